// CAHVORModel: JPL's CAHV model with radial lens distortion (Gennery): C, A, H, V as in
// CAHVModel, O the unit optical axis (about which the distortion is symmetric; often close to
// A but not equal), and R = (r0, r1, r2) the radial distortion coefficients.
//
// Forward projection of a world point P, in closed form:
//   p      = P - C
//   zeta   = p.O                        (distance along the optical axis; must be > 0)
//   l      = p - zeta O                 (the part perpendicular to the axis)
//   tau    = |l|^2 / zeta^2             (tan^2 of the angle between p and O)
//   mu     = r0 + r1 tau + r2 tau^2
//   p'     = p + mu l                   (the distorted point: moved radially, not along O)
//   u = p'.H / p'.A,  v = p'.V / p'.A   (the CAHV projection of p')
// In terms of t = |l| / zeta (tan of the off-axis angle) the distorted point has
// t' = t (1 + r0 + r1 t^2 + r2 t^4) and the same zeta: the model maps incoming angles to
// image angles by that odd polynomial.
//
// Back projection: the CAHV ray d' of the pixel gives zeta and t' (scale free: d' is any
// point on it); t solves t (1 + r0 + r1 t^2 + r2 t^4) = t' by Newton's method starting at
// t' / (1 + r0 + r1 t'^2 + r2 t'^4), and the ray is zeta O + (t / t') l'. PixelToRayErr when the polynomial is not
// increasing on [0, t] (the distortion folds back: the pixel is beyond what the lens images,
// or sees two directions) or when the iteration does not converge.
//
//   CAHVORModel cam("navcam.cahvor");
//   Vector2 pix = cam.point_to_pixel(P);
//   Vector3 dir = cam.pixel_to_vector(pix);       // unit
//   double worst = 0;
//   CAHVModel lin = linearize_camera(cam, 1024, 1024, &worst);  // best-fit pinhole
//
// The .cahvor file format (JPL's text format) is described in docs/camera-cahv.md.
#ifndef VW_CAMERA_CAHVORMODEL_H
#define VW_CAMERA_CAHVORMODEL_H

#include <vw/Camera/CAHVModel.h>
#include <vw/Camera/CameraModel.h>
#include <vw/Math/Vector.h>

#include <cstddef>
#include <iosfwd>
#include <string>

namespace vw {
namespace camera {

class CAHVORModel final : public CameraModel {
public:
  Vector3 C, A, H, V, O, R;

  /// The identity camera of CAHVModel() with no distortion (O = A, R = 0).
  CAHVORModel() : C(0, 0, 0), A(0, 0, 1), H(1, 0, 0), V(0, 1, 0), O(0, 0, 1), R(0, 0, 0) {}

  /// From the six vectors; O is normalized. ArgumentErr when C, A, H, V are not a valid CAHV
  /// (see CAHVModel), O is zero or not within 90 degrees of A, or 1 + r0 <= 0.
  CAHVORModel(Vector3 const& C, Vector3 const& A, Vector3 const& H, Vector3 const& V,
              Vector3 const& O, Vector3 const& R);

  /// A distortion-free CAHVOR with the vectors of `cahv` (O = A normalized, R = 0).
  explicit CAHVORModel(CAHVModel const& cahv);

  /// Reads a .cahvor file (keys C, A, H, V, O, R; see docs/camera-cahv.md). IOErr when it
  /// cannot be read, ArgumentErr naming the file and line for malformed content, or a CAHVORE
  /// file (it has E).
  explicit CAHVORModel(std::string const& filename);

  /// Writes the model as a .cahvor file. IOErr on failure.
  void write_cahvor(std::string const& filename) const;

  std::string type() const override { return "CAHVOR"; }

  /// PointToPixelErr when the point is not in front of the lens ((P - C).O <= 0) or its
  /// distorted image is not in front of the camera.
  Vector2 point_to_pixel(Vector3 const& point) const override {
    Vector2 pix;
    double depth;
    if (!project(point, pix, depth)) detail::throw_point_behind("CAHVOR", point, depth);
    return pix;
  }

  /// The unit direction of the ray through `pix` (Newton inversion of the distortion).
  /// PixelToRayErr when the pixel has no unique ray (see the header comment).
  Vector3 pixel_to_vector(Vector2 const& pix) const override;

  Vector3 camera_center(Vector2 const& = Vector2()) const override { return C; }

  /// The pose of the CAHV part (see CAHVModel::camera_pose).
  Quat camera_pose(Vector2 const& = Vector2()) const override;

  /// The row maps (CameraModel.h): the same arithmetic as point_to_pixel and
  /// pixel_to_vector, NaN where they throw.
  void point_to_pixel_row(Vector3 const* points, Vector2* pixels, std::size_t n) const override;
  void pixel_to_ray_row(Vector2 const* pixels, Vector3* centers, Vector3* directions,
                        std::size_t n) const override;

  /// The C, A, H, V part: the same camera without its distortion.
  CAHVModel cahv() const;

private:
  // point_to_pixel: true and `pix`, or false and the failing depth (zeta or p'.A).
  bool project(Vector3 const& point, Vector2& pix, double& depth) const {
    double const p0 = point[0] - C[0], p1 = point[1] - C[1], p2 = point[2] - C[2];
    double const zeta = p0 * O[0] + p1 * O[1] + p2 * O[2];
    depth = zeta;
    if (!(zeta > 0)) return false;
    double const l0 = p0 - zeta * O[0], l1 = p1 - zeta * O[1], l2 = p2 - zeta * O[2];
    double const tau = (l0 * l0 + l1 * l1 + l2 * l2) / (zeta * zeta);
    double const mu = R[0] + tau * (R[1] + tau * R[2]);
    double const q0 = p0 + mu * l0, q1 = p1 + mu * l1, q2 = p2 + mu * l2;
    depth = q0 * A[0] + q1 * A[1] + q2 * A[2];
    if (!(depth > 0)) return false;
    double const inv = 1.0 / depth;
    pix = Vector2((q0 * H[0] + q1 * H[1] + q2 * H[2]) * inv, (q0 * V[0] + q1 * V[1] + q2 * V[2]) * inv);
    return true;
  }
  // pixel_to_vector: 0 and `dir`; 1 for a ray not in front of the lens; else the radial
  // inversion of `tp` failed and the value is 1 + its detail::RadialInversion reason.
  int back_project(Vector2 const& pix, Vector3& dir, double& tp) const;
};

std::ostream& operator<<(std::ostream& os, CAHVORModel const& m);

/// The CAHV with the same C whose projection best fits `model` over a cols x rows image: it
/// minimizes the squared pixel distance between each pixel of a grid covering the image
/// (corners included) and the CAHV projection of that pixel's CAHVOR ray (a linear least-
/// squares solve, re-weighted until the algebraic error equals the pixel error). When
/// `max_residual` is given it receives the largest such distance over the grid, in pixels
/// (0 up to rounding for a model whose distortion is only r0, which is linear). Grid pixels
/// without a ray are left out; ArgumentErr for an image smaller than 2x2 or when too few
/// have one.
CAHVModel linearize_camera(CAHVORModel const& model, int cols, int rows,
                           double* max_residual = nullptr);

} // namespace camera
} // namespace vw

#endif // VW_CAMERA_CAHVORMODEL_H
