// Tests of <vw/Image/Transform.h>: known answers (integer and fractional translations,
// bounding boxes), identities between transforms (a homography that is a translation, a
// radial identity, a transform of a transform), composition with crop anywhere in the
// output plane, tiled versus whole rasterization, lazy versus memory inputs, errors, and
// anti-aliased downsampling.
#include <vw/Image/Transform.h>
#include <vw/Image/Filter.h>
#include <vw/Image/ImageMath.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/ImageViewRef.h>
#include <vw/Image/Manipulation.h>
#include <vw/Image/PixelTypes.h>
#include <vw/Image/Rasterize.h>

#include <gtest/gtest.h>

#include "ViewTestSupport.h"

#include <cmath>
#include <random>

namespace {
using namespace vw;

ImageView<float> noise(int32 cols, int32 rows, unsigned seed = 1) {
  ImageView<float> im(cols, rows);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 100.0f);
  for (int32 y = 0; y < rows; ++y)
    for (int32 x = 0; x < cols; ++x) im(x, y) = u(rng);
  return im;
}

template <class A, class B> double max_abs_diff(A const& a, B const& b) {
  EXPECT_EQ(a.cols(), b.cols());
  EXPECT_EQ(a.rows(), b.rows());
  double m = 0;
  for (int32 p = 0; p < a.planes(); ++p)
    for (int32 y = 0; y < a.rows(); ++y)
      for (int32 x = 0; x < a.cols(); ++x) m = std::max(m, std::abs(double(a(x, y, p)) - double(b(x, y, p))));
  return m;
}

Matrix3x3 homography() {
  return Matrix3x3(0.9, 0.15, 3.5, -0.1, 1.05, -2.25, 0.0007, -0.0004, 1.0);
}

TEST(Transform, IntegerTranslateIsAShiftedCopyWithZeroEdges) {
  ImageView<float> im = noise(23, 17);
  ImageView<float> out = translate(im, 5, -3);
  ASSERT_EQ(out.cols(), 23);
  ASSERT_EQ(out.rows(), 17);
  for (int32 y = 0; y < 17; ++y)
    for (int32 x = 0; x < 23; ++x) {
      int32 const sx = x - 5, sy = y + 3;
      float const want = (sx >= 0 && sx < 23 && sy >= 0 && sy < 17) ? im(sx, sy) : 0.0f;
      ASSERT_EQ(out(x, y), want) << x << "," << y;
    }
  // Every mode reproduces integer shifts exactly.
  ImageView<float> cub = translate(im, 5, -3, ZeroEdgeExtension(), BicubicInterpolation());
  ImageView<float> nn = translate(im, 5, -3, ZeroEdgeExtension(), NearestPixelInterpolation());
  for (int32 y = 0; y < 14; ++y)
    for (int32 x = 5; x < 23; ++x) {
      ASSERT_NEAR(cub(x, y), im(x - 5, y + 3), 1e-4);
      ASSERT_EQ(nn(x, y), im(x - 5, y + 3));
    }
  // The spec's example: cropping wider shows the shifted pixels, a black band on the left.
  ImageView<float> wide = crop(translate(im, 4, 0), 0, 0, 27, 17);
  EXPECT_EQ(wide(26, 5), im(22, 5));
  EXPECT_EQ(wide(3, 5), 0.0f);
  // transform() with the functor is translate().
  ImageView<float> same = transform(im, TranslateTransform(5, -3));
  EXPECT_EQ(max_abs_diff(same, out), 0.0);
}

