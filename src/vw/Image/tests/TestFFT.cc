// Tests of <vw/Image/FFT.h>: known transforms (impulse, constant, cosine, a naive DFT),
// round trips for even, odd and prime sizes, Parseval, the half spectrum, the quadrant
// shifts, FFT convolution against a naive spatial convolution written here for every edge
// mode, tiled versus whole rasterization, planning from several threads at once, and
// argument errors.
#include <vw/Core/Settings.h>
#include <vw/Image/Algorithms.h>
#include <vw/Image/EdgeExtension.h>
#include <vw/Image/FFT.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/Manipulation.h>
#include <vw/Image/PixelTypes.h>
#include <vw/Image/Rasterize.h>

#include <gtest/gtest.h>

#include "ViewTestSupport.h"

#include <cmath>
#include <complex>
#include <numbers>
#include <random>
#include <thread>
#include <vector>

namespace {
using namespace vw;
using cf = std::complex<float>;
using cd = std::complex<double>;

using test::random_image;

/// A random kernel of total absolute weight 1 (as smoothing and derivative kernels are).
ImageView<float> random_kernel(int32 cols, int32 rows, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<float> dist(-1.f, 1.f);
  ImageView<float> k(cols, rows);
  double sum = 0;
  for (float& v : k) sum += std::abs(v = dist(gen));
  for (float& v : k) v = float(v / sum);
  return k;
}

/// The DFT straight from its definition, in double.
ImageView<cd> naive_dft(ImageView<cd> const& x) {
  int32 const c = x.cols(), r = x.rows();
  ImageView<cd> out(c, r);
  for (int32 v = 0; v < r; ++v)
    for (int32 u = 0; u < c; ++u) {
      cd sum = 0;
      for (int32 y = 0; y < r; ++y)
        for (int32 xx = 0; xx < c; ++xx)
          sum += x(xx, y) * std::polar(1.0, -2 * std::numbers::pi * (double(u) * xx / c + double(v) * y / r));
      out(u, v) = sum;
    }
  return out;
}

/// out(x, y) = sum k(u, v) in(x + ox - u, y + oy - v), in extended by EdgeT, in double.
template <class EdgeT>
ImageView<double> naive_convolution(ImageView<float> const& in, ImageView<float> const& k, int32 ox, int32 oy,
                                    int32 p = 0) {
  ImageView<double> out(in.cols(), in.rows());
  for (int32 y = 0; y < in.rows(); ++y)
    for (int32 x = 0; x < in.cols(); ++x) {
      double sum = 0;
      for (int32 v = 0; v < k.rows(); ++v)
        for (int32 u = 0; u < k.cols(); ++u) {
          int32 const sx = EdgeT::map(x + ox - u, in.cols()), sy = EdgeT::map(y + oy - v, in.rows());
          if (sx >= 0 && sy >= 0) sum += double(k(u, v)) * in(sx, sy, p);
        }
      out(x, y) = sum;
    }
  return out;
}

template <class A, class B> double max_abs_difference(A const& a, B const& b, int32 p = 0) {
  EXPECT_EQ(a.cols(), b.cols());
  EXPECT_EQ(a.rows(), b.rows());
  double worst = 0;
  for (int32 y = 0; y < a.rows(); ++y)
    for (int32 x = 0; x < a.cols(); ++x) worst = std::max(worst, double(std::abs(a(x, y, p) - b(x, y, p))));
  return worst;
}

// ---- Transforms -----------------------------------------------------------------------

TEST(FFT, GoodSizesHaveOnlyFactorsTwoToSeven) {
  EXPECT_EQ(fft_good_size(0), 1);
  EXPECT_EQ(fft_good_size(1), 1);
  EXPECT_EQ(fft_good_size(11), 12);
  EXPECT_EQ(fft_good_size(13), 14);
  EXPECT_EQ(fft_good_size(17), 18);
  EXPECT_EQ(fft_good_size(97), 98);
  EXPECT_EQ(fft_good_size(1000), 1000);
  EXPECT_EQ(fft_good_size(1025), 1029);  // 3 * 7^3
  EXPECT_EQ(fft_good_size(2049), 2058);  // 2 * 3 * 7^3
  for (int32 n = 1; n < 3000; n += 7) {
    int32 g = fft_good_size(n);
    EXPECT_GE(g, n);
    for (int32 f : {2, 3, 5, 7})
      while (g % f == 0) g /= f;
    EXPECT_EQ(g, 1) << n;
  }
}

TEST(FFT, ImpulseAtTheOriginTransformsToAllOnes) {
  ImageView<float> im(12, 7);
  im(0, 0) = 1;
  ImageView<cf> const s = fft(im);
  ASSERT_EQ(s.cols(), 12);
  ASSERT_EQ(s.rows(), 7);
  for (cf v : s) {
    EXPECT_NEAR(v.real(), 1.f, 1e-6);
    EXPECT_NEAR(v.imag(), 0.f, 1e-6);
  }
}

TEST(FFT, ShiftedImpulseTransformsToAPhaseRamp) {
  ImageView<double> im(9, 6);
  im(2, 1) = 1;
  ImageView<cd> const s = fft(im);  // double in, double out
  for (int32 v = 0; v < 6; ++v)
    for (int32 u = 0; u < 9; ++u) {
      cd const expected = std::polar(1.0, -2 * std::numbers::pi * (u * 2 / 9.0 + v * 1 / 6.0));
      EXPECT_NEAR(std::abs(s(u, v) - expected), 0, 1e-12) << u << "," << v;
    }
}

TEST(FFT, ConstantTransformsToAnImpulseOfItsSum) {
  ImageView<float> im(10, 6);
  for (float& v : im) v = 0.5f;
  ImageView<cf> const s = fft(im);
  EXPECT_NEAR(s(0, 0).real(), 0.5f * 60, 1e-4);
  for (int32 v = 0; v < 6; ++v)
    for (int32 u = 0; u < 10; ++u)
      if (u || v) { EXPECT_NEAR(std::abs(s(u, v)), 0, 1e-5); }
}

TEST(FFT, CosineTransformsToTwoPeaks) {
  int32 const c = 32, r = 8, k = 5, l = 3;
  ImageView<float> im(c, r);
  for (int32 y = 0; y < r; ++y)
    for (int32 x = 0; x < c; ++x) im(x, y) = float(std::cos(2 * std::numbers::pi * (double(k) * x / c + double(l) * y / r)));
  ImageView<cf> const s = fft(im);
  for (int32 v = 0; v < r; ++v)
    for (int32 u = 0; u < c; ++u) {
      bool const peak = (u == k && v == l) || (u == c - k && v == r - l);
      EXPECT_NEAR(s(u, v).real(), peak ? c * r / 2.0 : 0.0, 1e-3) << u << "," << v;
      EXPECT_NEAR(s(u, v).imag(), 0.0, 1e-3) << u << "," << v;
    }
}

TEST(FFT, MatchesTheDefinitionOnComplexInput) {
  std::mt19937 gen(3);
  std::normal_distribution<double> dist;
  ImageView<cd> x(5, 3);
  for (cd& v : x) v = cd(dist(gen), dist(gen));
  ImageView<cd> const fast = fft(x), slow = naive_dft(x);
  EXPECT_LT(max_abs_difference(fast, slow), 1e-12);
  // and the inverse is the conjugate transform divided by the size
  ImageView<cd> const inv = ifft(x);
  for (int32 v = 0; v < 3; ++v)
    for (int32 u = 0; u < 5; ++u) {
      cd sum = 0;
      for (int32 yy = 0; yy < 3; ++yy)
        for (int32 xx = 0; xx < 5; ++xx)
          sum += x(xx, yy) * std::polar(1.0, 2 * std::numbers::pi * (u * xx / 5.0 + v * yy / 3.0));
      EXPECT_NEAR(std::abs(inv(u, v) - sum / 15.0), 0, 1e-12);
    }
}

TEST(FFT, MatchesTheDefinitionOnRealInput) {
  // Real input goes through the half spectrum and its conjugate mirror: check every column.
  for (auto [c, r] : {std::pair{7, 4}, {6, 5}, {8, 6}, {1, 3}, {2, 1}}) {
    ImageView<double> const x = ImageView<double>(random_image(c, r, unsigned(c + 10 * r)));
    EXPECT_LT(max_abs_difference(fft(x), naive_dft(ImageView<cd>(x))), 1e-12) << c << "x" << r;
  }
}

TEST(FFT, RoundTripsForEvenOddAndPrimeSizes) {
  for (auto [c, r] : {std::pair{16, 8}, {15, 9}, {13, 17}, {1, 7}, {7, 1}, {1, 1}, {101, 3}, {64, 97}}) {
    ImageView<float> const im = random_image(c, r, unsigned(c * 100 + r));
    ImageView<cf> const back = ifft(fft(im));
    ASSERT_EQ(back.cols(), c);
    ASSERT_EQ(back.rows(), r);
    double worst = 0;
    for (int32 y = 0; y < r; ++y)
      for (int32 x = 0; x < c; ++x) worst = std::max(worst, double(std::abs(back(x, y) - cf(im(x, y)))));
    EXPECT_LT(worst, 1e-5) << c << "x" << r;
  }
}

TEST(FFT, RoundTripsEachPlaneAndUnalignedPlanes) {
  // 7x5 complex<float> planes start 280 bytes apart: not SIMD-aligned, FFTW gets unaligned plans.
  ImageView<float> const im = random_image(7, 5, 11, 3);
  ImageView<cf> const s = fft(im);
  ASSERT_EQ(s.planes(), 3);
  for (int32 p = 0; p < 3; ++p) {
    ImageView<cf> const single = fft(select_plane(im, p));
    EXPECT_LT(max_abs_difference(select_plane(s, p), single), 1e-5) << p;
  }
  ImageView<cf> const back = ifft(s);
  for (int32 p = 0; p < 3; ++p)
    for (int32 y = 0; y < 5; ++y)
      for (int32 x = 0; x < 7; ++x) EXPECT_NEAR(back(x, y, p).real(), im(x, y, p), 1e-5);
}

TEST(FFT, LargeTransformsSplitOverThreadsMatchOneThread) {
  // From 2^18 values the transforms run as bands of row and column FFTs on the thread pool.
  ImageView<float> const im = random_image(520, 512, 17);  // 520: chunks of 8 columns, a short last one
  int const saved = vw_settings().default_num_threads();
  vw_settings().set_default_num_threads(1);
  ImageView<cf> const one = fft(im), half_one = rfft(im);
  vw_settings().set_default_num_threads(3);
  ImageView<cf> const three = fft(im), half_three = rfft(im);
  ImageView<cf> const back = ifft(three);
  ImageView<float> const half_back = irfft(half_three, 520);
  vw_settings().set_default_num_threads(saved);
  double const scale = std::abs(one(0, 0));  // the largest coefficient
  EXPECT_LT(max_abs_difference(one, three), 1e-6 * scale);
  EXPECT_LT(max_abs_difference(half_one, half_three), 1e-6 * scale);
  for (int32 v = 0; v < 512; v += 37)
    for (int32 u = 0; u < 261; u += 13) EXPECT_NEAR(std::abs(half_three(u, v) - three(u, v)), 0, 1e-6 * scale);
  double worst = 0;
  for (int32 y = 0; y < 512; ++y)
    for (int32 x = 0; x < 520; ++x) worst = std::max(worst, double(std::abs(back(x, y) - cf(im(x, y)))));
  EXPECT_LT(worst, 1e-5);
  EXPECT_LT(max_abs_difference(half_back, im), 1e-5);
}

TEST(FFT, ParsevalHolds) {
  ImageView<float> const im = random_image(45, 28, 5);
  ImageView<cf> const s = fft(im);
  double space = 0, freq = 0;
  for (float v : im) space += double(v) * v;
  for (cf v : s) freq += std::norm(cd(v));
  EXPECT_NEAR(freq / (45 * 28), space, 1e-5 * space);
}

TEST(FFT, HalfSpectrumIsTheLeftHalfOfTheFullOne) {
  for (int32 c : {10, 11}) {
    ImageView<float> const im = random_image(c, 6, unsigned(c));
    ImageView<cf> const full = fft(im), half = rfft(im);
    ASSERT_EQ(half.cols(), c / 2 + 1);
    ASSERT_EQ(half.rows(), 6);
    for (int32 v = 0; v < 6; ++v)
      for (int32 u = 0; u < half.cols(); ++u) EXPECT_NEAR(std::abs(half(u, v) - full(u, v)), 0, 1e-5);
    ImageView<cf> const before = copy(half);
    ImageView<float> const back = irfft(half, c);
    ASSERT_EQ(back.cols(), c);
    EXPECT_LT(max_abs_difference(back, im), 1e-6);
    EXPECT_EQ(max_abs_difference(half, before), 0.0);  // irfft left its input alone
  }
  ImageView<cd> const d = rfft(ImageView<double>(random_image(8, 8, 1)));
  EXPECT_NO_THROW(irfft(d, 9));            // 9 columns also have a 5-column half
  EXPECT_THROW(irfft(d, 10), ArgumentErr);  // 10 need 6
}

TEST(FFT, ShiftsSwapQuadrantsAndUndoEachOther) {
  ImageView<int32> im(5, 4);
  for (int32 y = 0; y < 4; ++y)
    for (int32 x = 0; x < 5; ++x) im(x, y) = 10 * y + x;
  ImageView<int32> const s = fft_shift(im);
  EXPECT_EQ(s(2, 2), 0);   // the zero frequency lands at (cols/2, rows/2)
  EXPECT_EQ(s(0, 0), 23);  // (3, 2) moved to (0, 0)
  EXPECT_EQ(s(4, 3), 12);
  ImageView<int32> const back = ifft_shift(s);
  for (int32 y = 0; y < 4; ++y)
    for (int32 x = 0; x < 5; ++x) EXPECT_EQ(back(x, y), im(x, y));
}

TEST(FFT, EmptyImagesAreArgumentErrors) {
  EXPECT_THROW(fft(ImageView<float>()), ArgumentErr);
  EXPECT_THROW(ifft(ImageView<cf>(0, 3)), ArgumentErr);
  EXPECT_THROW(rfft(ImageView<float>(4, 0)), ArgumentErr);
}

// ---- Convolution ----------------------------------------------------------------------

template <class EdgeT> void expect_matches_naive(int32 kc, int32 kr, unsigned seed) {
  ImageView<float> const im = random_image(53, 37, seed);
  ImageView<float> const k = random_kernel(kc, kr, seed + 1);
  ImageView<float> const fast = fft_convolution_filter(im, k, EdgeT());
  EXPECT_LT(max_abs_difference(fast, naive_convolution<EdgeT>(im, k, kc / 2, kr / 2)), 1e-4)
      << kc << "x" << kr;
  // an origin off the center (and one outside the kernel)
  ImageView<float> const shifted = fft_convolution_filter(im, k, 0, kr - 1, EdgeT());
  EXPECT_LT(max_abs_difference(shifted, naive_convolution<EdgeT>(im, k, 0, kr - 1)), 1e-4);
  ImageView<float> const corner = fft_convolution_filter(im, k, kc - 1, 0, EdgeT());
  EXPECT_LT(max_abs_difference(corner, naive_convolution<EdgeT>(im, k, kc - 1, 0)), 1e-4);
}

template <class EdgeT> void expect_matches_naive_for_kernel_sizes(unsigned seed) {
  for (auto [kc, kr] : {std::pair{1, 1}, {3, 3}, {5, 2}, {1, 9}, {8, 8}, {15, 15}, {31, 31}, {31, 4}})
    expect_matches_naive<EdgeT>(kc, kr, seed++);
}

TEST(FFTConvolution, MatchesNaiveConvolutionWithConstantEdges) {
  expect_matches_naive_for_kernel_sizes<ConstantEdgeExtension>(10);
}
TEST(FFTConvolution, MatchesNaiveConvolutionWithZeroEdges) { expect_matches_naive_for_kernel_sizes<ZeroEdgeExtension>(20); }
TEST(FFTConvolution, MatchesNaiveConvolutionWithReflectEdges) {
  expect_matches_naive_for_kernel_sizes<ReflectEdgeExtension>(30);
}
TEST(FFTConvolution, MatchesNaiveConvolutionWithSymmetricEdges) {
  expect_matches_naive_for_kernel_sizes<SymmetricEdgeExtension>(40);
}
TEST(FFTConvolution, MatchesNaiveConvolutionWithPeriodicEdges) {
  expect_matches_naive_for_kernel_sizes<PeriodicEdgeExtension>(50);
}

TEST(FFTConvolution, IsAConvolutionNotACorrelation) {
  // An impulse convolved with an asymmetric kernel reproduces the kernel itself, unflipped,
  // with the origin on the impulse.
  ImageView<float> im(9, 9);
  im(4, 4) = 1;
  ImageView<float> k(3, 2);
  for (int32 i = 0; i < 6; ++i) k.data()[i] = float(i + 1);  // 1 2 3 / 4 5 6
  ImageView<float> const out = fft_convolution_filter(im, k, ZeroEdgeExtension());  // origin (1, 1)
  for (int32 v = 0; v < 2; ++v)
    for (int32 u = 0; u < 3; ++u) EXPECT_NEAR(out(4 - 1 + u, 4 - 1 + v), k(u, v), 1e-5);
  EXPECT_NEAR(out(3, 5), 0, 1e-5);
}

TEST(FFTConvolution, PixelTypesAreTheInputsWithFloatingChannels) {
  static_assert(std::is_same_v<view_pixel_t<decltype(fft_convolution_filter(ImageView<float>(), ImageView<float>(1, 1)))>, float>);
  static_assert(std::is_same_v<view_pixel_t<decltype(fft_convolution_filter(ImageView<uint8>(), ImageView<float>(1, 1)))>, float>);
  static_assert(std::is_same_v<view_pixel_t<decltype(fft_convolution_filter(ImageView<float>(), ImageView<double>(1, 1)))>, float>);
  static_assert(std::is_same_v<view_pixel_t<decltype(fft_convolution_filter(ImageView<double>(), ImageView<int>(1, 1)))>, double>);
  static_assert(std::is_same_v<view_pixel_t<decltype(fft_convolution_filter(ImageView<PixelRGB<uint8>>(), ImageView<float>(1, 1)))>,
                               PixelRGB<float>>);
  ImageView<uint8> bytes(20, 10);
  for (int32 i = 0; i < 200; ++i) bytes.data()[i] = uint8(i);
  ImageView<float> const k = random_kernel(5, 5, 7);
  ImageView<float> const as_float = ImageView<float>(bytes);
  ImageView<float> const a = fft_convolution_filter(bytes, k), b = fft_convolution_filter(as_float, k);
  EXPECT_LT(max_abs_difference(a, b), 1e-3);  // values up to 200
  ImageView<double> const d = fft_convolution_filter(ImageView<double>(as_float), ImageView<double>(k));
  EXPECT_LT(max_abs_difference(d, naive_convolution<ConstantEdgeExtension>(as_float, k, 2, 2)), 1e-10);
}

TEST(FFTConvolution, ConvolvesEachChannelAndPlane) {
  ImageView<float> const r = random_image(30, 20, 1), g = random_image(30, 20, 2), b = random_image(30, 20, 3);
  ImageView<PixelRGB<float>> rgb(30, 20);
  for (int32 y = 0; y < 20; ++y)
    for (int32 x = 0; x < 30; ++x) rgb(x, y) = PixelRGB<float>(r(x, y), g(x, y), b(x, y));
  ImageView<float> const k = random_kernel(7, 5, 9);
  ImageView<PixelRGB<float>> const out = fft_convolution_filter(rgb, k, ReflectEdgeExtension());
  ImageView<float> const channels[3] = {r, g, b};
  for (int32 c = 0; c < 3; ++c) {
    ImageView<double> const expected = naive_convolution<ReflectEdgeExtension>(channels[c], k, 3, 2);
    double worst = 0;
    for (int32 y = 0; y < 20; ++y)
      for (int32 x = 0; x < 30; ++x) worst = std::max(worst, std::abs(double(out(x, y)[c]) - expected(x, y)));
    EXPECT_LT(worst, 1e-4) << c;
  }
  ImageView<float> const planes = random_image(25, 15, 4, 2);
  ImageView<float> const out2 = fft_convolution_filter(planes, k);
  for (int32 p = 0; p < 2; ++p)
    EXPECT_LT(max_abs_difference(select_plane(out2, p), naive_convolution<ConstantEdgeExtension>(planes, k, 3, 2, p)), 1e-4);
}

TEST(FFTConvolution, TiledInParallelEqualsWholeAndCropsAndPixels) {
  ImageView<float> const im = random_image(120, 90, 8);
  ImageView<float> const k = random_kernel(31, 17, 6);
  auto const view = fft_convolution_filter(im, k, SymmetricEdgeExtension());
  ImageView<float> whole(120, 90);
  rasterize(view, whole, {1, Vector2i(view.cols(), view.rows())});  // one tile, serially
  ImageView<float> tiled(120, 90);
  rasterize(view, tiled, RasterizeOptions{3, Vector2i(0, 7)});  // 3 threads, 7-row tiles
  EXPECT_LT(max_abs_difference(whole, tiled), 2e-6);
  EXPECT_LT(max_abs_difference(whole, naive_convolution<SymmetricEdgeExtension>(im, k, 15, 8)), 1e-4);
  ImageView<float> const window = crop(view, 33, 21, 40, 30);
  EXPECT_LT(max_abs_difference(window, crop(whole, 33, 21, 40, 30)), 2e-6);
  EXPECT_NEAR(view(0, 0), whole(0, 0), 1e-5);  // per-pixel reads (spatial sum)
  EXPECT_NEAR(view(77, 44), whole(77, 44), 1e-5);
  EXPECT_NEAR(view(119, 89), whole(119, 89), 1e-5);
}

TEST(FFTConvolution, ComposesWithLazyInput) {
  ImageView<float> const im = random_image(40, 30, 12);
  ImageView<float> const k = random_kernel(9, 9, 13);
  ImageView<float> const flipped = copy(flip_horizontal(im));
  ImageView<float> const lazy = fft_convolution_filter(flip_horizontal(im), k, PeriodicEdgeExtension());
  ImageView<float> const eager = fft_convolution_filter(flipped, k, PeriodicEdgeExtension());
  EXPECT_LT(max_abs_difference(lazy, eager), 1e-6);
}

TEST(FFTConvolution, ArgumentErrors) {
  ImageView<float> const im = random_image(8, 8, 1);
  EXPECT_THROW(fft_convolution_filter(im, ImageView<float>()), ArgumentErr);
  EXPECT_THROW(fft_convolution_filter(im, ImageView<float>(0, 3)), ArgumentErr);
  EXPECT_THROW(fft_convolution_filter(im, ImageView<float>(3, 3, 2)), ArgumentErr);
  EXPECT_THROW(fft_convolution_filter(im, ImageView<float>(3, 3), 3, 0), ArgumentErr);   // origin outside
  EXPECT_THROW(fft_convolution_filter(im, ImageView<float>(3, 3), 0, -1), ArgumentErr);
  EXPECT_NO_THROW(fft_convolution_filter(im, ImageView<float>(3, 3), 2, 2));
  // an empty image convolves to an empty image
  ImageView<float> const empty = fft_convolution_filter(ImageView<float>(0, 5), ImageView<float>(3, 3));
  EXPECT_EQ(empty.cols(), 0);
  EXPECT_EQ(empty.rows(), 5);
}

TEST(FFTConvolution, CostModelPrefersSpatialForSmallKernelsAndFFTForLargeOnes) {
  EXPECT_FALSE(fft_convolution_is_faster(3, 3, 2048, 32));
  EXPECT_FALSE(fft_convolution_is_faster(5, 5, 512, 512));
  EXPECT_TRUE(fft_convolution_is_faster(63, 63, 512, 512));
  EXPECT_TRUE(fft_convolution_is_faster(31, 31, 1024, 1024));
  EXPECT_FALSE(fft_convolution_is_faster(0, 3, 10, 10));
}

// ---- Concurrency (rerun under ThreadSanitizer) ------------------------------------------

TEST(FFTConcurrency, PlansAndTransformsFromManyThreadsAtOnce) {
  // Sizes no other test plans, so the threads race to create the plans.
  constexpr int num_threads = 4;
  std::vector<ImageView<float>> inputs;
  for (int t = 0; t < num_threads; ++t) inputs.push_back(random_image(37 + t % 2, 23, unsigned(t)));
  std::vector<double> errors(num_threads, 1.0);
  std::vector<std::thread> threads;
  for (int t = 0; t < num_threads; ++t)
    threads.emplace_back([&, t] {
      double worst = 0;
      for (int rep = 0; rep < 3; ++rep) {
        ImageView<cf> const back = ifft(fft(inputs[t]));
        ImageView<float> const half = irfft(rfft(inputs[t]), inputs[t].cols());
        for (int32 y = 0; y < 23; ++y)
          for (int32 x = 0; x < inputs[t].cols(); ++x)
            worst = std::max({worst, double(std::abs(back(x, y) - cf(inputs[t](x, y)))),
                              double(std::abs(half(x, y) - inputs[t](x, y)))});
      }
      errors[t] = worst;
    });
  for (auto& th : threads) th.join();
  for (int t = 0; t < num_threads; ++t) EXPECT_LT(errors[t], 1e-5) << t;
}

TEST(FFTConcurrency, OneConvolutionViewRasterizedByThreeThreads) {
  ImageView<float> const im = random_image(61, 47, 21);
  ImageView<float> const k = random_kernel(13, 11, 22);
  auto const view = fft_convolution_filter(im, k, ReflectEdgeExtension());  // spectra cached on first use
  ImageView<float> tiled(61, 47);
  rasterize(view, tiled, RasterizeOptions{3, Vector2i(0, 4)});
  EXPECT_LT(max_abs_difference(tiled, naive_convolution<ReflectEdgeExtension>(im, k, 6, 5)), 1e-4);
}

// ---- What FFT convolution reads (source_bbox) ------------------------------------------------

TEST(FFTConvolution, SourceBBoxKnownAnswers) {
  ImageView<float> const im = random_image(30, 20, 3);
  ImageView<float> const k = random_image(5, 4, 4);
  // Origin (1, 2): out(x, y) reads in(x + 1 - u, y + 2 - v), u < 5, v < 4: x - 3 .. x + 1.
  auto const f = fft_convolution_filter(im, k, 1, 2);
  EXPECT_EQ(f.source_bbox(BBox2i(10, 10, 4, 3)), BBox2i(7, 9, 8, 6));
  EXPECT_EQ(f.source_bbox(BBox2i(0, 0, 2, 2)), BBox2i(0, 0, 3, 4));  // clamped at the corner
  EXPECT_TRUE(fft_convolution_filter(im, k, 1, 2, ZeroEdgeExtension()).source_bbox(BBox2i(40, 0, 2, 2)).empty());
  EXPECT_TRUE(f.source_bbox(BBox2i()).empty());
}

template <class EdgeT> void expect_fft_reads_its_source_bbox() {
  ImageView<float> const im = random_image(26, 19, 5);
  ImageView<float> const k = random_image(6, 5, 6);
  for (BBox2i const& out : test::source_bbox_regions(im.cols(), im.rows()))
    test::expect_source_bbox_right(im, [&](auto const& c) { return fft_convolution_filter(c, k, 4, 1, EdgeT()); }, out);
}
TEST(FFTConvolution, SourceBBoxIsWhatItReadsConstant) { expect_fft_reads_its_source_bbox<ConstantEdgeExtension>(); }
TEST(FFTConvolution, SourceBBoxIsWhatItReadsZero) { expect_fft_reads_its_source_bbox<ZeroEdgeExtension>(); }
TEST(FFTConvolution, SourceBBoxIsWhatItReadsReflect) { expect_fft_reads_its_source_bbox<ReflectEdgeExtension>(); }
TEST(FFTConvolution, SourceBBoxIsWhatItReadsPeriodic) { expect_fft_reads_its_source_bbox<PeriodicEdgeExtension>(); }

} // namespace
