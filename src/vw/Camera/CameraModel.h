// The camera model interface (guide chapter 7.2): forward projection of a 3-D point to a
// pixel, and back projection of a pixel to a ray (origin camera_center, direction
// pixel_to_vector). Coordinates are not homogeneous: pixels are Vector2 (column, row, with
// (0,0) the centre of the top-left pixel), points and directions are Vector3.
//
//   CAHVModel cam(C, A, H, V);
//   Vector2 pix = cam.point_to_pixel(point);
//   Vector3 ray_origin = cam.camera_center(pix), ray_dir = cam.pixel_to_vector(pix);
//   // every point ray_origin + t * ray_dir (t > 0) projects back to pix
//
// Subclass CameraModel for a new geometry. Linescan models have a different centre and
// pose per image row, which is why camera_center and camera_pose take the pixel.
//
// Row maps. point_to_pixel_row and pixel_to_ray_row are the non-throwing forms of the
// single-point functions, for loops over whole images (camera_transform, stereo, mosaics):
//
//   std::vector<Vector3> pts = ...;  std::vector<Vector2> pix(pts.size());
//   cam.point_to_pixel_row(pts.data(), pix.data(), pts.size());
//   if (std::isnan(pix[i][0])) ...   // cam cannot image pts[i]
//
// The no-projection rule: where the single-point function throws PointToPixelErr or
// PixelToRayErr, the row map writes NaN to every component of that element's outputs and
// goes on; everywhere else it writes exactly what the single-point function returns. An
// input with a NaN component gives NaN outputs without calling the model. The base class's
// defaults call the single-point functions and catch, so a subclass of your own has row maps
// without writing any; the built-in models override them with code that throws nothing. A
// subclass that overrides a single-point function of a built-in model overrides the matching
// row map too (or calls the CameraModel:: default from it), or the two disagree.
#ifndef VW_CAMERA_CAMERAMODEL_H
#define VW_CAMERA_CAMERAMODEL_H

#include <vw/Core/Exception.h>
#include <vw/Math/Quaternion.h>
#include <vw/Math/Vector.h>

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>

namespace vw {
namespace camera {

/// A point cannot be projected (behind the camera, on its centre, or no solution found).
VW_DEFINE_EXCEPTION(PointToPixelErr, Exception);
/// A pixel has no ray (outside the model's valid domain, or its inversion did not converge).
VW_DEFINE_EXCEPTION(PixelToRayErr, Exception);

class CameraModel {
public:
  virtual ~CameraModel();

  /// The model's name, e.g. "CAHV", "Pinhole".
  virtual std::string type() const = 0;

  /// The pixel where `point` (world coordinates) is imaged. PointToPixelErr if it cannot be.
  virtual Vector2 point_to_pixel(Vector3 const& point) const = 0;

  /// The unit direction, in world coordinates, of the ray seen by `pix`.
  virtual Vector3 pixel_to_vector(Vector2 const& pix) const = 0;

  /// The origin of the ray seen by `pix` (the same for every pixel of a frame camera).
  virtual Vector3 camera_center(Vector2 const& pix = Vector2()) const = 0;

  /// The rotation from camera to world coordinates when `pix` was taken. Models without a
  /// defined camera frame throw NoImplErr.
  virtual Quat camera_pose(Vector2 const& pix = Vector2()) const;

  /// For i < n: pixels[i] = point_to_pixel(points[i]), or (NaN, NaN) where that throws (the
  /// no-projection rule above). Throws nothing for the built-in models.
  virtual void point_to_pixel_row(Vector3 const* points, Vector2* pixels, std::size_t n) const;

  /// For i < n: centers[i] = camera_center(pixels[i]) and directions[i] =
  /// pixel_to_vector(pixels[i]), or both all NaN where either throws.
  virtual void pixel_to_ray_row(Vector2 const* pixels, Vector3* centers, Vector3* directions,
                                std::size_t n) const;
};

namespace detail {
inline bool has_nan(Vector2 const& p) { return p[0] != p[0] || p[1] != p[1]; }
inline bool has_nan(Vector3 const& p) { return p[0] != p[0] || p[1] != p[1] || p[2] != p[2]; }
inline Vector2 nan_pixel() {
  double const nan = std::numeric_limits<double>::quiet_NaN();
  return Vector2(nan, nan);
}
inline Vector3 nan_vector() {
  double const nan = std::numeric_limits<double>::quiet_NaN();
  return Vector3(nan, nan, nan);
}
} // namespace detail

/// For i < n, the pixel of `to` seeing the point one unit along the ray of pixel (x0 + i, y)
/// of `from` (to.point_to_pixel(from.camera_center(p) + from.pixel_to_vector(p))), NaN where
/// either model has no projection: the two row maps, a chunk of pixels at a time, without
/// exceptions for the built-in models. What CameraTransform computes for its rows.
void map_pixel_row_by_rays(CameraModel const& from, CameraModel const& to, std::int32_t x0,
                           std::int32_t y, std::int32_t n, double* sx, double* sy);

} // namespace camera
} // namespace vw

#endif // VW_CAMERA_CAMERAMODEL_H
