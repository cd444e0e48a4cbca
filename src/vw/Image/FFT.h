// Frequency-domain image processing on FFTW3: the 2-D discrete Fourier transform of images,
// its inverse, the half spectrum of real images, quadrant shifts, and convolution through
// the FFT for large kernels.
//
//   ImageView<float> image = ...;
//   ImageView<std::complex<float>> spectrum = fft(image);     // unnormalized forward DFT
//   ImageView<std::complex<float>> back = ifft(spectrum);     // scaled by 1/(cols*rows):
//                                                             // back == image (+0i)
//   auto half = rfft(image);                  // (cols/2 + 1) x rows: the other half is the
//   ImageView<float> same = irfft(half, image.cols());       // conjugate mirror of this one
//   ImageView<std::complex<float>> centered = fft_shift(spectrum);   // DC at (cols/2, rows/2)
//
//   ImageView<float> kernel = ...;                           // say 63x63
//   ImageView<float> blurred = fft_convolution_filter(image, kernel);   // a lazy view
//   fft_convolution_filter(image, kernel, ox, oy, ReflectEdgeExtension());
//
// Conventions. fft(x)(u, v) = sum_{x,y} x(x, y) exp(-2 pi i (u x / cols + v y / rows)), the
// sign and (lack of) scaling of FFTW, numpy and cv::dft; ifft divides by cols * rows, so
// ifft(fft(x)) == x up to rounding. Real and integer images transform in single precision (complex<float>),
// double and complex<double> ones in double. Only single-channel pixel types transform
// (multi-channel images: fft(select_channel(rgb, 0))); each plane of a multi-plane image is
// transformed on its own. Any size works (FFTW handles every length, fastest when it has only
// small prime factors: fft_good_size(n) is the next 2^a 3^b 5^c 7^d >= n, the size to pad to).
//
// Plans. FFTW plans are made with FFTW_ESTIMATE (no measurement, no wisdom files read or
// written), under one process-wide mutex since FFTW's planner is not thread-safe, and cached
// by size and kind; the transforms themselves run concurrently from any number of threads.
//
// fft_convolution_filter(im, kernel[, ox, oy][, edge]) computes exactly what the spatial
// convolution_filter of <vw/Image/Filter.h> does, through the FFT:
//
//   out(x, y) = sum_{u, v} kernel(u, v) * in(x + ox - u, y + oy - v)
//
// a true convolution (the kernel is flipped: correlation with the 180-degree rotated
// kernel), with the origin (ox, oy) at (kernel.cols() / 2, kernel.rows() / 2) by default
// (it must lie inside the kernel) and `in` edge-extended by the last argument
// (ConstantEdgeExtension by default). The kernel is any single-plane image of scalar
// weights. The output has the input's size and, like convolution_filter, the input's pixel
// type with floating channels: double stays double, every other channel type becomes float
// (uint8 -> float, PixelRGB<uint16> -> PixelRGB<float>); sums run in that type.
// Multi-channel pixels (PixelRGB<float>) are convolved channel by channel. It is
// a lazy view: prerasterize(tile) computes the edge-extended input over the tile padded by the
// kernel extents once, convolves it by overlap-save in FFT blocks (sizes picked to minimize
// the work; the kernel's spectrum is computed once per block size and shared by all tiles and
// threads), and keeps the tile. Results agree with the spatial sum to float rounding, not bit
// for bit (measured: under 1e-7 of the sum of |kernel| times the image's range).
//
// Each tile pays for the kernel's padding (kernel - 1 extra rows and columns), so the view asks
// for square tiles (TileHint.h): on 2048x2048 with a 63x63 kernel, 256-row tiles take half the
// time of 64K-pixel full-width (32-row) bands.
//
// fft_convolution_is_faster(kernel_cols, kernel_rows, tile_cols, tile_rows) is the cost model
// (calibrated by bench/Image/BenchFFT.cc on a 2-core x86-64 with AVX2) that says when the FFT
// route beats a vectorized spatial loop; convolution_filter can use it to pick automatically.
#ifndef VW_IMAGE_FFT_H
#define VW_IMAGE_FFT_H

#include <vw/Core/Exception.h>
#include <vw/FundamentalTypes.h>
#include <vw/Image/BufferView.h>
#include <vw/Image/EdgeExtension.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/ImageViewBase.h>
#include <vw/Image/PixelTypeInfo.h>
#include <vw/Image/TileHint.h>
#include <vw/TypeDeduction.h>

#include <complex>
#include <cstddef>
#include <memory>
#include <type_traits>

