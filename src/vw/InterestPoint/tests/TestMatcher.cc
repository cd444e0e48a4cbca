// The matchers of Matcher.h: known answers on hand-placed descriptors (the ratio test on
// distances, constraints, bidirectional matching), synthetic correspondences among
// distractors, the KD-tree and brute-force matchers agreeing, and remove_duplicates.
#include <vw/InterestPoint/Matcher.h>

#include <vw/Core/Exception.h>
#include <vw/Image/RowKernels.h>  // detail::set_row_kernel_target: Highway's target for the process

#include <gtest/gtest.h>

#include <cmath>
#include <list>
#include <random>
#include <vector>

using namespace vw;
using namespace vw::ip;

namespace {

InterestPoint pt(std::vector<float> const& desc, float x = 0, float y = 0, float scale = 1, float ori = 0) {
  InterestPoint p(x, y, scale, 0, ori);
  p.descriptor = Vector<float>(desc.size(), desc.data());
  return p;
}

/// The matches of both matchers, checked equal; returned as index pairs.
template <class Metric = L2NormMetric, class Constraint = NullConstraint>
MatchIndices both(std::vector<InterestPoint> const& a, std::vector<InterestPoint> const& b, double threshold,
                  bool bidirectional = false, Constraint constraint = Constraint()) {
  InterestPointMatcher<Metric, Constraint> kd(threshold, Metric(), constraint);
  InterestPointMatcherSimple<Metric, Constraint> bf(threshold, Metric(), constraint);
  MatchIndices const m = kd.match_indices(a, b, bidirectional);
  EXPECT_EQ(bf.match_indices(a, b, bidirectional), m);
  return m;
}

/// A unit vector of n random values, and one at distance about `noise` from it.
std::vector<float> random_unit(std::mt19937& rng, int n) {
  std::normal_distribution<float> g(0, 1);
  std::vector<float> v(n);
  double s = 0;
  for (auto& x : v) x = g(rng), s += x * x;
  for (auto& x : v) x = float(x / std::sqrt(s));
  return v;
}
std::vector<float> perturbed(std::mt19937& rng, std::vector<float> v, float noise) {
  std::normal_distribution<float> g(0, noise / std::sqrt(float(v.size())));
  for (auto& x : v) x += g(rng);
  return v;
}

/// Graf-like data: n2 train descriptors; the first `pairs` queries are noisy copies of
/// train descriptors 3k + 1, the rest random distractors.
void correspondences(int pairs, int distractors, int n2, int dims, std::vector<InterestPoint>& a,
                     std::vector<InterestPoint>& b, unsigned seed = 1) {
  ASSERT_GT(n2, 3 * (pairs - 1) + 1);
  std::mt19937 rng(seed);
  b.clear(), a.clear();
  for (int j = 0; j < n2; ++j) b.push_back(pt(random_unit(rng, dims), float(j), float(2 * j)));
  for (int k = 0; k < pairs; ++k) a.push_back(pt(perturbed(rng, std::vector<float>(b[3 * k + 1].begin(), b[3 * k + 1].end()), 0.2f), float(k)));
  for (int k = 0; k < distractors; ++k) a.push_back(pt(random_unit(rng, dims), float(pairs + k)));
}

} // namespace

TEST(Matcher, RatioTestIsOnDistancesNotSquares) {
  std::vector<InterestPoint> const a{pt({0})};
  std::vector<InterestPoint> const b{pt({1.0f}), pt({0.7f})};
  // d1 / d2 = 0.7, its square 0.49: a threshold of 0.6 rejects the pair on distances.
  EXPECT_TRUE(both(a, b, 0.6).empty());
  EXPECT_EQ(both(a, b, 0.75), (MatchIndices{{0, 1}}));
  // Strict: d1 == threshold * d2 is no match.
  std::vector<InterestPoint> const c{pt({0.5f}), pt({1.0f})};
  EXPECT_TRUE(both(a, c, 0.5).empty());
  EXPECT_EQ(both(a, c, 0.5001), (MatchIndices{{0, 0}}));
}

