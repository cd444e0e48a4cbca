#include <vw/Stereo/DisparityMap.h>

#include <vw/Core/Exception.h>
#include <vw/FileIO/DiskImageResource.h>
#include <vw/FileIO/DiskImageView.h>
#include <vw/FileIO/PixelFormat.h>
#include <vw/FileIO/ReadWrite.h>
#include <vw/Image/Rasterize.h>
#include <vw/Image/TransformFunctors.h>

#include "../../FileIO/tests/ScratchDirTest.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

using namespace vw;
using namespace vw::stereo;

namespace {
using Px = PixelMask<Vector2f>;
using Disparity = ImageView<Px>;

Disparity constant_disparity(int cols, int rows, float dx, float dy) {
  Disparity d(cols, rows);
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < cols; ++x) d(x, y) = Px(Vector2f(dx, dy));
  return d;
}

Px invalid(float dx, float dy) { return Px::with_validity(Vector2f(dx, dy), false); }

/// Noisy disparities with holes, the same for the same seed.
Disparity noisy_disparity(int cols, int rows, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-3, 3);
  Disparity d(cols, rows);
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < cols; ++x) d(x, y) = Px::with_validity(Vector2f(std::round(u(rng)), 0.5f * u(rng)), u(rng) > -2);
  return d;
}

template <class A, class B> void expect_same_disparities(A const& a, B const& b) {
  ASSERT_EQ(a.cols(), b.cols());
  ASSERT_EQ(a.rows(), b.rows());
  for (int y = 0; y < a.rows(); ++y)
    for (int x = 0; x < a.cols(); ++x) {
      ASSERT_EQ(is_valid(a(x, y)), is_valid(b(x, y))) << x << "," << y;
      ASSERT_EQ(a(x, y).child(), b(x, y).child()) << x << "," << y;
    }
}
}  // namespace

TEST(DisparityMap, RangeIsComponentWiseOverValidPixels) {
  Disparity d = constant_disparity(4, 3, 1, 0);
  d(0, 0) = Px(Vector2f(-5, 2));
  d(3, 2) = Px(Vector2f(7, -1.5f));
  d(1, 1) = invalid(100, -100);
  BBox2 const r = get_disparity_range(d);
  EXPECT_EQ(r.min(), Vector2(-5, -1.5));
  EXPECT_EQ(r.max(), Vector2(7, 2));
  Disparity tall = constant_disparity(3, 700, 0, 0);  // several bands of rows, merged
  tall(1, 650) = Px(Vector2f(-4, 0));
  tall(2, 300) = Px(Vector2f(0, 9));
  tall(0, 500) = invalid(-99, 99);
  EXPECT_EQ(get_disparity_range(tall).min(), Vector2(-4, 0));
  EXPECT_EQ(get_disparity_range(tall).max(), Vector2(0, 9));
  EXPECT_TRUE(get_disparity_range(Disparity(3, 3)).empty());  // nothing valid
}

TEST(DisparityMap, MissingPixelImageColours) {
  Disparity d = constant_disparity(2, 1, 0, 0);
  d(1, 0).invalidate();
  ImageView<PixelRGB<uint8>> const m = missing_pixel_image(d);
  EXPECT_EQ(m(0, 0), PixelRGB<uint8>(200, 200, 200));
  EXPECT_EQ(m(1, 0), PixelRGB<uint8>(255, 0, 0));
}

TEST(DisparityMap, DisparityMaskFollowsTheMatchIntoTheRightMask) {
  Disparity d = constant_disparity(5, 3, 1, 0);
  d(0, 1) = Px(Vector2f(-0.4f, 0));  // lands on x = -0.4, rounds to 0: inside
  d(1, 1) = Px(Vector2f(-1.6f, 0));  // lands on x = -0.6, rounds to -1: outside
  d(2, 2) = Px(Vector2f(0, 0.6f));   // y 2.6 rounds to 3: outside a 3-row right mask
  d(1, 0) = invalid(1, 0);
  ImageView<uint8> lmask(5, 3), rmask(6, 3);
  fill(lmask, 255);
  fill(rmask, 255);
  lmask(3, 0) = 0;
  rmask(5, 2) = 0;  // the match of (4, 2)
  Disparity const m = disparity_mask(d, lmask, rmask);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 5; ++x) {
      bool const want = !(x == 1 && y == 1) && !(x == 2 && y == 2) && !(x == 1 && y == 0) &&
                        !(x == 3 && y == 0) && !(x == 4 && y == 2);
      EXPECT_EQ(m(x, y).valid(), want) << x << "," << y;
      EXPECT_EQ(m(x, y).child(), d(x, y).child());
    }
  EXPECT_THROW(disparity_mask(d, rmask, rmask), ArgumentErr);
}