namespace vw {

/// The smallest 2^a 3^b 5^c 7^d >= n (1 for n <= 1): a length FFTW transforms fast.
int32 fft_good_size(int32 n);

/// True when convolving a tile_cols x tile_rows tile with a kernel_cols x kernel_rows kernel
/// is expected to be faster through the FFT (fft_convolution_filter) than with a vectorized
/// spatial loop (cost about kernel_cols * kernel_rows per pixel).
bool fft_convolution_is_faster(int32 kernel_cols, int32 kernel_rows, int32 tile_cols, int32 tile_rows);

namespace detail {

/// The precision a pixel type transforms in: double for double and complex<double>
/// channels, float for everything else.
template <class P>
using fft_real_t = std::conditional_t<
    std::is_same_v<typename RealPart<std::remove_cv_t<PixelChannelType_t<P>>>::type, double> ||
        std::is_same_v<typename RealPart<std::remove_cv_t<PixelChannelType_t<P>>>::type, long double>,
    double, float>;

// Raw 2-D transforms of contiguous row-major arrays (FFT.cc; T is float or double; any
// alignment; sizes >= 1). Unnormalized, out of place; the input is left untouched.
template <class T>
void dft_c2c(std::complex<T> const* in, std::complex<T>* out, int32 cols, int32 rows, bool inverse);
/// out has (cols / 2 + 1) x rows values.
template <class T> void dft_r2c(T const* in, std::complex<T>* out, int32 cols, int32 rows);
/// The full cols x rows spectrum of real input: the half spectrum, mirrored (conjugated).
template <class T> void dft_r2c_full(T const* in, std::complex<T>* out, int32 cols, int32 rows);
/// in has (cols / 2 + 1) x rows values, out cols x rows.
template <class T> void dft_c2r(std::complex<T> const* in, T* out, int32 cols, int32 rows);

/// A convolution kernel ready for overlap-save FFT convolution, shared (and safe to use
/// concurrently) by all the tiles of a view. Its spectra are cached per FFT block size.
template <class T> class FftKernel {
public:
  /// Takes a copy of the kernel (a single plane, at least 1x1).
  explicit FftKernel(ImageView<T> const& kernel);
  int32 cols() const;
  int32 rows() const;
  /// out(i, j) = sum_{u, v} k(u, v) in(i + cols() - 1 - u, j + rows() - 1 - v) for
  /// i < out_cols, j < out_rows: `in` holds (out_cols + cols() - 1) x (out_rows + rows() - 1)
  /// values with row stride in_stride, out has row stride out_stride (both in values).
  void convolve(T const* in, std::ptrdiff_t in_stride, T* out, std::ptrdiff_t out_stride,
                int32 out_cols, int32 out_rows) const;

private:
  struct Impl;
  std::shared_ptr<Impl> m_impl;
};

/// The work of FFT-convolving a tile_cols x tile_rows tile with a kernel_cols x kernel_rows
/// kernel with the block sizes the convolution picks, in the cost model's unit (one value
/// through one log2 stage of an FFT); fft_convolution_is_faster weighs it.
double fft_convolution_cost(int32 kernel_cols, int32 kernel_rows, int32 tile_cols, int32 tile_rows);

template <class V> void check_fft_arguments(char const* what, V const& image) {
  if (image.cols() == 0 || image.rows() == 0)
    vw_throw(ArgumentErr() << what << ": empty " << image.cols() << "x" << image.rows() << " image");
}

/// The image as a contiguous ImageView<P>, without a copy when it already is one.
template <class P, class V> ImageView<P> contiguous_as(V const& image) {
  if constexpr (std::is_same_v<std::remove_cvref_t<V>, ImageView<P>>) return image;
  else return ImageView<P>(image);
}

} // namespace detail

// ---- Transforms ----------------------------------------------------------------------

/// The forward 2-D DFT (unnormalized) of a single-channel real or complex image, per plane.
template <ImageViewConcept V> auto fft(V const& image) {
  using P = view_pixel_t<V>;
  static_assert(!IsCompound_v<P>, "fft: single-channel pixels only (use select_channel)");
  using T = detail::fft_real_t<P>;
  detail::check_fft_arguments("fft", image);
  ImageView<std::complex<T>> out(image.cols(), image.rows(), image.planes());
  if constexpr (IsComplex_v<P>) {
    ImageView<std::complex<T>> const in = detail::contiguous_as<std::complex<T>>(image);
    for (int32 p = 0; p < in.planes(); ++p)
      detail::dft_c2c<T>(&in(0, 0, p), &out(0, 0, p), in.cols(), in.rows(), false);
  } else {  // real input: the real-to-complex transform, about twice as fast
    ImageView<T> const in = detail::contiguous_as<T>(image);
    for (int32 p = 0; p < in.planes(); ++p) detail::dft_r2c_full<T>(&in(0, 0, p), &out(0, 0, p), in.cols(), in.rows());
  }
  return out;
}

/// The inverse 2-D DFT, divided by cols * rows: ifft(fft(x)) == x.
template <ImageViewConcept V> auto ifft(V const& spectrum) {
  using P = view_pixel_t<V>;
  static_assert(!IsCompound_v<P>, "ifft: single-channel pixels only (use select_channel)");
  using T = detail::fft_real_t<P>;
  detail::check_fft_arguments("ifft", spectrum);
  ImageView<std::complex<T>> const in = detail::contiguous_as<std::complex<T>>(spectrum);
  ImageView<std::complex<T>> out(in.cols(), in.rows(), in.planes());
  T const scale = T(1) / (T(in.cols()) * T(in.rows()));
  for (int32 p = 0; p < in.planes(); ++p)
    detail::dft_c2c<T>(&in(0, 0, p), &out(0, 0, p), in.cols(), in.rows(), true);
  for (auto& v : out) v *= scale;
  return out;
}

/// The non-redundant half of the forward DFT of a real image: columns 0 .. cols/2 of fft(x)
/// (the others are conjugates: fft(x)(u, v) == conj(fft(x)((cols - u) % cols, (rows - v) % rows))).
template <ImageViewConcept V> auto rfft(V const& image) {
  using P = view_pixel_t<V>;
  static_assert(!IsCompound_v<P> && !IsComplex_v<P>, "rfft: real single-channel pixels only");
  using T = detail::fft_real_t<P>;
  detail::check_fft_arguments("rfft", image);
  ImageView<T> const in = detail::contiguous_as<T>(image);
  ImageView<std::complex<T>> out(in.cols() / 2 + 1, in.rows(), in.planes());
  for (int32 p = 0; p < in.planes(); ++p) detail::dft_r2c<T>(&in(0, 0, p), &out(0, 0, p), in.cols(), in.rows());
  return out;
}

/// The real image of `cols` columns whose rfft is `half` (which must have cols/2 + 1
/// columns), divided by cols * rows: irfft(rfft(x), x.cols()) == x.
template <ImageViewConcept V> auto irfft(V const& half, int32 cols) {
  using P = view_pixel_t<V>;
  static_assert(!IsCompound_v<P>, "irfft: single-channel pixels only");
  using T = detail::fft_real_t<P>;
  detail::check_fft_arguments("irfft", half);
  if (cols < 1 || half.cols() != cols / 2 + 1)
    vw_throw(ArgumentErr() << "irfft: a half spectrum of " << half.cols()
                           << " columns cannot come from " << cols << " columns (needs "
                           << "cols / 2 + 1)");
  ImageView<std::complex<T>> const in = detail::contiguous_as<std::complex<T>>(half);
  ImageView<T> out(cols, in.rows(), in.planes());
  T const scale = T(1) / (T(cols) * T(in.rows()));
  for (int32 p = 0; p < in.planes(); ++p) detail::dft_c2r<T>(&in(0, 0, p), &out(0, 0, p), cols, in.rows());
  for (T& v : out) v *= scale;
  return out;
}

/// The quadrant swap that moves the zero frequency from (0, 0) to (cols/2, rows/2):
/// out((x + cols/2) % cols, (y + rows/2) % rows) = in(x, y). ifft_shift undoes it (they
/// differ for odd sizes).
template <ImageViewConcept V> ImageView<view_pixel_t<V>> fft_shift(V const& image) {
  ImageView<view_pixel_t<V>> const in = detail::contiguous_as<view_pixel_t<V>>(image);
  ImageView<view_pixel_t<V>> out(in.cols(), in.rows(), in.planes());
  int32 const c = in.cols(), r = in.rows();
  for (int32 p = 0; p < in.planes(); ++p)
    for (int32 y = 0; y < r; ++y)
      for (int32 x = 0; x < c; ++x) out((x + c / 2) % c, (y + r / 2) % r, p) = in(x, y, p);
  return out;
}
template <ImageViewConcept V> ImageView<view_pixel_t<V>> ifft_shift(V const& image) {
  ImageView<view_pixel_t<V>> const in = detail::contiguous_as<view_pixel_t<V>>(image);
  ImageView<view_pixel_t<V>> out(in.cols(), in.rows(), in.planes());
  int32 const c = in.cols(), r = in.rows();
  for (int32 p = 0; p < in.planes(); ++p)
    for (int32 y = 0; y < r; ++y)
      for (int32 x = 0; x < c; ++x) out(x, y, p) = in((x + c / 2) % c, (y + r / 2) % r, p);
  return out;
}

// ---- Convolution through the FFT --------------------------------------------------------

/// The lazy view fft_convolution_filter returns (see the header comment).
template <class ViewT, class EdgeT>
class FFTConvolutionView : public ImageViewBase<FFTConvolutionView<ViewT, EdgeT>> {
  using child_pixel = view_pixel_t<ViewT>;
  using child_channel = std::remove_cv_t<PixelChannelType_t<child_pixel>>;
  static_assert(!IsComplex_v<child_channel> && !IsMasked_v<child_pixel>,
                "fft_convolution_filter: real pixels only (no complex or masked pixels)");
  static constexpr int32 num_channels = int32(PixelNumChannels_v<child_pixel>);

public:
  /// What the sums and FFTs run in and the output's channel type: double for double
  /// channels, float for all others (as convolution_filter).
  using compute_type = std::conditional_t<std::is_same_v<child_channel, double>, double, float>;
  using pixel_type = PixelChannelCast_t<child_pixel, compute_type>;
  using result_type = pixel_type;
  using prerasterize_type = BufferView<pixel_type>;
  /// Each tile pays for the kernel's padding on its perimeter: square tiles pay least.
  static constexpr TileHint tile_hint = TileHint::squares;

