#include <vw/Stereo/OptimizedCorrelator.h>
#include <vw/Stereo/ReferenceCorrelator.h>

#include <vw/Core/Exception.h>
#include <vw/Stereo/tests/BlockMatchSupport.h>

#include <gtest/gtest.h>

using namespace vw;
using namespace vw::stereo;
using namespace vw::stereo::test;

namespace {
using Disparity = ImageView<PixelMask<Vector2f>>;

// The share of correlated interior pixels holding exactly (dx, dy).
double share_exact(Disparity const& d, int dx, int dy, int margin) {
  int hit = 0, n = 0;
  for (int y = margin; y < d.rows() - margin; ++y)
    for (int x = margin; x < d.cols() - margin; ++x) {
      ++n;
      if (d(x, y).valid() && d(x, y).child() == Vector2f(float(dx), float(dy))) ++hit;
    }
  return double(hit) / n;
}
}  // namespace

TEST(OptimizedCorrelator, FindsKnownIntegerShifts) {
  ImageView<float> const left = random_texture(64, 48, 1);
  for (Vector2i shift : {Vector2i(3, 0), Vector2i(-5, 2), Vector2i(4, -3), Vector2i(0, 0)}) {
    ImageView<float> const right = shifted(left, shift.x(), shift.y(), 2);
    OptimizedCorrelator corr(BBox2i(-6, -4, 12, 8), 7, -1.0f, 1.0f);
    Disparity const d = corr(left, right, NullStereoPreprocessingFilter());
    // Away from the borders the window sees only the shifted texture.
    EXPECT_GT(share_exact(d, shift.x(), shift.y(), 12), 0.99) << shift;
  }
}

namespace {
struct Case {
  CorrelatorType type;
  Vector2i kernel;
  BBox2i search;  // inclusive ends
  int blur;
  float score_thr;
};

Disparity reference_of(Case const& c, ImageView<float> const& l, ImageView<float> const& r, double xcorr) {
  ReferenceCorrelator ref(c.search.min().x(), c.search.max().x(), c.search.min().y(), c.search.max().y(),
                          c.kernel.x(), c.kernel.y(), false, xcorr, false, false, false);
  ref.set_correlator_options(c.blur, c.type);
  ref.set_corr_score_threshold(c.score_thr);
  return ref(l, r, NullStereoPreprocessingFilter());
}
OptimizedCorrelator optimized_of(Case const& c, double xcorr) {
  return OptimizedCorrelator(c.search, c.kernel, float(xcorr), c.score_thr, c.blur, c.type);
}
BBox2i range(int x0, int x1, int y0, int y1) { return BBox2i(Vector2i(x0, y0), Vector2i(x1, y1)); }
}  // namespace

// Runs body once per copy of the engine the CPU runs (the baseline, and AVX2 where present).
template <class F> void for_each_engine(F body) {
  for (bool baseline : {false, true}) {
    if (!baseline && !stereo::detail::block_match_has_avx2()) continue;
    SCOPED_TRACE(baseline ? "baseline engine" : "AVX2 engine");
    stereo::detail::set_block_match_baseline(baseline);
    body();
  }
  stereo::detail::set_block_match_baseline(false);
}