TEST(DisparityMap, RangeMaskKeepsTheClosedRange) {
  Disparity d(4, 1);
  d(0, 0) = Px(Vector2f(-2, 0));
  d(1, 0) = Px(Vector2f(3, 1));
  d(2, 0) = Px(Vector2f(3.01f, 0));
  d(3, 0) = Px(Vector2f(0, -1.5f));
  Disparity const m = disparity_range_mask(d, Vector2f(-2, -1), Vector2f(3, 1));
  EXPECT_TRUE(m(0, 0).valid());
  EXPECT_TRUE(m(1, 0).valid());
  EXPECT_FALSE(m(2, 0).valid());
  EXPECT_FALSE(m(3, 0).valid());
  EXPECT_THROW(disparity_range_mask(d, Vector2f(1, 0), Vector2f(0, 0)), ArgumentErr);
  EXPECT_THROW(disparity_range_mask(d, Vector2f(0, std::nanf("")), Vector2f(1, 1)), ArgumentErr);
}

TEST(DisparityMap, RemoveOutliersKnownAnswers) {
  Disparity d = constant_disparity(7, 7, 2, 0);
  d(3, 3) = Px(Vector2f(9, 0));     // an outlier: alone in its window
  d(5, 1) = Px(Vector2f(2.9f, 0));  // within 1 of its neighbours: they and it agree
  Disparity const r = remove_outliers(d, 1, 1, 1.0, 0.5);
  EXPECT_FALSE(r(3, 3).valid());
  EXPECT_TRUE(r(5, 1).valid());
  EXPECT_TRUE(r(2, 2).valid());  // 8 of 9 agree
  EXPECT_FALSE(r(0, 0).valid());  // a corner: 4 of 9 (beyond the image is invalid)
  EXPECT_TRUE(r(0, 3).valid());   // an edge: 6 of 9
  // The share is compared with >=: 6 of 9 agree at an edge, exactly 2/3.
  Disparity const e = remove_outliers(d, 1, 1, 1.0, 6.0 / 9.0);
  EXPECT_TRUE(e(0, 3).valid());
  Disparity const f = remove_outliers(d, 1, 1, 1.0, 6.5 / 9.0);
  EXPECT_FALSE(f(0, 3).valid());
  // A larger, asymmetric window: 5 x 3 around (3, 3) holds the outlier and 14 agreeing.
  Disparity const g = remove_outliers(d, 2, 1, 1.0, 14.0 / 15.0);
  EXPECT_TRUE(g(3, 2).valid());   // 14 of 15 (the outlier below disagrees)
  EXPECT_FALSE(g(2, 0).valid());  // 10 of 15
  EXPECT_EQ(g(3, 2).child(), Vector2f(2, 0));  // values are kept
  EXPECT_THROW(remove_outliers(d, 0, 1, 1.0, 0.5), ArgumentErr);
  EXPECT_THROW(remove_outliers(d, 1, -1, 1.0, 0.5), ArgumentErr);
  EXPECT_THROW(remove_outliers(d, 1, 1, -1.0, 0.5), ArgumentErr);
  EXPECT_THROW(remove_outliers(d, 1, 1, 1.0, 1.5), ArgumentErr);
}

TEST(DisparityMap, CleanUpIsTwoPassesOfRemoveOutliers) {
  Disparity const d = noisy_disparity(40, 30, 4);
  Disparity const first = remove_outliers(d, 2, 2, 1.5, 0.4);
  Disparity const want = remove_outliers(first, 1, 1, 1.0, 0.75);
  expect_same_disparities(disparity_clean_up(d, 2, 2, 1.5, 0.4), want);
  expect_same_disparities(clean_up(d, 2, 2, 1.5, 0.4), want);
  Disparity const defaults = remove_outliers(remove_outliers(d, 3, 2, 1.0, 0.75), 1, 1, 1.0, 0.75);
  expect_same_disparities(clean_up(d, 3, 2), defaults);
  // Known answer: a lone pixel that survives a lenient first pass goes in the second.
  Disparity lone(5, 5);
  lone(2, 2) = Px(Vector2f(1, 1));
  lone(2, 1) = Px(Vector2f(1, 1));
  Disparity const lenient = remove_outliers(lone, 1, 1, 1.0, 0.2);
  EXPECT_TRUE(lenient(2, 2).valid());
  EXPECT_FALSE(Disparity(clean_up(lone, 1, 1, 1.0, 0.2))(2, 2).valid());
}