TEST(Transform, FractionalTranslateBilinearKnownValues) {
  ImageView<float> im(4, 3);
  for (int32 y = 0; y < 3; ++y)
    for (int32 x = 0; x < 4; ++x) im(x, y) = float(10 * y + x * x);
  // out(x, y) = im(x - 0.25, y - 0.5)
  ImageView<float> out = translate(im, 0.25, 0.5);
  // (1, 1) reads (0.75, 0.5): rows 0 and 1, columns 0 and 1.
  double const top = 0.25 * 0 + 0.75 * 1, bot = 0.25 * 10 + 0.75 * 11;
  EXPECT_NEAR(out(1, 1), 0.5 * top + 0.5 * bot, 1e-5);
  // (3, 2) reads (2.75, 1.5)
  double const t2 = 0.25 * 14 + 0.75 * 19, b2 = 0.25 * 24 + 0.75 * 29;
  EXPECT_NEAR(out(3, 2), 0.5 * t2 + 0.5 * b2, 1e-5);
  // (0, 0) reads (-0.25, -0.5): three of its four taps are zero (zero extension).
  EXPECT_NEAR(out(0, 0), 0.75 * 0.5 * im(0, 0), 1e-5);
  // Constant extension smears the edge instead.
  ImageView<float> smear = translate(im, 0.25, 0.5, ConstantEdgeExtension());
  EXPECT_NEAR(smear(0, 0), im(0, 0), 1e-5);
  // Per-pixel reads of the view equal the rasterized pixels.
  auto lazy = translate(im, 0.25, 0.5);
  for (int32 y = 0; y < 3; ++y)
    for (int32 x = 0; x < 4; ++x) EXPECT_EQ(lazy(x, y), out(x, y));
}

TEST(Transform, CropOfTransformEqualsCropOfWholeAnywhere) {
  ImageView<float> im = noise(40, 30);
  for (auto const& mode : {0, 1, 2}) {
    auto check = [&](auto interp) {
      auto t = transform(im, HomographyTransform(homography()), ConstantEdgeExtension(), interp);
      ImageView<float> whole = crop(t, -10, -12, 65, 55);  // beyond every side
      for (BBox2i const& b : {BBox2i(0, 0, 40, 30), BBox2i(-10, -12, 7, 9), BBox2i(13, 4, 20, 1),
                              BBox2i(30, 25, 25, 18), BBox2i(-3, 20, 50, 5)}) {
        ImageView<float> part = crop(t, b);
        ImageView<float> ref = crop(whole, b.min().x() + 10, b.min().y() + 12, b.width(), b.height());
        EXPECT_EQ(max_abs_diff(part, ref), 0.0) << b << " mode " << mode;
      }
    };
    if (mode == 0) check(NearestPixelInterpolation());
    if (mode == 1) check(BilinearInterpolation());
    if (mode == 2) check(BicubicInterpolation());
  }
}

TEST(Transform, TiledEqualsWholeAndLazyInputEqualsMemoryInput) {
  ImageView<float> im = noise(97, 61, 3);
  HomographyTransform const H(homography());
  auto t = transform(im, H, ReflectEdgeExtension(), BicubicInterpolation());
  ImageView<float> whole(97, 61);
  rasterize(t.prerasterize(BBox2i(0, 0, 97, 61)), whole, BBox2i(0, 0, 97, 61));
  ImageView<float> tiled(97, 61);
  RasterizeOptions opt;
  opt.num_threads = 3;
  opt.tile_size = Vector2i(0, 3);
  rasterize(t, tiled, opt);
  EXPECT_EQ(max_abs_diff(tiled, whole), 0.0);
  // A lazy input (im * 1 + 0) prerasterized per tile gives the same pixels.
  auto lazy_in = im * 1.0f + 0.0f;
  auto t2 = transform(lazy_in, H, ReflectEdgeExtension(), BicubicInterpolation());
  ImageView<float> tiled2(97, 61);
  rasterize(t2, tiled2, opt);
  EXPECT_EQ(max_abs_diff(tiled2, whole), 0.0);
  // Strong rotation of a lazy input, in the hint's squares and in bands: results unchanged.
  auto r1 = rotate(im, 0.7, ConstantEdgeExtension(), BilinearInterpolation());
  auto r2 = rotate(lazy_in, 0.7, ConstantEdgeExtension(), BilinearInterpolation());
  ImageView<float> a = r1, b(97, 61);
  for (Vector2i const tile : {Vector2i(0, 0), Vector2i(97, 5), Vector2i(16, 16)}) {
    opt.tile_size = tile;
    rasterize(r2, b, opt);
    EXPECT_EQ(max_abs_diff(a, b), 0.0) << tile;
  }
}