// Random textures (partly correlated: the right image is the left shifted, plus noise) so the
// matches are neither all trivial nor all ties.
TEST(OptimizedCorrelator, EqualsTheReferenceForEveryCostKernelAndSearch) {
  for_each_engine([] {
  ImageView<float> const left = random_texture(41, 33, 7);
  ImageView<float> right = shifted(left, -2, 1, 8);
  ImageView<float> const noise = random_texture(41, 33, 9);
  for (int y = 0; y < right.rows(); ++y)
    for (int x = 0; x < right.cols(); ++x) right(x, y) = 0.8f * right(x, y) + 0.2f * noise(x, y);
  std::vector<Case> const cases = {
      {ABS_DIFF_CORRELATOR, Vector2i(5, 5), range(-4, 3, -2, 2), 1, 1.0f},
      {ABS_DIFF_CORRELATOR, Vector2i(7, 3), range(-5, 0, 0, 0), 1, 1.0f},  // non-square, even width (6)
      {ABS_DIFF_CORRELATOR, Vector2i(4, 6), range(-3, 4, -1, 2), 3, 1.2f},  // even kernel, blur
      {SQR_DIFF_CORRELATOR, Vector2i(5, 3), range(-4, 1, -1, 1), 1, 1.1f},
      {SQR_DIFF_CORRELATOR, Vector2i(3, 5), range(-2, 2, 0, 0), 2, 1.0f},
      {NORM_XCORR_CORRELATOR, Vector2i(5, 5), range(-4, 2, -1, 1), 1, 1.0f},
      {NORM_XCORR_CORRELATOR, Vector2i(6, 4), range(-3, 0, 0, 0), 3, 1.05f},
      {CENSUS_CORRELATOR, Vector2i(5, 5), range(-4, 3, -2, 1), 1, 1.0f},
      {CENSUS_CORRELATOR, Vector2i(7, 5), range(-6, 0, 0, 0), 3, 1.1f},
      {TERNARY_CENSUS_CORRELATOR, Vector2i(5, 3), range(-3, 3, -1, 1), 1, 1.05f},
      {TERNARY_CENSUS_CORRELATOR, Vector2i(3, 3), range(-5, 0, 0, 0), 1, 1.0f},
  };
  for (Case const& c : cases) {
    for (double xcorr : {-1.0, 0.0}) {
      SCOPED_TRACE(::testing::Message() << correlator_type_name(c.type) << " kernel " << c.kernel << " search "
                                        << c.search << " blur " << c.blur << " score " << c.score_thr << " lr "
                                        << xcorr);
      Disparity const ref = reference_of(c, left, right, xcorr);
      Disparity const opt = optimized_of(c, xcorr)(left, right, NullStereoPreprocessingFilter());
      EXPECT_EQ(count_differences(ref, opt), 0);
      int valid = 0;
      for (int y = 0; y < ref.rows(); ++y)
        for (int x = 0; x < ref.cols(); ++x) valid += ref(x, y).valid();
      EXPECT_GT(valid, 50);  // the comparison is not between two empty maps
    }
  }
  });
}

TEST(OptimizedCorrelator, BitImagePathEqualsTheFloatAbsDiffPath) {
  ImageView<float> const left = random_texture(60, 40, 11);
  ImageView<float> const right = shifted(left, -4, 1, 12);
  SlogStereoPreprocessingFilter const slog(1.0);
  for (Vector2i kernel : {Vector2i(7, 7), Vector2i(9, 5), Vector2i(6, 20)}) {
    for (int blur : {1, 3}) {
      SCOPED_TRACE(::testing::Message() << "kernel " << kernel << " blur " << blur);
      OptimizedCorrelator bits(BBox2i(Vector2i(-7, -2), Vector2i(1, 2)), kernel, 1.0f, 1.1f, blur);
      OptimizedCorrelator plain = bits;
      bits.set_bit_image(BitImageMode::On);
      plain.set_bit_image(BitImageMode::Off);
      Disparity const a = bits(left, right, slog), b = plain(left, right, slog);
      EXPECT_EQ(count_differences(a, b), 0);
      EXPECT_GT(share_exact(a, -4, 1, 16), 0.9);
      ReferenceCorrelator ref(-7, 1, -2, 2, kernel.x(), kernel.y(), false, 1.0, false, false, false);
      ref.set_correlator_options(blur, ABS_DIFF_CORRELATOR);
      ref.set_corr_score_threshold(1.1f);
      EXPECT_EQ(count_differences(a, ref(left, right, slog)), 0);
    }
  }
  // Forcing the bit path on images that are not 0/1, or on another cost, is refused.
  OptimizedCorrelator forced(BBox2i(-4, 0, 4, 0), 5, -1.0f, 1.0f);
  forced.set_bit_image(BitImageMode::On);
  EXPECT_THROW(forced(left, right, NullStereoPreprocessingFilter()), ArgumentErr);
  OptimizedCorrelator census(BBox2i(-4, 0, 4, 0), 5, -1.0f, 1.0f, 1, CENSUS_CORRELATOR);
  census.set_bit_image(BitImageMode::On);
  EXPECT_THROW(census(left, right, slog), ArgumentErr);
}

