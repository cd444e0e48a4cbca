// CAHVORModel: construction, the Newton back projection, pose, the .cahvor file, and
// linearize_camera (the best-fit CAHV).
#include <vw/Camera/CAHVORModel.h>

#include <vw/Camera/CAHVFile.h>
#include <vw/Math/LinearAlgebra.h>
#include <vw/Math/Matrix.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <ostream>
#include <vector>

namespace vw::camera {
namespace {

void check_distortion(Vector3 const& A, Vector3 const& O, Vector3 const& R, char const* where) {
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(O[i]) || !std::isfinite(R[i]))
      vw_throw(ArgumentErr() << where << ": a non-finite O or R");
  if (!(norm_2(O) > 0)) vw_throw(ArgumentErr() << where << ": O is the zero vector");
  if (!(dot_prod(O, A) > 0))
    vw_throw(ArgumentErr() << where << ": the optical axis O = " << O
                           << " does not point forward (O.A <= 0, A = " << A << ")");
  if (!(1 + R[0] > 0))
    vw_throw(ArgumentErr() << where << ": 1 + r0 must be positive (R = " << R << ")");
}

// The angle-mapping polynomial t -> t (k0 + r1 t^2 + r2 t^4) with k0 = 1 + r0, t = tan of
// the angle off the axis. Its derivative k0 + 3 r1 t^2 + 5 r2 t^4 is a quadratic in t^2.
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

CAHVORModel::CAHVORModel(Vector3 const& c, Vector3 const& a, Vector3 const& h, Vector3 const& v,
                         Vector3 const& o, Vector3 const& r)
    : C(c), A(a), H(h), V(v), O(o), R(r) {
  CAHVModel const check(C, A, H, V);  // ArgumentErr for a degenerate CAHV part
  check_distortion(A, O, R, "CAHVORModel");
  O = normalize(O);
}

CAHVORModel::CAHVORModel(CAHVModel const& cahv)
    : CAHVORModel(cahv.C, cahv.A, cahv.H, cahv.V, cahv.A, Vector3(0, 0, 0)) {}

CAHVORModel::CAHVORModel(std::string const& filename) {
  detail::CmodFile const f(filename, {"C", "A", "H", "V", "O", "R", "E", "Dimensions", "Hs",
                                      "Hc", "Vs", "Vc", "Theta"});
  if (f.has("E"))
    f.fail("E", "has the entrance-pupil term 'E': CAHVORE models are not supported");
  C = f.vector3("C");
  A = f.vector3("A");
  H = f.vector3("H");
  V = f.vector3("V");
  O = f.vector3("O");
  R = f.vector3("R");
  try {
    *this = CAHVORModel(C, A, H, V, O, R);
  } catch (ArgumentErr const& e) {
    vw_throw(ArgumentErr() << filename << ": " << e.what());
  }
}

void CAHVORModel::write_cahvor(std::string const& filename) const {
  std::ofstream out(filename);
  if (!out) vw_throw(IOErr() << filename << ": cannot create the camera model file");
  CAHVModel const linear = cahv();
  out << "# CAHVOR camera model (JPL's text format)\n";
  out << "Model = CAHVOR = perspective, distortion\n";
  detail::write_cmod_vector(out, "C", C);
  detail::write_cmod_vector(out, "A", A);
  detail::write_cmod_vector(out, "H", H);
  detail::write_cmod_vector(out, "V", V);
  detail::write_cmod_vector(out, "O", O);
  detail::write_cmod_vector(out, "R", R);
  detail::write_cmod_scalar(out, "Hs", linear.hs());
  detail::write_cmod_scalar(out, "Hc", linear.hc());
  detail::write_cmod_scalar(out, "Vs", linear.vs());
  detail::write_cmod_scalar(out, "Vc", linear.vc());
  out.flush();
  if (!out) vw_throw(IOErr() << filename << ": write error");
}

CAHVModel CAHVORModel::cahv() const { return CAHVModel(C, A, H, V); }

Quat CAHVORModel::camera_pose(Vector2 const& pix) const { return cahv().camera_pose(pix); }

Vector3 CAHVORModel::pixel_to_vector(Vector2 const& pix) const {
  // The CAHV ray of the pixel: a point d of the distorted ray (see CAHVModel.h).
  Vector3 const d = detail::cahv_ray(A, H, V, pix[0], pix[1]);
  double const zeta = dot_prod(d, O);
  if (!(zeta > 0))
    vw_throw(PixelToRayErr() << "CAHVOR camera model: pixel " << pix
                             << " sees no ray in front of the lens (its CAHV ray makes 90 "
                                "degrees or more with O)");
  Vector3 const lp = d - O * zeta;  // distorted perpendicular part
  double const tp = norm_2(lp) / zeta;
  if (tp == 0) return d;

  // Solve value(t) = tp on the increasing branch [0, fold): Newton steps, with bisection
  // whenever a step leaves the bracket, so it always converges when a root exists.
  RadialMap const map{1 + R[0], R[1], R[2]};
  double lo = 0, hi = map.fold();
  if (std::isfinite(hi)) {
    if (map.value(hi) <= tp)
      vw_throw(PixelToRayErr() << "CAHVOR camera model: pixel " << pix
                               << " is beyond the fold of the radial distortion (tan of its "
                                  "angle off O, "
                               << tp << ", exceeds the largest the lens images, "
                               << map.value(hi) << ")");
  } else {
    hi = std::max(tp / map.k0, 1.0);
    for (int i = 0; map.value(hi) <= tp; ++i) {
      if (i == 64) vw_throw(PixelToRayErr() << "CAHVOR camera model: pixel " << pix << " has no ray");
      hi *= 2;
    }
  }
  // Start from the tangent the distortion at t' would give: near the root for mild lenses.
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
  if (!converged && map.value(t) != tp)
    vw_throw(PixelToRayErr() << "CAHVOR camera model: the distortion inversion did not converge "
                                "for pixel "
                             << pix);
  Vector3 const p = O * zeta + lp * (t / tp);
  return p / norm_2(p);
}

std::ostream& operator<<(std::ostream& os, CAHVORModel const& m) {
  return os << "CAHVOR(C = " << m.C << ", A = " << m.A << ", H = " << m.H << ", V = " << m.V
            << ", O = " << m.O << ", R = " << m.R << ")";
}

CAHVModel linearize_camera(CAHVORModel const& model, int cols, int rows, double* max_residual) {
  // A single row or column of rays does not fix the other axis of the image plane.
  if (cols < 2 || rows < 2)
    vw_throw(ArgumentErr() << "linearize_camera: the image size " << cols << "x" << rows
                           << " is too small (at least 2x2 pixels)");
  // The rays of a grid over the image, corners included.
  struct Sample {
    double u, v;
    Vector3 d;
  };
  std::vector<Sample> samples;
  int const nu = std::min(cols, 32), nv = std::min(rows, 32);
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      double const u = nu == 1 ? 0.0 : (cols - 1) * double(i) / (nu - 1);
      double const v = nv == 1 ? 0.0 : (rows - 1) * double(j) / (nv - 1);
      try {
        samples.push_back({u, v, model.pixel_to_vector(Vector2(u, v))});
      } catch (PixelToRayErr const&) {
        // Beyond the lens's fold: nothing to fit there.
      }
    }
  if (samples.size() < 8)
    vw_throw(ArgumentErr() << "linearize_camera: only " << samples.size()
                           << " pixels of the grid have a ray; cannot fit a CAHV");

