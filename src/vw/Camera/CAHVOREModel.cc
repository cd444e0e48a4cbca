// CAHVOREModel: construction, the Newton solves of both projections, the pupil offset, the
// .cahvore file, and linearize_camera. The derivation is in CAHVOREModel.h.
#include <vw/Camera/CAHVOREModel.h>

#include <vw/Camera/detail/CAHVFile.h>
#include <vw/Camera/detail/CAHVFit.h>
#include <vw/Camera/detail/CAHVRadial.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <ostream>
#include <string>

namespace vw::camera {
namespace {

constexpr double kPi = std::numbers::pi;

// theta - sin(theta), given sin(theta), without the cancellation near 0 (the series there,
// to theta^7).
double theta_minus_sin(double theta, double sin_theta) {
  if (std::abs(theta) < 1e-3) {
    double const t2 = theta * theta;
    return theta * t2 / 6 * (1 - t2 / 20 * (1 - t2 / 42));
  }
  return theta - sin_theta;
}

// The virtual perspective distance chi of the incidence angle theta for the linearity L.
double chi_of_theta(double L, double theta) {
  if (L > 0) return std::tan(L * theta) / L;
  if (L < 0) return std::sin(L * theta) / L;
  return theta;
}

void check_cahvore(Vector3 const& A, Vector3 const& O, Vector3 const& R, Vector3 const& E,
                   double L) {
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(O[i]) || !std::isfinite(R[i]) || !std::isfinite(E[i]))
      vw_throw(ArgumentErr() << "CAHVOREModel: a non-finite O, R or E");
  if (!std::isfinite(L)) vw_throw(ArgumentErr() << "CAHVOREModel: the linearity is not finite");
  if (!(norm_2(O) > 0)) vw_throw(ArgumentErr() << "CAHVOREModel: O is the zero vector");
  if (!(dot_prod(O, A) > 0))
    vw_throw(ArgumentErr() << "CAHVOREModel: the optical axis O = " << O
                           << " does not point forward (O.A <= 0, A = " << A << ")");
  if (!(1 + R[0] > 0))
    vw_throw(ArgumentErr() << "CAHVOREModel: 1 + r0 must be positive (R = " << R << ")");
}

} // namespace

CAHVOREModel::CAHVOREModel(Vector3 const& c, Vector3 const& a, Vector3 const& h,
                           Vector3 const& v, Vector3 const& o, Vector3 const& r,
                           Vector3 const& e, double linearity)
    : C(c), A(a), H(h), V(v), O(o), R(r), E(e), L(linearity) {
  CAHVModel const check(C, A, H, V);  // ArgumentErr for a degenerate CAHV part
  check_cahvore(A, O, R, E, L);
  O = normalize(O);
}

CAHVOREModel::CAHVOREModel(CAHVORModel const& m)
    : CAHVOREModel(m.C, m.A, m.H, m.V, m.O, m.R, Vector3(0, 0, 0), perspective) {}

CAHVOREModel::CAHVOREModel(std::string const& filename) {
  detail::CmodFile const f(filename, {"C", "A", "H", "V", "O", "R", "E", "T", "P", "Dimensions",
                                      "Hs", "Hc", "Vs", "Vc", "Theta"});
  C = f.vector3("C");
  A = f.vector3("A");
  H = f.vector3("H");
  V = f.vector3("V");
  O = f.vector3("O");
  R = f.vector3("R");
  E = f.vector3("E");
  // The lens type, given two ways: JPL's cmod and mrcal put it in the Model line
  // ("CAHVORE1", "CAHVORE2", "CAHVORE3,0.4"), other writers in T and P. Both give the same
  // rule: 1 perspective, 2 fisheye (a parameter with them is not used), 3 general with its
  // linearity. Without a type, P alone gives the linearity.
  auto const linearity = [&](int type, std::optional<double> parameter, std::string const& key) -> double {
    if (type == 1) return perspective;
    if (type == 2) return fisheye;
    if (type != 3) f.fail(key, "the CAHVORE lens type must be 1 (perspective), 2 (fisheye) or 3 (general)");
    if (!parameter)
      f.fail(key, key == "T" ? "the general lens type (T = 3) needs its parameter 'P'"
                             : "the general lens type (CAHVORE3) needs its linearity, as in 'CAHVORE3,0.4'");
    return *parameter;
  };
  std::optional<double> from_lines, from_model;
  if (f.has("T")) {
    double const t = f.scalar("T");
    int const type = t == 1 ? 1 : t == 2 ? 2 : t == 3 ? 3 : 0;
    from_lines = linearity(type, f.has("P") ? std::optional(f.scalar("P")) : std::nullopt, "T");
  } else if (f.has("P")) {
    from_lines = f.scalar("P");
  }
  f.expect_family("CAHVORE");
  if (auto const name = f.model_name(); name && name->family == "CAHVORE" && name->type)
    from_model = linearity(*name->type, name->parameter, "Model");
  // JPL writes the Model's parameter with 6 significant digits (%g).
  if (from_lines && from_model &&
      std::abs(*from_lines - *from_model) > 1e-6 * std::max(1.0, std::abs(*from_lines)))
    f.fail(f.has("T") ? "T" : "P",
           "the lens given by T/P (L = " + detail::cmod_number(*from_lines) +
               ") disagrees with the Model line (line " + std::to_string(f.line_of("Model")) +
               ", L = " + detail::cmod_number(*from_model) + ")");
  if (!from_lines && !from_model)
    f.fail("", "neither the lens type (a 'T' line, or 'Model = CAHVORE<type>') nor its linearity 'P' is given");
  L = from_lines ? *from_lines : *from_model;
  try {
    *this = CAHVOREModel(C, A, H, V, O, R, E, L);
  } catch (ArgumentErr const& e) {
    vw_throw(ArgumentErr() << filename << ": " << e.what());
  }
}

