// CAHVModel: JPL's linear (pinhole) camera model, parameterized by four 3-vectors (guide
// 7.3.1, Yakimovsky & Cunningham 1978):
//   C  the camera centre (world coordinates),
//   A  the unit pointing (optical axis) vector,
//   H  hs * H' + hc * A, V  vs * V' + vc * A, where H' and V' are the unit image-plane axes
//      (columns grow along H', rows along V'), hs and vs the focal lengths in pixels, and
//      (hc, vc) the principal point in pixels.
// A world point P is imaged at
//   u = (P - C).H / (P - C).A,   v = (P - C).V / (P - C).A       (column, row)
// and the ray through pixel (u, v) is along (V - v A) x (H - u A): it is perpendicular to
// both H - u A and V - v A, the two planes of points imaged in column u and in row v.
//
//   CAHVModel cam(C, A, H, V);                       // or CAHVModel cam("left.cahv");
//   Vector2 pix = cam.point_to_pixel(P);
//   Vector3 dir = cam.pixel_to_vector(pix);          // unit, dir.A > 0
//   // C + t * dir (t > 0) projects back to pix
//   cam.write_cahv("copy.cahv");
//
// The .cahv file format (JPL's text format) is described in docs/camera-cahv.md.
#ifndef VW_CAMERA_CAHVMODEL_H
#define VW_CAMERA_CAHVMODEL_H

#include <vw/Camera/CameraModel.h>
#include <vw/Math/Vector.h>

#include <cmath>
#include <cstddef>
#include <iosfwd>
#include <string>

namespace vw {
namespace camera {

class PinholeModel;

namespace detail {
[[noreturn]] void throw_point_behind(char const* model, Vector3 const& point, double depth);

/// The unit ray through pixel (u, v) of the CAHV (A, H, V): along (V - v A) x (H - u A),
/// signed so that its A component is positive.
inline Vector3 cahv_ray(Vector3 const& A, Vector3 const& H, Vector3 const& V, double u, double v) {
  double const h0 = H[0] - u * A[0], h1 = H[1] - u * A[1], h2 = H[2] - u * A[2];
  double const v0 = V[0] - v * A[0], v1 = V[1] - v * A[1], v2 = V[2] - v * A[2];
  double const d0 = v1 * h2 - v2 * h1, d1 = v2 * h0 - v0 * h2, d2 = v0 * h1 - v1 * h0;
  double const along = d0 * A[0] + d1 * A[1] + d2 * A[2];
  double const s = (along < 0 ? -1.0 : 1.0) / std::sqrt(d0 * d0 + d1 * d1 + d2 * d2);
  return Vector3(d0 * s, d1 * s, d2 * s);
}

/// The CAHV projection of `point`: true and `pix` set when it is in front ((P - C).A > 0),
/// else false with its depth (P - C).A.
inline bool cahv_project(Vector3 const& C, Vector3 const& A, Vector3 const& H, Vector3 const& V,
                         Vector3 const& point, Vector2& pix, double& depth) {
  double const p0 = point[0] - C[0], p1 = point[1] - C[1], p2 = point[2] - C[2];
  depth = p0 * A[0] + p1 * A[1] + p2 * A[2];
  if (!(depth > 0)) return false;
  double const inv = 1.0 / depth;
  pix = Vector2((p0 * H[0] + p1 * H[1] + p2 * H[2]) * inv, (p0 * V[0] + p1 * V[1] + p2 * V[2]) * inv);
  return true;
}
} // namespace detail

class CAHVModel final : public CameraModel {
public:
  Vector3 C, A, H, V;

  /// The identity camera: C = 0, A = +z, H = +x, V = +y (unit focal length, principal
  /// point 0).
  CAHVModel() : C(0, 0, 0), A(0, 0, 1), H(1, 0, 0), V(0, 1, 0) {}

  /// From the four vectors. ArgumentErr when A is zero or A, H, V are linearly dependent (no
  /// image plane). A should be a unit vector (JPL's convention; the derived intrinsics below
  /// assume nothing, but hs, hc, vs, vc mean pixels only when |A| = 1).
  CAHVModel(Vector3 const& C, Vector3 const& A, Vector3 const& H, Vector3 const& V);

