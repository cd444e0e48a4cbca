// Writing point clouds (guide §12.4): an ImageView<Vector3> of points (StereoView's pixels,
// (0, 0, 0) where there is none) as a PLY file for meshing and viewers.
//
//   write_point_cloud_ply("run.ply", cloud);             // x, y, z as float64
//   write_point_cloud_ply("run.ply", cloud, left_rgb);   // with each point's colour
//
// The file is binary little-endian PLY 1.0 with one vertex per point that is non-zero and
// finite, in raster order: `property double x/y/z`, then `uchar red/green/blue` with a colour
// image (of the cloud's size, else ArgumentErr). It is written atomically like FileIO's
// images: a temporary file in the destination's folder put in place when complete, so a
// failed write leaves the destination as it was (IOErr naming the file). The other format of
// a point cloud is a 3-channel float TIFF: write_image("run-PC.tif", cloud).
#ifndef VW_STEREO_POINTCLOUD_H
#define VW_STEREO_POINTCLOUD_H

#include <vw/Image/ImageView.h>
#include <vw/Image/PixelTypes.h>
#include <vw/Math/Vector.h>

#include <cstddef>
#include <string>

namespace vw {
namespace stereo {

/// Writes the non-zero finite points; returns how many.
std::size_t write_point_cloud_ply(std::string const& filename, ImageView<Vector3> const& points);
/// The same with colour[x, y] for the point of pixel (x, y).
std::size_t write_point_cloud_ply(std::string const& filename, ImageView<Vector3> const& points,
                                  ImageView<PixelRGB<uint8>> const& colors);

}  // namespace stereo
}  // namespace vw

#endif  // VW_STEREO_POINTCLOUD_H
