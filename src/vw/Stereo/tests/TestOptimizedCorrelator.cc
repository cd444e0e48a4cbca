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

// Random textures (partly correlated: the right image is the left shifted, plus noise) so the
// matches are neither all trivial nor all ties.
TEST(OptimizedCorrelator, EqualsTheReferenceForEveryCostKernelAndSearch) {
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
}