TEST(OptimizedCorrelator, LeftRightCheckRejectsOccludedMatches) {
  // The right image is the left shifted by −5 except a band where it shows fresh texture: the
  // left pixels seen there have no true match; the check must remove most of them.
  ImageView<float> const left = random_texture(80, 40, 21);
  ImageView<float> right = shifted(left, -5, 0, 22);
  ImageView<float> const fresh = random_texture(80, 40, 23);
  for (int y = 0; y < 40; ++y)
    for (int x = 30; x < 40; ++x) right(x, y) = fresh(x, y);
  BBox2i const search(-8, 0, 8, 0);
  Disparity const off = OptimizedCorrelator(search, 5, -1.0f, 1.0f)(left, right, NullStereoPreprocessingFilter());
  Disparity const on = OptimizedCorrelator(search, 5, 0.0f, 1.0f)(left, right, NullStereoPreprocessingFilter());
  int wrong_off = 0, wrong_on = 0, right_on = 0;
  for (int y = 2; y < 38; ++y)
    for (int x = 10; x < 78; ++x) {
      bool const good_off = off(x, y).valid() && off(x, y).child() == Vector2f(-5, 0);
      bool const good_on = on(x, y).valid() && on(x, y).child() == Vector2f(-5, 0);
      wrong_off += off(x, y).valid() && !good_off;
      wrong_on += on(x, y).valid() && !good_on;
      right_on += good_on;
    }
  EXPECT_GT(wrong_off, 100);           // without the check the occluded band matches somewhere
  EXPECT_LT(wrong_on, wrong_off / 3);   // with it, most go (a random match is consistent by chance)
  EXPECT_GT(right_on, 36 * 50);        // and the true matches stay
  // The reference applies the same check.
  ReferenceCorrelator ref(-8, 0, 0, 0, 5, 5, false, 0.0, false, false, false);
  EXPECT_EQ(count_differences(on, ref(left, right, NullStereoPreprocessingFilter())), 0);
}

TEST(OptimizedCorrelator, MasksInvalidateLeftPixelsAndMatchesIntoTheRightMask) {
  ImageView<float> const left = random_texture(50, 30, 31);
  ImageView<float> const right = shifted(left, 3, 0, 32);
  ImageView<uint8> lmask(50, 30), rmask(50, 30);
  for (int y = 0; y < 30; ++y)
    for (int x = 0; x < 50; ++x) {
      lmask(x, y) = (x >= 10 && x < 14) ? 0 : 255;
      rmask(x, y) = (x >= 30 && x < 33) ? 0 : 1;
    }
  OptimizedCorrelator corr(BBox2i(0, 0, 6, 0), 5, -1.0f, 1.0f);
  Disparity const d = corr(left, right, lmask, rmask, NullStereoPreprocessingFilter());
  Disparity const free = corr(left, right, NullStereoPreprocessingFilter());
  for (int y = 2; y < 28; ++y)
    for (int x = 2; x < 42; ++x) {
      ASSERT_TRUE(free(x, y).valid()) << x << "," << y;
      bool const masked = (x >= 10 && x < 14) || (x + 3 >= 30 && x + 3 < 33);
      EXPECT_EQ(d(x, y).valid(), !masked) << x << "," << y;
    }
  ReferenceCorrelator ref(0, 6, 0, 0, 5, 5, false, -1.0, false, false, false);
  EXPECT_EQ(count_differences(d, ref(left, right, lmask, rmask, NullStereoPreprocessingFilter())), 0);
}

