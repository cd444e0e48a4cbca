// Internal: the radial distortion shared by CAHVORModel and CAHVOREModel. Not part of the
// public API (not in <vw/Camera.h>).
//
// Both models move an image point off the optical axis O by the odd polynomial
//   t' = t (1 + r0 + r1 t^2 + r2 t^4)
// of its distance t from the axis (for CAHVOR t is the tangent of the angle off O; for
// CAHVORE the "chi" of its lens type). Back projection inverts it.
#ifndef VW_CAMERA_CAHVRADIAL_H
#define VW_CAMERA_CAHVRADIAL_H

#include <vw/Math/Vector.h>

namespace vw::camera::detail {

/// The t >= 0 with t (1 + r0 + r1 t^2 + r2 t^4) = tp (tp > 0, R = (r0, r1, r2), 1 + r0 > 0)
/// on the polynomial's increasing branch: bracketed Newton steps, so it converges whenever a
/// root exists. PixelToRayErr, naming `model` and `pix`, when tp is beyond the fold of the
/// polynomial (where its slope first vanishes) or the iteration does not converge.
double invert_radial(Vector3 const& R, double tp, char const* model, Vector2 const& pix);

/// Why invert_radial has no answer.
enum class RadialInversion { Ok, BeyondFold, NoRoot, NoConvergence };

/// invert_radial without exceptions: Ok and `t` set, or the reason it would throw.
RadialInversion try_invert_radial(Vector3 const& R, double tp, double& t);

/// The PixelToRayErr invert_radial throws for the failure `why` (not Ok).
[[noreturn]] void throw_radial_failure(RadialInversion why, Vector3 const& R, double tp,
                                       char const* model, Vector2 const& pix);

} // namespace vw::camera::detail

#endif // VW_CAMERA_CAHVRADIAL_H
