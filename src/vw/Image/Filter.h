// Linear image filters (section 4.1, table 4.1), as lazy views: nothing is computed until the
// result is rasterized, and then only the region asked for (a crop of a filter filters the
// crop's padded region; tiles run in parallel; a DiskImageView child is read tile by tile).
//
//   ImageView<float> blurred = gaussian_filter(image, 3.0);
//   ImageView<float> dx = derivative_filter(image, 1, 0);                  // d/dx, [-1/2 0 1/2]
//   ImageView<float> sx = sobel_filter(image, 1, 0);                       // cv::Sobel, ksize 3
//   ImageView<float> lap = laplacian_filter(image, ReflectEdgeExtension());
//   ImageView<float> k(5, 5);  /* weights */
//   ImageView<float> out = convolution_filter(image, k);                    // origin (2, 2)
//   ImageView<float> sep = separable_convolution_filter(image, std::vector{1.f, 2.f, 1.f},
//                                                       std::vector{1.f, 0.f, -1.f});
//
// Conventions
// - Every function takes an edge extension (EdgeExtension.h) as its last argument;
//   ConstantEdgeExtension (nearest edge pixel, OpenCV's BORDER_REPLICATE) by default.
// - Pixel type: the input's with floating channels: float for every channel type but double,
//   which stays double (uint8 -> float, PixelRGB<uint16> -> PixelRGB<float>). Sums are
//   accumulated in that type. Filtered integer images are thus neither rounded nor saturated
//   (derivatives are signed); pixel_cast the result to go back.
// - convolution_filter and separable_convolution_filter convolve: the kernel is the filter's
//   impulse response, out(x, y) = sum_{u,v} K(u, v) in(x + ox - u, y + oy - v), so the x
//   derivative kernel is [1 0 -1] with origin 1. (OpenCV's filter2D and sepFilter2D correlate:
//   they equal these with the kernel flipped and the anchor at (cols-1-ox, rows-1-oy).) The
//   origin defaults to (cols / 2, rows / 2).
// - gaussian_filter: kernels sampled at pixel centres and normalized to sum 1; size 0 (or
//   omitted) is gaussian_kernel_size(sigma) = round(8 sigma + 1) | 1 (OpenCV's choice for
//   float images); sigma 0 does not filter that axis; sizes must be odd.
// - derivative_filter(im, xderiv, yderiv, xsize, ysize): the derivative itself, with the
//   polynomial-fit kernels of derivative_kernel (FilterKernels.h): exact on polynomials of
//   degree below the kernel size (central differences for size 3; the other axis, of order
//   0, is left alone). Default sizes: derivative_kernel_size (3 for orders up to 2). A size
//   must be odd and greater than its order (ArgumentErr).
// - sobel_filter(im, xderiv, yderiv, xsize, ysize): the Sobel kernels of cv::getDerivKernels
//   (sobel_kernel), equal to cv::Sobel with the same ksize: positive on increasing
//   functions, unnormalized; a ramp of slope s in x gives s * 2^(xsize - 2) * 2^(ysize - 1)
//   for (1, 0). Same default sizes and checks.
// - laplacian_filter: the 3x3 kernel [0 1 0; 1 -4 1; 0 1 0] (cv::Laplacian with ksize 1).
#ifndef VW_IMAGE_FILTER_H
#define VW_IMAGE_FILTER_H

#include <vw/Core/Exception.h>
#include <vw/Image/EdgeExtension.h>
#include <vw/Image/FFT.h>
#include <vw/Image/FilterKernels.h>
#include <vw/Image/FilterViews.h>
#include <vw/Image/ImageView.h>
#include <vw/Math/Vector.h>

#include <algorithm>
#include <concepts>
#include <optional>
#include <ranges>
#include <type_traits>
#include <vector>