TEST(DisparityMap, LazyResultsAreTheSameForAnyTilingAndThreadCount) {
  Disparity const d = noisy_disparity(67, 45, 8);
  auto const view = disparity_clean_up(disparity_range_mask(d, Vector2f(-2, -1), Vector2f(2, 1)), 2, 1, 1.0, 0.5);
  for (Vector2i block : {Vector2i(1, 1), Vector2i(7, 5), Vector2i(64, 3), Vector2i(256, 256)})
    for (int threads : {1, 2}) {
      Disparity out(d.cols(), d.rows());
      rasterize(view, out, RasterizeOptions{threads, block, nullptr});
      for (int y = 0; y < out.rows(); ++y)
        for (int x = 0; x < out.cols(); ++x) {
          ASSERT_EQ(out(x, y).valid(), view(x, y).valid()) << x << "," << y << " " << block;
          ASSERT_EQ(out(x, y).child(), view(x, y).child());
        }
    }
}

TEST(DisparityMap, StdDevImageIsTheLocalUnbiasedStandardDeviation) {
  ImageView<float> im(5, 3);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 5; ++x) im(x, y) = float(x + 1);  // 1 2 3 4 5 on each row
  ImageView<float> const row = std_dev_image(im, 3, 1);
  EXPECT_NEAR(row(2, 1), 1.0f, 1e-6);  // {2, 3, 4}: variance (1 + 0 + 1) / 2
  EXPECT_NEAR(row(0, 0), 1.0f, 1e-6);  // {0, 1, 2} with the zero beyond the edge
  EXPECT_NEAR(row(4, 0), std::sqrt(7.0f), 1e-5);  // {4, 5, 0}: mean 3, (1 + 4 + 9) / 2 = 7
  ImageView<float> const constant = std_dev_image(im, 3, 1, ConstantEdgeExtension());
  EXPECT_NEAR(constant(4, 0), std::sqrt(1.0f / 3.0f), 1e-6);  // {4, 5, 5}
  ImageView<float> const column = std_dev_image(im, 1, 3, ConstantEdgeExtension());
  EXPECT_EQ(column(3, 1), 0.0f);  // constant down each column
  ImageView<float> const one = std_dev_image(im, 1, 1);
  EXPECT_EQ(one(2, 2), 0.0f);
  // An even window: offsets -1 .. 0 around the pixel, {3, 4} for x = 3: sqrt(0.5).
  ImageView<float> const even = std_dev_image(im, 2, 1);
  EXPECT_NEAR(even(3, 0), std::sqrt(0.5f), 1e-6);
  ImageView<uint8> bytes(3, 3);
  bytes(1, 1) = 9;  // 3x3 window with one 9: mean 1, (64 + 8) / 8 = 9
  EXPECT_NEAR(ImageView<float>(std_dev_image(bytes, 3, 3))(1, 1), 3.0f, 1e-6);
  EXPECT_THROW(std_dev_image(im, 0, 3), ArgumentErr);
}

TEST(DisparityMap, StdDevImageMatchesTheTwoPassFormulaAtAnyTiling) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(0, 1);
  ImageView<float> im(53, 41);
  for (float& v : im) v = u(rng);
  int const w = 7, h = 4;
  auto const view = std_dev_image(im, w, h, ReflectEdgeExtension());
  auto const ext = edge_extend(im, ReflectEdgeExtension());
  for (int y = 0; y < im.rows(); y += 5)
    for (int x = 0; x < im.cols(); x += 3) {
      double sum = 0, ss = 0;
      for (int j = -h / 2; j < h - h / 2; ++j)
        for (int i = -w / 2; i < w - w / 2; ++i) sum += ext(x + i, y + j);
      double const mean = sum / (w * h);
      for (int j = -h / 2; j < h - h / 2; ++j)
        for (int i = -w / 2; i < w - w / 2; ++i) ss += (ext(x + i, y + j) - mean) * (ext(x + i, y + j) - mean);
      ASSERT_NEAR(view(x, y), std::sqrt(ss / (w * h - 1)), 1e-6) << x << "," << y;
    }
  for (Vector2i block : {Vector2i(1, 1), Vector2i(7, 5), Vector2i(64, 3), Vector2i(256, 256)})
    for (int threads : {1, 2}) {
      ImageView<float> out(im.cols(), im.rows());
      rasterize(view, out, RasterizeOptions{threads, block, nullptr});
      for (int y = 0; y < out.rows(); ++y)
        for (int x = 0; x < out.cols(); ++x) ASSERT_EQ(out(x, y), view(x, y)) << x << "," << y << " " << block;
    }
  EXPECT_EQ(view.source_bbox(BBox2i(10, 10, 5, 5)), BBox2i(7, 8, 11, 8));
}