  /// kernel: non-empty, one plane; (ox, oy) inside it (fft_convolution_filter checks).
  FFTConvolutionView(ViewT child, ImageView<compute_type> const& kernel, int32 ox, int32 oy)
      : m_extended(std::move(child)), m_kernel(kernel), m_ox(ox), m_oy(oy),
        m_fft_kernel(std::make_shared<detail::FftKernel<compute_type>>(kernel)) {}

  int32 cols() const { return m_extended.cols(); }
  int32 rows() const { return m_extended.rows(); }
  int32 planes() const { return m_extended.planes(); }

  /// One pixel, by the spatial sum (reading pixel by pixel is not what the FFT is for).
  pixel_type operator()(int32 x, int32 y, int32 p = 0) const {
    pixel_type result{};
    for (int32 c = 0; c < num_channels; ++c) {
      compute_type sum = 0;
      for (int32 v = 0; v < m_kernel.rows(); ++v)
        for (int32 u = 0; u < m_kernel.cols(); ++u)
          sum += compute_type(m_kernel(u, v)) *
                 compute_type(compound_select_channel<child_channel>(m_extended(x + m_ox - u, y + m_oy - v, p), c));
      compound_select_channel<compute_type&>(result, c) = sum;
    }
    return result;
  }

  /// The input over bbox padded by the kernel (edge-extended), convolved block by block.
  prerasterize_type prerasterize(BBox2i const& bbox) const {
    int32 const w = bbox.width(), h = bbox.height();
    ImageView<pixel_type> out = detail::scratch_image<pixel_type>(w, h, planes());
    if (w > 0 && h > 0) {
      auto const src = m_extended.prerasterize(padded(bbox));
      ImageView<child_pixel> const& in = src.buffer();
      for (int32 p = 0; p < planes(); ++p) convolve_plane(in, out, p);
    }
    return prerasterize_type(std::move(out), bbox.min().x(), bbox.min().y(), cols(), rows());
  }