TEST(Transform, AsksForSquareTilesAndCutsLargerRequestsIntoThem) {
  static_assert(tile_hint_v<decltype(transform(ImageView<float>(), HomographyTransform(homography())))> ==
                TileHint::squares);
  static_assert(tile_hint_v<decltype(crop(rotate(ImageView<float>() * 2.0f, 0.3, ZeroEdgeExtension(), BilinearInterpolation()), 0, 0, 5, 5))> == TileHint::squares);
  // Behind a ref (which hides the hint: bands) a strongly rotated lazy input is asked for
  // full-width bands; the transform cuts them into its squares. Same pixels as from memory.
  ImageView<float> im = noise(700, 520, 21);
  auto lazy_in = im * 1.0f + 0.0f;
  ImageView<float> expected = rotate(im, 0.8, ConstantEdgeExtension(), BicubicInterpolation());
  ImageViewRef<float> ref = rotate(lazy_in, 0.8, ConstantEdgeExtension(), BicubicInterpolation());
  static_assert(tile_hint_v<ImageViewRef<float>> == TileHint::bands);
  for (Vector2i const tile : {Vector2i(0, 0), Vector2i(0, 40), Vector2i(700, 520), Vector2i(33, 300)}) {
    ImageView<float> got(700, 520);
    rasterize(ref, got, {2, tile, nullptr});
    EXPECT_EQ(max_abs_diff(got, expected), 0.0) << tile;
  }
}

TEST(Transform, WritesMemoryTilesDirectlyInStripsWithTheSamePixels) {
  using T = decltype(transform(ImageView<float>(), HomographyTransform(homography())));
  static_assert(PrefersDirectRasterize<T>::value, "the rasterizer hands a transform its destination's windows");
  // 300 columns: tiles wider than a strip (128) are computed strip by strip. Every path (the
  // rasterizer's direct tiles of any shape, a window of a larger image, a strided
  // destination that takes the buffered path, one pixel at a time) gives the same pixels.
  ImageView<float> im = noise(300, 140, 17);
  auto check = [](auto const& t) {
    ImageView<float> ref(300, 140);
    for (int32 y = 0; y < 140; ++y)
      for (int32 x = 0; x < 300; ++x) ref(x, y) = t(x, y);
    for (Vector2i const tile : {Vector2i(0, 0), Vector2i(300, 7), Vector2i(129, 50), Vector2i(300, 140)}) {
      ImageView<float> got(300, 140);
      rasterize(t, got, {2, tile, nullptr});
      EXPECT_EQ(max_abs_diff(got, ref), 0.0) << tile;
    }
    ImageView<float> big(320, 150);
    std::fill(big.begin(), big.end(), -1.0f);
    BBox2i const where(10, 5, 300, 140);
    t.rasterize(detail::memory_window(big, where), BBox2i(0, 0, 300, 140));
    EXPECT_EQ(max_abs_diff(crop(big, where), ref), 0.0);
    for (int32 y = 0; y < 150; ++y)
      for (int32 x = 0; x < 320; ++x)
        if (!where.contains(Vector2i(x, y))) {
          ASSERT_EQ(big(x, y), -1.0f) << "wrote outside the window at " << x << "," << y;
        }
    ImageView<float> wide(600, 140);
    StridedView<float> const every_other(nullptr, wide.data(), 300, 140, 1, 2, 600, 600 * 140);
    t.rasterize(every_other, BBox2i(0, 0, 300, 140));
    for (int32 y = 0; y < 140; ++y)
      for (int32 x = 0; x < 300; ++x) ASSERT_EQ(wide(2 * x, y), ref(x, y)) << x << "," << y;
  };
  check(transform(im, HomographyTransform(homography()), ReflectEdgeExtension(), BilinearInterpolation()));
  check(transform(im, HomographyTransform(homography()), ZeroEdgeExtension(), BicubicInterpolation()));
  check(rotate(im * 1.0f, 0.5, ConstantEdgeExtension(), NearestPixelInterpolation()));  // a lazy input
}

