// CAHVORModel: construction, the Newton back projection, pose, the .cahvor file, and
// linearize_camera (the best-fit CAHV).
#include <vw/Camera/CAHVORModel.h>

#include <vw/Camera/detail/CAHVFile.h>
#include <vw/Camera/detail/CAHVFit.h>
#include <vw/Camera/detail/CAHVRadial.h>

#include <cmath>
#include <ostream>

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
    f.fail("E", "has the entrance-pupil term 'E': this is a CAHVORE model (read it with CAHVOREModel)");
  f.expect_family("CAHVOR");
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
  detail::write_cmod_file(filename, "CAHVOR", "CAHVOR = perspective, distortion", cahv(), [&](std::ostream& out) {
    detail::write_cmod_vector(out, "O", O);
    detail::write_cmod_vector(out, "R", R);
  });
}

CAHVModel CAHVORModel::cahv() const { return CAHVModel(C, A, H, V); }

Quat CAHVORModel::camera_pose(Vector2 const& pix) const { return cahv().camera_pose(pix); }

int CAHVORModel::back_project(Vector2 const& pix, Vector3& dir, double& tp) const {
  // The CAHV ray of the pixel: a point d of the distorted ray (see CAHVModel.h).
  Vector3 const d = detail::cahv_ray(A, H, V, pix[0], pix[1]);
  double const zeta = dot_prod(d, O);
  if (!(zeta > 0)) return 1;
  Vector3 const lp = d - O * zeta;  // distorted perpendicular part
  tp = norm_2(lp) / zeta;
  if (tp == 0) {
    dir = d;
    return 0;
  }
  double t = 0;
  if (auto const r = detail::try_invert_radial(R, tp, t); r != detail::RadialInversion::Ok) return 1 + int(r);
  Vector3 const p = O * zeta + lp * (t / tp);
  dir = p / norm_2(p);
  return 0;
}

Vector3 CAHVORModel::pixel_to_vector(Vector2 const& pix) const {
  Vector3 dir;
  double tp = 0;
  int const status = back_project(pix, dir, tp);
  if (status == 0) return dir;
  if (status == 1)
    vw_throw(PixelToRayErr() << "CAHVOR camera model: pixel " << pix
                             << " sees no ray in front of the lens (its CAHV ray makes 90 "
                                "degrees or more with O)");
  detail::throw_radial_failure(detail::RadialInversion(status - 1), R, tp, "CAHVOR", pix);
}

void CAHVORModel::point_to_pixel_row(Vector3 const* points, Vector2* pixels, std::size_t n) const {
  for (std::size_t i = 0; i < n; ++i) {
    double depth;
    if (!project(points[i], pixels[i], depth)) pixels[i] = detail::nan_pixel();
  }
}

void CAHVORModel::pixel_to_ray_row(Vector2 const* pixels, Vector3* centers, Vector3* directions,
                                   std::size_t n) const {
  for (std::size_t i = 0; i < n; ++i) {
    double tp;
    bool const ok = !detail::has_nan(pixels[i]) && back_project(pixels[i], directions[i], tp) == 0;
    centers[i] = ok ? C : detail::nan_vector();
    if (!ok) directions[i] = detail::nan_vector();
  }
}

std::ostream& operator<<(std::ostream& os, CAHVORModel const& m) {
  return os << "CAHVOR(C = " << m.C << ", A = " << m.A << ", H = " << m.H << ", V = " << m.V
            << ", O = " << m.O << ", R = " << m.R << ")";
}

CAHVModel linearize_camera(CAHVORModel const& model, int cols, int rows, double* max_residual) {
  return detail::fit_cahv(model, model.C, model.A, cols, rows, max_residual, "linearize_camera");
}

} // namespace vw::camera
