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
#ifndef VW_CAMERA_CAMERAMODEL_H
#define VW_CAMERA_CAMERAMODEL_H

#include <vw/Core/Exception.h>
#include <vw/Math/Quaternion.h>
#include <vw/Math/Vector.h>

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
};

} // namespace camera
} // namespace vw

#endif // VW_CAMERA_CAMERAMODEL_H
