// The inversion of the CAHVOR / CAHVORE radial distortion polynomial: see CAHVRadial.h.
#include <vw/Camera/detail/CAHVRadial.h>

#include <vw/Camera/CameraModel.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace vw::camera::detail {
namespace {

// The map t -> t (k0 + r1 t^2 + r2 t^4) with k0 = 1 + r0. Its derivative
// k0 + 3 r1 t^2 + 5 r2 t^4 is a quadratic in t^2.
struct RadialMap {
  double k0, r1, r2;
  double value(double t) const {
    double const t2 = t * t;
    return t * (k0 + t2 * (r1 + t2 * r2));
  }
  double slope(double t) const {
    double const t2 = t * t;
    return k0 + t2 * (3 * r1 + 5 * r2 * t2);
  }
  // The smallest t > 0 where the slope is 0 (the map folds back there), or +infinity.
  double fold() const {
    double x = std::numeric_limits<double>::infinity();  // x = t^2
    if (r2 == 0) {
      if (r1 < 0) x = -k0 / (3 * r1);
    } else {
      double const disc = 9 * r1 * r1 - 20 * r2 * k0;
      if (disc >= 0) {
        // Roots of 5 r2 x^2 + 3 r1 x + k0, in the cancellation-free form.
        double const q = -0.5 * (3 * r1 + std::copysign(std::sqrt(disc), r1));
        for (double root : {q / (5 * r2), q != 0 ? k0 / q : -1.0})
          if (root > 0) x = std::min(x, root);
      }
    }
    return std::sqrt(x);
  }
};

} // namespace

RadialInversion try_invert_radial(Vector3 const& R, double tp, double& t_out) {
  // Solve value(t) = tp on the increasing branch [0, fold): Newton steps, with bisection
  // whenever a step leaves the bracket, so it always converges when a root exists.
  RadialMap const map{1 + R[0], R[1], R[2]};
  double lo = 0, hi = map.fold();
  if (std::isfinite(hi)) {
    if (map.value(hi) <= tp) return RadialInversion::BeyondFold;
  } else {
    hi = std::max(tp / map.k0, 1.0);
    for (int i = 0; map.value(hi) <= tp; ++i) {
      if (i == 64) return RadialInversion::NoRoot;
      hi *= 2;
    }
  }
  // Start from the t the distortion at t' would give: near the root for mild lenses.
  double t = std::clamp(tp / (map.value(tp) / tp), lo, hi);
  bool converged = false;
  for (int iter = 0; iter < 100 && !converged; ++iter) {
    double const f = map.value(t) - tp;
    if (f == 0) break;
    (f < 0 ? lo : hi) = t;
    double const step = f / map.slope(t);
    // Converged when the step is at rounding level (it may then not move t off the bracket
    // end it just set: test it before the bracket does).
    bool const tiny_step = std::abs(step) <= 1e-14 * t;
    double next = t - step;
    if (!tiny_step && !(next > lo && next < hi)) next = 0.5 * (lo + hi);
    converged = tiny_step || hi - lo <= 1e-15 * hi;
    t = next;
  }
  if (!converged && map.value(t) != tp) return RadialInversion::NoConvergence;
  t_out = t;
  return RadialInversion::Ok;
}

double invert_radial(Vector3 const& R, double tp, char const* model, Vector2 const& pix) {
  double t = 0;
  RadialInversion const why = try_invert_radial(R, tp, t);
  if (why != RadialInversion::Ok) throw_radial_failure(why, R, tp, model, pix);
  return t;
}

void throw_radial_failure(RadialInversion why, Vector3 const& R, double tp, char const* model,
                          Vector2 const& pix) {
  switch (why) {
  case RadialInversion::Ok: break;
  case RadialInversion::BeyondFold: {
    RadialMap const map{1 + R[0], R[1], R[2]};
    vw_throw(PixelToRayErr() << model << " camera model: pixel " << pix
                             << " is beyond the fold of the radial distortion (its distance "
                                "off O, "
                             << tp << ", exceeds the largest the lens images, "
                             << map.value(map.fold()) << ")");
  }
  case RadialInversion::NoRoot:
    vw_throw(PixelToRayErr() << model << " camera model: pixel " << pix << " has no ray");
  case RadialInversion::NoConvergence: break;
  }
  vw_throw(PixelToRayErr() << model << " camera model: the distortion inversion did not "
                              "converge for pixel "
                           << pix);
}

} // namespace vw::camera::detail