TEST(Transform, HorizonAndHugeSourceRegions) {
  ImageView<float> im = noise(40, 30, 13);
  // Reverse map w = 0.02 x + 1: zero at x = -50, where positions are infinite.
  Matrix3x3 const M(1, 0, 0, 0, 1, 0, 0.02, 0, 1);
  auto t = transform(im, HomographyTransform(inverse(M)), ConstantEdgeExtension(), BicubicInterpolation());
  ImageView<float> out = crop(t, -100, 0, 200, 30);
  for (int32 y = 0; y < 30; ++y) EXPECT_EQ(out(50, y), 0.0f);  // x = -50
  for (int32 y = 0; y < 30; y += 7)
    for (int32 x = 0; x < 200; x += 3) ASSERT_EQ(out(x, y), t(x - 100, y)) << x << "," << y;
  // A lazy input whose needed region (2400x2000 here) exceeds what a tile may hold (4M
  // pixels) is read per pixel: the
  // same values as from memory.
  auto big_lazy = crop(edge_extend(im, PeriodicEdgeExtension()), 0, 0, 2400, 2000);
  ImageView<float> big = big_lazy;
  ResampleTransform const shrink(1 / 400.0, 1 / 400.0);
  ImageView<float> a = transform(big_lazy, shrink, 7, 6, ConstantEdgeExtension(), BilinearInterpolation());
  ImageView<float> b = transform(big, shrink, 7, 6, ConstantEdgeExtension(), BilinearInterpolation());
  EXPECT_EQ(max_abs_diff(a, b), 0.0);
  EXPECT_EQ(a(1, 2), im(400 % 40, 800 % 30));
}

TEST(Transform, FilterOfACropOfATransformEqualsStepByStep) {
  ImageView<float> im = noise(80, 60, 19);
  BBox2i const box(10, -5, 50, 55);  // partly above the image
  auto fused = gaussian_filter(crop(transform(im, HomographyTransform(homography())), box), 2.0) * 0.5f + 0.1f;
  ImageView<float> a(50, 55);
  RasterizeOptions opt;
  opt.num_threads = 3;
  opt.tile_size = Vector2i(0, 4);
  rasterize(fused, a, opt);
  ImageView<float> warped = transform(im, HomographyTransform(homography()));
  ImageView<float> cropped = crop(transform(im, HomographyTransform(homography())), box);
  ImageView<float> blurred = gaussian_filter(cropped, 2.0);
  ImageView<float> b = blurred * 0.5f + 0.1f;
  EXPECT_EQ(max_abs_diff(a, b), 0.0);
  EXPECT_EQ(cropped(5, 20), warped(15, 15));
}

TEST(Transform, TransformOfATransform) {
  ImageView<float> im = noise(50, 40, 5);
  // Two translations by integers compose exactly into one.
  ImageView<float> twice = transform(translate(im, 3, 2, ConstantEdgeExtension()), TranslateTransform(-7, 4),
                                     ConstantEdgeExtension(), BilinearInterpolation());
  // twice(x, y) = E(translated)(x + 7, y - 4) with translated = E(im)(. - 3, . - 2):
  for (int32 y = 0; y < 40; ++y)
    for (int32 x = 0; x < 50; ++x) {
      int32 const tx = std::clamp(x + 7, 0, 49), ty = std::clamp(y - 4, 0, 39);
      float const want = im(std::clamp(tx - 3, 0, 49), std::clamp(ty - 2, 0, 39));
      ASSERT_EQ(twice(x, y), want) << x << "," << y;
    }
  // A rotation undone (bicubic twice) is close to the input away from the edges.
  ImageView<float> smooth = resample(resample(im, 0.5), 2.0);  // smooth enough to interpolate well
  ImageView<float> back = rotate(rotate(smooth, 0.3, ConstantEdgeExtension(), BicubicInterpolation()), -0.3,
                                 ConstantEdgeExtension(), BicubicInterpolation());
  double m = 0;
  for (int32 y = 12; y < 28; ++y)
    for (int32 x = 15; x < 35; ++x) m = std::max(m, std::abs(double(back(x, y)) - smooth(x, y)));
  EXPECT_LT(m, 6.0);   // of values spanning ~60
  EXPECT_GT(m, 0.0);
}

