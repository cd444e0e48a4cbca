// LinescanModel: rays from the trajectory, and the time solve that inverts them.
#include <vw/Camera/LinescanModel.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace vw::camera {

namespace {

bool finite3(Vector3 const& p) {
  return std::isfinite(p(0)) && std::isfinite(p(1)) && std::isfinite(p(2));
}

// Strictly opposite signs (a zero is handled by the caller as a root on its own).
bool opposite_signs(double a, double b) { return (a < 0 && b > 0) || (a > 0 && b < 0); }

// Lines to which the time solve refines a root: far below what a 1e-6 px round trip needs,
// still well above double rounding for images of up to ~1e6 lines.
constexpr double kLineTolerance = 1e-10;
constexpr int kScanPieces = 64;

} // namespace

LinescanModel::LinescanModel(LinescanSensor const& s) : m_sensor(s) {
  auto positive = [](double x) { return std::isfinite(x) && x > 0; };
  if (s.lines < 1 || s.samples < 1)
    vw_throw(ArgumentErr() << "LinescanModel: the image must have at least one line and one "
                              "sample (given " << s.lines << " lines of " << s.samples << " samples)");
  if (!positive(s.line_period))
    vw_throw(ArgumentErr() << "LinescanModel: line_period must be positive and finite (given "
                           << s.line_period << ")");
  if (!positive(s.focal_length))
    vw_throw(ArgumentErr() << "LinescanModel: focal_length must be positive and finite (given "
                           << s.focal_length << ")");
  if (!positive(s.pixel_pitch))
    vw_throw(ArgumentErr() << "LinescanModel: pixel_pitch must be positive and finite (given "
                           << s.pixel_pitch << ")");
  if (!std::isfinite(s.first_line_time) || !std::isfinite(s.principal_sample) ||
      !std::isfinite(s.along_track_offset))
    vw_throw(ArgumentErr() << "LinescanModel: first_line_time, principal_sample and "
                              "along_track_offset must be finite");
  // Every pixel direction (x, y0, f) of the line lies in the plane spanned by X = (1,0,0)
  // and (0, y0, f); its normal is X x (0, y0, f) = (0, -f, y0), taken here with the sign
  // that points along +Y (the along-track direction).
  m_normal_cam = normalize(Vector3(0, s.focal_length, -s.along_track_offset));
  m_margin_lines = std::max(16.0, s.lines / 2.0);
}

void LinescanModel::set_search_margin_lines(double margin) {
  if (!std::isfinite(margin) || margin < 0)
    vw_throw(ArgumentErr() << "LinescanModel: the search margin must be finite and >= 0 (given "
                           << margin << " lines)");
  m_margin_lines = margin;
}

Vector3 LinescanModel::direction_camera(double u) const {
  return Vector3((u - m_sensor.principal_sample) * m_sensor.pixel_pitch,
                 m_sensor.along_track_offset, m_sensor.focal_length);
}

Vector3 LinescanModel::camera_center(Vector2 const& pix) const {
  return camera_center_at_line(pix(1));
}

Quat LinescanModel::camera_pose(Vector2 const& pix) const {
  return camera_pose_at_line(pix(1));
}

// The row map's directions are computed as here, with the pose of the same line.
Vector3 LinescanModel::pixel_to_vector(Vector2 const& pix) const {
  if (!std::isfinite(pix(0)) || !std::isfinite(pix(1)))
    vw_throw(PixelToRayErr() << type() << " camera model: pixel " << pix << " is not finite");
  Quat const pose = camera_pose_at_line(pix(1));
  return normalize(pose.rotate(direction_camera(pix(0))));
}

bool LinescanModel::column_at(Vector3 const& point, Vector3 const& center, Quat const& pose,
                              double& u) const {
  // In camera coordinates a point of the sensor plane is lambda * (x, y0, f); it is in
  // front when lambda > 0, i.e. when its z is, and then x / z = (u - u0) * pitch / f.
  Vector3 const p = pose.conj().rotate(point - center);
  if (!(p(2) > 0)) return false;
  u = m_sensor.principal_sample + m_sensor.focal_length * p(0) / (p(2) * m_sensor.pixel_pitch);
  return std::isfinite(u);
}

void LinescanModel::throw_behind(Vector3 const& point, double v) const {
  vw_throw(PointToPixelErr() << type() << " camera model: the point " << point
                             << " is behind the sensor (or on its centre) when it crosses the "
                                "sensor's plane, at line " << v);
}

double LinescanModel::plane_distance(Vector3 const& point, double v) const {
  Vector3 const n = camera_pose_at_line(v).rotate(m_normal_cam);
  return dot_prod(n, point - camera_center_at_line(v));
}

