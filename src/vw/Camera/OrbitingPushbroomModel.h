// A pushbroom camera on a curved path with a varying pointing (guide 7.3.2), e.g. on an
// orbiter: a linescan sensor (see LinescanModel.h) whose trajectory is given as evenly spaced
// samples, positions p_k at position_t0 + k * position_dt and camera->world rotations q_k at
// pose_t0 + k * pose_dt (the two series may have different times and spacings).
//
// Between samples:
// - positions follow the cubic Hermite curve through p_k and p_k+1 whose end tangents are
//   the velocities at those samples: the ones given, else estimated by finite differences
//   (central (p_k+1 - p_k-1) / 2dt inside, the three-point one-sided formula at the ends,
//   the chord with only two samples). The curve passes through every sample, is C1 (one
//   velocity per sample), and reproduces quadratic motion exactly (cubic motion too when
//   the velocities are given). On a circular orbit of radius r and angular step w dt
//   between samples its error is about r (w dt)^3 / 60 with estimated velocities (3 mm at
//   r = 3600 km sampled every 4 s) and r (w dt)^4 / 384 with the true ones (2 um).
// - rotations follow slerp from q_k to q_k+1 (the shorter arc, constant angular speed),
//   evaluated as q_k * exp(s * log(q_k^-1 q_k+1)) with the logarithm from atan2, which
//   stays exact for the small steps between samples.
// Both series must cover the image's lines; times before the first or after the last
// sample (in the time solve's search margin) extrapolate the first or last piece. Per line,
// the interpolants take the time since each series' t0 (first_line_time - t0 is exact when
// they are close), so times counted from J2000 lose no precision.
//
//   LinescanSensor s;  s.lines = 4000;  s.samples = 2000;  s.line_period = 5e-3;
//   s.focal_length = 5000;  s.principal_sample = 999.5;
//   OrbitingPushbroomModel cam(s, -60.0, 4.0, positions, -60.0, 4.0, orientations);
//   Vector2 pix = cam.point_to_pixel(ground_point);  // time solve of LinescanModel
#ifndef VW_CAMERA_ORBITINGPUSHBROOMMODEL_H
#define VW_CAMERA_ORBITINGPUSHBROOMMODEL_H

#include <vw/Camera/LinescanModel.h>

#include <vector>

namespace vw {
namespace camera {

class OrbitingPushbroomModel : public LinescanModel {
public:
  /// ArgumentErr for bad sensor parameters (see LinescanModel), fewer than two samples in
  /// either series, a non-positive or non-finite dt or t0, a series whose times do not
  /// cover the image's lines, non-finite samples, a zero quaternion, or `velocities` neither
  /// empty nor one per position.
  OrbitingPushbroomModel(LinescanSensor const& sensor, double position_t0, double position_dt,
                         std::vector<Vector3> positions, double pose_t0, double pose_dt,
                         std::vector<Quat> poses, std::vector<Vector3> velocities = {});

  std::string type() const override { return "OrbitingPushbroom"; }

  Vector3 camera_center_at_time(double t) const override;
  Quat camera_pose_at_time(double t) const override;
  Vector3 camera_center_at_line(double v) const override;
  Quat camera_pose_at_line(double v) const override;
  /// The derivative of the interpolated position.
  Vector3 camera_velocity_at_time(double t) const;

  double position_t0() const { return m_pos_t0; }
  double position_dt() const { return m_pos_dt; }
  double pose_t0() const { return m_pose_t0; }
  double pose_dt() const { return m_pose_dt; }
  std::vector<Vector3> const& positions() const { return m_positions; }
  /// The velocity at each position sample, given or estimated.
  std::vector<Vector3> const& velocities() const { return m_velocities; }
  /// The pose samples, normalized.
  std::vector<Quat> const& poses() const { return m_poses; }

private:
  // The sample interval [k, k+1] that serves the time `elapsed` after a series' t0, and its
  // place x in it (0 at k, 1 at k+1, outside [0, 1] when extrapolating).
  static std::size_t piece(double elapsed, double dt, std::size_t n, double& x);
  // The interpolants, at a time since the series' t0.
  Vector3 position_at(double elapsed) const;
  Quat pose_at(double elapsed) const;

  double m_pos_t0, m_pos_dt, m_pose_t0, m_pose_dt;
  double m_line0_after_pos_t0, m_line0_after_pose_t0;  // first_line_time - t0, per series
  std::vector<Vector3> m_positions, m_velocities;
  std::vector<Quat> m_poses;
  std::vector<Vector3> m_step_axis;   // unit axis of q_k^-1 q_k+1 (any unit vector if angle 0)
  std::vector<double> m_step_angle;   // its angle in [0, pi]
};

} // namespace camera
} // namespace vw

#endif // VW_CAMERA_ORBITINGPUSHBROOMMODEL_H