TEST(Transform, HomographyThatIsATranslationEqualsTranslate) {
  ImageView<float> im = noise(31, 29, 7);
  Matrix3x3 const H(1, 0, 4.25, 0, 1, -2.5, 0, 0, 1);
  for (int mode = 0; mode < 2; ++mode) {
    ImageView<float> a, b;
    if (mode == 0) {
      a = transform(im, HomographyTransform(H));
      b = translate(im, 4.25, -2.5);
    } else {
      a = transform(im, HomographyTransform(H * 2.0), ConstantEdgeExtension(), BicubicInterpolation());
      b = translate(im, 4.25, -2.5, ConstantEdgeExtension(), BicubicInterpolation());
    }
    EXPECT_LE(max_abs_diff(a, b), 1e-4) << mode;
  }
  // And an AffineTransform that is one.
  ImageView<float> c = transform(im, AffineTransform(Matrix2x2(1, 0, 0, 1), Vector2(4.25, -2.5)));
  ImageView<float> d = translate(im, 4.25, -2.5);
  EXPECT_LE(max_abs_diff(c, d), 1e-5);
}

TEST(Transform, ComputeTransformedBBox) {
  ImageView<float> im(320, 240);
  BBox2i const b = compute_transformed_bbox(im, TranslateTransform(100, 0));
  EXPECT_EQ(b, BBox2i(100, 0, 320, 240));
  EXPECT_EQ(compute_transformed_bbox_fast(im, TranslateTransform(100, 0)), b);
  // Scaling by 2 about pixel 0: centres 0..319 go to 0..638.
  EXPECT_EQ(compute_transformed_bbox(im, ResampleTransform(2, 0.5)), BBox2i(0, 0, 639, 120));
  // A quarter turn about the origin: x' = -y, y' = x.
  AffineTransform const quarter(Matrix2x2(0, -1, 1, 0), Vector2(0, 0));
  EXPECT_EQ(compute_transformed_bbox(im, quarter), BBox2i(-239, 0, 240, 320));
  EXPECT_EQ(compute_transformed_bbox_fast(im, quarter), BBox2i(-239, 0, 240, 320));
  HomographyTransform const h(homography());
  EXPECT_EQ(compute_transformed_bbox_fast(im, h), compute_transformed_bbox(im, h));
  // The box crops the whole result: nothing outside it is non-zero.
  ImageView<float> small = noise(30, 20);
  BBox2i const box = compute_transformed_bbox(small, quarter);
  ImageView<float> all = crop(transform(small, quarter), box);
  double sum_in = 0;
  for (float v : all) sum_in += v;
  double sum_src = 0;
  for (float v : small) sum_src += v;
  EXPECT_NEAR(sum_in, sum_src, 1e-2 * sum_src);
}

struct ReverseOnly : TransformBase<ReverseOnly> {
  Vector2 reverse(Vector2 const& p) const { return Vector2(p[0] - 0.5 * p[1], p[1]); }
};

TEST(Transform, MissingDirectionsAndBadArgumentsThrow) {
  ImageView<float> im(8, 8);
  EXPECT_THROW(compute_transformed_bbox(im, ReverseOnly()), NoImplErr);
  EXPECT_THROW(compute_transformed_bbox(im, PointLookupTransform(ImageView<Vector2>(8, 8))), NoImplErr);
  struct Nothing : TransformBase<Nothing> {};
  EXPECT_THROW(Nothing().reverse(Vector2(1, 1)), NoImplErr);
  EXPECT_THROW(Nothing().forward(Vector2(1, 1)), NoImplErr);
  EXPECT_THROW(HomographyTransform(Matrix3x3(1, 2, 3, 2, 4, 6, 0, 0, 1)), ArgumentErr);
  EXPECT_THROW(AffineTransform(Matrix2x2(1, 2, 2, 4), Vector2(0, 0)), ArgumentErr);
  EXPECT_THROW(ResampleTransform(0, 1), ArgumentErr);
  EXPECT_THROW(resample(im, -2.0), ArgumentErr);
  EXPECT_THROW(resize(im, 0, 5), ArgumentErr);
  EXPECT_THROW(transform(ImageView<float>(), ReverseOnly(), ConstantEdgeExtension()), ArgumentErr);
  // A reverse-only functor transforms fine (shear).
  ImageView<float> ramp(8, 8);
  for (int32 y = 0; y < 8; ++y)
    for (int32 x = 0; x < 8; ++x) ramp(x, y) = float(x);
  ImageView<float> sheared = transform(ramp, ReverseOnly(), ConstantEdgeExtension());
  EXPECT_NEAR(sheared(5, 4), 3.0f, 1e-6);
  EXPECT_NEAR(sheared(5, 3), 3.5f, 1e-6);
  // The zero extension of an empty image is zero.
  ImageView<float> z = transform(ImageView<float>(0, 0, 1), ReverseOnly(), 3, 2, ZeroEdgeExtension());
  EXPECT_EQ(z(2, 1), 0.0f);
}