  /// The verbose pinhole form of guide 7.3.1. `focal_length` and `pixel_size` (width, height
  /// of a pixel) are in the same length unit (e.g. mm), so hs = focal_length / pixel_size[0]
  /// and vs = focal_length / pixel_size[1] are in pixels; the principal point is in pixels.
  /// `pointing_vector` is the optical axis; `horizontal_vector` and `vertical_vector` the
  /// directions in which columns and rows grow: they are normalized and made perpendicular
  /// to the axis (their components along it are dropped). ArgumentErr for non-positive
  /// lengths or degenerate directions.
  CAHVModel(double focal_length, Vector2 const& pixel_size, double principal_point_h,
            double principal_point_v, Vector3 const& camera_center, Vector3 const& pointing_vector,
            Vector3 const& horizontal_vector, Vector3 const& vertical_vector);

  /// The CAHV of a pinhole camera's distortion-free part (exact for a PinholeModel without
  /// lens distortion): A = R w, H = f_u R u + c_u A, V = f_v R v + c_v A, with R the pinhole's
  /// rotation and u, v, w its frame. For a distorted pinhole, convert linearize_camera(pinhole,
  /// cols, rows) instead.
  explicit CAHVModel(PinholeModel const& pinhole);

  /// Reads a .cahv file (keys C, A, H, V; see docs/camera-cahv.md). IOErr when it cannot be
  /// read, ArgumentErr naming the file and line for malformed content, or when the file holds
  /// distortion terms (O, R, E: read it with CAHVORModel).
  explicit CAHVModel(std::string const& filename);

  /// Writes the model as a .cahv file (with the derived Hs, Hc, Vs, Vc). IOErr on failure.
  void write_cahv(std::string const& filename) const;

  std::string type() const override { return "CAHV"; }

  /// PointToPixelErr when the point is not in front of the camera ((P - C).A <= 0).
  Vector2 point_to_pixel(Vector3 const& point) const override {
    Vector2 pix;
    double depth;
    if (!detail::cahv_project(C, A, H, V, point, pix, depth)) detail::throw_point_behind("CAHV", point, depth);
    return pix;
  }

  /// The unit direction of the ray through `pix`, oriented so that its A component is
  /// positive. Defined for every pixel.
  Vector3 pixel_to_vector(Vector2 const& pix) const override {
    return detail::cahv_ray(A, H, V, pix[0], pix[1]);
  }

  Vector3 camera_center(Vector2 const& = Vector2()) const override { return C; }

  /// The row maps (CameraModel.h): NaN for points not in front; every pixel has a ray.
  void point_to_pixel_row(Vector3 const* points, Vector2* pixels, std::size_t n) const override;
  void pixel_to_ray_row(Vector2 const* pixels, Vector3* centers, Vector3* directions,
                        std::size_t n) const override;

  /// The rotation from the camera frame (x along H', y = A x H', z along A; for an
  /// orthogonal camera y is V') to the world. NoImplErr when the image axes are mirrored
  /// ((H' x V').A < 0: no rotation maps the camera's rows to V').
  Quat camera_pose(Vector2 const& = Vector2()) const override;

  // Derived intrinsics (JPL's names), computed from A, H, V with A normalized:
  double hc() const;        ///< principal point column: A.H
  double vc() const;        ///< principal point row: A.V
  double hs() const;        ///< horizontal focal length in pixels: |A x H|
  double vs() const;        ///< vertical focal length in pixels: |A x V|
  Vector3 hprime() const;   ///< unit column axis H' = (H - hc A) / hs
  Vector3 vprime() const;   ///< unit row axis V' = (V - vc A) / vs
};

std::ostream& operator<<(std::ostream& os, CAHVModel const& m);

/// A CAHV is already linear: `model` itself, for generic code such as
/// linearize_camera_transform. `max_residual`, when given, receives 0.
CAHVModel linearize_camera(CAHVModel const& model, int cols, int rows, double* max_residual = nullptr);

} // namespace camera
} // namespace vw

#endif // VW_CAMERA_CAHVMODEL_H
