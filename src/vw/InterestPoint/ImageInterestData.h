// ImageInterestData (guide §11.4): one image and the images derived from it that the
// interest measures, the orientation assignment and the descriptors share, computed once.
#ifndef VW_INTERESTPOINT_IMAGEINTERESTDATA_H
#define VW_INTERESTPOINT_IMAGEINTERESTDATA_H

#include <vw/Core/Exception.h>
#include <vw/Image/Filter.h>
#include <vw/Image/ImageView.h>

#include <cmath>
#include <cstddef>
#include <type_traits>

namespace vw::ip {

/// A source image (one plane, floating pixels) with its gradients (central differences,
/// derivative_filter), their magnitude and direction atan2(dy, dx) (radians, x = column,
/// y = row), and the interest image, which an interest measure fills (compute_interest).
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
    T const* gx = grad_x.data();
    T const* gy = grad_y.data();
    T* mag = magnitude.data();
    T* ori = orientation.data();
    std::ptrdiff_t const n = std::ptrdiff_t(image.cols()) * image.rows();
    for (std::ptrdiff_t i = 0; i < n; ++i) {
      mag[i] = std::sqrt(gx[i] * gx[i] + gy[i] * gy[i]);
      ori[i] = std::atan2(gy[i], gx[i]);
    }
  }

  int32 cols() const { return source.cols(); }
  int32 rows() const { return source.rows(); }
};

} // namespace vw::ip

#endif // VW_INTERESTPOINT_IMAGEINTERESTDATA_H
