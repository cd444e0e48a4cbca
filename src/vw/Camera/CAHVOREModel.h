// CAHVOREModel: JPL's CAHVORE camera model (Gennery 2006, "Generalized camera calibration
// including fish-eye lenses"): CAHVOR's radial distortion on a lens of any type from
// perspective to fisheye, with an entrance pupil that moves along the optical axis.
//
// Parameters: C, A, H, V as in CAHVModel; O the unit optical axis; R = (r0, r1, r2) the radial
// distortion; E = (e0, e1, e2) the entrance-pupil terms (a length, in C's unit); L the
// linearity of the lens: 1 perspective (JPL's type T = 1), 0 fisheye (T = 2), any other value
// general (T = 3, the value is JPL's P).
//
// Geometry. A ray entering at the angle theta from O passes through the point
//   C + s(theta) O,   s(theta) = (theta / sin(theta) - 1) (e0 + e1 theta^2 + e2 theta^4)
// of the axis (s -> 0 on the axis): the camera is not central and camera_center(pix) depends
// on the pixel. Inside the lens the angle theta becomes the distance
//   chi = tan(L theta) / L  (L > 0),  sin(L theta) / L  (L < 0),  theta  (L = 0)
// from the axis of a virtual perspective image (so L = 1 is a pinhole, L = 0 the equidistant
// fisheye), which CAHVOR's radial distortion chi' = chi (1 + r0 + r1 chi^2 + r2 chi^4) moves,
// and CAHV images.
//
// Forward projection of a world point P: p = P - C, zeta = p.O, l = p - zeta O, lambda = |l|.
// The ray from C + s O at the angle theta reaches P when (zeta - s) tan(theta) = lambda, i.e.
//   f(theta) = zeta sin(theta) - lambda cos(theta) - (theta - sin(theta)) e(theta) = 0,
//   e(theta) = e0 + e1 theta^2 + e2 theta^4 (using s sin(theta) = (theta - sin(theta)) e),
// solved by Newton's method from theta = atan2(lambda, zeta) (the root for E = 0), with
//   f'(theta) = zeta cos + lambda sin - (1 - cos) e(theta) - (theta - sin) (2 e1 theta + 4 e2 theta^3).
// Then the virtual point p' = (lambda / chi) O + (1 + mu) l, mu = r0 + r1 chi^2 + r2 chi^4
// (p' = p on the axis), is imaged by the CAHV: u = p'.H / p'.A, v = p'.V / p'.A. With E = 0
// and L = 1, chi = lambda / zeta and p' = p + mu l: exactly CAHVOR.
// PointToPixelErr when |L| theta >= pi / 2 (the lens type does not image that angle: for a
// perspective lens the point is not in front), f has no root near the start, or p'.A <= 0.
//
// Back projection of a pixel: the CAHV ray r' of the pixel gives zeta' = r'.O,
// l' = r' - zeta' O and chi' = |l'| / zeta'; chi inverts the radial polynomial (as in
// CAHVOR); theta = atan(L chi) / L (L > 0), asin(L chi) / L (L < 0), chi (L = 0); the ray
// direction is sin(theta) l' / |l'| + cos(theta) O, from C + s(theta) O. PixelToRayErr when
// r' is not in front of the lens (zeta' <= 0), the pixel is beyond the fold of the radial
// distortion, or |L chi| > 1 for L < 0.
//
//   CAHVOREModel cam("hazcam.cahvore");
//   Vector2 pix = cam.point_to_pixel(P);
//   Vector3 dir = cam.pixel_to_vector(pix);       // unit
//   Vector3 from = cam.camera_center(pix);        // where that ray enters the lens
//   double worst = 0;
//   CAHVModel lin = linearize_camera(cam, 1024, 1024, &worst);  // best-fit pinhole
//
// The .cahvore file format (JPL's text format) is described in docs/camera-cahv.md.
#ifndef VW_CAMERA_CAHVOREMODEL_H
#define VW_CAMERA_CAHVOREMODEL_H

#include <vw/Camera/CAHVModel.h>
#include <vw/Camera/CAHVORModel.h>
#include <vw/Camera/CameraModel.h>
#include <vw/Math/Vector.h>

#include <cstddef>
#include <iosfwd>
#include <string>