void CAHVOREModel::write_cahvore(std::string const& filename) const {
  // The Model line as JPL's cmod writes it, which is where JPL's and mrcal's readers look
  // for the lens type; T and P repeat it for the readers that look there.
  int const t = L == perspective ? 1 : L == fisheye ? 2 : 3;
  std::string const model = t == 1   ? "CAHVORE1 = perspective, distortion, pupil"
                            : t == 2 ? "CAHVORE2 = fish-eye"
                                     : "CAHVORE3," + detail::cmod_number(L) + " = general";
  detail::write_cmod_file(filename, "CAHVORE", model, cahv(), [&](std::ostream& out) {
    detail::write_cmod_vector(out, "O", O);
    detail::write_cmod_vector(out, "R", R);
    detail::write_cmod_vector(out, "E", E);
    out << "T = " << t << "\n";
    detail::write_cmod_scalar(out, "P", L);
  });
}

CAHVModel CAHVOREModel::cahv() const { return CAHVModel(C, A, H, V); }

Quat CAHVOREModel::camera_pose(Vector2 const& pix) const { return cahv().camera_pose(pix); }

double CAHVOREModel::pupil_offset(double theta) const {
  double const s = std::sin(theta);
  if (s == 0) return 0;
  double const t2 = theta * theta;
  return theta_minus_sin(theta, s) / s * (E[0] + t2 * (E[1] + t2 * E[2]));
}

int CAHVOREModel::project(Vector3 const& point, Vector2& pix, double& info) const {
  Vector3 const p = point - C;
  double const zeta = dot_prod(p, O);
  Vector3 const l = p - O * zeta;
  double const lambda = norm_2(l);

  // Newton on f(theta) (see the header), from the root of the fixed-pupil camera. f' is
  // about |p| there, so for pupil terms small next to the range the first step is nearly
  // the whole correction; quadratic convergence makes a step of 1e-12 the last one needed.
  // At the start sin and cos are lambda / |p| and zeta / |p|: no trigonometry needed.
  double theta = std::atan2(lambda, zeta);
  double const range = std::hypot(lambda, zeta);
  bool converged = lambda == 0;  // on the axis: theta is 0 or pi exactly
  for (int iter = 0; iter < 50 && !converged; ++iter) {
    double const s = iter == 0 ? lambda / range : std::sin(theta);
    double const c = iter == 0 ? zeta / range : std::cos(theta), t2 = theta * theta;
    double const e = E[0] + t2 * (E[1] + t2 * E[2]);
    double const de = theta * (2 * E[1] + 4 * E[2] * t2);
    double const tms = theta_minus_sin(theta, s);
    double const f = zeta * s - lambda * c - tms * e;
    double const fp = zeta * c + lambda * s - (1 - c) * e - tms * de;
    if (f == 0) {
      converged = true;
      break;
    }
    double const step = f / fp;
    if (!std::isfinite(step)) break;
    theta -= step;
    converged = std::abs(step) <= 1e-12 * (1 + theta);
  }
  if (!converged || !(theta >= 0 && theta < kPi)) return 1;
  info = theta;
  if (std::abs(L) * theta >= kPi / 2) return 2;

  // The virtual perspective point p' (p itself on the axis).
  Vector3 q = p;
  double const chi = chi_of_theta(L, theta);
  if (chi != 0) {
    double const c2 = chi * chi;
    double const mu = R[0] + c2 * (R[1] + c2 * R[2]);
    q = O * (lambda / chi) + l * (1 + mu);
  }
  double const depth = dot_prod(q, A);
  info = depth;
  if (!(depth > 0)) return 3;
  pix = Vector2(dot_prod(q, H) / depth, dot_prod(q, V) / depth);
  return 0;
}