TEST(Matcher, AnEqualSecondNeighbourIsNoMatch) {
  std::vector<InterestPoint> const a{pt({0, 0})};
  EXPECT_TRUE(both(a, {pt({1, 0}), pt({0, 1})}, 0.99).empty());
  // One candidate only: no ratio to test, no match.
  EXPECT_TRUE(both(a, {pt({0.1f, 0})}, 0.99).empty());
  EXPECT_TRUE(both({}, {pt({0.1f, 0})}, 0.99).empty());
  EXPECT_TRUE(both(a, {}, 0.99).empty());
}

TEST(Matcher, FindsKnownCorrespondencesAmongDistractors) {
  std::vector<InterestPoint> a, b;
  correspondences(100, 60, 400, 128, a, b);
  MatchIndices const m = both(a, b, 0.8);
  MatchIndices expect;
  for (std::size_t k = 0; k < 100; ++k) expect.emplace_back(k, 3 * k + 1);
  EXPECT_EQ(m, expect);  // every noisy copy found, no distractor matched

  InterestPointMatcher<> matcher(0.8);
  std::vector<InterestPoint> m1, m2;
  matcher(a, b, m1, m2);
  ASSERT_EQ(m1.size(), 100u);
  EXPECT_FLOAT_EQ(m1[7].x, 7.0f);
  EXPECT_FLOAT_EQ(m2[7].x, 22.0f);
  // Lists in, lists out.
  std::list<InterestPoint> const la(a.begin(), a.end()), lb(b.begin(), b.end());
  InterestPointList l1, l2;
  InterestPointMatcherSimple<>(0.8)(la, lb, l1, l2);
  ASSERT_EQ(l1.size(), 100u);
  EXPECT_FLOAT_EQ(std::next(l2.begin(), 7)->x, 22.0f);
}

TEST(Matcher, KDTreeAndBruteForceAgreeOnSiftLikeData) {
  std::vector<InterestPoint> a, b;
  correspondences(300, 400, 1000, 128, a, b, 5);
  for (bool bidirectional : {false, true}) {
    SCOPED_TRACE(bidirectional);
    InterestPointMatcher<> kd(0.8);
    InterestPointMatcherSimple<> bf(0.8);
    bf.set_num_threads(1);
    MatchIndices const m = kd.match_indices(a, b, bidirectional);
    EXPECT_GE(m.size(), 295u);
    EXPECT_EQ(bf.match_indices(a, b, bidirectional), m);
    bf.set_num_threads(2);
    EXPECT_EQ(bf.match_indices(a, b, bidirectional), m);
    kd.set_num_threads(1);
    EXPECT_EQ(kd.match_indices(a, b, bidirectional), m);
  }
}

TEST(Matcher, BruteForceKernelAgreesOnEveryInstructionSet) {
  std::vector<InterestPoint> a, b;
  correspondences(100, 150, 333, 128, a, b, 13);
  MatchIndices const expect = InterestPointMatcher<>(0.8).match_indices(a, b);
  EXPECT_GE(expect.size(), 98u);
  std::vector<std::string> const targets = vw::detail::row_kernel_targets();
  EXPECT_FALSE(targets.empty());
  for (std::string const& target : targets) {
    SCOPED_TRACE(target);
    vw::detail::set_row_kernel_target(target);
    EXPECT_EQ(InterestPointMatcherSimple<>(0.8).match_indices(a, b), expect);
  }
  vw::detail::set_row_kernel_target("");
}

TEST(Matcher, AgreeOnTiesAndOddSizes) {
  // Equal descriptors in the train set, and sizes that leave partial SIMD panels and blocks.
  std::mt19937 rng(3);
  std::vector<InterestPoint> b;
  for (int j = 0; j < 37; ++j) b.push_back(pt(random_unit(rng, 5)));
  b[20] = b[3];  // a query near b[3] has an equal second neighbour: no match
  std::vector<InterestPoint> a;
  for (int k = 0; k < 67; ++k) a.push_back(pt(perturbed(rng, std::vector<float>(b[k % 37].begin(), b[k % 37].end()), 0.01f)));
  MatchIndices const m = both(a, b, 0.7);
  for (auto const& [i, j] : m) {
    EXPECT_EQ(j, i % 37);
    EXPECT_NE(j, 3u);
    EXPECT_NE(j, 20u);
  }
  EXPECT_GE(m.size(), 55u);
}

