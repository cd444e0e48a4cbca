// CAHVModel: construction, validation, derived intrinsics, pose, and the .cahv file.
#include <vw/Camera/CAHVModel.h>

#include <vw/Camera/detail/CAHVFile.h>
#include <vw/Camera/PinholeModel.h>
#include <vw/Math/Matrix.h>

#include <ostream>

namespace vw::camera {
namespace {

// u = p.H / p.A = p.(H/|A|) / p.a with a = A/|A|: the intrinsics are those of (a, H/|A|).
struct Axis {
  double center, scale;
  Vector3 unit;
};
Axis derive_axis(Vector3 const& A, Vector3 const& X) {
  double const n = norm_2(A);
  Vector3 const a = A / n, x = X / n;
  double const center = dot_prod(a, x);
  Vector3 const perp = x - a * center;
  double const scale = norm_2(perp);
  return {center, scale, perp / scale};
}

void check_cahv(Vector3 const& C, Vector3 const& A, Vector3 const& H, Vector3 const& V,
                char const* where) {
  for (Vector3 const* x : {&C, &A, &H, &V})
    for (int i = 0; i < 3; ++i)
      if (!std::isfinite((*x)[i])) vw_throw(ArgumentErr() << where << ": a non-finite parameter");
  double const na = norm_2(A), nh = norm_2(H), nv = norm_2(V);
  if (!(na > 0)) vw_throw(ArgumentErr() << where << ": A is the zero vector");
  // A, H, V must span space: otherwise there is no image plane (every ray is ambiguous).
  if (!(std::abs(dot_prod(A, cross_prod(H, V))) > 1e-12 * na * nh * nv))
    vw_throw(ArgumentErr() << where << ": A, H and V are linearly dependent (A = " << A
                           << ", H = " << H << ", V = " << V << ")");
}

} // namespace

CAHVModel::CAHVModel(Vector3 const& c, Vector3 const& a, Vector3 const& h, Vector3 const& v)
    : C(c), A(a), H(h), V(v) {
  check_cahv(C, A, H, V, "CAHVModel");
}

CAHVModel::CAHVModel(double focal_length, Vector2 const& pixel_size, double principal_point_h,
                     double principal_point_v, Vector3 const& camera_center,
                     Vector3 const& pointing_vector, Vector3 const& horizontal_vector,
                     Vector3 const& vertical_vector)
    : C(camera_center) {
  if (!(focal_length > 0) || !(pixel_size[0] > 0) || !(pixel_size[1] > 0) ||
      !std::isfinite(focal_length / pixel_size[0]) || !std::isfinite(focal_length / pixel_size[1]))
    vw_throw(ArgumentErr() << "CAHVModel: the focal length (" << focal_length
                           << ") and pixel size (" << pixel_size << ") must be positive");
  double const na = norm_2(pointing_vector);
  if (!(na > 0)) vw_throw(ArgumentErr() << "CAHVModel: the pointing vector is zero");
  A = pointing_vector / na;
  auto const axis = [&](Vector3 const& dir, char const* name) {
    Vector3 const perp = dir - A * dot_prod(A, dir);
    double const n = norm_2(perp);
    if (!(n > 1e-9 * norm_2(dir)))
      vw_throw(ArgumentErr() << "CAHVModel: the " << name << " vector " << dir
                             << " is zero or parallel to the pointing vector");
    return perp / n;
  };
  Vector3 const hp = axis(horizontal_vector, "horizontal"), vp = axis(vertical_vector, "vertical");
  H = hp * (focal_length / pixel_size[0]) + A * principal_point_h;
  V = vp * (focal_length / pixel_size[1]) + A * principal_point_v;
  check_cahv(C, A, H, V, "CAHVModel");
}

CAHVModel::CAHVModel(PinholeModel const& pinhole) : C(pinhole.camera_center()) {
  Matrix3x3 const r = pinhole.camera_rotation();
  Vector3 u, v, w;
  pinhole.coordinate_frame(u, v, w);
  Vector2 const f = pinhole.focal_length(), c = pinhole.point_offset();
  A = r * w;
  H = r * u * f(0) + A * c(0);
  V = r * v * f(1) + A * c(1);
  check_cahv(C, A, H, V, "CAHVModel(PinholeModel)");
}

CAHVModel::CAHVModel(std::string const& filename) {
  detail::CmodFile const f(filename, {"C", "A", "H", "V", "O", "R", "E", "Dimensions", "Hs",
                                      "Hc", "Vs", "Vc", "Theta"});
  for (char const* key : {"O", "R", "E"})
    if (f.has(key))
      f.fail(key, std::string("has the distortion term '") + key +
                      "': this is a CAHVOR(E) model, not a CAHV one");
  // mrcal writes an OpenCV model as its CAHV part plus the distortion under this key: the
  // CAHV part alone would project wrongly, so say so rather than drop it.
  for (char const* prefix : {"LENSMODEL_OPENCV", "DISTORTION_OPENCV"})
    if (auto const key = f.key_with_prefix(prefix))
      f.fail(*key, "has the OpenCV lens distortion '" + *key +
                       "' (as mrcal writes it), which a CAHV model cannot represent");
  f.expect_family("CAHV");
  C = f.vector3("C");
  A = f.vector3("A");
  H = f.vector3("H");
  V = f.vector3("V");
  try {
    check_cahv(C, A, H, V, "CAHV");
  } catch (ArgumentErr const& e) {
    vw_throw(ArgumentErr() << filename << ": " << e.what());
  }
}

void CAHVModel::write_cahv(std::string const& filename) const {
  detail::write_cmod_file(filename, "CAHV", "CAHV = perspective, linear", *this);
}

double CAHVModel::hc() const { return derive_axis(A, H).center; }
double CAHVModel::vc() const { return derive_axis(A, V).center; }
double CAHVModel::hs() const { return derive_axis(A, H).scale; }
double CAHVModel::vs() const { return derive_axis(A, V).scale; }
Vector3 CAHVModel::hprime() const { return derive_axis(A, H).unit; }
Vector3 CAHVModel::vprime() const { return derive_axis(A, V).unit; }

Quat CAHVModel::camera_pose(Vector2 const&) const {
  Vector3 const z = normalize(A), x = hprime(), y = cross_prod(z, x);
  if (dot_prod(cross_prod(x, vprime()), z) < 0)
    vw_throw(NoImplErr() << "CAHV camera model: camera_pose is not defined for mirrored image "
                            "axes ((H' x V').A < 0)");
  Matrix3x3 R;
  for (int i = 0; i < 3; ++i) {
    R(i, 0) = x[i];
    R(i, 1) = y[i];
    R(i, 2) = z[i];
  }
  return Quat(R);
}

void CAHVModel::point_to_pixel_row(Vector3 const* points, Vector2* pixels, std::size_t n) const {
  for (std::size_t i = 0; i < n; ++i) {
    double depth;
    if (!detail::cahv_project(C, A, H, V, points[i], pixels[i], depth)) pixels[i] = detail::nan_pixel();
  }
}

void CAHVModel::pixel_to_ray_row(Vector2 const* pixels, Vector3* centers, Vector3* directions,
                                 std::size_t n) const {
  for (std::size_t i = 0; i < n; ++i) {
    bool const ok = !detail::has_nan(pixels[i]);
    centers[i] = ok ? C : detail::nan_vector();
    directions[i] = ok ? detail::cahv_ray(A, H, V, pixels[i][0], pixels[i][1]) : detail::nan_vector();
  }
}

CAHVModel linearize_camera(CAHVModel const& model, int, int, double* max_residual) {
  if (max_residual) *max_residual = 0;
  return model;
}

std::ostream& operator<<(std::ostream& os, CAHVModel const& m) {
  return os << "CAHV(C = " << m.C << ", A = " << m.A << ", H = " << m.H << ", V = " << m.V << ")";
}

} // namespace vw::camera