  // Normalized pixel coordinates x = (u - cu) / s keep the problem well scaled.
  double const cu = (cols - 1) / 2.0, cv = (rows - 1) / 2.0, s = std::max(cols, rows) / 2.0;
  // For rays e scaled so that e.A = 1, x (e.A) - e.Hn is the error in x. Stack the rays as
  // the rows of E (n x 3) and the rows x_i e_i as XE: for a fixed A, the best Hn is the
  // least-squares solution of E Hn = XE A, which leaves the error P XE A, P the projection
  // off E's column space (from E's SVD, without forming normal equations). With the same for
  // y, the best unit A is the right singular vector of [P XE; P YE] of the smallest singular
  // value. The scaling 1 / (d.A) uses the previous A, so repeating converges to the least
  // squares of the pixel errors.
  std::size_t const n = samples.size();
  Vector3 a = normalize(model.A), hn, vn;
  for (int iter = 0; iter < 20; ++iter) {
    Matrix<double> E(n, 3), XE(n, 3), YE(n, 3);
    for (std::size_t i = 0; i < n; ++i) {
      Vector3 const e = samples[i].d / dot_prod(samples[i].d, a);
      double const x = (samples[i].u - cu) / s, y = (samples[i].v - cv) / s;
      for (int c = 0; c < 3; ++c) {
        E(i, c) = e[c];
        XE(i, c) = x * e[c];
        YE(i, c) = y * e[c];
      }
    }
    Matrix<double> U, VT;
    Vector<double> sv;
    svd(E, U, sv, VT);
    if (!(sv[2] > 1e-12 * sv[0]))
      vw_throw(ArgumentErr() << "linearize_camera: the rays of the grid are coplanar");
    Matrix<double> const Ut = transpose(U);
    Matrix<double> const PX = XE - U * (Ut * XE), PY = YE - U * (Ut * YE);
    Matrix<double> W(2 * n, 3);
    for (std::size_t i = 0; i < n; ++i)
      for (int c = 0; c < 3; ++c) {
        W(i, c) = PX(i, c);
        W(n + i, c) = PY(i, c);
      }
    Matrix<double> U2, VT2;
    Vector<double> sv2;
    svd(W, U2, sv2, VT2);
    Vector3 next(VT2(2, 0), VT2(2, 1), VT2(2, 2));
    if (dot_prod(next, model.A) < 0) next = -next;
    hn = least_squares(E, XE * next);
    vn = least_squares(E, YE * next);
    double const change = norm_2(next - a);
    a = next;
    if (change < 1e-15) break;
  }
  CAHVModel const result(model.C, a, hn * s + a * cu, vn * s + a * cv);

  if (max_residual) {
    double worst = 0;
    for (Sample const& smp : samples) {
      Vector2 const p = result.point_to_pixel(model.C + smp.d);
      worst = std::max(worst, std::hypot(p[0] - smp.u, p[1] - smp.v));
    }
    *max_residual = worst;
  }
  return result;
}

} // namespace vw::camera