TEST(Matcher, ConstraintsChooseAmongAllowedPoints) {
  std::vector<InterestPoint> const a{pt({0}, 10, 10, 1.0f, 3.1f)};
  // The nearest has twice the scale; the next two are allowed.
  std::vector<InterestPoint> const b{pt({0.1f}, 10, 10, 2.0f, 3.1f), pt({0.3f}, 200, 10, 1.05f, -3.1f),
                                     pt({1.0f}, 12, 10, 1.0f, 3.1f)};
  EXPECT_EQ(both(a, b, 0.5), (MatchIndices{{0, 0}}));
  // Orientations 3.1 and -3.1 differ by 0.083 across the wrap: allowed.
  EXPECT_EQ(both<L2NormMetric>(a, b, 0.5, false, ScaleOrientationConstraint()), (MatchIndices{{0, 1}}));
  EXPECT_TRUE(both<L2NormMetric>(a, b, 0.5, false, ScaleOrientationConstraint(0.9, 1.1, -0.05, 0.05)).empty());
  // Positions: b[1] is 190 pixels away; b[0] and b[2] within 5.
  EXPECT_EQ(both<L2NormMetric>(a, b, 0.5, false, PositionConstraint(5)), (MatchIndices{{0, 0}}));
  EXPECT_EQ(both<L2NormMetric>(a, b, 0.9, false, PositionConstraint(5, Vector2(190, 0))), MatchIndices{});
  // Only one allowed candidate: no match.
  EXPECT_TRUE(both<L2NormMetric>(a, b, 0.9, false, PositionConstraint(1)).empty());

  ScaleOrientationConstraint const c;
  EXPECT_TRUE(c(pt({}, 0, 0, 2.0f, 0.0f), pt({}, 0, 0, 2.19f, 0.09f)));
  EXPECT_TRUE(c(pt({}, 0, 0, 2.0f, 0.0f), pt({}, 0, 0, 1.81f, -0.09f)));
  EXPECT_FALSE(c(pt({}, 0, 0, 2.0f, 0.0f), pt({}, 0, 0, 2.21f, 0.0f)));
  EXPECT_FALSE(c(pt({}, 0, 0, 2.0f, 0.0f), pt({}, 0, 0, 2.0f, -0.11f)));
}

TEST(Matcher, ConstraintsAtScaleAgree) {
  std::vector<InterestPoint> a, b;
  correspondences(300, 300, 900, 32, a, b, 9);
  // Keep the pairs' positions close and put the distractors' partners far away.
  for (std::size_t k = 0; k < a.size(); ++k) a[k].x = k < 300 ? float(3 * k + 1) : -1000.0f, a[k].y = 2 * a[k].x;
  MatchIndices const m = both<L2NormMetric>(a, b, 0.8, false, PositionConstraint(30));
  EXPECT_GE(m.size(), 295u);
  for (auto const& [i, j] : m) EXPECT_EQ(j, 3 * i + 1);
}

TEST(Matcher, BidirectionalKeepsMutualMatches) {
  std::vector<InterestPoint> const a{pt({0}), pt({0.05f})};
  std::vector<InterestPoint> const b{pt({0.06f}), pt({5})};
  EXPECT_EQ(both(a, b, 0.5), (MatchIndices{{0, 0}, {1, 0}}));
  EXPECT_EQ(both(a, b, 0.5, true), (MatchIndices{{1, 0}}));
  // The reverse match must pass the ratio test too: b[0] is 0.01 from a[1] and 0.012 from a[0].
  std::vector<InterestPoint> const c{pt({0.048f}), pt({0.05f})};
  EXPECT_EQ(both(c, {pt({0.06f}), pt({5})}, 0.5).size(), 2u);
  EXPECT_TRUE(both(c, {pt({0.06f}), pt({5})}, 0.5, true).empty());
}

namespace {
struct L1Metric {
  double operator()(InterestPoint const& a, InterestPoint const& b) const {
    double s = 0;
    for (std::size_t i = 0; i < a.size(); ++i) s += std::abs(double(a.descriptor[i]) - double(b.descriptor[i]));
    return s;
  }
};
} // namespace