Vector2 CAHVOREModel::point_to_pixel(Vector3 const& point) const {
  Vector2 pix;
  double info = 0;
  switch (project(point, pix, info)) {
  case 0: return pix;
  case 1:
    vw_throw(PointToPixelErr() << "CAHVORE camera model: the point (" << point[0] << ", "
                               << point[1] << ", " << point[2]
                               << ") has no incidence angle (behind the lens, or the "
                                  "entrance-pupil solve did not converge)");
  case 2:
    vw_throw(PointToPixelErr() << "CAHVORE camera model: the point (" << point[0] << ", "
                               << point[1] << ", " << point[2] << ") is " << info * 180 / kPi
                               << " degrees off the axis, more than the lens (linearity " << L
                               << ") images");
  default: detail::throw_point_behind("CAHVORE", point, info);
  }
}

int CAHVOREModel::try_back_project(Vector2 const& pix, double& theta, Vector3& dir, double& info) const {
  Vector3 const d = detail::cahv_ray(A, H, V, pix[0], pix[1]);
  double const zeta = dot_prod(d, O);
  if (!(zeta > 0)) return 1;
  Vector3 const lp = d - O * zeta;
  double const lpn = norm_2(lp);
  double const tp = lpn / zeta;
  if (tp == 0) {  // on the axis
    theta = 0;
    dir = d;
    return 0;
  }
  double chi = 0;
  if (auto const r = detail::try_invert_radial(R, tp, chi); r != detail::RadialInversion::Ok) {
    info = tp;
    return 3 + int(r);
  }
  if (L > 0) {
    theta = std::atan(L * chi) / L;
  } else if (L < 0) {
    double const x = L * chi;
    info = std::abs(x);
    if (!(std::abs(x) <= 1)) return 2;
    theta = std::asin(x) / L;
  } else {
    theta = chi;
  }
  info = theta;
  if (!(theta < kPi)) return 3;
  dir = lp * (std::sin(theta) / lpn) + O * std::cos(theta);
  dir = dir / norm_2(dir);
  return 0;
}

void CAHVOREModel::back_project(Vector2 const& pix, double& theta, Vector3& dir) const {
  double info = 0;
  int const status = try_back_project(pix, theta, dir, info);
  if (status == 0) return;
  if (status == 1)
    vw_throw(PixelToRayErr() << "CAHVORE camera model: pixel " << pix
                             << " sees no ray in front of the lens (its CAHV ray makes 90 "
                                "degrees or more with O)");
  if (status == 2)
    vw_throw(PixelToRayErr() << "CAHVORE camera model: pixel " << pix
                             << " is beyond the field of the lens (|L chi| = " << info
                             << " > 1 for the linearity " << L << ")");
  if (status == 3)
    vw_throw(PixelToRayErr() << "CAHVORE camera model: pixel " << pix << " would see "
                             << info * 180 / kPi << " degrees off the axis (180 at most)");
  detail::throw_radial_failure(detail::RadialInversion(status - 3), R, info, "CAHVORE", pix);
}

Vector3 CAHVOREModel::pixel_to_vector(Vector2 const& pix) const {
  double theta;
  Vector3 dir;
  back_project(pix, theta, dir);
  return dir;
}

Vector3 CAHVOREModel::camera_center(Vector2 const& pix) const {
  double theta;
  Vector3 dir;
  back_project(pix, theta, dir);
  return C + O * pupil_offset(theta);
}

void CAHVOREModel::point_to_pixel_row(Vector3 const* points, Vector2* pixels, std::size_t n) const {
  for (std::size_t i = 0; i < n; ++i) {
    double info;
    if (detail::has_nan(points[i]) || project(points[i], pixels[i], info) != 0) pixels[i] = detail::nan_pixel();
  }
}

void CAHVOREModel::pixel_to_ray_row(Vector2 const* pixels, Vector3* centers, Vector3* directions,
                                    std::size_t n) const {
  for (std::size_t i = 0; i < n; ++i) {
    double theta, info;
    if (!detail::has_nan(pixels[i]) && try_back_project(pixels[i], theta, directions[i], info) == 0) {
      centers[i] = C + O * pupil_offset(theta);
    } else {
      centers[i] = directions[i] = detail::nan_vector();
    }
  }
}

std::ostream& operator<<(std::ostream& os, CAHVOREModel const& m) {
  return os << "CAHVORE(C = " << m.C << ", A = " << m.A << ", H = " << m.H << ", V = " << m.V
            << ", O = " << m.O << ", R = " << m.R << ", E = " << m.E << ", L = " << m.L << ")";
}

CAHVModel linearize_camera(CAHVOREModel const& model, int cols, int rows, double* max_residual) {
  return detail::fit_cahv(model, model.C, model.A, cols, rows, max_residual, "linearize_camera");
}

} // namespace vw::camera