  /// The child region output region `out` reads (ViewTraits.h): out padded by the kernel,
  /// mapped by the edge extension.
  BBox2i source_bbox(BBox2i const& out) const {
    if (out.empty()) return BBox2i();
    return m_extended.source_bbox(padded(out));
  }

  /// Reads its child at other positions than the pixel it computes (Aliasing.h).
  MemoryReads reads_memory(MemoryLayout const& dest) const { return reads_elsewhere(view_reads_memory(m_extended, dest)); }
  ImageView<compute_type> const& kernel() const { return m_kernel; }
  int32 origin_x() const { return m_ox; }
  int32 origin_y() const { return m_oy; }

private:
  /// The edge-extended input region that the output region bbox (not empty) convolves.
  BBox2i padded(BBox2i const& bbox) const {
    int32 const kc = m_kernel.cols(), kr = m_kernel.rows();
    return BBox2i(bbox.min().x() - (kc - 1 - m_ox), bbox.min().y() - (kr - 1 - m_oy), bbox.width() + kc - 1,
                  bbox.height() + kr - 1);
  }

  void convolve_plane(ImageView<child_pixel> const& in, ImageView<pixel_type> const& out, int32 p) const {
    using T = compute_type;
    int32 const w = out.cols(), h = out.rows();
    constexpr bool direct_in = std::is_same_v<child_pixel, T>;
    constexpr bool direct_out = std::is_same_v<pixel_type, T>;
    for (int32 c = 0; c < num_channels; ++c) {
      // One channel of the padded input and of the output as contiguous T planes.
      ImageView<T> in_channel, out_channel_buffer;
      T const* src;
      if constexpr (direct_in) {
        src = &in(0, 0, p);
      } else {
        in_channel = ImageView<T>(in.cols(), in.rows());
        for (int32 j = 0; j < in.rows(); ++j) {
          child_pixel const* row = &in(0, j, p);
          T* dst = &in_channel(0, j);
          for (int32 i = 0; i < in.cols(); ++i) dst[i] = T(compound_select_channel<child_channel>(row[i], c));
        }
        src = in_channel.data();
      }
      T* dst;
      if constexpr (direct_out) {
        dst = &out(0, 0, p);
      } else {
        out_channel_buffer = ImageView<T>(w, h);
        dst = out_channel_buffer.data();
      }
      m_fft_kernel->convolve(src, in.cols(), dst, w, w, h);
      if constexpr (!direct_out) {
        for (int32 j = 0; j < h; ++j) {
          pixel_type* row = &out(0, j, p);
          T const* from = &out_channel_buffer(0, j);
          for (int32 i = 0; i < w; ++i) compound_select_channel<compute_type&>(row[i], c) = from[i];
        }
      }
    }
  }