TEST(Matcher, OtherMetricsCompareEveryPair) {
  // L2: (1, 1) is nearer to the origin (1.41) than (1.6, 0); L1 says the reverse (2 > 1.6).
  std::vector<InterestPoint> const a{pt({0, 0})};
  std::vector<InterestPoint> const b{pt({1, 1}), pt({1.6f, 0}), pt({10, 10})};
  EXPECT_EQ(both(a, b, 0.95), (MatchIndices{{0, 0}}));
  EXPECT_EQ(both<L1Metric>(a, b, 0.95), (MatchIndices{{0, 1}}));
}

TEST(Matcher, RefusesDescriptorsOfDifferentLengths) {
  InterestPointMatcher<> kd;
  EXPECT_THROW(kd.match_indices(std::vector<InterestPoint>{pt({0, 1})}, std::vector<InterestPoint>{pt({0}), pt({1})}),
               ArgumentErr);
  InterestPointMatcherSimple<> bf;
  EXPECT_THROW(bf.match_indices(std::vector<InterestPoint>{pt({}), pt({})}, std::vector<InterestPoint>{pt({}), pt({})}),
               ArgumentErr);
}

TEST(Matcher, ReportsProgress) {
  std::vector<InterestPoint> a, b;
  correspondences(10, 10, 50, 64, a, b);
  ProgressCallback progress;
  std::vector<InterestPoint> m1, m2;
  InterestPointMatcher<>(0.8)(a, b, m1, m2, true, progress);
  EXPECT_DOUBLE_EQ(progress.progress(), 1.0);
  EXPECT_EQ(m1.size(), 10u);
}

TEST(Matcher, RemoveDuplicatesDropsRepeatedPairs) {
  std::vector<InterestPoint> m1{pt({}, 1, 1), pt({}, 2, 2), pt({}, 1, 1, 3.0f), pt({}, 1, 1), pt({}, -0.0f, 0)};
  std::vector<InterestPoint> m2{pt({}, 5, 5), pt({}, 6, 6), pt({}, 5, 5), pt({}, 7, 7), pt({}, 0, 0)};
  m1.push_back(pt({}, 0, 0)), m2.push_back(pt({}, 0, 0));  // same as the pair before (-0 == 0)
  remove_duplicates(m1, m2);
  ASSERT_EQ(m1.size(), 4u);
  ASSERT_EQ(m2.size(), 4u);
  EXPECT_FLOAT_EQ(m1[0].x, 1); EXPECT_FLOAT_EQ(m2[0].x, 5);
  EXPECT_FLOAT_EQ(m1[1].x, 2); EXPECT_FLOAT_EQ(m2[1].x, 6);
  EXPECT_FLOAT_EQ(m1[2].x, 1); EXPECT_FLOAT_EQ(m2[2].x, 7);  // same first point, other partner
  EXPECT_FLOAT_EQ(m1[3].x, 0);
  EXPECT_FLOAT_EQ(m1[0].scale, 1.0f);  // the first of the repeated pairs is kept

  InterestPointList l1{pt({}, 1, 1), pt({}, 1, 1)}, l2{pt({}, 2, 2), pt({}, 2, 2)};
  remove_duplicates(l1, l2);
  EXPECT_EQ(l1.size(), 1u);
  std::vector<InterestPoint> one(1), two(2);
  EXPECT_THROW(remove_duplicates(one, two), ArgumentErr);
}

// Run by the tsan preset too (the suite name ends in Concurrency): the parallel search writes
// each query's result in its own place and reads shared data only.
TEST(MatcherConcurrency, SameMatchesOnAnyThreadCount) {
  std::vector<InterestPoint> a, b;
  correspondences(60, 140, 300, 32, a, b, 21);
  for (bool bidirectional : {false, true}) {
    InterestPointMatcher<> kd(0.8);
    InterestPointMatcherSimple<> bf(0.8);
    kd.set_num_threads(1);
    MatchIndices const serial = kd.match_indices(a, b, bidirectional);
    EXPECT_GE(serial.size(), 58u);
    for (int threads : {2, 4}) {
      kd.set_num_threads(threads), bf.set_num_threads(threads);
      EXPECT_EQ(kd.match_indices(a, b, bidirectional), serial);
      EXPECT_EQ(bf.match_indices(a, b, bidirectional), serial);
    }
  }
}