TEST(Transform, ResampleDownsamplingDoesNotAlias) {
  ImageView<float> board(64, 48);
  for (int32 y = 0; y < 48; ++y)
    for (int32 x = 0; x < 64; ++x) board(x, y) = float((x + y) % 2);
  ImageView<float> half = resample(board, 0.5);
  ASSERT_EQ(half.cols(), 32);
  ASSERT_EQ(half.rows(), 24);
  // (Row and column 0 read the constant extension, which breaks the pattern.)
  for (int32 y = 1; y < 24; ++y)
    for (int32 x = 1; x < 32; ++x) ASSERT_NEAR(half(x, y), 0.5f, 1e-5) << x << "," << y;
  ImageView<float> half_reflect = resample(board, 0.5, 0.5, ReflectEdgeExtension());
  for (float v : half_reflect) ASSERT_NEAR(v, 0.5f, 1e-5);
  // Without the low-pass the same sampling aliases to a constant 0 (even pixels).
  ImageView<float> aliased = transform(board, ResampleTransform(0.5, 0.5), 32, 24, ConstantEdgeExtension(),
                                       NearestPixelInterpolation());
  EXPECT_EQ(aliased(5, 7), 0.0f);
  EXPECT_EQ(aliased(6, 7), 0.0f);
  // A third: still the mean (to the tent's discretization), vertical stripes too.
  ImageView<float> stripes(90, 30);
  for (int32 y = 0; y < 30; ++y)
    for (int32 x = 0; x < 90; ++x) stripes(x, y) = float(x % 2);
  ImageView<float> third = resample(stripes, 1.0 / 3.0, 1.0);
  ASSERT_EQ(third.cols(), 30);
  for (int32 x = 1; x < 29; ++x) EXPECT_NEAR(third(x, 10), 0.5f, 0.06f) << x;
  // Upsampling interpolates; every other output pixel is an input pixel.
  ImageView<float> im = noise(10, 8);
  ImageView<float> up = resample(im, 2.0);
  ASSERT_EQ(up.cols(), 20);
  EXPECT_EQ(up(6, 4), im(3, 2));
  EXPECT_NEAR(up(7, 4), 0.5f * (im(3, 2) + im(4, 2)), 1e-4);
  // resize aligns areas: a constant stays constant to the borders.
  ImageView<float> flat(17, 9);
  for (float& v : flat) v = 3.0f;
  ImageView<float> r = resize(flat, 40, 4);
  for (float v : r) EXPECT_NEAR(v, 3.0f, 1e-5);
  ImageView<float> r2 = resize(board, 32, 24);  // reads (2x + 0.5, 2y + 0.5): between pixels
  for (int32 y = 1; y < 23; ++y)
    for (int32 x = 1; x < 31; ++x) ASSERT_NEAR(r2(x, y), 0.5f, 1e-5);
}

struct PolarIdentity : TransformBase<PolarIdentity> {
  Vector2 forward(Vector2 const& p) const { return p; }
  Vector2 reverse(Vector2 const& p) const { return p; }
};
struct PolarTwist : TransformBase<PolarTwist> {  // rotates by angle r: out(r, t) = in(r, t - r)
  Vector2 forward(Vector2 const& p) const { return Vector2(p[0], p[1] + p[0]); }
  Vector2 reverse(Vector2 const& p) const { return Vector2(p[0], p[1] - p[0]); }
};

