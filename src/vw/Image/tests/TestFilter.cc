// Tests of <vw/Image/Filter.h>: known answers (impulse responses, constants, ramps,
// quadratics), the edge modes at the borders, composition with crops, tiled versus whole
// rasterization, non-float inputs, and argument errors.
#include <vw/Image/Filter.h>
#include <vw/Image/Algorithms.h>
#include <vw/Image/ImageMath.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/Manipulation.h>
#include <vw/Image/PixelTypes.h>
#include <vw/Image/Rasterize.h>
#include <vw/Image/Transform.h>

#include <gtest/gtest.h>

#include "ViewTestSupport.h"

#include <array>
#include <deque>
#include <list>

#include <cmath>
#include <memory>
#include <mutex>
#include <random>
#include <vector>

namespace {
using namespace vw;

using test::random_image;

template <class A, class B> double max_abs_diff(A const& a, B const& b) {
  ImageView<float> x = a, y = b;
  EXPECT_EQ(x.cols(), y.cols());
  EXPECT_EQ(x.rows(), y.rows());
  double m = 0;
  for (int32 j = 0; j < x.rows(); ++j)
    for (int32 i = 0; i < x.cols(); ++i) m = std::max(m, double(std::abs(x(i, j) - y(i, j))));
  return m;
}

TEST(FilterKernels, GaussianAndDerivativeKernels) {
  EXPECT_EQ(gaussian_kernel_size(3.0), 25);
  EXPECT_EQ(gaussian_kernel_size(1.0), 9);
  EXPECT_EQ(gaussian_kernel_size(0.5), 5);
  EXPECT_EQ(gaussian_kernel_size(0.0), 1);
  std::vector<double> g = gaussian_kernel(1.5);
  ASSERT_EQ(g.size(), 13u);
  double sum = 0;
  for (double v : g) sum += v;
  EXPECT_NEAR(sum, 1.0, 1e-12);
  EXPECT_NEAR(g[6] / g[7], std::exp(1 / (2 * 1.5 * 1.5)), 1e-12);
  // Sobel kernels (cv::getDerivKernels).
  EXPECT_EQ(sobel_kernel(1, 3), (std::vector<double>{-1, 0, 1}));
  EXPECT_EQ(sobel_kernel(0, 3), (std::vector<double>{1, 2, 1}));
  EXPECT_EQ(sobel_kernel(2, 3), (std::vector<double>{1, -2, 1}));
  EXPECT_EQ(sobel_kernel(1, 5), (std::vector<double>{-1, -2, 0, 2, 1}));
  EXPECT_EQ(sobel_kernel(2, 5), (std::vector<double>{1, 0, -2, 0, 1}));
  EXPECT_EQ(sobel_kernel(0, 1), (std::vector<double>{1}));
  // Exact derivative kernels: central differences and their higher-order fits.
  auto near = [](std::vector<double> const& got, std::vector<double> const& want) {
    ASSERT_EQ(got.size(), want.size());
    for (std::size_t i = 0; i < got.size(); ++i) EXPECT_NEAR(got[i], want[i], 1e-12) << i;
  };
  near(derivative_kernel(1, 3), {-0.5, 0, 0.5});
  near(derivative_kernel(0, 3), {0, 1, 0});
  near(derivative_kernel(2, 3), {1, -2, 1});
  near(derivative_kernel(1, 5), {1.0 / 12, -2.0 / 3, 0, 2.0 / 3, -1.0 / 12});
  near(derivative_kernel(2, 5), {-1.0 / 12, 4.0 / 3, -2.5, 4.0 / 3, -1.0 / 12});
  near(derivative_kernel(3, 5), {-0.5, 1, 0, -1, 0.5});
  near(derivative_kernel(0, 1), {1});
  // Exact on every monomial of degree below the size: sum_k w[k] (k - o)^d = d! [d == order].
  for (int32 size : {3, 5, 7, 9})
    for (int32 order = 0; order < size; ++order) {
      std::vector<double> const w = derivative_kernel(order, size);
      for (int32 d = 0; d < size; ++d) {
        double sum = 0;
        for (int32 k = 0; k < size; ++k) sum += w[k] * std::pow(double(k - size / 2), d);
        double const want = d == order ? std::tgamma(order + 1.0) : 0.0;
        EXPECT_NEAR(sum, want, 1e-8 * (1 + std::abs(want))) << size << " " << order << " " << d;
      }
    }
  EXPECT_THROW(derivative_kernel(2, 2), ArgumentErr);
  EXPECT_THROW(sobel_kernel(-1, 3), ArgumentErr);
  EXPECT_EQ(derivative_kernel_size(1, 0), 3);
  EXPECT_EQ(derivative_kernel_size(2, 1), 3);
  EXPECT_EQ(derivative_kernel_size(3, 0), 5);
  EXPECT_EQ(derivative_kernel_size(4, 4), 5);
}

TEST(Filter, ImpulseResponseIsTheKernel) {
  ImageView<float> impulse(11, 9);
  impulse(5, 4) = 1;
  ImageView<float> k(3, 2);  // asymmetric, origin at the centre (1, 1)
  float const w[6] = {1, 2, 3, 4, 5, 6};
  for (int32 i = 0; i < 6; ++i) k(i % 3, i / 3) = w[i];
  ImageView<float> out = convolution_filter(impulse, k, ZeroEdgeExtension());
  for (int32 y = 0; y < 9; ++y)
    for (int32 x = 0; x < 11; ++x) {
      int32 const u = x - 5 + 1, v = y - 4 + 1;  // the kernel pixel seen at (x, y)
      float const expect = (u >= 0 && u < 3 && v >= 0 && v < 2) ? k(u, v) : 0.0f;
      EXPECT_EQ(out(x, y), expect) << x << "," << y;
    }
  // Explicit origin (0, 0): the kernel lands with its top-left on the impulse.
  ImageView<float> out0 = convolution_filter(impulse, k, 0, 0);
  EXPECT_EQ(out0(5, 4), 1.0f);
  EXPECT_EQ(out0(7, 5), 6.0f);
  EXPECT_EQ(out0(4, 4), 0.0f);
  // Separable: the outer product of the kernels, same convention.
  std::vector<float> kx{1, 2, 4, 8};
  math::Vector<double, 3> ky(1, 10, 100);
  ImageView<float> sep = separable_convolution_filter(impulse, kx, ky);  // origin (2, 1)
  for (int32 y = 0; y < 9; ++y)
    for (int32 x = 0; x < 11; ++x) {
      int32 const u = x - 5 + 2, v = y - 4 + 1;
      float const expect = (u >= 0 && u < 4 && v >= 0 && v < 3) ? kx[u] * float(ky[v]) : 0.0f;
      EXPECT_EQ(sep(x, y), expect) << x << "," << y;
    }
  // Kernels as images (a row and a column) give the same.
  ImageView<float> kxi(4, 1), kyi(1, 3);
  for (int32 i = 0; i < 4; ++i) kxi(i, 0) = kx[i];
  for (int32 i = 0; i < 3; ++i) kyi(0, i) = float(ky[i]);
  EXPECT_EQ(max_abs_diff(separable_convolution_filter(impulse, kxi, kyi), sep), 0.0);
  // Any STL container of numbers is a kernel (section 4.1.3).
  std::list<double> const kyl{1, 10, 100};
  std::deque<int> const kxd{1, 2, 4, 8};
  std::array<float, 3> const kya{1, 10, 100};
  EXPECT_EQ(max_abs_diff(separable_convolution_filter(impulse, kx, kyl), sep), 0.0);
  EXPECT_EQ(max_abs_diff(separable_convolution_filter(impulse, kxd, kya), sep), 0.0);
  EXPECT_EQ(max_abs_diff(separable_convolution_filter(impulse, std::vector<float>{1, 2, 4, 8}, std::list<double>{1, 10, 100}, 2, 1), sep), 0.0);
  // The derivative kernel of the spec's example, [1 0 -1], is a positive x derivative.
  ImageView<float> ramp(6, 3);
  for (int32 y = 0; y < 3; ++y)
    for (int32 x = 0; x < 6; ++x) ramp(x, y) = 2.0f * x;
  ImageView<float> d = separable_convolution_filter(ramp, std::vector<float>{1, 0, -1}, std::vector<float>{1});
  EXPECT_EQ(d(2, 1), 4.0f);
}

TEST(Filter, NormalizedFiltersKeepConstants) {
  ImageView<float> c(37, 23);
  for (float& v : c) v = 0.625f;
  ImageView<float> g = gaussian_filter(c, 2.5);
  ImageView<float> g2 = gaussian_filter(c, 1.0, 3.0, 5, 11, ReflectEdgeExtension());
  ImageView<float> g3 = gaussian_filter(c, 0.7, PeriodicEdgeExtension());
  ImageView<float> g4 = gaussian_filter(c, 3);  // the spec's call: an integer sigma
  ImageView<float> g5 = gaussian_filter(c, 3.0, ZeroEdgeExtension());
  EXPECT_NEAR(g4(18, 11), 0.625f, 1e-6);
  EXPECT_LT(g5(0, 0), 0.625f * 0.5f);  // zeros outside pull the corner down
  for (int32 y = 0; y < c.rows(); ++y)
    for (int32 x = 0; x < c.cols(); ++x) {
      EXPECT_NEAR(g(x, y), 0.625f, 1e-6);
      EXPECT_NEAR(g2(x, y), 0.625f, 1e-6);
      EXPECT_NEAR(g3(x, y), 0.625f, 1e-6);
    }
  // Derivatives and the Laplacian of a constant are zero.
  ImageView<float> dx = derivative_filter(c, 1, 0), lap = laplacian_filter(c);
  for (float v : dx) EXPECT_EQ(v, 0.0f);
  for (float v : lap) EXPECT_EQ(v, 0.0f);
}

TEST(Filter, SigmaZeroDoesNotFilterThatAxis) {
  ImageView<float> im = random_image(20, 15);
  EXPECT_EQ(max_abs_diff(gaussian_filter(im, 0.0), im), 0.0);
  // Only y filtered: every column is filtered alone, so a column of zeros stays zero.
  ImageView<float> im2 = copy(im);
  for (int32 y = 0; y < 15; ++y) im2(7, y) = 0;
  ImageView<float> gy = gaussian_filter(im2, 0.0, 2.0);
  for (int32 y = 0; y < 15; ++y) EXPECT_EQ(gy(7, y), 0.0f);
  EXPECT_GT(std::abs(gy(3, 3) - im2(3, 3)), 1e-4);
}

TEST(Filter, DerivativeIsTrueToScale) {
  // The ramp 0.01 x^2 (plus a y term): d/dx is 0.02 x, d2/dx2 is 0.02, exactly.
  ImageView<double> q(40, 20);
  for (int32 y = 0; y < 20; ++y)
    for (int32 x = 0; x < 40; ++x) q(x, y) = 0.01 * x * x - 0.3 * y;
  ImageView<double> dx = derivative_filter(q, 1, 0), dxx = derivative_filter(q, 2, 0);
  ImageView<double> dy = derivative_filter(q, 0, 1), dx5 = derivative_filter(q, 1, 0, 5, 5);
  for (int32 y = 2; y < 18; ++y)
    for (int32 x = 2; x < 38; ++x) {
      EXPECT_NEAR(dx(x, y), 0.02 * x, 1e-12) << x;
      EXPECT_NEAR(dxx(x, y), 0.02, 1e-12) << x;
      EXPECT_NEAR(dy(x, y), -0.3, 1e-12) << x;
      EXPECT_NEAR(dx5(x, y), 0.02 * x, 1e-12) << x;
    }
  // Exact on a cubic in both axes with 5-tap kernels: d2/dxdy of x^2 y^3 / 100 is 6 x y^2 / 100.
  ImageView<double> c(20, 20);
  for (int32 y = 0; y < 20; ++y)
    for (int32 x = 0; x < 20; ++x) c(x, y) = double(x) * x * y * y * y / 100;
  ImageView<double> dxy = derivative_filter(c, 1, 1, 5, 5);
  for (int32 y = 2; y < 18; ++y)
    for (int32 x = 2; x < 18; ++x) EXPECT_NEAR(dxy(x, y), 6.0 * x * y * y / 100, 1e-9);
  // float images too: the slope of 0.5 x - 0.25 y.
  ImageView<float> ramp(30, 20);
  for (int32 y = 0; y < 20; ++y)
    for (int32 x = 0; x < 30; ++x) ramp(x, y) = 0.5f * x - 0.25f * y;
  ImageView<float> fx = derivative_filter(ramp, 1, 0), fy = derivative_filter(ramp, 0, 1);
  EXPECT_FLOAT_EQ(fx(10, 10), 0.5f);
  EXPECT_FLOAT_EQ(fy(10, 10), -0.25f);
}

TEST(Filter, SobelOfRampIsScaledSlope) {
  ImageView<float> ramp(30, 20);
  for (int32 y = 0; y < 20; ++y)
    for (int32 x = 0; x < 30; ++x) ramp(x, y) = 0.5f * x - 0.25f * y;
  // Sobel scale: 2^(xsize-2) for the difference, 2^(ysize-1) for the smoothing.
  ImageView<float> dx3 = sobel_filter(ramp, 1, 0);
  ImageView<float> dy3 = sobel_filter(ramp, 0, 1);
  ImageView<float> dx5 = sobel_filter(ramp, 1, 0, 5, 5);
  ImageView<float> dxx = sobel_filter(ramp, 2, 0);
  for (int32 y = 3; y < 17; ++y)
    for (int32 x = 3; x < 27; ++x) {
      EXPECT_FLOAT_EQ(dx3(x, y), 0.5f * 2 * 4);
      EXPECT_FLOAT_EQ(dy3(x, y), -0.25f * 2 * 4);
      EXPECT_FLOAT_EQ(dx5(x, y), 0.5f * 8 * 16);
      EXPECT_NEAR(dxx(x, y), 0.0f, 1e-5);
    }
}

TEST(Filter, LaplacianOfParaboloidIsFour) {
  ImageView<double> q(16, 12);
  for (int32 y = 0; y < 12; ++y)
    for (int32 x = 0; x < 16; ++x) q(x, y) = double(x * x + y * y);
  ImageView<double> lap = laplacian_filter(q);  // double in, double out
  for (int32 y = 1; y < 11; ++y)
    for (int32 x = 1; x < 15; ++x) EXPECT_EQ(lap(x, y), 4.0);
  // The second derivatives sum to the Laplacian; Sobel's are 4 times that (3x3 smoothing).
  ImageView<double> dxx = derivative_filter(q, 2, 0), dyy = derivative_filter(q, 0, 2);
  EXPECT_NEAR(dxx(5, 5) + dyy(5, 5), 4.0, 1e-12);
  ImageView<double> sxx = sobel_filter(q, 2, 0), syy = sobel_filter(q, 0, 2);
  EXPECT_EQ(sxx(5, 5) + syy(5, 5), 16.0);
}

// A direct reference: sum over the kernel of the extended image, with the extension written
// from its table (constant / zero / reflect / periodic).
template <class EdgeT>
float reference_convolution(ImageView<float> const& im, ImageView<float> const& k, int32 x, int32 y, int32 ox,
                            int32 oy) {
  double s = 0;
  for (int32 v = 0; v < k.rows(); ++v)
    for (int32 u = 0; u < k.cols(); ++u) {
      int32 const sx = EdgeT::map(x + ox - u, im.cols()), sy = EdgeT::map(y + oy - v, im.rows());
      if (sx < 0 || sy < 0) continue;
      s += double(k(u, v)) * im(sx, sy);
    }
  return float(s);
}

template <class EdgeT> void check_edges(EdgeT edge) {
  ImageView<float> im = random_image(13, 9, 3);
  ImageView<float> k = random_image(5, 4, 4);
  ImageView<float> out = convolution_filter(im, k, edge);
  ImageView<float> out2 = convolution_filter(im, k, 4, 0, edge);
  // Separable with a rank-one kernel built from the two vectors.
  std::vector<float> kx{0.5f, -1.0f, 2.0f, 0.25f, 1.5f}, ky{1.0f, 0.3f, -0.7f};
  ImageView<float> kk(5, 3);
  for (int32 v = 0; v < 3; ++v)
    for (int32 u = 0; u < 5; ++u) kk(u, v) = kx[u] * ky[v];
  ImageView<float> sep = separable_convolution_filter(im, kx, ky, 1, 2, edge);
  for (int32 y = 0; y < im.rows(); ++y)
    for (int32 x = 0; x < im.cols(); ++x) {
      EXPECT_NEAR(out(x, y), reference_convolution<EdgeT>(im, k, x, y, 2, 2), 1e-5) << x << "," << y;
      EXPECT_NEAR(out2(x, y), reference_convolution<EdgeT>(im, k, x, y, 4, 0), 1e-5) << x << "," << y;
      EXPECT_NEAR(sep(x, y), reference_convolution<EdgeT>(im, kk, x, y, 1, 2), 1e-5) << x << "," << y;
      // operator() of the view computes the same pixel on its own.
      EXPECT_NEAR(convolution_filter(im, k, edge)(x, y), out(x, y), 1e-5);
      EXPECT_NEAR(separable_convolution_filter(im, kx, ky, 1, 2, edge)(x, y), sep(x, y), 1e-5);
    }
}

TEST(Filter, EdgeModesAtTheBorders) {
  check_edges(ConstantEdgeExtension());
  check_edges(ZeroEdgeExtension());
  check_edges(ReflectEdgeExtension());
  check_edges(SymmetricEdgeExtension());
  check_edges(PeriodicEdgeExtension());
  // A known border value: constant extension repeats the edge pixel.
  ImageView<float> step(4, 1);
  step(0, 0) = 1;
  std::vector<float> box{1, 1, 1};
  ImageView<float> c = separable_convolution_filter(step, box, std::vector<float>{1});
  ImageView<float> z = separable_convolution_filter(step, box, std::vector<float>{1}, ZeroEdgeExtension());
  ImageView<float> r = separable_convolution_filter(step, box, std::vector<float>{1}, ReflectEdgeExtension());
  ImageView<float> p = separable_convolution_filter(step, box, std::vector<float>{1}, PeriodicEdgeExtension());
  EXPECT_EQ(c(0, 0), 2.0f);  // 1 1 | 1 0
  EXPECT_EQ(z(0, 0), 1.0f);  // 0 | 1 0
  EXPECT_EQ(r(0, 0), 1.0f);  // 0 | 1 0 (mirrored about the edge pixel)
  EXPECT_EQ(p(3, 0), 1.0f);  // 0 0 | 1 (wraps)
  EXPECT_EQ(c(3, 0), 0.0f);
}

TEST(Filter, CropOfFilterComputesTheSamePixels) {
  ImageView<float> im = random_image(61, 47, 5);
  auto g = gaussian_filter(im, 2.0, ReflectEdgeExtension());
  ImageView<float> whole = g;
  ImageView<float> k = random_image(5, 5, 6);
  auto c2 = convolution_filter(im, k, PeriodicEdgeExtension());
  ImageView<float> whole2 = c2;
  for (BBox2i const& b : {BBox2i(0, 0, 10, 7), BBox2i(20, 13, 17, 21), BBox2i(50, 40, 11, 7), BBox2i(3, 30, 1, 1)}) {
    ImageView<float> part = crop(g, b);
    ImageView<float> part2 = crop(c2, b);
    EXPECT_EQ(max_abs_diff(part, crop(whole, b)), 0.0);
    EXPECT_EQ(max_abs_diff(part2, crop(whole2, b)), 0.0);
  }
  // A crop reaching outside the image reads the filter of the extended image there.
  ImageView<float> outside = crop(g, BBox2i(-5, -4, 12, 9));
  EXPECT_NEAR(outside(5, 4), whole(0, 0), 0.0);
  EXPECT_NEAR(outside(0, 0), g(-5, -4), 1e-6);
}

TEST(Filter, TiledEqualsWhole) {
  ImageView<PixelRGB<float>> im(83, 71);
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (auto& p : im) p = PixelRGB<float>(u(rng), u(rng), u(rng));
  auto g = gaussian_filter(im, 1.7, ConstantEdgeExtension());
  auto d = derivative_filter(im, 1, 1, 5, 3, SymmetricEdgeExtension());
  auto l = laplacian_filter(im, ZeroEdgeExtension());
  ImageView<PixelRGB<float>> g1(83, 71), gt(83, 71), d1(83, 71), dt(83, 71), l1(83, 71), lt(83, 71);
  rasterize(g, g1, {1, Vector2i(0, 0)});
  // Over memory the spatial filters ask for bands (no tile redoes another's work); over a
  // transform they take its squares.
  static_assert(tile_hint_v<decltype(g)> == TileHint::bands);
  static_assert(tile_hint_v<decltype(gaussian_filter(transform(im, TranslateTransform(1, 2)), 1.0))> == TileHint::squares);
  rasterize(g, gt, {3, Vector2i(7, 3)});  // blocks
  rasterize(d, d1, {1, Vector2i(0, 0)});
  rasterize(d, dt, {3, Vector2i(5, 11)});
  rasterize(l, l1, {1, Vector2i(0, 0)});
  rasterize(l, lt, {3, Vector2i(0, 1)});
  // A dense 2-D kernel runs two rows at a time: odd tiles end with a single row.
  auto k = convolution_filter(im, random_image(5, 4, 12), ReflectEdgeExtension());
  ImageView<PixelRGB<float>> k1(83, 71), kt(83, 71);
  rasterize(k, k1, {1, Vector2i(0, 0)});
  rasterize(k, kt, {3, Vector2i(9, 3)});
  for (int32 y = 0; y < 71; ++y)
    for (int32 x = 0; x < 83; ++x)
      for (int c = 0; c < 3; ++c) {
        EXPECT_EQ(k1(x, y)[c], kt(x, y)[c]);
        EXPECT_EQ(g1(x, y)[c], gt(x, y)[c]);
        EXPECT_EQ(d1(x, y)[c], dt(x, y)[c]);
        EXPECT_EQ(l1(x, y)[c], lt(x, y)[c]);
      }
  // Channels are filtered independently: channel 1 equals the filter of channel 1.
  ImageView<float> ch1 = select_channel(im, 1);
  ImageView<float> gch = gaussian_filter(ch1, 1.7);
  for (int32 y = 0; y < 71; ++y)
    for (int32 x = 0; x < 83; ++x) EXPECT_NEAR(g1(x, y)[1], gch(x, y), 1e-6);
}

TEST(Filter, PlanesAreFilteredIndependently) {
  ImageView<float> im(21, 17, 2);
  ImageView<float> p0 = random_image(21, 17, 21), p1 = random_image(21, 17, 22);
  for (int32 y = 0; y < 17; ++y)
    for (int32 x = 0; x < 21; ++x) im(x, y, 0) = p0(x, y), im(x, y, 1) = p1(x, y);
  ImageView<float> k = random_image(3, 3, 23);
  ImageView<float> g = gaussian_filter(im, 1.3), c = convolution_filter(im, k);
  ImageView<float> g0 = gaussian_filter(p0, 1.3), g1 = gaussian_filter(p1, 1.3);
  ImageView<float> c0 = convolution_filter(p0, k), c1 = convolution_filter(p1, k);
  for (int32 y = 0; y < 17; ++y)
    for (int32 x = 0; x < 21; ++x) {
      EXPECT_EQ(g(x, y, 0), g0(x, y));
      EXPECT_EQ(g(x, y, 1), g1(x, y));
      EXPECT_EQ(c(x, y, 0), c0(x, y));
      EXPECT_EQ(c(x, y, 1), c1(x, y));
    }
}

TEST(Filter, FilterOfACropAndOfALazyView) {
  ImageView<float> big = random_image(50, 40, 11);
  BBox2i const b(7, 5, 30, 25);
  ImageView<float> window = crop(big, b);  // a copy: edges are the window's own
  ImageView<float> a = gaussian_filter(crop(big, b), 1.2);  // filter of a strided crop
  ImageView<float> e = gaussian_filter(window, 1.2);
  EXPECT_EQ(max_abs_diff(a, e), 0.0);
  // Of a lazy view (copied into a buffer first) and of a transposed (strided) one.
  ImageView<float> lazy = gaussian_filter(window * 2.0f, 1.2);
  EXPECT_NEAR(max_abs_diff(lazy, e * 2.0f), 0.0, 1e-6);
  ImageView<float> t = gaussian_filter(transpose(window), 1.2, 0.5);
  ImageView<float> t2 = transpose(gaussian_filter(window, 0.5, 1.2));
  EXPECT_NEAR(max_abs_diff(t, t2), 0.0, 1e-6);
  // A filter of a filter.
  ImageView<float> gg = gaussian_filter(gaussian_filter(window, 1.0), 1.0);
  ImageView<float> g1 = gaussian_filter(window, 1.0);
  ImageView<float> gg2 = gaussian_filter(g1, 1.0);
  EXPECT_EQ(max_abs_diff(gg, gg2), 0.0);
}

// A child that records the regions asked of it (as a DiskImageView would read them).
struct RecordingView : ImageViewBase<RecordingView> {
  using pixel_type = float;
  using result_type = float;
  using prerasterize_type = ImageView<float>;
  ImageView<float> im;
  std::shared_ptr<std::vector<BBox2i>> asked = std::make_shared<std::vector<BBox2i>>();
  int32 cols() const { return im.cols(); }
  int32 rows() const { return im.rows(); }
  int32 planes() const { return im.planes(); }
  float operator()(int32 x, int32 y, int32 p = 0) const { return im(x, y, p); }
  ImageView<float> prerasterize(BBox2i const& b) const {
    static std::mutex m;
    std::lock_guard<std::mutex> lock(m);
    asked->push_back(b);
    return im;
  }
};

TEST(Filter, TilesReadOnlyTheirPaddedRegion) {
  RecordingView v;
  v.im = random_image(40, 64, 13);
  auto g = gaussian_filter(v, 1.0);  // 9 taps: 4 rows and columns of padding
  ImageView<float> out(40, 64);
  rasterize(g, out, {3, Vector2i(0, 8)});
  ASSERT_EQ(v.asked->size(), 8u);
  for (BBox2i const& b : *v.asked) {
    EXPECT_LE(b.height(), 8 + 2 * 4);
    EXPECT_EQ(b.width(), 40);  // clamped to the image: constant extension reads no further
  }
  EXPECT_EQ(max_abs_diff(out, gaussian_filter(v.im, 1.0)), 0.0);
  v.asked->clear();
  ImageView<float> part = crop(g, BBox2i(10, 20, 5, 6));
  ASSERT_EQ(v.asked->size(), 1u);
  EXPECT_EQ(v.asked->front(), BBox2i(6, 16, 13, 14));
}

TEST(Filter, IntegerImagesGiveFloatPixels) {
  ImageView<uint8> im(8, 6);
  for (int32 y = 0; y < 6; ++y)
    for (int32 x = 0; x < 8; ++x) im(x, y) = uint8(x * 30);
  auto d = derivative_filter(im, 1, 0);
  static_assert(std::is_same_v<decltype(d)::pixel_type, float>);
  ImageView<float> out = d;
  EXPECT_EQ(out(3, 2), 30.0f);   // the slope: 30 per pixel
  EXPECT_EQ(out(7, 2), 15.0f);   // constant extension on the right
  ImageView<float> neg = derivative_filter(ImageView<uint8>(copy(flip_horizontal(im))), 1, 0);
  EXPECT_EQ(neg(3, 2), -30.0f);  // signed, not saturated
  ImageView<float> sob = sobel_filter(im, 1, 0);
  EXPECT_EQ(sob(3, 2), 240.0f);  // 60 per 2 pixels, times 4
  static_assert(std::is_same_v<decltype(gaussian_filter(ImageView<PixelRGB<uint16>>(), 1.0))::pixel_type,
                               PixelRGB<float>>);
}

TEST(Filter, ArgumentErrors) {
  ImageView<float> im(10, 10);
  EXPECT_THROW(gaussian_filter(im, -1.0), ArgumentErr);
  EXPECT_THROW(gaussian_filter(im, std::nan("")), ArgumentErr);
  EXPECT_THROW(gaussian_filter(im, 1.0, 1.0, 4, 5), ArgumentErr);   // even size
  EXPECT_THROW(gaussian_filter(im, 1.0, 1.0, 5, -3), ArgumentErr);
  EXPECT_THROW(derivative_filter(im, 1, 0, 1, 3), ArgumentErr);     // size must exceed order
  EXPECT_THROW(derivative_filter(im, 2, 0, 2, 3), ArgumentErr);
  EXPECT_THROW(derivative_filter(im, 3, 0, 3, 3), ArgumentErr);
  EXPECT_THROW(derivative_filter(im, 0, 1, 3, 4), ArgumentErr);     // even
  EXPECT_THROW(derivative_filter(im, -1, 0), ArgumentErr);
  EXPECT_NO_THROW(derivative_filter(im, 3, 0, 5, 1));
  EXPECT_THROW(sobel_filter(im, 1, 0, 1, 3), ArgumentErr);
  EXPECT_THROW(sobel_filter(im, 0, 1, 3, 4), ArgumentErr);
  EXPECT_THROW(sobel_filter(im, 0, -1), ArgumentErr);
  EXPECT_THROW(convolution_filter(im, ImageView<float>()), ArgumentErr);
  EXPECT_THROW(convolution_filter(im, ImageView<float>(3, 3), 3, 0), ArgumentErr);
  EXPECT_THROW(convolution_filter(im, ImageView<float>(3, 3, 2)), ArgumentErr);
  EXPECT_THROW(separable_convolution_filter(im, std::vector<float>{}, std::vector<float>{1}), ArgumentErr);
  EXPECT_THROW(separable_convolution_filter(im, std::vector<float>{1}, std::vector<float>{1, 2}, 0, 2), ArgumentErr);
  // Empty images filter to empty images; reading one outside its bounds needs zero extension.
  ImageView<float> empty(0, 5);
  ImageView<float> e = gaussian_filter(empty, 2.0);
  EXPECT_EQ(e.cols(), 0);
  EXPECT_THROW(gaussian_filter(empty, 2.0).prerasterize(BBox2i(0, 0, 2, 2)), ArgumentErr);
  auto z = gaussian_filter(empty, 2.0, ZeroEdgeExtension()).prerasterize(BBox2i(0, 0, 2, 2));
  EXPECT_EQ(z(1, 1), 0.0f);
}

TEST(Filter, DerivativeAndSobelOverloadsHaveOneShape) {
  ImageView<float> const im = random_image(14, 11, 21);
  // The same two forms, the default size (derivative_kernel_size) for both axes.
  EXPECT_EQ(max_abs_diff(derivative_filter(im, 1, 0), derivative_filter(im, 1, 0, 3, 3)), 0.0);
  EXPECT_EQ(max_abs_diff(derivative_filter(im, 3, 1, ReflectEdgeExtension()),
                         derivative_filter(im, 3, 1, 5, 5, ReflectEdgeExtension())), 0.0);
  EXPECT_EQ(max_abs_diff(sobel_filter(im, 0, 1), sobel_filter(im, 0, 1, 3, 3)), 0.0);
  EXPECT_EQ(max_abs_diff(sobel_filter(im, 3, 1, ZeroEdgeExtension()), sobel_filter(im, 3, 1, 5, 5, ZeroEdgeExtension())),
            0.0);
  // The same checks: a negative order names the function, whichever form is called.
  auto message = [](auto call) -> std::string {
    try {
      call();
    } catch (ArgumentErr const& e) {
      return e.what();
    }
    return "no exception";
  };
  for (std::string const name : {"derivative_filter", "sobel_filter"}) {
    bool const d = name == "derivative_filter";
    std::string const want = name + ": negative derivative order (-1, 0)";
    EXPECT_NE(message([&] { d ? (void)derivative_filter(im, -1, 0) : (void)sobel_filter(im, -1, 0); }).find(want),
              std::string::npos);
    EXPECT_NE(message([&] { d ? (void)derivative_filter(im, -1, 0, 3, 3) : (void)sobel_filter(im, -1, 0, 3, 3); }).find(want),
              std::string::npos);
    EXPECT_NE(message([&] {
                d ? (void)derivative_filter(im, -1, 0, 3, 3, ZeroEdgeExtension())
                  : (void)sobel_filter(im, -1, 0, 3, 3, ZeroEdgeExtension());
              }).find(want),
              std::string::npos);
  }
}

// ---- What a filter reads (source_bbox) -------------------------------------------------------

TEST(Filter, SourceBBoxKnownAnswers) {
  ImageView<float> const im = random_image(20, 15);
  // sigma 1: 9 taps, 4 each side; constant extension clamps to the image.
  auto const g = gaussian_filter(im, 1.0);
  EXPECT_EQ(g.source_bbox(BBox2i(5, 5, 3, 2)), BBox2i(1, 1, 11, 10));
  EXPECT_EQ(g.source_bbox(BBox2i(0, 0, 3, 2)), BBox2i(0, 0, 7, 6));
  EXPECT_EQ(g.source_bbox(BBox2i(-10, -10, 3, 3)), BBox2i(0, 0, 1, 1));  // the corner pixel, repeated
  EXPECT_TRUE(g.source_bbox(BBox2i()).empty());
  // Zero extension past the edge reads nothing; periodic wraps to the far side.
  EXPECT_TRUE(gaussian_filter(im, 1.0, ZeroEdgeExtension()).source_bbox(BBox2i(-10, -10, 3, 3)).empty());
  EXPECT_EQ(gaussian_filter(im, 1.0, PeriodicEdgeExtension()).source_bbox(BBox2i(0, 7, 1, 1)), BBox2i(0, 3, 20, 9));
  // A separable kernel with its origin off centre reaches further on one side.
  std::vector<float> const k{1, 2, 3, 4};  // convolution origin 1: correlation origin 2
  auto const s = separable_convolution_filter(im, k, std::vector<float>{1.0f}, 1, 0);
  EXPECT_EQ(s.source_bbox(BBox2i(8, 4, 2, 2)), BBox2i(6, 4, 5, 2));
  EXPECT_EQ(laplacian_filter(im).source_bbox(BBox2i(19, 14, 1, 1)), BBox2i(18, 13, 2, 2));
  // convolution_filter reports the reach of the path it takes: origin (0, 0) convolves
  // in(x - u, y - v), so 4 columns and 2 rows before the region.
  ImageView<float> const k5 = random_image(5, 3, 4);
  EXPECT_EQ(convolution_filter(im, k5, 0, 0).source_bbox(BBox2i(6, 6, 2, 2)), BBox2i(2, 4, 6, 4));
}

template <class EdgeT> void expect_filters_read_their_source_bbox() {
  ImageView<float> const im = random_image(23, 17, 9);
  ImageView<float> const k = random_image(4, 3, 10);  // dense: every tap is read
  std::vector<float> const kx{0.5f, -1.0f, 2.0f, 0.25f, 1.5f}, ky{1.0f, 0.3f};
  for (BBox2i const& out : test::source_bbox_regions(im.cols(), im.rows())) {
    test::expect_source_bbox_right(im, [](auto const& c) { return gaussian_filter(c, 1.2, 0.6, EdgeT()); }, out);
    test::expect_source_bbox_right(
        im, [&](auto const& c) { return separable_convolution_filter(c, kx, ky, 3, 1, EdgeT()); }, out);
    test::expect_source_bbox_right(im, [](auto const& c) { return laplacian_filter(c, EdgeT()); }, out);
    test::expect_source_bbox_right(im, [&](auto const& c) { return convolution_filter(c, k, 1, 2, EdgeT()); }, out);
    test::expect_source_bbox_right(im, [](auto const& c) { return derivative_filter(c, 1, 2, 5, 3, EdgeT()); }, out);
  }
}

TEST(Filter, SourceBBoxIsWhatTheFiltersReadConstant) { expect_filters_read_their_source_bbox<ConstantEdgeExtension>(); }
TEST(Filter, SourceBBoxIsWhatTheFiltersReadZero) { expect_filters_read_their_source_bbox<ZeroEdgeExtension>(); }
TEST(Filter, SourceBBoxIsWhatTheFiltersReadReflect) { expect_filters_read_their_source_bbox<ReflectEdgeExtension>(); }
TEST(Filter, SourceBBoxIsWhatTheFiltersReadSymmetric) { expect_filters_read_their_source_bbox<SymmetricEdgeExtension>(); }
TEST(Filter, SourceBBoxIsWhatTheFiltersReadPeriodic) { expect_filters_read_their_source_bbox<PeriodicEdgeExtension>(); }

} // namespace

