#include <vw/Stereo/Correlate.h>

#include <vw/Core/Exception.h>

#include <gtest/gtest.h>

using namespace vw;

namespace {
using Disparity = ImageView<PixelMask<Vector2f>>;

Disparity constant_disparity(int cols, int rows, float dx, float dy) {
  Disparity d(cols, rows);
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < cols; ++x) d(x, y) = PixelMask<Vector2f>(Vector2f(dx, dy));
  return d;
}
}  // namespace

TEST(Correlate, CostTypesAreUsableUnqualifiedWithTheGuidesNumbers) {
  CorrelatorType type = ABS_DIFF_CORRELATOR;
  EXPECT_EQ(int(type), 0);
  EXPECT_EQ(int(SQR_DIFF_CORRELATOR), 1);
  EXPECT_EQ(int(NORM_XCORR_CORRELATOR), 2);
  EXPECT_EQ(stereo::correlator_type_name(CENSUS_CORRELATOR), "census");
  EXPECT_NO_THROW(stereo::check_correlator_type("test", 4));
  EXPECT_THROW(stereo::check_correlator_type("test", 5), ArgumentErr);
  EXPECT_THROW(stereo::check_correlator_type("test", -1), ArgumentErr);
}

TEST(Correlate, SlogIsTheSignOfTheLaplacianOfGaussian) {
  ImageView<float> im(21, 21);
  im(10, 10) = 100.0f;  // a bright dot: LoG negative on it, positive on its ring
  ImageView<float> const slog = stereo::SlogStereoPreprocessingFilter(1.5)(im);
  ImageView<float> const log = stereo::LogStereoPreprocessingFilter(1.5)(im);
  EXPECT_LT(log(10, 10), 0.0f);
  EXPECT_EQ(slog(10, 10), 0.0f);
  EXPECT_GT(log(10, 14), 0.0f);
  EXPECT_EQ(slog(10, 14), 1.0f);
  static_assert(stereo::SlogStereoPreprocessingFilter::is_binary);
  static_assert(!stereo::LogStereoPreprocessingFilter::is_binary);
}

TEST(Correlate, BlurKeepsAConstantAndNullTakesTheFirstChannel) {
  ImageView<PixelRGB<uint8>> rgb(4, 4);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x) rgb(x, y) = PixelRGB<uint8>(7, 1, 2);
  ImageView<float> const blurred = stereo::BlurStereoPreprocessingFilter(2.0)(rgb);
  ImageView<float> const plain = stereo::NullStereoPreprocessingFilter()(rgb);
  EXPECT_NEAR(blurred(0, 0), 7.0f, 1e-4);
  EXPECT_NEAR(blurred(2, 3), 7.0f, 1e-4);
  EXPECT_EQ(plain(3, 3), 7.0f);
}

TEST(Correlate, ConsistencyKeepsMatchesThatMapBack) {
  Disparity l2r = constant_disparity(8, 4, 2, 0);
  Disparity r2l = constant_disparity(8, 4, -2, 0);
  r2l(5, 1) = PixelMask<Vector2f>(Vector2f(-4, 0));  // (3, 1) maps to (5, 1), which comes back to 1
  EXPECT_EQ(stereo::cross_corr_consistency_check(l2r, r2l, 1.0), 2 * 4 + 1);
  EXPECT_TRUE(l2r(0, 0).valid());
  EXPECT_TRUE(l2r(5, 0).valid());
  EXPECT_FALSE(l2r(3, 1).valid());
  EXPECT_FALSE(l2r(6, 2).valid());   // lands at x = 8, outside the right image
  EXPECT_FALSE(l2r(7, 3).valid());
}

TEST(Correlate, ConsistencyHonoursTheThresholdAndTheOrigin) {
  Disparity r2l = constant_disparity(10, 1, -1.5f, 0);  // 0.5 px off everywhere
  Disparity loose = constant_disparity(4, 1, 1, 0);
  EXPECT_EQ(stereo::cross_corr_consistency_check(loose, r2l, -1.0), 0);   // disabled
  EXPECT_EQ(stereo::cross_corr_consistency_check(loose, r2l, 0.5), 0);
  Disparity tight = constant_disparity(4, 1, 1, 0);
  EXPECT_EQ(stereo::cross_corr_consistency_check(tight, r2l, 0.25), 4);
  // r2l starting at x = 3 of the right image: left x = 0 lands at 1, outside it.
  Disparity shifted = constant_disparity(4, 1, 1, 0);
  EXPECT_EQ(stereo::cross_corr_consistency_check(shifted, r2l, 1.0, Vector2i(3, 0)), 2);
}