TEST(DisparityMap, TransformDisparitiesUndoesTheRightImagesTransform) {
  Disparity d = constant_disparity(4, 3, 2, 0);
  d(1, 1) = invalid(2, 0);
  // Right image translated by (3, -1) before correlation: reverse(p) = p - (3, -1).
  Disparity const t = transform_disparities(d, TranslateTransform(3, -1));
  EXPECT_EQ(t(0, 0).child(), Vector2f(-1, 1));
  EXPECT_EQ(t(3, 2).child(), Vector2f(-1, 1));
  EXPECT_FALSE(t(1, 1).valid());
  // A homography scaling by 2: reverse(p) = p / 2, d' = ((x, y) + d) / 2 - (x, y).
  Matrix3x3 H;
  H(0, 0) = 2;
  H(1, 1) = 2;
  H(2, 2) = 1;
  Disparity const h = transform_disparities(d, HomographyTransform(H));
  EXPECT_EQ(h(3, 2).child(), Vector2f((3 + 2) / 2.0f - 3, 2 / 2.0f - 2));
  EXPECT_EQ(h(0, 0).child(), Vector2f(1, 0));
  EXPECT_TRUE(h(3, 2).valid());
  // Where the homography sends the match to infinity, the disparity becomes invalid.
  Matrix3x3 Q;  // the inverse of P = (1 0 0; 0 1 0; 1 0 -2), whose w = x - 2 is 0 at x = 2
  Q(0, 0) = 1;
  Q(1, 1) = 1;
  Q(2, 0) = 0.5;
  Q(2, 2) = -0.5;
  HomographyTransform const proj(Q);
  Disparity z = constant_disparity(2, 1, 2, 0);  // (0, 0) + (2, 0) has x = 2
  Disparity const zt = transform_disparities(z, proj);
  EXPECT_FALSE(zt(0, 0).valid());
  EXPECT_TRUE(zt(1, 0).valid());
}

// Disparity files (module notes P1): a float32 TIFF of three samples (dx, dy, valid).
using DisparityFileTest = NamedScratchDirTest<"stereo_disparity">;

TEST_F(DisparityFileTest, WriteImageGivesAThreeChannelFloatTiffThatReadsBack) {
  Disparity const d = noisy_disparity(37, 21, 3);
  write_image(path("run-D.tif"), d);
  auto const res = DiskImageResource::open(path("run-D.tif"));
  EXPECT_EQ(num_channels(res->pixel_format()) * res->planes(), 3) << pixel_format_name(res->pixel_format());
  EXPECT_EQ(res->channel_type(), VW_CHANNEL_FLOAT32);
  ImageView<Vector3f> samples;  // the samples as they are: dx, dy, then the validity 1 or 0
  read_image(samples, path("run-D.tif"));
  for (int y = 0; y < d.rows(); ++y)
    for (int x = 0; x < d.cols(); ++x) {
      ASSERT_EQ(samples(x, y), Vector3f(d(x, y).child()[0], d(x, y).child()[1], d(x, y).valid() ? 1.0f : 0.0f));
    }
  Disparity back;
  read_image(back, path("run-D.tif"));
  expect_same_disparities(back, d);
  expect_same_disparities(DiskImageView<Px>(path("run-D.tif")), d);
  BBox2 const range = get_disparity_range(DiskImageView<Px>(path("run-D.tif")));  // in bands
  EXPECT_EQ(range.min(), get_disparity_range(d).min());
  EXPECT_EQ(range.max(), get_disparity_range(d).max());
  // A lazy map is streamed to the file tile by tile, and its file reads back the same.
  auto const lazy = disparity_clean_up(DiskImageView<Px>(path("run-D.tif")), 2, 2, 1.0, 0.5);
  ImageWriteOptions tiled;
  tiled.tiled = true;
  tiled.block_size = Vector2i(16, 16);
  write_image(path("clean-D.tif"), lazy, tiled);
  expect_same_disparities(DiskImageView<Px>(path("clean-D.tif")), Disparity(disparity_clean_up(d, 2, 2, 1.0, 0.5)));
  EXPECT_EQ(entries(), 2);  // no temporaries left
}
