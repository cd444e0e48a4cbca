// Descriptors (guide §11.5): the vector that identifies an interest point across images.
//
//   PatchDescriptor<float> pd;                       // the 41x41 patch around each point
//   generate_descriptors(points, source_image, pd);
//
//   ImageOctaveHistory<ImageInterestData<float>> history;
//   detector.record_history(&history);               // before interest_points(src, &detector)
//   SIFT_Descriptor<float> sd;                       // from the plane at each point's scale
//   generate_descriptors(points, history, sd);
//
// A descriptor class has `pixel_type`, `size()` and one of
//   void compute_descriptor(ImageView<T> const& image, InterestPoint& point) const;
//   void compute_descriptor(ImageInterestData<T> const& data, InterestPoint& point) const;
// with the point in that image's pixels (position and scale); generate_descriptors gives
// each the form it wants, for every point at once (in parallel: compute_descriptor must be
// thread-safe).
#ifndef VW_INTERESTPOINT_DESCRIPTOR_H
#define VW_INTERESTPOINT_DESCRIPTOR_H

#include <vw/Core/ThreadPool.h>
#include <vw/Image/EdgeExtension.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/Interpolation.h>
#include <vw/InterestPoint/ImageInterestData.h>
#include <vw/InterestPoint/ImageOctave.h>
#include <vw/InterestPoint/InterestData.h>
#include <vw/InterestPoint/SIFTHistogram.h>
#include <vw/Math/Vector.h>

#include <cmath>
#include <cstddef>
#include <string>
#include <type_traits>
#include <vector>

