// LinearPushbroomModel: constant velocity, fixed orientation, closed-form projection.
#include <vw/Camera/LinearPushbroomModel.h>

#include <cmath>

namespace vw::camera {

namespace {
bool finite3(Vector3 const& p) {
  return std::isfinite(p(0)) && std::isfinite(p(1)) && std::isfinite(p(2));
}
} // namespace

LinearPushbroomModel::LinearPushbroomModel(LinescanSensor const& sensor, Vector3 const& position,
                                           Vector3 const& velocity, Quat const& pose)
    : LinescanModel(sensor), m_position(position), m_velocity(velocity) {
  if (!finite3(position) || !finite3(velocity))
    vw_throw(ArgumentErr() << "LinearPushbroomModel: position " << position << " and velocity "
                           << velocity << " must be finite");
  if (!(pose.norm() > 0) || !std::isfinite(pose.norm()))
    vw_throw(ArgumentErr() << "LinearPushbroomModel: the pose quaternion " << pose
                           << " is zero or not finite");
  m_pose = pose.normalized();
  m_normal = m_pose.rotate(plane_normal_camera());
  double const speed = norm_2(velocity);
  double const sweep = dot_prod(m_normal, velocity);  // speed of the plane along its normal
  // Below ~1e-9 rad between the velocity and the plane, a point's line is pure round-off.
  if (!(speed > 0) || !(std::abs(sweep) > 1e-9 * speed))
    vw_throw(ArgumentErr() << "LinearPushbroomModel: the velocity " << velocity
                           << " is zero or lies in the sensor's plane (normal " << m_normal
                           << "), so the sensor never sweeps across the scene");
  m_lines_per_unit = 1 / (sweep * sensor.line_period);
}

Vector3 LinearPushbroomModel::camera_center_at_time(double t) const {
  return m_position + m_velocity * (t - sensor().first_line_time);
}

Vector3 LinearPushbroomModel::camera_center_at_line(double v) const {
  return m_position + m_velocity * (v * sensor().line_period);
}

// The point P is in the sensor plane at line v when n . (P - C(v)) = 0 with
// C(v) = position + velocity * v * line_period, a linear equation in v:
//   v = n . (P - position) / (n . velocity * line_period),
// the orthographic along-track coordinate of Gupta & Hartley's model. The column is then the
// perspective projection from C(v) (LinescanModel::column_at).
bool LinearPushbroomModel::project(Vector3 const& point, Vector2& pix, double& line) const {
  double const v = dot_prod(m_normal, point - m_position) * m_lines_per_unit;
  line = v;
  double u;
  if (!column_at(point, camera_center_at_line(v), m_pose, u)) return false;
  pix = Vector2(u, v);
  return true;
}

Vector2 LinearPushbroomModel::point_to_pixel(Vector3 const& point) const {
  if (!finite3(point))
    vw_throw(PointToPixelErr() << type() << " camera model: the point " << point << " is not finite");
  Vector2 pix;
  double v;
  if (!project(point, pix, v)) throw_behind(point, v);
  return pix;
}

void LinearPushbroomModel::point_to_pixel_row(Vector3 const* points, Vector2* pixels,
                                              std::size_t n) const {
  for (std::size_t i = 0; i < n; ++i) {
    double v;
    if (!finite3(points[i]) || !project(points[i], pixels[i], v)) pixels[i] = detail::nan_pixel();
  }
}

} // namespace vw::camera
