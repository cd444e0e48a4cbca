// Triangulation (guide §12.4): the 3-D point two cameras see at a pair of matching pixels.
//
//   StereoModel model(&left_camera, &right_camera);
//   double miss;
//   Vector3 p = model(Vector2(120, 80), Vector2(95.5, 80.25), miss);   // miss: ray distance
//   ImageView<double> errors;
//   ImageView<Vector3> cloud = model(disparity, errors);               // (0, 0, 0) where invalid
//
// Each pixel's ray is camera_center(pix) + t pixel_to_vector(pix); the point is the midpoint
// of the shortest segment between the two rays and the error that segment's length (0 when
// the rays meet). Nearly parallel rays (their angle under 1e-8 rad: the point is at infinity
// for any baseline) and pixels without a ray give (0, 0, 0) with error 0. Works for any
// CameraModel; the cameras are borrowed and must outlive the model.
#ifndef VW_STEREO_STEREOMODEL_H
#define VW_STEREO_STEREOMODEL_H

#include <vw/Camera/CameraModel.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/PixelMask.h>
#include <vw/Math/Vector.h>

#include <cstddef>

namespace vw {
namespace stereo {

class StereoModel {
public:
  /// ArgumentErr if either camera is null.
  StereoModel(camera::CameraModel const* camera1, camera::CameraModel const* camera2);

  /// The point seen at pix1 by camera 1 and at pix2 by camera 2; err is the rays' distance.
  Vector3 operator()(Vector2 const& pix1, Vector2 const& pix2, double& err) const;

  /// The point cloud of a disparity map (pixel (x, y) of camera 1 matches (x, y) + d of
  /// camera 2): (0, 0, 0) and error 0 where d is invalid. err is resized to the map's size.
  ImageView<Vector3> operator()(ImageView<PixelMask<Vector2f>> const& disparity, ImageView<double>& err) const;

  /// For i < n: points[i] and errors[i] (if not null) of the pair pix1[i], pix2[i], through the
  /// cameras' row maps (no exception per pixel). A pair with a NaN gives (0, 0, 0), 0.
  void triangulate_row(Vector2 const* pix1, Vector2 const* pix2, Vector3* points, double* errors,
                       std::size_t n) const;

  /// The midpoint of the closest approach of two rays and its length (0, 0, 0 and 0 for
  /// parallel or undefined rays).
  static Vector3 closest_point(Vector3 const& origin1, Vector3 const& dir1, Vector3 const& origin2,
                               Vector3 const& dir2, double& err);

  camera::CameraModel const& camera1() const { return *m_camera1; }
  camera::CameraModel const& camera2() const { return *m_camera2; }

private:
  camera::CameraModel const* m_camera1;
  camera::CameraModel const* m_camera2;
};

}  // namespace stereo
}  // namespace vw

#endif  // VW_STEREO_STEREOMODEL_H
