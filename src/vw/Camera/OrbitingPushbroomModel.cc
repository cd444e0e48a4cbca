// OrbitingPushbroomModel: Hermite positions and slerp orientations between samples.
#include <vw/Camera/OrbitingPushbroomModel.h>

#include <algorithm>
#include <cmath>
#include <utility>

namespace vw::camera {

namespace {

bool finite3(Vector3 const& p) {
  return std::isfinite(p(0)) && std::isfinite(p(1)) && std::isfinite(p(2));
}

void check_series(char const* what, double t0, double dt, std::size_t n) {
  if (n < 2)
    vw_throw(ArgumentErr() << "OrbitingPushbroomModel: at least two " << what
                           << " samples are needed (given " << n << ")");
  if (!std::isfinite(t0) || !std::isfinite(dt) || !(dt > 0))
    vw_throw(ArgumentErr() << "OrbitingPushbroomModel: the " << what << " samples need a finite t0 "
                              "and a positive, finite dt (given t0 = " << t0 << ", dt = " << dt << ")");
}

// Velocities at evenly spaced samples by second-order finite differences.
std::vector<Vector3> estimate_velocities(std::vector<Vector3> const& p, double dt) {
  std::size_t const n = p.size();
  std::vector<Vector3> v(n);
  if (n == 2) {
    v[0] = v[1] = (p[1] - p[0]) / dt;
    return v;
  }
  for (std::size_t k = 1; k + 1 < n; ++k) v[k] = (p[k + 1] - p[k - 1]) / (2 * dt);
  // One-sided: p'(0) ~ (-3 p0 + 4 p1 - p2) / 2dt, exact for quadratics like the central one.
  v[0] = (p[0] * -3.0 + p[1] * 4.0 - p[2]) / (2 * dt);
  v[n - 1] = (p[n - 1] * 3.0 - p[n - 2] * 4.0 + p[n - 3]) / (2 * dt);
  return v;
}

} // namespace

OrbitingPushbroomModel::OrbitingPushbroomModel(LinescanSensor const& sensor, double position_t0,
                                               double position_dt, std::vector<Vector3> positions,
                                               double pose_t0, double pose_dt, std::vector<Quat> poses,
                                               std::vector<Vector3> velocities)
    : LinescanModel(sensor), m_pos_t0(position_t0), m_pos_dt(position_dt), m_pose_t0(pose_t0),
      m_pose_dt(pose_dt), m_positions(std::move(positions)), m_poses(std::move(poses)) {
  check_series("position", m_pos_t0, m_pos_dt, m_positions.size());
  check_series("pose", m_pose_t0, m_pose_dt, m_poses.size());
  // Both series must span the image's lines: outside them the model only extrapolates (for
  // the search margin), and a series that misses the image is usually a t0 or dt in the
  // wrong unit or epoch.
  double const span = (sensor.lines - 1) * sensor.line_period;  // of the image's lines
  auto check_cover = [&](char const* what, double t0, double dt, std::size_t n) {
    double const start = sensor.first_line_time - t0, end = dt * double(n - 1);  // since t0
    double const slack = 1e-9 * end;
    if (start < -slack || start + span > end + slack)
      vw_throw(ArgumentErr() << "OrbitingPushbroomModel: the " << what << " samples span times "
                             << t0 << " to " << t0 + end << " s, which does not cover the image's lines ("
                             << sensor.first_line_time << " to " << sensor.first_line_time + span << " s)");
  };
  check_cover("position", m_pos_t0, m_pos_dt, m_positions.size());
  check_cover("pose", m_pose_t0, m_pose_dt, m_poses.size());
  // Exact when the series start near the first line (Sterbenz), however large the times.
  m_line0_after_pos_t0 = sensor.first_line_time - m_pos_t0;
  m_line0_after_pose_t0 = sensor.first_line_time - m_pose_t0;
  for (std::size_t k = 0; k < m_positions.size(); ++k)
    if (!finite3(m_positions[k]))
      vw_throw(ArgumentErr() << "OrbitingPushbroomModel: position sample " << k << " "
                             << m_positions[k] << " is not finite");
  if (!velocities.empty()) {
    if (velocities.size() != m_positions.size())
      vw_throw(ArgumentErr() << "OrbitingPushbroomModel: " << velocities.size()
                             << " velocities given for " << m_positions.size()
                             << " positions (give one per position, or none)");
    for (std::size_t k = 0; k < velocities.size(); ++k)
      if (!finite3(velocities[k]))
        vw_throw(ArgumentErr() << "OrbitingPushbroomModel: velocity sample " << k << " "
                               << velocities[k] << " is not finite");
    m_velocities = std::move(velocities);
  } else {
    m_velocities = estimate_velocities(m_positions, m_pos_dt);
  }

  for (std::size_t k = 0; k < m_poses.size(); ++k) {
    double const n = m_poses[k].norm();
    if (!(n > 0) || !std::isfinite(n))
      vw_throw(ArgumentErr() << "OrbitingPushbroomModel: pose sample " << k << " " << m_poses[k]
                             << " is zero or not finite");
    m_poses[k] = m_poses[k].normalized();
  }
  // The rotation from each pose sample to the next, in the first one's frame, as axis and
  // angle: with r = q_k^-1 q_k+1 = (cos(a/2), sin(a/2) axis), a = 2 atan2(|r_xyz|, r_w),
  // accurate at every angle (acos(r_w) loses half the digits for small ones).
  for (std::size_t k = 0; k + 1 < m_poses.size(); ++k) {
    Quat r = m_poses[k].conj() * m_poses[k + 1];
    if (r.w() < 0) r = -r;  // the shorter arc
    double const s = std::sqrt(r.x() * r.x() + r.y() * r.y() + r.z() * r.z());
    m_step_angle.push_back(2 * std::atan2(s, r.w()));
    m_step_axis.push_back(s > 0 ? Vector3(r.x() / s, r.y() / s, r.z() / s) : Vector3(1, 0, 0));
  }
}

std::size_t OrbitingPushbroomModel::piece(double elapsed, double dt, std::size_t n, double& x) {
  double const s = elapsed / dt;
  double const k = std::clamp(std::floor(s), 0.0, double(n - 2));  // NaN-safe below
  std::size_t const i = std::isfinite(k) ? std::size_t(k) : 0;
  x = s - double(i);
  return i;
}

// Cubic Hermite on [k, k+1] in the unit parameter x: p(x) = h00 p_k + h10 dt v_k + h01 p_k+1
// + h11 dt v_k+1 with h00 = 2x^3 - 3x^2 + 1, h10 = x^3 - 2x^2 + x, h01 = 3x^2 - 2x^3 and
// h11 = x^3 - x^2: h00 and h01 give the end values, h10 and h11 the end slopes.
Vector3 OrbitingPushbroomModel::camera_center_at_time(double t) const { return position_at(t - m_pos_t0); }

Vector3 OrbitingPushbroomModel::camera_center_at_line(double v) const {
  return position_at(m_line0_after_pos_t0 + v * sensor().line_period);
}

Vector3 OrbitingPushbroomModel::position_at(double elapsed) const {
  double x;
  std::size_t const k = piece(elapsed, m_pos_dt, m_positions.size(), x);
  double const x2 = x * x, x3 = x2 * x;
  double const h00 = 2 * x3 - 3 * x2 + 1, h10 = x3 - 2 * x2 + x, h01 = 3 * x2 - 2 * x3, h11 = x3 - x2;
  return m_positions[k] * h00 + m_positions[k + 1] * h01 +
         (m_velocities[k] * h10 + m_velocities[k + 1] * h11) * m_pos_dt;
}

Vector3 OrbitingPushbroomModel::camera_velocity_at_time(double t) const {
  double x;
  std::size_t const k = piece(t - m_pos_t0, m_pos_dt, m_positions.size(), x);
  double const x2 = x * x;
  // d/dx of the Hermite basis; d/dt = d/dx / dt.
  double const d00 = 6 * x2 - 6 * x, d10 = 3 * x2 - 4 * x + 1, d11 = 3 * x2 - 2 * x;
  return (m_positions[k + 1] - m_positions[k]) * (-d00 / m_pos_dt) + m_velocities[k] * d10 +
         m_velocities[k + 1] * d11;
}

// slerp(x, q_k, q_k+1) = q_k * (cos(x a / 2), sin(x a / 2) axis).
Quat OrbitingPushbroomModel::camera_pose_at_time(double t) const { return pose_at(t - m_pose_t0); }

Quat OrbitingPushbroomModel::camera_pose_at_line(double v) const {
  return pose_at(m_line0_after_pose_t0 + v * sensor().line_period);
}

Quat OrbitingPushbroomModel::pose_at(double elapsed) const {
  double x;
  std::size_t const k = piece(elapsed, m_pose_dt, m_poses.size(), x);
  double const half = 0.5 * x * m_step_angle[k];
  double const s = std::sin(half);
  Vector3 const& a = m_step_axis[k];
  return m_poses[k] * Quat(std::cos(half), a(0) * s, a(1) * s, a(2) * s);
}

} // namespace vw::camera