TEST(Transform, RadialTransformAdaptor) {
  ImageView<float> im = noise(21, 15, 9);
  ImageView<float> same = transform(im, RadialTransformAdaptor(PolarIdentity(), im), ConstantEdgeExtension());
  EXPECT_LE(max_abs_diff(same, im), 1e-3);
  // r = 1 at the left edge: (cols / 2 = 10.5 px from the centre (10, 7)).
  RadialTransformAdaptor const a(PolarTwist(), im);
  Vector2 const q = a.reverse(Vector2(10 - 10.5, 7));  // r = 1, theta = pi -> pi - 1
  EXPECT_NEAR(q[0], 10 + 10.5 * std::cos(M_PI - 1), 1e-9);
  EXPECT_NEAR(q[1], 7 + 10.5 * std::sin(M_PI - 1), 1e-9);
  Vector2 const f = a.forward(q);
  EXPECT_NEAR(f[0], -0.5, 1e-9);
  EXPECT_NEAR(f[1], 7, 1e-9);
}

TEST(Transform, LookupAndOffsetTables) {
  ImageView<float> im = noise(12, 10, 11);
  ImageView<Vector2> table(12, 10), offsets(12, 10);
  for (int32 y = 0; y < 10; ++y)
    for (int32 x = 0; x < 12; ++x) {
      table(x, y) = Vector2(11 - x, y);  // a mirror
      offsets(x, y) = Vector2(0.5, -1);
    }
  ImageView<float> mirrored = transform(im, PointLookupTransform(table));
  for (int32 y = 0; y < 10; ++y)
    for (int32 x = 0; x < 12; ++x) ASSERT_EQ(mirrored(x, y), im(11 - x, y));
  // Outside the table there is no source.
  ImageView<float> wider = crop(transform(im, PointLookupTransform(table), ConstantEdgeExtension()), 0, 0, 14, 10);
  EXPECT_EQ(wider(13, 3), 0.0f);
  ImageView<float> shifted = transform(im, PointOffsetTransform(offsets), ConstantEdgeExtension());
  ImageView<float> ref = translate(im, -0.5, 1, ConstantEdgeExtension());
  EXPECT_LE(max_abs_diff(shifted, ref), 1e-5);
}

TEST(Transform, RotateKnownAnswers) {
  ImageView<float> im = noise(9, 7, 17);
  // A quarter turn about (4, 3): out(x, y) = im(4 + (y - 3), 3 - (x - 4)), +x towards +y.
  ImageView<float> q = rotate(im, M_PI / 2, Vector2(4, 3), ConstantEdgeExtension());
  for (int32 y = 1; y < 6; ++y)
    for (int32 x = 2; x < 7; ++x) EXPECT_NEAR(q(x, y), im(4 + (y - 3), 3 - (x - 4)), 1e-4) << x << "," << y;
  // About the default centre ((9 - 1) / 2, (7 - 1) / 2) = (4, 3): the same.
  ImageView<float> d = rotate(im, M_PI / 2, ConstantEdgeExtension());
  EXPECT_LE(max_abs_diff(d, q), 0.0);
  // Forward of the functor: pixel (5, 3) goes to (4, 4).
  ImageView<float> z = rotate(im, M_PI / 2);
  EXPECT_NEAR(z(4, 4), im(5, 3), 1e-4);
}