namespace vw {

namespace detail {

template <class V> using FilterChannel_t = PixelChannelType_t<FilterPixel_t<view_pixel_t<V>>>;

/// The weights of a kernel image (one plane, scalar pixels), row-major.
template <ImageViewConcept K> std::vector<double> kernel_image_values(K const& kernel) {
  static_assert(std::is_arithmetic_v<view_pixel_t<K>>, "a kernel image has scalar pixels");
  if (kernel.planes() != 1) vw_throw(ArgumentErr() << "filter: a kernel image has one plane, not " << kernel.planes());
  ImageView<view_pixel_t<K>> k = kernel;
  return std::vector<double>(k.begin(), k.end());
}

/// A 1-D kernel from any container or range of numbers (std::vector, std::list, std::deque,
/// std::array, math::Vector, a C array), in its iteration order.
template <std::ranges::input_range K>
  requires(!ImageViewConcept<K> && std::is_arithmetic_v<std::remove_cvref_t<std::ranges::range_value_t<K>>>)
std::vector<double> kernel_values(K const& k) {
  std::vector<double> out;
  for (auto const& w : k) out.push_back(double(w));
  return out;
}
/// A 1-D kernel as an image: all its pixels in row-major order (a row or a column).
template <ImageViewConcept K> std::vector<double> kernel_values(K const& k) { return kernel_image_values(k); }

/// Flips a convolution kernel into correlation order.
inline std::vector<double> reversed(std::vector<double> v) {
  std::reverse(v.begin(), v.end());
  return v;
}

} // namespace detail

/// What separable_convolution_filter accepts as a 1-D kernel.
template <class K>
concept FilterKernel1D = requires(K const& k) { detail::kernel_values(k); };

// ---- Gaussian ---------------------------------------------------------------------------

template <ImageViewConcept V, EdgeExtensionMode EdgeT = ConstantEdgeExtension>
SeparableFilterView<V, EdgeT> gaussian_filter(V const& im, double xsigma, double ysigma, int32 xsize,
                                              int32 ysize, EdgeT = EdgeT()) {
  using F = detail::FilterChannel_t<V>;
  std::vector<double> const kx = gaussian_kernel(xsigma, xsize), ky = gaussian_kernel(ysigma, ysize);
  return SeparableFilterView<V, EdgeT>(im, detail::Kernel1D<F>(kx, int32(kx.size()) / 2),
                                       detail::Kernel1D<F>(ky, int32(ky.size()) / 2));
}
template <ImageViewConcept V, EdgeExtensionMode EdgeT = ConstantEdgeExtension>
SeparableFilterView<V, EdgeT> gaussian_filter(V const& im, double xsigma, double ysigma, EdgeT edge = EdgeT()) {
  return gaussian_filter(im, xsigma, ysigma, 0, 0, edge);
}
template <ImageViewConcept V, EdgeExtensionMode EdgeT = ConstantEdgeExtension>
SeparableFilterView<V, EdgeT> gaussian_filter(V const& im, double sigma, EdgeT edge = EdgeT()) {
  return gaussian_filter(im, sigma, sigma, 0, 0, edge);
}

// ---- Derivatives and Laplacian ------------------------------------------------------------

namespace detail {
template <ImageViewConcept V, class EdgeT>
SeparableFilterView<V, EdgeT> separable_from_kernels(V const& im, std::vector<double> const& kx,
                                                     std::vector<double> const& ky) {
  using F = FilterChannel_t<V>;
  return SeparableFilterView<V, EdgeT>(im, Kernel1D<F>(kx, int32(kx.size()) / 2), Kernel1D<F>(ky, int32(ky.size()) / 2));
}
inline void check_derivative_orders(char const* what, int32 xderiv, int32 yderiv) {
  if (xderiv < 0 || yderiv < 0)
    vw_throw(ArgumentErr() << what << ": negative derivative order (" << xderiv << ", " << yderiv << ")");
}

/// The default kernel size of derivative_filter and sobel_filter, after checking the orders.
inline int32 default_derivative_size(char const* what, int32 xderiv, int32 yderiv) {
  check_derivative_orders(what, xderiv, yderiv);
  return derivative_kernel_size(xderiv, yderiv);
}

/// The one body of derivative_filter and sobel_filter, which differ only in their kernel
/// function (kernel(order, size), which checks the sizes): the orders are checked first.
template <class V, class EdgeT>
SeparableFilterView<V, EdgeT> derivative_family_filter(char const* what, std::vector<double> (*kernel)(int32, int32),
                                                       V const& im, int32 xderiv, int32 yderiv, int32 xsize,
                                                       int32 ysize) {
  check_derivative_orders(what, xderiv, yderiv);
  return separable_from_kernels<V, EdgeT>(im, kernel(xderiv, xsize), kernel(yderiv, ysize));
}
} // namespace detail

// derivative_filter and sobel_filter have the same two forms, (im, xderiv, yderiv[, edge])
// and (im, xderiv, yderiv, xsize, ysize[, edge]), and the same checks (a negative order is
// an ArgumentErr naming the function, in both forms); the default size, for both axes, is
// derivative_kernel_size(xderiv, yderiv).

/// The partial derivative d^(xderiv + yderiv) / dx^xderiv dy^yderiv, true to scale: the
/// separable kernels of derivative_kernel, exact on polynomials of degree below the kernel
/// size in each axis (derivative_filter(im, 1, 0) of 0.01 x^2 is 0.02 x).
template <ImageViewConcept V, EdgeExtensionMode EdgeT = ConstantEdgeExtension>
SeparableFilterView<V, EdgeT> derivative_filter(V const& im, int32 xderiv, int32 yderiv, int32 xsize,
                                                int32 ysize, EdgeT = EdgeT()) {
  return detail::derivative_family_filter<V, EdgeT>("derivative_filter", &derivative_kernel, im, xderiv, yderiv,
                                                    xsize, ysize);
}
template <ImageViewConcept V, EdgeExtensionMode EdgeT = ConstantEdgeExtension>
SeparableFilterView<V, EdgeT> derivative_filter(V const& im, int32 xderiv, int32 yderiv, EdgeT edge = EdgeT()) {
  int32 const size = detail::default_derivative_size("derivative_filter", xderiv, yderiv);
  return derivative_filter(im, xderiv, yderiv, size, size, edge);
}

/// The Sobel operator of cv::Sobel with the same ksize (sobel_kernel): smoothed across,
/// unnormalized (a ramp of slope s in x gives s * 2^(xsize - 2) * 2^(ysize - 1) for (1, 0)).
template <ImageViewConcept V, EdgeExtensionMode EdgeT = ConstantEdgeExtension>
SeparableFilterView<V, EdgeT> sobel_filter(V const& im, int32 xderiv, int32 yderiv, int32 xsize, int32 ysize,
                                           EdgeT = EdgeT()) {
  return detail::derivative_family_filter<V, EdgeT>("sobel_filter", &sobel_kernel, im, xderiv, yderiv, xsize, ysize);
}
template <ImageViewConcept V, EdgeExtensionMode EdgeT = ConstantEdgeExtension>
SeparableFilterView<V, EdgeT> sobel_filter(V const& im, int32 xderiv, int32 yderiv, EdgeT edge = EdgeT()) {
  int32 const size = detail::default_derivative_size("sobel_filter", xderiv, yderiv);
  return sobel_filter(im, xderiv, yderiv, size, size, edge);
}

template <ImageViewConcept V, EdgeExtensionMode EdgeT = ConstantEdgeExtension>
FilterView2D<V, EdgeT> laplacian_filter(V const& im, EdgeT = EdgeT()) {
  using F = detail::FilterChannel_t<V>;
  std::vector<double> const k{0, 1, 0, 1, -4, 1, 0, 1, 0};
  return FilterView2D<V, EdgeT>(im, detail::Kernel2D<F>(k, 3, 3, 1, 1));
}

// ---- General convolution ------------------------------------------------------------------

/// What convolution_filter returns: the spatial FilterView2D, or, for kernels large enough
/// that convolving through the FFT is faster (fft_convolution_is_faster for the tiles the
/// rasterizer typically asks for), FFTConvolutionView. The choice is made once per view.
/// Both compute the same sums; the spatial loops give identical pixels for every tiling and
/// crop, the FFT ones agree across tilings to floating-point rounding (about 1e-7 relative),
/// since each tile is transformed in blocks sized for it.
template <class V, class EdgeT> class ConvolutionView : public ImageViewBase<ConvolutionView<V, EdgeT>> {
  using Spatial = FilterView2D<V, EdgeT>;

public:
  static constexpr bool fft_capable =
      !IsMasked_v<view_pixel_t<V>> && !IsComplex_v<std::remove_cv_t<PixelChannelType_t<view_pixel_t<V>>>>;
  using Fft = std::conditional_t<fft_capable, FFTConvolutionView<V, EdgeT>, Spatial>;
  using pixel_type = typename Spatial::pixel_type;
  using result_type = pixel_type;
  using prerasterize_type = BufferView<pixel_type>;

  ConvolutionView(Spatial spatial, std::optional<Fft> fft) : m_spatial(std::move(spatial)), m_fft(std::move(fft)) {}

  int32 cols() const { return m_spatial.cols(); }
  int32 rows() const { return m_spatial.rows(); }
  int32 planes() const { return m_spatial.planes(); }
  pixel_type operator()(int32 x, int32 y, int32 p = 0) const { return m_fft ? (*m_fft)(x, y, p) : m_spatial(x, y, p); }
  prerasterize_type prerasterize(BBox2i const& bbox) const {
    return m_fft ? m_fft->prerasterize(bbox) : m_spatial.prerasterize(bbox);
  }
  /// The path's own rasterize: the spatial one writes a memory destination directly.
  template <class DestT> void rasterize(DestT const& dest, BBox2i const& bbox) const {
    if (m_fft) m_fft->rasterize(dest, bbox);
    else m_spatial.rasterize(dest, bbox);
  }
  /// Reads its child at other positions than the pixel it computes (Aliasing.h).
  MemoryReads reads_memory(MemoryLayout const& dest) const { return reads_elsewhere(view_reads_memory(m_spatial, dest)); }
  MemoryReads reads_memory(MemoryLayout const& dest, BBox2i const& region) const {
    return m_fft ? view_reads_memory(*m_fft, dest, region) : m_spatial.reads_memory(dest, region);
  }
  /// The spatial path's hint at run time (its child's).
  TileHint runtime_tile_hint() const { return tile_hint_of(m_spatial); }
  /// The child region output region `out` reads: that of the path it takes (ViewTraits.h).
  BBox2i source_bbox(BBox2i const& out) const { return m_fft ? m_fft->source_bbox(out) : m_spatial.source_bbox(out); }
  /// True when this view convolves through the FFT.
  bool uses_fft() const { return m_fft.has_value(); }

private:
  Spatial m_spatial;
  std::optional<Fft> m_fft;
};

template <class V, class EdgeT> struct PrefersDirectRasterize<ConvolutionView<V, EdgeT>> : std::true_type {};

/// Convolution with an image kernel whose pixel (ox, oy) is the origin. Large kernels
/// (from about 25x25) are convolved through the FFT, automatically (ConvolutionView).
template <ImageViewConcept V, ImageViewConcept K, EdgeExtensionMode EdgeT = ConstantEdgeExtension>
ConvolutionView<V, EdgeT> convolution_filter(V const& im, K const& kernel, int32 ox, int32 oy, EdgeT = EdgeT()) {
  using F = detail::FilterChannel_t<V>;
  using View = ConvolutionView<V, EdgeT>;
  int32 const kc = kernel.cols(), kr = kernel.rows();
  if (kc == 0 || kr == 0) vw_throw(ArgumentErr() << "convolution_filter: empty kernel");
  if (ox < 0 || ox >= kc || oy < 0 || oy >= kr)
    vw_throw(ArgumentErr() << "convolution_filter: origin (" << ox << ", " << oy << ") outside the "
                           << kc << "x" << kr << " kernel");
  // Reversing the row-major weights flips both axes; the origin moves with them.
  FilterView2D<V, EdgeT> spatial(
      im, detail::Kernel2D<F>(detail::reversed(detail::kernel_image_values(kernel)), kc, kr, kc - 1 - ox, kr - 1 - oy));
  if constexpr (View::fft_capable) {
    // The rasterizer's tiles hold about 64K pixels: whole rows of up to a few thousand.
    int32 const tile_cols = std::clamp(im.cols(), 1, 2048);
    int32 const tile_rows = std::clamp(65536 / std::max(im.cols(), 1), 16, 256);
    if (fft_convolution_is_faster(kc, kr, tile_cols, tile_rows))
      return View(std::move(spatial), fft_convolution_filter(im, kernel, ox, oy, EdgeT()));
  }
  return View(std::move(spatial), std::nullopt);
}
/// Convolution with an image kernel whose centre pixel (cols / 2, rows / 2) is the origin.
template <ImageViewConcept V, ImageViewConcept K, EdgeExtensionMode EdgeT = ConstantEdgeExtension>
ConvolutionView<V, EdgeT> convolution_filter(V const& im, K const& kernel, EdgeT edge = EdgeT()) {
  return convolution_filter(im, kernel, kernel.cols() / 2, kernel.rows() / 2, edge);
}

/// Convolution with the separable kernel K(u, v) = xkernel(u) ykernel(v), origin (ox, oy).
template <ImageViewConcept V, FilterKernel1D KX, FilterKernel1D KY, EdgeExtensionMode EdgeT = ConstantEdgeExtension>
SeparableFilterView<V, EdgeT> separable_convolution_filter(V const& im, KX const& xkernel, KY const& ykernel,
                                                           int32 ox, int32 oy, EdgeT = EdgeT()) {
  using F = detail::FilterChannel_t<V>;
  std::vector<double> const kx = detail::kernel_values(xkernel), ky = detail::kernel_values(ykernel);
  if (kx.empty() || ky.empty()) vw_throw(ArgumentErr() << "separable_convolution_filter: empty kernel");
  int32 const nx = int32(kx.size()), ny = int32(ky.size());
  if (ox < 0 || ox >= nx || oy < 0 || oy >= ny)
    vw_throw(ArgumentErr() << "separable_convolution_filter: origin (" << ox << ", " << oy
                           << ") outside the " << nx << "x" << ny << " kernel");
  return SeparableFilterView<V, EdgeT>(im, detail::Kernel1D<F>(detail::reversed(kx), nx - 1 - ox),
                                       detail::Kernel1D<F>(detail::reversed(ky), ny - 1 - oy));
}
/// The same with the origin at the kernels' centres (size / 2).
template <ImageViewConcept V, FilterKernel1D KX, FilterKernel1D KY, EdgeExtensionMode EdgeT = ConstantEdgeExtension>
SeparableFilterView<V, EdgeT> separable_convolution_filter(V const& im, KX const& xkernel, KY const& ykernel,
                                                           EdgeT edge = EdgeT()) {
  int32 const nx = int32(detail::kernel_values(xkernel).size()), ny = int32(detail::kernel_values(ykernel).size());
  return separable_convolution_filter(im, xkernel, ykernel, nx / 2, ny / 2, edge);
}

} // namespace vw

#endif // VW_IMAGE_FILTER_H
