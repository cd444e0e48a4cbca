// Gupta & Hartley's linear pushbroom camera (guide 7.3.2): a linescan sensor (see
// LinescanModel.h for the sensor parameters and the camera frame) moving at a constant
// velocity with a fixed orientation. Its centre at time t is
//   C(t) = position + velocity * (t - first_line_time)
// (`position` is where it is when line 0 is read) and its camera->world rotation is `pose`
// at every time. The sensor plane keeps its normal n = pose * n_cam while it slides along
// the velocity, so the along-track image coordinate is an orthographic (affine) function of
// the point and point_to_pixel has a closed form (see the .cc); the across-track one stays a
// perspective projection.
//
//   LinescanSensor s;  s.lines = 2000;  s.samples = 1000;  s.line_period = 0.01;
//   s.focal_length = 1000;  s.principal_sample = 500;
//   Quat down(Matrix3x3(1, 0, 0, 0, -1, 0, 0, 0, -1));        // camera +Z = world -Z
//   LinearPushbroomModel cam(s, Vector3(0, 0, 1000), Vector3(0, -100, 0), down);
//   cam.point_to_pixel(Vector3(50, -30, 0));                  // (550, 30)
#ifndef VW_CAMERA_LINEARPUSHBROOMMODEL_H
#define VW_CAMERA_LINEARPUSHBROOMMODEL_H

#include <vw/Camera/LinescanModel.h>

namespace vw {
namespace camera {

class LinearPushbroomModel : public LinescanModel {
public:
  /// ArgumentErr for bad sensor parameters (see LinescanModel), non-finite vectors, a zero
  /// pose quaternion, or a velocity (nearly) parallel to the sensor plane, with which the
  /// sensor would never sweep across the scene.
  LinearPushbroomModel(LinescanSensor const& sensor, Vector3 const& position,
                       Vector3 const& velocity, Quat const& pose);

  std::string type() const override { return "LinearPushbroom"; }

  Vector3 position() const { return m_position; }
  Vector3 velocity() const { return m_velocity; }
  Quat pose() const { return m_pose; }

  Vector3 camera_center_at_time(double t) const override;
  Quat camera_pose_at_time(double) const override { return m_pose; }
  Vector3 camera_center_at_line(double v) const override;
  Quat camera_pose_at_line(double) const override { return m_pose; }

  /// Closed form: every point crosses the sensor plane exactly once, at any line (no search
  /// range). PointToPixelErr if it is behind the sensor then, or not finite.
  Vector2 point_to_pixel(Vector3 const& point) const override;
  /// The same closed form, NaN where point_to_pixel throws.
  void point_to_pixel_row(Vector3 const* points, Vector2* pixels, std::size_t n) const override;

private:
  // point_to_pixel of a finite point: false (and its line) when it is behind the sensor.
  bool project(Vector3 const& point, Vector2& pix, double& line) const;

  Vector3 m_position, m_velocity;
  Quat m_pose;
  Vector3 m_normal;          // sensor-plane normal in world coordinates
  double m_lines_per_unit;  // 1 / (n . velocity * line_period): lines per unit of distance along n
};

} // namespace camera
} // namespace vw

#endif // VW_CAMERA_LINEARPUSHBROOMMODEL_H
