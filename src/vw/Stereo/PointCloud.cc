#include <vw/Stereo/PointCloud.h>

#include <vw/Core/Exception.h>
#include <vw/FileIO/detail/AtomicFile.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

namespace vw::stereo {

namespace {

bool is_point(Vector3 const& p) {
  return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]) && !(p[0] == 0 && p[1] == 0 && p[2] == 0);
}

/// Appends v as 8 little-endian bytes.
void put_double(std::vector<unsigned char>& out, double v) {
  std::uint64_t bits;
  std::memcpy(&bits, &v, 8);
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<unsigned char>(bits >> (8 * i)));
}

std::size_t write_ply(std::string const& filename, ImageView<Vector3> const& points,
                      ImageView<PixelRGB<uint8>> const* colors) {
  if (colors && (colors->cols() != points.cols() || colors->rows() != points.rows()))
    vw_throw(ArgumentErr() << "write_point_cloud_ply: \"" << filename << "\": the colour image is "
                           << colors->cols() << "x" << colors->rows() << ", the point cloud " << points.cols()
                           << "x" << points.rows());
  std::size_t count = 0;
  for (int32 y = 0; y < points.rows(); ++y)
    for (int32 x = 0; x < points.cols(); ++x) count += is_point(points(x, y));

  AtomicFileWriter file(filename, "PLY");
  std::string header = "ply\nformat binary_little_endian 1.0\ncomment NASA Vision Workbench point cloud\n";
  header += "element vertex " + std::to_string(count) + "\n";
  header += "property double x\nproperty double y\nproperty double z\n";
  if (colors) header += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  header += "end_header\n";
  if (std::fwrite(header.data(), 1, header.size(), file.file()) != header.size()) file.fail("cannot write the header");
  std::vector<unsigned char> row;
  for (int32 y = 0; y < points.rows(); ++y) {
    row.clear();
    for (int32 x = 0; x < points.cols(); ++x) {
      Vector3 const& p = points(x, y);
      if (!is_point(p)) continue;
      for (int i = 0; i < 3; ++i) put_double(row, p[i]);
      if (colors) {
        PixelRGB<uint8> const& c = (*colors)(x, y);
        row.insert(row.end(), {c.r(), c.g(), c.b()});
      }
    }
    if (!row.empty() && std::fwrite(row.data(), 1, row.size(), file.file()) != row.size())
      file.fail("cannot write the points");
  }
  file.commit();
  return count;
}

}  // namespace

std::size_t write_point_cloud_ply(std::string const& filename, ImageView<Vector3> const& points) {
  return write_ply(filename, points, nullptr);
}

std::size_t write_point_cloud_ply(std::string const& filename, ImageView<Vector3> const& points,
                                  ImageView<PixelRGB<uint8>> const& colors) {
  return write_ply(filename, points, &colors);
}

}  // namespace vw::stereo
