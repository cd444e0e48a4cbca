// Epipolar rectification of a CAHV stereo pair: two CAHV models with the sources' centres
// and one common A, H, V, so that every 3-D point is imaged on the same row by both, and the
// column difference (the disparity) has the same sign for every point in front of them.
//
//   CAHVModel left("left.cahv"), right("right.cahv"), rect_left, rect_right;
//   epipolar(left, right, rect_left, rect_right);
//   // camera_transform(left_image, left, rect_left) etc. give the rectified pair
//
// Construction: H' is the unit baseline C1 - C0 (signed to agree with the sources' H', so
// the images are not mirrored); A is the mean of the sources' unit A made perpendicular to
// the baseline; V' = A x H' (signed to agree with the sources' V'). The focal lengths in
// pixels are the sources' means, and the principal point the mean of the points where the
// rectified models image the sources' optical axes, so the rectified images cover about
// what the sources do. Then v = (P - C).V / (P - C).A is the same from both centres because
// (C1 - C0).V = (C1 - C0).A = 0, and u0 - u1 = hs |C1 - C0| / (P - C).A (times the sign of
// H' along the baseline) never changes sign.
#ifndef VW_CAMERA_CAHVEPIPOLAR_H
#define VW_CAMERA_CAHVEPIPOLAR_H

#include <vw/Camera/CAHVModel.h>

namespace vw {
namespace camera {

/// Rectifies the pair (src0, src1) into (dst0, dst1) as described above. ArgumentErr when
/// the centres coincide, the baseline is along the viewing direction (forward motion cannot
/// be rectified this way), or a source's axis is 90 degrees or more from the common A.
void epipolar(CAHVModel const& src0, CAHVModel const& src1, CAHVModel& dst0, CAHVModel& dst1);

} // namespace camera
} // namespace vw

#endif // VW_CAMERA_CAHVEPIPOLAR_H