TEST(Transform, MultiPlaneAndIntegerPixels) {
  ImageView<PixelRGB<uint8>> rgb(9, 7);
  for (int32 y = 0; y < 7; ++y)
    for (int32 x = 0; x < 9; ++x) rgb(x, y) = PixelRGB<uint8>(uint8(20 * x), uint8(30 * y), uint8(250));
  ImageView<PixelRGB<uint8>> t = translate(rgb, 0.5, 0, ConstantEdgeExtension());
  EXPECT_EQ(t(3, 2), PixelRGB<uint8>(50, 60, 250));  // (40 + 60) / 2 = 50
  ImageView<float> planes(6, 5, 2);
  for (int32 p = 0; p < 2; ++p)
    for (int32 y = 0; y < 5; ++y)
      for (int32 x = 0; x < 6; ++x) planes(x, y, p) = float(x + 100 * p);
  ImageView<float> tp = translate(planes, 1, 0);
  EXPECT_EQ(tp(3, 2, 0), 2.0f);
  EXPECT_EQ(tp(3, 2, 1), 102.0f);
}

// ---- What a transform reads (source_bbox) -----------------------------------------------------

TEST(Transform, SourceBBoxKnownAnswers) {
  ImageView<float> const im = test::random_image(20, 16, 2);
  // Bilinear at (x - 2.5, y - 1): x 5.5 .. 8.5 reads columns 5 .. 9, and the box is padded
  // by the mode's reach (one pixel) on the low side too.
  auto const t = translate(im, 2.5, 1.0);
  EXPECT_EQ(t.source_bbox(BBox2i(8, 8, 4, 2)), BBox2i(4, 6, 6, 4));
  EXPECT_TRUE(t.source_bbox(BBox2i(-20, 0, 3, 3)).empty());  // zero extension off the image
  EXPECT_EQ(translate(im, 2.5, 1.0, ConstantEdgeExtension()).source_bbox(BBox2i(-20, 0, 3, 3)), BBox2i(0, 0, 1, 3));
  EXPECT_TRUE(t.source_bbox(BBox2i()).empty());
  // The anti-aliasing of resample(im, 0.5): tent of radius 1 around the region.
  detail::AntiAliasView<ImageView<float>, ConstantEdgeExtension> const aa(im, 0.5, 0.5);
  EXPECT_EQ(aa.source_bbox(BBox2i(5, 5, 2, 2)), BBox2i(4, 4, 4, 4));
  EXPECT_EQ(aa.source_bbox(BBox2i(0, 0, 2, 2)), BBox2i(0, 0, 3, 3));
}

template <class EdgeT> void expect_transforms_read_their_source_bbox() {
  ImageView<float> const im = test::random_image(21, 17, 8);
  Matrix3x3 H;
  H.set_identity();
  H(0, 1) = 0.05;
  H(2, 0) = 0.002;
  H(0, 2) = 1.5;
  for (BBox2i const& out : test::source_bbox_regions(im.cols(), im.rows())) {
    // The transforms' boxes are padded by the interpolation's reach on both sides: not tight.
    test::expect_source_bbox_right(im, [](auto const& c) { return translate(c, 2.25, -1.5, EdgeT()); }, out, false);
    test::expect_source_bbox_right(
        im, [](auto const& c) { return rotate(c, 0.4, EdgeT(), BicubicInterpolation()); }, out, false);
    test::expect_source_bbox_right(
        im, [](auto const& c) { return transform(c, ResampleTransform(1.7, 0.8), EdgeT(), NearestPixelInterpolation()); },
        out, false);
    test::expect_source_bbox_right(im, [&](auto const& c) { return transform(c, HomographyTransform(H), EdgeT()); },
                                   out, false);
    // The low-pass before shrinking reads exactly its tent's reach.
    test::expect_source_bbox_right(
        im, [](auto const& c) { return detail::AntiAliasView<std::remove_cvref_t<decltype(c)>, EdgeT>(c, 0.3, 0.6); },
        out);
  }
}
TEST(Transform, SourceBBoxIsWhatItReadsZero) { expect_transforms_read_their_source_bbox<ZeroEdgeExtension>(); }
TEST(Transform, SourceBBoxIsWhatItReadsConstant) { expect_transforms_read_their_source_bbox<ConstantEdgeExtension>(); }
TEST(Transform, SourceBBoxIsWhatItReadsReflect) { expect_transforms_read_their_source_bbox<ReflectEdgeExtension>(); }
TEST(Transform, SourceBBoxIsWhatItReadsPeriodic) { expect_transforms_read_their_source_bbox<PeriodicEdgeExtension>(); }

} // namespace
