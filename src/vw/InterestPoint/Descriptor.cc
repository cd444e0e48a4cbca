// The PCA basis of the PCA descriptor: made from patches, written and read as OpenEXR.
#include <vw/FileIO/ReadWrite.h>
#include <vw/InterestPoint/Descriptor.h>
#include <vw/Math/LinearAlgebra.h>
#include <vw/Math/Matrix.h>

#include <filesystem>

namespace vw::ip {

PCABasis make_pca_basis(std::vector<Vector<float>> const& patches, int32 components) {
  if (patches.size() < 2) vw_throw(ArgumentErr() << "make_pca_basis: " << patches.size() << " patches (at least 2)");
  std::size_t const n = patches.size(), len = patches[0].size();
  if (len == 0) vw_throw(ArgumentErr() << "make_pca_basis: empty patches");
  if (components < 1 || std::size_t(components) > std::min(n, len))
    vw_throw(ArgumentErr() << "make_pca_basis: " << components << " components from " << n << " patches of " << len
                           << " values");
  std::vector<double> mean(len, 0.0);
  for (Vector<float> const& p : patches) {
    if (p.size() != len) vw_throw(ArgumentErr() << "make_pca_basis: patches of " << len << " and " << p.size() << " values");
    for (std::size_t i = 0; i < len; ++i) mean[i] += p(i);
  }
  for (double& m : mean) m /= double(n);
  Matrix<double> centred(n, len);
  for (std::size_t r = 0; r < n; ++r)
    for (std::size_t i = 0; i < len; ++i) centred(r, i) = patches[r](i) - mean[i];
  Matrix<double> u, vt;
  Vector<double> s;
  svd(centred, u, s, vt);  // the rows of vt are the principal directions, by variance
  PCABasis out{ImageView<float>(int32(len), components), ImageView<float>(int32(len), 1)};
  for (int32 c = 0; c < components; ++c)
    for (std::size_t i = 0; i < len; ++i) out.basis(int32(i), c) = float(vt(std::size_t(c), i));
  for (std::size_t i = 0; i < len; ++i) out.average(int32(i), 0) = float(mean[i]);
  return out;
}

void write_pca_basis(PCABasis const& pca, std::string const& basis_file, std::string const& average_file) {
  write_image(basis_file, pca.basis);
  write_image(average_file, pca.average);
}

namespace {
ImageView<float> read_pca_image(std::string const& file, char const* what) {
  if (!std::filesystem::exists(file))
    vw_throw(IOErr() << "PCA descriptor: cannot read the " << what << " " << file << " (in "
                     << std::filesystem::current_path().string() << "): no such file");
  ImageView<float> image;
  try {
    read_image(image, file);
  } catch (Exception const& e) {
    vw_throw(IOErr() << "PCA descriptor: cannot read the " << what << " " << file << ": " << e.what());
  }
  return image;
}
} // namespace

PCABasis read_pca_basis(std::string const& basis_file, std::string const& average_file) {
  PCABasis out{read_pca_image(basis_file, "basis"), read_pca_image(average_file, "average")};
  if (out.average.rows() != 1 || out.average.cols() != out.basis.cols())
    vw_throw(IOErr() << "PCA descriptor: the average " << average_file << " is " << out.average.cols() << "x"
                     << out.average.rows() << ", not one row of " << out.basis.cols() << " like the basis "
                     << basis_file);
  return out;
}

} // namespace vw::ip
