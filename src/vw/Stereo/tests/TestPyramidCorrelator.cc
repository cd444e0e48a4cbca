#include <vw/Stereo/PyramidCorrelator.h>
#include <vw/Stereo/OptimizedCorrelator.h>

#include <vw/Core/Exception.h>
#include <vw/FileIO/ReadWrite.h>

#include "PyramidTestSupport.h"

#include <gtest/gtest.h>

#include <filesystem>

using namespace vw;
using namespace vw::stereo;
using vw::stereo::test::all_valid;
using vw::stereo::test::share_equal;
using vw::stereo::test::shifted_pair;

namespace {
using Disparity = ImageView<PixelMask<Vector2f>>;


Disparity constant(int cols, int rows, float dx, float dy) {
  Disparity d(cols, rows);
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < cols; ++x) d(x, y) = PixelMask<Vector2f>(Vector2f(dx, dy));
  return d;
}
}  // namespace

TEST(PyramidCorrelator, PyramidDownBlursThenKeepsEveryOtherPixel) {
  ImageView<float> im(5, 3);
  im(2, 1) = 16;  // an impulse: its blur is the kernel's outer product
  ImageView<float> const down = stereo::detail::pyramid_down(im);
  ASSERT_EQ(down.cols(), 3);
  ASSERT_EQ(down.rows(), 2);
  // Kept pixels (0,0) (2,0) (4,0) / (0,2) ... : row 0 takes weight 4/16 vertically, row 2 4/16.
  EXPECT_FLOAT_EQ(down(1, 0), 16 * (6.0f / 16) * (4.0f / 16));
  EXPECT_FLOAT_EQ(down(0, 0), 16 * (1.0f / 16) * (4.0f / 16));
  EXPECT_FLOAT_EQ(down(1, 1), 16 * (6.0f / 16) * (4.0f / 16));
  ImageView<float> flat(7, 4);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 7; ++x) flat(x, y) = 0.25f;
  ImageView<float> const fd = stereo::detail::pyramid_down(flat);
  for (int y = 0; y < fd.rows(); ++y)
    for (int x = 0; x < fd.cols(); ++x) EXPECT_FLOAT_EQ(fd(x, y), 0.25f);
}

TEST(PyramidCorrelator, CoarseMaskIsValidOnlyWhereAllFinePixelsAre) {
  ImageView<uint8> m = all_valid(5, 4);
  m(3, 0) = 0;
  ImageView<uint8> const down = stereo::detail::pyramid_down_mask(m);
  ASSERT_EQ(down.cols(), 3);
  ASSERT_EQ(down.rows(), 2);
  EXPECT_EQ(down(0, 0), 1);
  EXPECT_EQ(down(1, 0), 0);  // covers (2..3, 0..1)
  EXPECT_EQ(down(2, 0), 1);  // the odd last column covers (4, 0..1) only
  EXPECT_EQ(down(1, 1), 1);
}

TEST(PyramidCorrelator, LevelsShrinkForSmallImages) {
  EXPECT_EQ(stereo::detail::pyramid_levels(Vector2i(1000, 1000), Vector2i(15, 15), 4), 4);
  EXPECT_EQ(stereo::detail::pyramid_levels(Vector2i(1000, 100), Vector2i(15, 15), 4), 2);  // 100 / 2 ≥ 30 > 100 / 4
  EXPECT_EQ(stereo::detail::pyramid_levels(Vector2i(20, 20), Vector2i(15, 15), 4), 1);
  EXPECT_EQ(stereo::detail::pyramid_levels(Vector2i(1000, 1000), Vector2i(15, 15), 0), 1);
}