  EdgeExtensionView<ViewT, EdgeT> m_extended;
  ImageView<compute_type> m_kernel;
  int32 m_ox, m_oy;
  std::shared_ptr<detail::FftKernel<compute_type>> m_fft_kernel;
};

namespace detail {
/// The kernel, checked (non-empty, one plane, the origin inside), in the view's compute type.
template <class V, ImageViewConcept K>
ImageView<typename FFTConvolutionView<V, ConstantEdgeExtension>::compute_type> fft_kernel_for(K const& kernel, int32 ox,
                                                                                             int32 oy) {
  static_assert(std::is_arithmetic_v<view_pixel_t<K>>, "fft_convolution_filter: a kernel image has scalar pixels");
  int32 const kc = kernel.cols(), kr = kernel.rows();
  if (kc == 0 || kr == 0) vw_throw(ArgumentErr() << "fft_convolution_filter: empty kernel");
  if (kernel.planes() != 1)
    vw_throw(ArgumentErr() << "fft_convolution_filter: a kernel image has one plane, not " << kernel.planes());
  if (ox < 0 || ox >= kc || oy < 0 || oy >= kr)
    vw_throw(ArgumentErr() << "fft_convolution_filter: origin (" << ox << ", " << oy << ") outside the " << kc << "x"
                           << kr << " kernel");
  return ImageView<typename FFTConvolutionView<V, ConstantEdgeExtension>::compute_type>(kernel);
}
} // namespace detail

/// Convolution of `image` with `kernel` (an image of scalar weights) through the FFT, the
/// kernel's pixel (ox, oy) being the origin, `image` extended by `edge` (see the header
/// comment). ArgumentErr for an empty kernel, one of several planes or an origin outside it.
template <ImageViewConcept V, ImageViewConcept K, EdgeExtensionMode EdgeT = ConstantEdgeExtension>
FFTConvolutionView<V, EdgeT> fft_convolution_filter(V const& image, K const& kernel, int32 ox, int32 oy,
                                                    EdgeT = EdgeT()) {
  return FFTConvolutionView<V, EdgeT>(image, detail::fft_kernel_for<V>(kernel, ox, oy), ox, oy);
}
/// The same with the origin at the kernel's center (cols/2, rows/2).
template <ImageViewConcept V, ImageViewConcept K, EdgeExtensionMode EdgeT = ConstantEdgeExtension>
FFTConvolutionView<V, EdgeT> fft_convolution_filter(V const& image, K const& kernel, EdgeT edge = EdgeT()) {
  return fft_convolution_filter(image, kernel, kernel.cols() / 2, kernel.rows() / 2, edge);
}

} // namespace vw

#endif // VW_IMAGE_FFT_H
