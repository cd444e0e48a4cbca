#include <vw/Stereo/ReferenceCorrelator.h>

#include <vw/Core/Exception.h>
#include <vw/Stereo/tests/BlockMatchSupport.h>

#include <gtest/gtest.h>

using namespace vw;
using namespace vw::stereo;
using namespace vw::stereo::test;

namespace {
using Disparity = ImageView<PixelMask<Vector2f>>;
}

TEST(ReferenceCorrelator, FindsKnownShiftsAndLeavesTheBorderInvalid) {
  ImageView<float> const left = random_texture(40, 30, 3);
  for (Vector2i shift : {Vector2i(-4, 0), Vector2i(2, -1), Vector2i(0, 3)}) {
    ImageView<float> const right = shifted(left, shift.x(), shift.y(), 4);
    ReferenceCorrelator corr(-5, 3, -2, 3, 5, 5, false, -1.0, false, false, false);
    Disparity const d = corr(left, right, NullStereoPreprocessingFilter());
    for (int y = 0; y < 30; ++y)
      for (int x = 0; x < 40; ++x) {
        bool const border = x < 2 || y < 2 || x > 37 || y > 27;  // the 5×5 kernel does not fit
        if (border) {
          EXPECT_FALSE(d(x, y).valid()) << x << "," << y;
          continue;
        }
        // Inside, where the shifted window is all in the right image, the true shift wins.
        int const xr = x + shift.x(), yr = y + shift.y();
        if (xr < 4 || yr < 4 || xr > 35 || yr > 25) continue;
        ASSERT_TRUE(d(x, y).valid()) << x << "," << y;
        EXPECT_EQ(d(x, y).child(), Vector2f(float(shift.x()), float(shift.y()))) << x << "," << y;
      }
  }
}

TEST(ReferenceCorrelator, FlatImagesGiveNoMatchAndTheScoreThresholdRejectsAmbiguity) {
  ImageView<float> flat(20, 20);
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 20; ++x) flat(x, y) = 0.5f;
  ReferenceCorrelator corr(-2, 2, 0, 0, 3, 3, false, -1.0, false, false, false);
  Disparity const d = corr(flat, flat, NullStereoPreprocessingFilter());
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 20; ++x) EXPECT_FALSE(d(x, y).valid());  // every candidate costs the same
  // Stripes of period 3: the disparities 0 and ±3 match equally well; a threshold above 1
  // rejects them all, 1 keeps the first minimum (dx = −3).
  ImageView<float> stripes(30, 10);
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 30; ++x) stripes(x, y) = float(x % 3);
  ReferenceCorrelator wide(-3, 3, 0, 0, 3, 3, false, -1.0, false, false, false);
  EXPECT_EQ(wide(stripes, stripes, NullStereoPreprocessingFilter())(15, 5).child(), Vector2f(-3, 0));
  wide.set_corr_score_threshold(1.5f);
  EXPECT_FALSE(wide(stripes, stripes, NullStereoPreprocessingFilter())(15, 5).valid());
}

TEST(ReferenceCorrelator, KeepsTheSubpixelFlagsAndRejectsBadArguments) {
  ReferenceCorrelator corr(-5, 5, -1, 1, 7, 5, false, 2.0, true, false, true);
  EXPECT_TRUE(corr.do_h_subpixel());
  EXPECT_FALSE(corr.do_v_subpixel());
  EXPECT_TRUE(corr.do_affine_subpixel());
  EXPECT_EQ(corr.params().search.min(), Vector2i(-5, -1));
  EXPECT_EQ(corr.params().search.max(), Vector2i(5, 1));
  EXPECT_THROW(ReferenceCorrelator(5, -5, 0, 0, 3, 3, false, 1.0, false, false, false), ArgumentErr);
  EXPECT_THROW(ReferenceCorrelator(0, 5, 0, 0, 0, 3, false, 1.0, false, false, false), ArgumentErr);
  EXPECT_THROW(corr.set_correlator_options(0, ABS_DIFF_CORRELATOR), ArgumentErr);
  EXPECT_THROW(corr.set_census_window(Vector2i(9, 9)), ArgumentErr);  // 80 neighbours > 64
  ImageView<PixelRGB<float>> const rgb(10, 10);
  EXPECT_THROW(corr(rgb, rgb, NullStereoPreprocessingFilter()), ArgumentErr);
}