TEST(PyramidCorrelator, PatchRangesAreTheDoubledSeedsWithAMargin) {
  Disparity coarse = constant(40, 20, 3, -1);
  // A region of 4 × 4 seeds of 5 under patch 1 (coarse 16..31 grown by 1), and a lone
  // outlier under patch 2, which the trimming of the extreme 2 % leaves out.
  for (int y = 4; y < 8; ++y)
    for (int x = 27; x < 31; ++x) coarse(x, y) = PixelMask<Vector2f>(Vector2f(5, -1));
  coarse(35, 10) = PixelMask<Vector2f>(Vector2f(40, -1));
  stereo::detail::SearchRange const bound{Vector2i(-100, -100), Vector2i(100, 100)};
  std::vector<stereo::detail::PatchSearch> const ps = stereo::detail::seeded_patches(coarse, 80, 40, bound, 32, 2);
  ASSERT_EQ(ps.size(), 6u);  // 3 × 2 patches of 32 over 80 × 40
  EXPECT_EQ(ps[0].patch, BBox2i(0, 0, 32, 32));
  EXPECT_EQ(ps[0].search.min, Vector2i(4, -4));
  EXPECT_EQ(ps[0].search.max, Vector2i(8, 0));
  EXPECT_EQ(ps[1].patch, BBox2i(32, 0, 32, 32));
  EXPECT_EQ(ps[1].search.min, Vector2i(4, -4));
  EXPECT_EQ(ps[1].search.max, Vector2i(12, 0));  // the seed 5 doubled, + 2
  EXPECT_EQ(ps[2].patch, BBox2i(64, 0, 16, 32));
  EXPECT_EQ(ps[2].search.max, Vector2i(8, 0));   // coarse 31..39: the outlier is trimmed
  // Ranges stay inside the level's bound.
  stereo::detail::SearchRange const narrow{Vector2i(5, -1), Vector2i(7, 0)};
  std::vector<stereo::detail::PatchSearch> const pn = stereo::detail::seeded_patches(coarse, 80, 40, narrow, 32, 2);
  EXPECT_EQ(pn[0].search.min, Vector2i(5, -1));
  EXPECT_EQ(pn[0].search.max, Vector2i(7, 0));
}

TEST(PyramidCorrelator, PatchesWithoutSeedsBorrowTheirNeighboursOrAreDropped) {
  Disparity coarse(64, 16);
  coarse(2, 2) = PixelMask<Vector2f>(Vector2f(1, 0));
  stereo::detail::SearchRange const bound{Vector2i(-100, -100), Vector2i(100, 100)};
  std::vector<stereo::detail::PatchSearch> const ps = stereo::detail::seeded_patches(coarse, 128, 32, bound, 32, 2);
  // Patch 0 has the seed, patch 1 (coarse 16..31) finds it within half a patch (16 coarse
  // pixels), patch 2 (coarse 32..47) within a patch; patch 3 (coarse 48..63) has none.
  ASSERT_EQ(ps.size(), 3u);
  EXPECT_EQ(ps[2].patch.min().x(), 64);
  EXPECT_EQ(ps[2].search.min, Vector2i(0, -2));
  EXPECT_EQ(ps[2].search.max, Vector2i(4, 2));
  EXPECT_TRUE(stereo::detail::seeded_patches(Disparity(64, 16), 128, 32, bound, 32, 2).empty());
}

// A shift much smaller than the range is found exactly through four levels.
TEST(PyramidCorrelator, FindsKnownIntegerShifts) {
  for (Vector2i shift : {Vector2i(-13, 0), Vector2i(0, 9), Vector2i(21, -6)}) {
    auto const pair = shifted_pair(240, 200, shift.x(), shift.y());
    PyramidCorrelator corr(BBox2(-60, -30, 120, 60), Vector2i(9, 9), 1.0f, 1.0f, 1, ABS_DIFF_CORRELATOR, 4);
    Disparity const d = corr(pair.left, pair.right, all_valid(240, 200), all_valid(240, 200),
                             NullStereoPreprocessingFilter());
    // Away from the borders where the match leaves the right image.
    BBox2i const inner(30, 20, 180, 160);
    EXPECT_GT(share_equal(d, inner, float(shift.x()), float(shift.y())), 0.99) << shift;
  }
}

TEST(PyramidCorrelator, AgreesWithTheOptimizedCorrelatorOnATexturedPair) {
  // Two regions of different disparity: right columns < 120 see a shift of 12, the rest 5.
  auto const pair = shifted_pair(256, 160, [](int x) { return x < 120 ? 12 : 5; }, 2);
  BBox2 const range(-20, -8, 40, 16);
  PyramidCorrelator pyr(range, Vector2i(11, 11), 1.0f, 1.0f, 1, ABS_DIFF_CORRELATOR, 3);
  Disparity const dp = pyr(pair.left, pair.right, all_valid(256, 160), all_valid(256, 160),
                           NullStereoPreprocessingFilter());
  // The optimized correlator over the whole range, on equal images with the range's origin at 0.
  OptimizedCorrelator opt(BBox2i(-20, -8, 40, 16), Vector2i(11, 11), 1.0f, 1.0f, 1, ABS_DIFF_CORRELATOR);
  Disparity const dopt = opt(pair.left, pair.right, NullStereoPreprocessingFilter());
  long same = 0, total = 0, valid = 0;
  for (int y = 20; y < 140; ++y)
    for (int x = 30; x < 226; ++x) {
      if (x >= 95 && x < 130) continue;  // the step and its occlusion: no true answer
      ++total;
      valid += dopt(x, y).valid();
      bool const eq = dp(x, y).valid() == dopt(x, y).valid() &&
                      (!dp(x, y).valid() || dp(x, y).child() == dopt(x, y).child());
      same += eq;
    }
  EXPECT_GT(double(valid) / double(total), 0.9);
  EXPECT_GT(double(same) / double(total), 0.99) << same << " of " << total;
}