namespace vw::ip {

/// The 41x41 samples of the image around a point, on a grid rotated to its orientation and
/// spaced by its scale (one pixel at scale 1), read with bilinear interpolation (constant
/// edge extension), less their mean and scaled to unit length: 1681 values (zero on flat
/// ground).
template <class T> class PatchDescriptor {
public:
  using pixel_type = T;
  static constexpr int32 width = 41;
  std::size_t size() const { return std::size_t(width) * width; }

  void compute_descriptor(ImageView<T> const& image, InterestPoint& point) const {
    point.descriptor = sample(image, point);
  }

  /// The patch values, normalized as above.
  Vector<float> sample(ImageView<T> const& image, InterestPoint const& point) const {
    auto const view = interpolate(image, BilinearInterpolation(), ConstantEdgeExtension());
    double const step = point.scale > 0 ? point.scale : 1;
    double const c = std::cos(point.orientation) * step, s = std::sin(point.orientation) * step;
    Vector<float> out(size());
    int32 const h = width / 2;
    double sum = 0;
    std::size_t n = 0;
    for (int32 j = -h; j <= h; ++j)
      for (int32 i = -h; i <= h; ++i, ++n) {
        double const px = point.x + c * i - s * j, py = point.y + s * i + c * j;
        out(n) = float(view(px, py));
        sum += out(n);
      }
    float const mean = float(sum / double(n));
    double n2 = 0;
    for (float& v : out) {
      v -= mean;
      n2 += double(v) * v;
    }
    float const inv = n2 > 0 ? float(1 / std::sqrt(n2)) : 0.f;
    for (float& v : out) v *= inv;
    return out;
  }
};

/// A PCA basis for patches: `basis` holds one component per row (cols = the patch length),
/// `average` the mean patch (one row). As files: pca_basis.exr and pca_avg.exr.
struct PCABasis {
  ImageView<float> basis;
  ImageView<float> average;
  int32 components() const { return basis.rows(); }
  int32 length() const { return basis.cols(); }
};

/// The mean and the first `components` principal components of `patches` (all of one
/// length, at least 2 of them, components at most their number): an SVD of the centred data.
PCABasis make_pca_basis(std::vector<Vector<float>> const& patches, int32 components);
/// Writes the basis and the average as one-channel float OpenEXR images.
void write_pca_basis(PCABasis const& pca, std::string const& basis_file = "pca_basis.exr",
                     std::string const& average_file = "pca_avg.exr");
/// Reads them back; IOErr naming the file when one is missing or unreadable, or when their
/// sizes disagree.
PCABasis read_pca_basis(std::string const& basis_file = "pca_basis.exr",
                        std::string const& average_file = "pca_avg.exr");

/// The PCA descriptor: the patch (PatchDescriptor) projected on a PCA basis read, by
/// default, from pca_basis.exr and pca_avg.exr in the current directory:
/// d_c = sum_i basis(i, c) (patch_i - average_i), one value per component.
template <class T> class PCADescriptor {
public:
  using pixel_type = T;
  explicit PCADescriptor(std::string const& basis_file = "pca_basis.exr",
                         std::string const& average_file = "pca_avg.exr")
      : PCADescriptor(read_pca_basis(basis_file, average_file)) {}
  explicit PCADescriptor(PCABasis pca) : m_pca(std::move(pca)) {
    if (std::size_t(m_pca.length()) != m_patch.size())
      vw_throw(ArgumentErr() << "PCADescriptor: the basis has " << m_pca.length() << " values per component, not "
                             << m_patch.size() << " (a 41x41 patch)");
  }
  std::size_t size() const { return std::size_t(m_pca.components()); }
  PCABasis const& basis() const { return m_pca; }

  void compute_descriptor(ImageView<T> const& image, InterestPoint& point) const {
    Vector<float> const patch = m_patch.sample(image, point);
    float const* avg = m_pca.average.data();
    Vector<float> out(size());
    for (int32 c = 0; c < m_pca.components(); ++c) {
      float const* b = &m_pca.basis(0, c);
      double sum = 0;
      for (std::size_t i = 0; i < patch.size(); ++i) sum += double(b[i]) * (patch(i) - avg[i]);
      out(std::size_t(c)) = float(sum);
    }
    point.descriptor = out;
  }

private:
  PatchDescriptor<T> m_patch;
  PCABasis m_pca;
};

/// SIFT's descriptor: 4x4 cells x 8 direction bins = 128 values from the gradients around
/// the point (detail::sift_histogram), rotated to its orientation, cells 3 scales wide.
template <class T> class SIFT_Descriptor {
public:
  using pixel_type = T;
  std::size_t size() const { return detail::sift_length; }

  void compute_descriptor(ImageInterestData<T> const& data, InterestPoint& point) const {
    Vector<float> out(size());
    detail::sift_histogram(data.magnitude.data(), data.orientation.data(), data.cols(), data.rows(),
                           data.magnitude.rstride(), point.x, point.y, point.scale, point.orientation, out.data());
    point.descriptor = out;
  }
};

namespace detail {

template <class G, class T>
concept DescribesGradients = requires(G const& g, ImageInterestData<T> const& d, InterestPoint& p) {
  g.compute_descriptor(d, p);
};

/// Every point of a std::vector or std::list, by address.
template <class Container> std::vector<InterestPoint*> point_addresses(Container& points) {
  std::vector<InterestPoint*> out;
  for (InterestPoint& p : points) out.push_back(&p);
  return out;
}

} // namespace detail

/// Gives every point (a std::vector or std::list of InterestPoint, positions and scales in
/// the pixels of `source_image`) its descriptor from `source_image` (any one-plane view,
/// rasterized once; its gradients are computed when the generator wants them).
template <class Container, ImageViewConcept ViewT, class Generator>
void generate_descriptors(Container& points, ViewT const& source_image, Generator const& generator) {
  using T = typename Generator::pixel_type;
  std::vector<InterestPoint*> const all = detail::point_addresses(points);
  if (all.empty()) return;
  if (source_image.cols() == 0 || source_image.rows() == 0 || source_image.planes() != 1)
    vw_throw(ArgumentErr() << "generate_descriptors: the source image is " << source_image.cols() << "x"
                           << source_image.rows() << "x" << source_image.planes() << ", not one non-empty plane");
  ImageView<T> image = source_image;
  if constexpr (detail::DescribesGradients<Generator, T>) {
    ImageInterestData<T> const data(image);
    parallel_for(all.size(), [&](std::size_t i) { generator.compute_descriptor(data, *all[i]); });
  } else {
    parallel_for(all.size(), [&](std::size_t i) { generator.compute_descriptor(image, *all[i]); });
  }
}

/// Gives every point its descriptor from the plane of `history` nearest to its scale
/// (ImageOctaveHistory::locate), in that plane's pixels. The history is the one the
/// detector recorded while finding these points (an untiled run: interest_points with no
/// tile size, as recording history forbids parallel tiles and keeps only the last image).
template <class Container, class T, class Generator>
void generate_descriptors(Container& points, ImageOctaveHistory<ImageInterestData<T>> const& history,
                          Generator const& generator) {
  static_assert(std::is_same_v<typename Generator::pixel_type, T>, "the generator's pixel type is the history's");
  std::vector<InterestPoint*> const all = detail::point_addresses(points);
  if (all.empty()) return;
  if (history.octaves().empty()) vw_throw(LogicErr() << "generate_descriptors: the history is empty (record_history before detecting)");
  parallel_for(all.size(), [&](std::size_t i) {
    InterestPoint& p = *all[i];
    std::size_t octave;
    int plane;
    history.locate(p.scale, octave, plane);
    ImageInterestData<T> const& data = history.octaves()[octave][std::size_t(plane)];
    float const b = history.base_scale(octave);
    InterestPoint local = p;
    local.x /= b;
    local.y /= b;
    local.scale /= b;
    if constexpr (detail::DescribesGradients<Generator, T>) generator.compute_descriptor(data, local);
    else generator.compute_descriptor(data.source, local);
    p.descriptor = std::move(local.descriptor);
  });
}

} // namespace vw::ip

#endif // VW_INTERESTPOINT_DESCRIPTOR_H
