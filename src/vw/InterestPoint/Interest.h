// Interest measures (guide §11.2): the images whose peaks are interest points. HarrisInterest
// and LoGInterest plug into the detectors; subclass InterestBase for another measure (set
// `type` in the constructor, override compute_interest). The free functions harris_interest
// and log_interest compute the same images from any view.
#ifndef VW_INTERESTPOINT_INTEREST_H
#define VW_INTERESTPOINT_INTEREST_H

#include <vw/Image/Filter.h>
#include <vw/Image/ImageView.h>
#include <vw/InterestPoint/ImageInterestData.h>
#include <vw/InterestPoint/InterestKernels.h>

#include <cmath>
#include <cstddef>

namespace vw::ip {

/// Which peaks of an interest image are interest points: maxima, minima or both.
enum PeakType { IP_MAX, IP_MIN, IP_MINMAX };

template <class T> class InterestBase {
public:
  /// The peaks that are interest points; set by the subclass's constructor.
  PeakType type = IP_MAX;

  virtual ~InterestBase() = default;

  /// Fills data.interest (the size of data.source) from the data's images. `scale` is the
  /// blur of data.source in its own pixels (1 for an unblurred image). Returns 0. Detectors
  /// may call it from several threads at once.
  virtual int compute_interest(ImageInterestData<T> const& data, T scale = 1) const = 0;

  /// How far (pixels) around a pixel compute_interest reads data.source at `scale`: what a
  /// tiled detection must add to its tiles. The default is generous for Gaussian-windowed
  /// measures; override it with the exact reach.
  virtual int32 support_radius(T scale) const { return int32(std::ceil(4 * scale)) + 2; }
};

namespace detail {

/// The Harris measure of gradients gx, gy (scale-normalized by `scale`): the structure tensor
/// smoothed by a Gaussian of sigma scale / v2, then det / (trace + 1e-6) when k < 0 (Noble's
/// measure), det - k trace^2 otherwise.
template <class T>
ImageView<T> harris_from_gradients(ImageView<T> const& gx, ImageView<T> const& gy, T k, T v2, T scale) {
  int32 const cols = gx.cols(), rows = gx.rows();
  std::ptrdiff_t const n = std::ptrdiff_t(cols) * rows;
  ImageView<T> xx(cols, rows), xy(cols, rows), yy(cols, rows);
  tensor_entries(gx.data(), gy.data(), scale * scale, xx.data(), xy.data(), yy.data(), n);
  double const sigma = double(scale / v2);
  ImageView<T> sxx = gaussian_filter(xx, sigma), sxy = gaussian_filter(xy, sigma), syy = gaussian_filter(yy, sigma);
  ImageView<T> out(cols, rows);
  harris_measure(sxx.data(), sxy.data(), syy.data(), k, out.data(), n);
  return out;
}

/// The scale-normalized Laplacian scale^2 (Ixx + Iyy), with second differences.
template <class T> ImageView<T> log_from_image(ImageView<T> const& image, T scale) {
  ImageView<T> dxx = derivative_filter(image, 2, 0), dyy = derivative_filter(image, 0, 2);
  scaled_laplacian(dxx.data(), dyy.data(), scale * scale, std::ptrdiff_t(image.cols()) * image.rows());
  return dxx;
}

template <class V> using InterestFloat_t = std::conditional_t<std::is_same_v<PixelChannelType_t<view_pixel_t<V>>, double>, double, float>;

} // namespace detail

/// Harris corners: peaks (IP_MAX) of the corner measure of the gradients' structure tensor,
/// smoothed at sigma scale / v2 (k < 0: det / trace; k >= 0: det - k trace^2).
template <class T> class HarrisInterest : public InterestBase<T> {
public:
  explicit HarrisInterest(T k = -1, T v2 = 2) : m_k(k), m_v2(v2) {
    if (!(v2 > 0)) vw_throw(ArgumentErr() << "HarrisInterest: v2 must be positive, not " << v2);
    this->type = IP_MAX;
  }
  int compute_interest(ImageInterestData<T> const& data, T scale = 1) const override {
    data.interest = detail::harris_from_gradients(data.grad_x, data.grad_y, m_k, m_v2, scale);
    return 0;
  }
  int32 support_radius(T scale) const override {
    return 1 + gaussian_kernel_size(double(scale / m_v2)) / 2;  // gradient, then the tensor's window
  }
  T k() const { return m_k; }
  T v2() const { return m_v2; }

private:
  T m_k, m_v2;
};

/// Blobs: extrema of both signs (IP_MINMAX) of the scale-normalized Laplacian of Gaussian,
/// scale^2 (Ixx + Iyy) of the blurred image, whose magnitude peaks at the blob's own sigma.
/// Bright blobs are minima, dark ones maxima.
template <class T> class LoGInterest : public InterestBase<T> {
public:
  LoGInterest() { this->type = IP_MINMAX; }
  int compute_interest(ImageInterestData<T> const& data, T scale = 1) const override {
    data.interest = detail::log_from_image(data.source, scale);
    return 0;
  }
  int32 support_radius(T) const override { return 1; }
};

/// The Harris image of any one-plane view (see HarrisInterest), float or double.
template <ImageViewConcept V>
ImageView<detail::InterestFloat_t<V>> harris_interest(V const& image, double k = -1, double scale = 1) {
  using T = detail::InterestFloat_t<V>;
  ImageInterestData<T> data{ImageView<T>(image)};
  HarrisInterest<T>(T(k)).compute_interest(data, T(scale));
  return data.interest;
}

/// The scale-normalized LoG image of any one-plane view (see LoGInterest).
template <ImageViewConcept V> ImageView<detail::InterestFloat_t<V>> log_interest(V const& image, double scale = 1) {
  using T = detail::InterestFloat_t<V>;
  return detail::log_from_image(ImageView<T>(image), T(scale));
}

} // namespace vw::ip

#endif // VW_INTERESTPOINT_INTEREST_H
