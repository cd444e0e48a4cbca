// ImageInterestData (guide §11.4): one image and the images derived from it that the
// interest measures, the orientation assignment and the descriptors share, computed once.
#ifndef VW_INTERESTPOINT_IMAGEINTERESTDATA_H
#define VW_INTERESTPOINT_IMAGEINTERESTDATA_H

#include <vw/Core/Exception.h>
#include <vw/Image/Filter.h>
#include <vw/Image/ImageView.h>
#include <vw/InterestPoint/InterestKernels.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <cstddef>
#include <type_traits>

namespace vw::ip {

namespace detail {
/// atan2(y, x) to 1e-5 radian, branch-free so that the gradient loops vectorize (libm's
/// atan2 took a third of a detection): the odd polynomial of Abramowitz & Stegun 4.4.49 for
/// atan on [0, 1], folded to the full circle. 0 for (0, 0).
template <class T> inline T fast_atan2(T y, T x) {
  // Arithmetic only (no selects the vectorizer must if-convert): fold to t = min / max in
  // [0, 1], then unfold by adding the reflections where they apply.
  T const ax = std::abs(x), ay = std::abs(y);
  T const t = std::min(ax, ay) / std::max(std::max(ax, ay), std::numeric_limits<T>::min());  // 0 at (0, 0)
  T const t2 = t * t;
  T r = t * (T(0.9998660) + t2 * (T(-0.3302995) + t2 * (T(0.1801410) + t2 * (T(-0.0851330) + t2 * T(0.0208351)))));
  r += T(ay > ax) * (T(1.57079632679489662) - 2 * r);
  r += T(x < 0) * (T(3.14159265358979324) - 2 * r);
  return std::copysign(r, y);
}
} // namespace detail

/// A source image (one plane, floating pixels) with its gradients (central differences,
/// derivative_filter), their magnitude and direction atan2(dy, dx) (radians in [-pi, pi],
/// to 1e-5: detail::fast_atan2; x = column, y = row), and the interest image, which an
/// interest measure fills (compute_interest).
template <class T> struct ImageInterestData {
  static_assert(std::is_floating_point_v<T>, "ImageInterestData holds float or double images");
  using pixel_type = T;

  ImageView<T> source, grad_x, grad_y, magnitude, orientation;
  /// The output slot of InterestBase::compute_interest, which takes the data as const: the
  /// other images are its input and stay as they are.
  mutable ImageView<T> interest;

  ImageInterestData() = default;
  explicit ImageInterestData(ImageView<T> const& image) : source(image) {
    if (image.planes() != 1)
      vw_throw(ArgumentErr() << "ImageInterestData: the image has " << image.planes() << " planes, not 1");
    grad_x = derivative_filter(image, 1, 0);
    grad_y = derivative_filter(image, 0, 1);
    magnitude.set_size(image.cols(), image.rows());
    orientation.set_size(image.cols(), image.rows());
    detail::gradient_polar(grad_x.data(), grad_y.data(), magnitude.data(), orientation.data(),
                           std::ptrdiff_t(image.cols()) * image.rows());
  }

  int32 cols() const { return source.cols(); }
  int32 rows() const { return source.rows(); }
};

} // namespace vw::ip

#endif // VW_INTERESTPOINT_IMAGEINTERESTDATA_H