// Brent's method on [a, b], g(a) and g(b) of opposite signs: keeps a bracket [b, c] around
// the root with b the best estimate, tries inverse quadratic interpolation through the last
// three iterates (the secant through two when only two differ) and takes that step only if
// it lands inside the bracket's near three quarters and shrinks faster than half the step
// before last; otherwise it bisects, so it never does worse than about twice bisection.
bool LinescanModel::solve_in(Vector3 const& point, double a, double ga, double b, double gb,
                             double& v) const {
  double c = a, gc = ga;
  double step = b - a, prev_step = step;
  for (int iter = 0; iter < 200; ++iter) {
    if ((gb > 0 && gc > 0) || (gb < 0 && gc < 0)) {  // the root left [b, c]: re-bracket with a
      c = a;
      gc = ga;
      step = prev_step = b - a;
    }
    if (std::abs(gc) < std::abs(gb)) {  // b must be the best estimate
      a = b, ga = gb;
      b = c, gb = gc;
      c = a, gc = ga;
    }
    double const tol = 2 * std::numeric_limits<double>::epsilon() * std::abs(b) + 0.5 * kLineTolerance;
    double const half = 0.5 * (c - b);
    if (gb == 0 || std::abs(half) <= tol) {
      v = b;
      return true;
    }
    if (std::abs(prev_step) >= tol && std::abs(ga) > std::abs(gb)) {
      double p, q;
      double const s = gb / ga;
      if (a == c) {  // secant through a and b
        p = 2 * half * s;
        q = 1 - s;
      } else {  // inverse quadratic through a, b, c
        double const qa = ga / gc, r = gb / gc;
        p = s * (2 * half * qa * (qa - r) - (b - a) * (r - 1));
        q = (qa - 1) * (r - 1) * (s - 1);
      }
      if (p > 0) q = -q;
      else p = -p;
      if (2 * p < std::min(3 * half * q - std::abs(tol * q), std::abs(prev_step * q))) {
        prev_step = step;
        step = p / q;
      } else {
        step = prev_step = half;
      }
    } else {
      step = prev_step = half;
    }
    a = b, ga = gb;
    b += std::abs(step) > tol ? step : (half > 0 ? tol : -tol);
    gb = plane_distance(point, b);
    if (!std::isfinite(gb)) return false;
  }
  return false;
}

int LinescanModel::locate(Vector3 const& point, Vector2& pix, double& line) const {
  if (!finite3(point)) return 1;
  double const lo = -m_margin_lines, hi = m_sensor.lines - 1 + m_margin_lines;
  // The image covers rows -0.5 to lines - 0.5 (pixel centres 0 to lines - 1), so a point on
  // the first or last line is inside whatever the round-off of its root.
  double const first_row = -0.5, last_row = m_sensor.lines - 0.5;

  // Evaluates a root: its column if the point is in front there.
  auto image_at = [&](double v, double& u) {
    return column_at(point, camera_center_at_line(v), camera_pose_at_line(v), u);
  };

  double const glo = plane_distance(point, lo), ghi = plane_distance(point, hi);
  bool seen_behind = false;
  double behind_line = 0;
  if (opposite_signs(glo, ghi)) {  // the usual case: the sensor plane sweeps once past the point
    double v, u;
    if (solve_in(point, lo, glo, hi, ghi, v)) {
      bool const front = image_at(v, u);
      if (front && v >= first_row && v <= last_row) {
        pix = Vector2(u, v);
        return 0;
      }
      if (!front) seen_behind = true, behind_line = v;
    }
  }

  // Every sign change over kScanPieces pieces of the range (and exact zeros at the nodes);
  // of the roots in front, the one nearest the image's rows, the earliest on a tie.
  double best_u = 0, best_v = 0, best_gap = std::numeric_limits<double>::infinity();
  auto consider = [&](double v) {
    double u;
    if (!image_at(v, u)) {
      if (!seen_behind) behind_line = v;
      seen_behind = true;
      return;
    }
    double const gap = std::max({0.0, first_row - v, v - last_row});
    if (gap < best_gap) best_gap = gap, best_u = u, best_v = v;
  };
  double x0 = lo, g0 = glo;
  if (g0 == 0) consider(x0);
  for (int k = 1; k <= kScanPieces; ++k) {
    double const x1 = k == kScanPieces ? hi : lo + (hi - lo) * k / kScanPieces;
    double const g1 = k == kScanPieces ? ghi : plane_distance(point, x1);
    double v;
    if (g1 == 0) consider(x1);
    else if (opposite_signs(g0, g1) && solve_in(point, x0, g0, x1, g1, v)) consider(v);
    x0 = x1, g0 = g1;
  }
  if (best_gap < std::numeric_limits<double>::infinity()) {
    pix = Vector2(best_u, best_v);
    return 0;
  }
  line = behind_line;
  return seen_behind ? 2 : 3;
}

Vector2 LinescanModel::point_to_pixel(Vector3 const& point) const {
  Vector2 pix;
  double line = 0;
  switch (locate(point, pix, line)) {
  case 0: return pix;
  case 1:
    vw_throw(PointToPixelErr() << type() << " camera model: the point " << point << " is not finite");
  case 2: throw_behind(point, line);
  default: break;
  }
  vw_throw(PointToPixelErr() << type() << " camera model: the point " << point
                             << " is never in the sensor's plane between lines " << -m_margin_lines
                             << " and " << m_sensor.lines - 1 + m_margin_lines << " (the image's "
                             << m_sensor.lines << " lines and a margin of " << m_margin_lines
                             << "): it is not seen");
}

void LinescanModel::point_to_pixel_row(Vector3 const* points, Vector2* pixels, std::size_t n) const {
  for (std::size_t i = 0; i < n; ++i) {
    double line;
    if (locate(points[i], pixels[i], line) != 0) pixels[i] = detail::nan_pixel();
  }
}

void LinescanModel::pixel_to_ray_row(Vector2 const* pixels, Vector3* centers, Vector3* directions,
                                     std::size_t n) const {
  // The trajectory once per line: a row of an image has one.
  double last_line = std::numeric_limits<double>::quiet_NaN();
  Vector3 center;
  Quat pose;
  for (std::size_t i = 0; i < n; ++i) {
    Vector2 const& pix = pixels[i];
    if (!std::isfinite(pix(0)) || !std::isfinite(pix(1))) {
      centers[i] = directions[i] = detail::nan_vector();
      continue;
    }
    if (!(pix(1) == last_line)) {
      last_line = pix(1);
      center = camera_center_at_line(last_line);
      pose = camera_pose_at_line(last_line);
    }
    centers[i] = center;
    directions[i] = normalize(pose.rotate(direction_camera(pix(0))));
  }
}

} // namespace vw::camera