TEST(PyramidCorrelator, MasksInvalidateLeftPixelsAndMatchesOnMaskedRightPixels) {
  auto const pair = shifted_pair(200, 160, 7, 0);
  ImageView<uint8> lmask = all_valid(200, 160), rmask = all_valid(200, 160);
  for (int y = 40; y < 60; ++y)
    for (int x = 40; x < 60; ++x) lmask(x, y) = 0;
  for (int y = 100; y < 120; ++y)
    for (int x = 107; x < 127; ++x) rmask(x, y) = 0;  // seen by left x in [100, 120)
  PyramidCorrelator corr(BBox2(-30, -10, 60, 20), Vector2i(9, 9));
  Disparity const d = corr(pair.left, pair.right, lmask, rmask, NullStereoPreprocessingFilter());
  for (int y = 40; y < 60; ++y)
    for (int x = 40; x < 60; ++x) EXPECT_FALSE(d(x, y).valid()) << x << "," << y;
  int valid = 0;
  for (int y = 100; y < 120; ++y)
    for (int x = 100; x < 120; ++x)
      if (d(x, y).valid()) {
        ++valid;
        EXPECT_NE(rmask(x + int(d(x, y).child().x()), y + int(d(x, y).child().y())), 0);
      }
  EXPECT_LT(valid, 40);  // of 400: the true matches all land on the masked square
  EXPECT_GT(share_equal(d, BBox2i(130, 20, 40, 40), 7, 0), 0.99);
}

TEST(PyramidCorrelator, DebugModeWritesEveryLevel) {
  auto const pair = shifted_pair(200, 160, 4, 0);
  std::filesystem::path const dir = std::filesystem::temp_directory_path() / "vw_pyramid_debug";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  PyramidCorrelator corr(BBox2(-16, -4, 32, 8), Vector2i(9, 9), 1, 1, 1, ABS_DIFF_CORRELATOR, 3);
  corr.set_debug_mode((dir / "dbg-").string());
  corr(pair.left, pair.right, all_valid(200, 160), all_valid(200, 160), NullStereoPreprocessingFilter());
  for (int k = 0; k < 3; ++k) {
    ImageView<uint8> h;
    read_image(h, (dir / ("dbg-level" + std::to_string(k) + "-H.png")).string());
    EXPECT_EQ(h.cols(), (200 + (1 << k) - 1) >> k);
    EXPECT_TRUE(std::filesystem::exists(dir / ("dbg-level" + std::to_string(k) + "-V.png")));
  }
  std::filesystem::remove_all(dir);
}

TEST(PyramidCorrelator, BadInputIsAnArgumentError) {
  EXPECT_THROW(PyramidCorrelator(BBox2(), Vector2i(5, 5)), ArgumentErr);
  EXPECT_THROW(PyramidCorrelator(BBox2(0, 0, 4, 4), Vector2i(0, 5)), ArgumentErr);
  EXPECT_THROW(PyramidCorrelator(BBox2(0, 0, 4, 4), Vector2i(5, 5), 1, 1, 1, CorrelatorType(9)), ArgumentErr);
  PyramidCorrelator corr(BBox2(0, 0, 4, 4), Vector2i(5, 5));
  ImageView<PixelRGB<float>> rgb(20, 20);
  ImageView<float> gray(20, 20);
  EXPECT_THROW(corr(rgb, gray, all_valid(20, 20), all_valid(20, 20), NullStereoPreprocessingFilter()), ArgumentErr);
  EXPECT_THROW(corr(gray, gray, all_valid(20, 19), all_valid(20, 20), NullStereoPreprocessingFilter()), ArgumentErr);
}