namespace vw {
namespace camera {

class CAHVOREModel final : public CameraModel {
public:
  Vector3 C, A, H, V, O, R, E;
  double L;  ///< linearity: 1 perspective, 0 fisheye

  static constexpr double perspective = 1.0, fisheye = 0.0;

  /// The identity perspective camera of CAHVModel() without distortion (O = A, R = E = 0).
  CAHVOREModel()
      : C(0, 0, 0), A(0, 0, 1), H(1, 0, 0), V(0, 1, 0), O(0, 0, 1), R(0, 0, 0), E(0, 0, 0), L(1) {}

  /// From the seven vectors and the linearity; O is normalized. ArgumentErr when C, A, H, V
  /// are not a valid CAHV (see CAHVModel), O is zero or not within 90 degrees of A,
  /// 1 + r0 <= 0, or a parameter is not finite.
  CAHVOREModel(Vector3 const& C, Vector3 const& A, Vector3 const& H, Vector3 const& V,
               Vector3 const& O, Vector3 const& R, Vector3 const& E, double linearity);

  /// The CAHVOR as a perspective CAHVORE with a fixed pupil (E = 0, L = 1).
  explicit CAHVOREModel(CAHVORModel const& cahvor);

  /// Reads a .cahvore file (keys C, A, H, V, O, R, E and the lens type T = 1|2|3 and/or its
  /// parameter P; see docs/camera-cahv.md). IOErr when it cannot be read, ArgumentErr naming
  /// the file and line for malformed content.
  explicit CAHVOREModel(std::string const& filename);

  /// Writes the model as a .cahvore file (with T and P). IOErr on failure.
  void write_cahvore(std::string const& filename) const;

  std::string type() const override { return "CAHVORE"; }

  /// The pixel of `point` (Newton solve for the incidence angle; see the header comment).
  /// PointToPixelErr when the lens does not image the point.
  Vector2 point_to_pixel(Vector3 const& point) const override;

  /// The unit direction of the ray through `pix`. PixelToRayErr when the pixel has no ray.
  Vector3 pixel_to_vector(Vector2 const& pix) const override;

  /// Where the ray through `pix` crosses the optical axis: C + s(theta) O. PixelToRayErr as
  /// pixel_to_vector.
  Vector3 camera_center(Vector2 const& pix = Vector2()) const override;

  /// The pose of the CAHV part (see CAHVModel::camera_pose).
  Quat camera_pose(Vector2 const& = Vector2()) const override;

  /// The C, A, H, V part.
  CAHVModel cahv() const;

  /// The distance s(theta) along O of the entrance pupil for the incidence angle theta.
  double pupil_offset(double theta) const;

  /// The row maps (CameraModel.h): both Newton solves as in the single-point functions,
  /// NaN where those throw (non-convergence included).
  void point_to_pixel_row(Vector3 const* points, Vector2* pixels, std::size_t n) const override;
  void pixel_to_ray_row(Vector2 const* pixels, Vector3* centers, Vector3* directions,
                        std::size_t n) const override;

private:
  // point_to_pixel: 0 and `pix`; 1 no incidence angle; 2 beyond the lens (info = theta);
  // 3 behind the camera (info = depth).
  int project(Vector3 const& point, Vector2& pix, double& info) const;
  // The incidence angle and the unit ray direction of the pixel: 0; 1 not in front of the
  // lens; 2 beyond the field (info = |L chi|); 3 beyond 180 degrees (info = theta); else the
  // radial inversion of info failed, for the reason RadialInversion(status - 3).
  int try_back_project(Vector2 const& pix, double& theta, Vector3& dir, double& info) const;
  // The same, throwing PixelToRayErr.
  void back_project(Vector2 const& pix, double& theta, Vector3& dir) const;
};

std::ostream& operator<<(std::ostream& os, CAHVOREModel const& m);

/// The CAHV with centre C that best fits the ray directions of `model` over a cols x rows
/// image, as linearize_camera(CAHVORModel const&, ...) (same grid, fit and errors).
/// `max_residual` receives the largest pixel distance for points far away; at a range d a
/// ray's entrance point C + s O adds up to about hs s / d pixels more (the CAHV is central).
CAHVModel linearize_camera(CAHVOREModel const& model, int cols, int rows,
                           double* max_residual = nullptr);

} // namespace camera
} // namespace vw

#endif // VW_CAMERA_CAHVOREMODEL_H