// The filters write a memory destination of their pixel type directly (no tile buffer copied
// out); any other destination goes through prerasterize. Same pixels either way, for every
// tiling, and nothing outside the destination window is touched.
TEST(Filter, WritesMemoryDestinationsDirectly) {
  static_assert(PrefersDirectRasterize<SeparableFilterView<ImageView<float>, ConstantEdgeExtension>>::value);
  static_assert(PrefersDirectRasterize<FilterView2D<ImageView<float>, ConstantEdgeExtension>>::value);
  static_assert(PrefersDirectRasterize<ConvolutionView<ImageView<float>, ConstantEdgeExtension>>::value);
  ImageView<float> im(37, 29, 2);
  {
    ImageView<float> const p0 = random_image(37, 29, 31), p1 = random_image(37, 29, 32);
    for (int32 y = 0; y < 29; ++y)
      for (int32 x = 0; x < 37; ++x) im(x, y, 0) = p0(x, y), im(x, y, 1) = p1(x, y);
  }
  ImageView<float> const k = random_image(5, 5, 33);
  auto const g = gaussian_filter(im, 1.4, ReflectEdgeExtension());
  auto const c = convolution_filter(im, k, ZeroEdgeExtension());
  auto expect_all_ways = [&](auto const& view) {
    auto const pre = view.prerasterize(BBox2i(0, 0, 37, 29));  // the tile-buffer path
    for (Vector2i const tile : {Vector2i(0, 0), Vector2i(0, 1), Vector2i(0, 3), Vector2i(7, 5), Vector2i(16, 16)})
      for (int threads : {1, 2}) {
        // Into a window of a larger image, its frame marked.
        ImageView<float> big(45, 35, 2);
        std::fill(big.begin(), big.end(), -7.0f);
        rasterize(view, crop(big, 3, 4, 37, 29), {threads, tile});
        // Into a transposed window (column stride != 1) and into doubles: through prerasterize.
        ImageView<float> t(29, 37, 2);
        rasterize(view, transpose(t), {threads, tile});
        ImageView<double> d(37, 29, 2);
        rasterize(view, d, {threads, tile});
        for (int32 p = 0; p < 2; ++p)
          for (int32 y = 0; y < 35; ++y)
            for (int32 x = 0; x < 45; ++x) {
              bool const inside = x >= 3 && x < 40 && y >= 4 && y < 33;
              if (!inside) {
                ASSERT_EQ(big(x, y, p), -7.0f) << x << "," << y;
              } else {
                ASSERT_EQ(big(x, y, p), pre(x - 3, y - 4, p)) << x << "," << y;
              }
            }
        for (int32 p = 0; p < 2; ++p)
          for (int32 y = 0; y < 29; ++y)
            for (int32 x = 0; x < 37; ++x) {
              ASSERT_EQ(t(y, x, p), pre(x, y, p));
              ASSERT_EQ(d(x, y, p), double(pre(x, y, p)));
            }
      }
  };
  expect_all_ways(g);
  expect_all_ways(c);
  expect_all_ways(laplacian_filter(im, SymmetricEdgeExtension()));
  // A sink's tiles are written directly too.
  ImageView<float> const whole = g;
  rasterize_to_sink(g, [&](ImageView<float> const& tile, BBox2i const& where) {
    for (int32 p = 0; p < 2; ++p)
      for (int32 y = 0; y < where.height(); ++y)
        for (int32 x = 0; x < where.width(); ++x)
          ASSERT_EQ(tile(x, y, p), whole(where.min().x() + x, where.min().y() + y, p));
  }, {1, Vector2i(11, 6)});
}