TEST(OptimizedCorrelator, SameResultForAnyThreadCount) {
  ImageView<float> const left = random_texture(200, 150, 41);
  ImageView<float> const right = shifted(left, -6, 1, 42);
  OptimizedCorrelator corr(BBox2i(-9, -2, 10, 3), Vector2i(7, 5), 1.0f, 1.05f, 3, CENSUS_CORRELATOR);
  corr.set_threads(1);
  Disparity const one = corr(left, right, NullStereoPreprocessingFilter());
  EXPECT_GT(share_exact(one, -6, 1, 20), 0.99);
  for (int threads : {2, 3, 8}) {
    corr.set_threads(threads);
    EXPECT_EQ(count_differences(one, corr(left, right, NullStereoPreprocessingFilter())), 0) << threads;
  }
}

TEST(OptimizedCorrelator, RejectsBadInputWithArgumentErr) {
  ImageView<float> const a(20, 20), b(21, 20);
  OptimizedCorrelator corr(BBox2i(-2, 0, 2, 0), 3, -1.0f, 1.0f);
  EXPECT_THROW(corr(a, b, NullStereoPreprocessingFilter()), ArgumentErr);
  ImageView<PixelRGB<float>> const rgb(20, 20);
  EXPECT_THROW(corr(rgb, rgb, NullStereoPreprocessingFilter()), ArgumentErr);
  ImageView<uint8> const small_mask(10, 10);
  EXPECT_THROW(corr(a, a, small_mask, small_mask, NullStereoPreprocessingFilter()), ArgumentErr);
  EXPECT_THROW(OptimizedCorrelator(BBox2i(2, 0, -4, 0), 3, -1.0f, 1.0f), ArgumentErr);  // max < min
  EXPECT_THROW(OptimizedCorrelator(BBox2i(-2, 0, 2, 0), 0, -1.0f, 1.0f), ArgumentErr);
  EXPECT_THROW(OptimizedCorrelator(BBox2i(-2, 0, 2, 0), 3, -1.0f, 1.0f, 0), ArgumentErr);
  EXPECT_THROW(OptimizedCorrelator(BBox2i(-2, 0, 2, 0), 3, -1.0f, 1.0f, 1, CorrelatorType(7)), ArgumentErr);
  OptimizedCorrelator census(BBox2i(-2, 0, 2, 0), 3, -1.0f, 1.0f, 1, CENSUS_CORRELATOR);
  EXPECT_THROW(census.set_census_window(Vector2i(4, 3)), ArgumentErr);
  EXPECT_THROW(ReferenceCorrelator(0, 4, 0, 0, 3, 3, false, 1.0, false, false, false)(a, b, NullStereoPreprocessingFilter()),
               ArgumentErr);
}

// A search wider than the vector loops (32 or more disparities), so the vectorized column
// updates and minimum search run, with ranges that are not a multiple of the vector width.
TEST(OptimizedCorrelator, EqualsTheReferenceOnWideSearches) {
  for_each_engine([] {
  ImageView<float> const left = random_texture(150, 22, 51);
  ImageView<float> const right = shifted(left, -37, 0, 52);
  struct Wide {
    CorrelatorType type;
    bool slog;
    BBox2i search;
  };
  for (Wide const& c : {Wide{CENSUS_CORRELATOR, false, range(-70, 3, 0, 0)}, Wide{ABS_DIFF_CORRELATOR, true, range(-66, 0, 0, 0)},
                        Wide{ABS_DIFF_CORRELATOR, false, range(-45, 0, -1, 1)},
                        Wide{TERNARY_CENSUS_CORRELATOR, false, range(-40, -3, 0, 0)}}) {
    SCOPED_TRACE(::testing::Message() << correlator_type_name(c.type) << (c.slog ? " slog" : "") << " " << c.search);
    ImageView<float> l = left, r = right;
    if (c.slog) l = SlogStereoPreprocessingFilter(1.0)(left), r = SlogStereoPreprocessingFilter(1.0)(right);
    Case const k{c.type, Vector2i(5, 3), c.search, 1, 1.02f};
    Disparity const ref = reference_of(k, l, r, -1.0);
    Disparity const opt = optimized_of(k, -1.0)(l, r, NullStereoPreprocessingFilter());
    EXPECT_EQ(count_differences(ref, opt), 0);
    EXPECT_GT(share_exact(opt, -37, 0, 0), 0.3);
  }
  });
}
