// Tests of vw/Math/RANSAC.h: a known homography recovered from matches with 40 % outliers
// (the inlier set exactly the true one), reproducibility under a seed, the sampling rules
// (distinct samples, exhaustive for small sets, the adaptive stop), the errors, and the
// guide's two listings of §11.7 as written.
#include <vw/Math/Geometry.h>
#include <vw/Math/RANSAC.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "FitTestData.h"

using namespace vw;
using vw::test::known_homography;
using vw::test::Matches;
using vw::test::max_map_difference;

namespace {

using HomographyRansac =
    math::RandomSampleConsensus<math::HomographyFittingFunctor, math::InterestPointErrorMetric>;

HomographyRansac homography_ransac(double threshold) {
  return HomographyRansac(math::HomographyFittingFunctor(), math::InterestPointErrorMetric(), threshold);
}

template <class F> std::string ransac_error(F f) {
  try {
    f();
  } catch (math::RANSACErr const& e) {
    return e.message();
  }
  return "no RANSACErr";
}

// A homography functor that records the samples it is given (the minimal ones), as the
// sets of their first coordinates (unique in the tests' data).
struct RecordingFit {
  std::shared_ptr<std::vector<std::vector<double>>> samples =
      std::make_shared<std::vector<std::vector<double>>>();
  template <class C> Matrix<double> operator()(C const& p1, C const& p2) const {
    std::vector<double> xs;
    for (auto const& p : p1) xs.push_back(p(0));
    samples->push_back(xs);
    return math::HomographyFittingFunctor()(p1, p2);
  }
  template <class C> std::size_t min_elements_needed_for_fit(C const&) const { return 4; }
};

// The interest point metric called pair by pair (not the vectorized path).
struct PlainMetric {
  double operator()(Matrix<double> const& H, Vector3 const& p1, Vector3 const& p2) const {
    return math::InterestPointErrorMetric()(H, p1, p2);
  }
};

} // namespace

TEST(RANSAC, HomographyWithFortyPercentOutliers) {
  Matrix3x3 const H = known_homography();
  Matches const m = vw::test::matches(H, 700, 0.4, 0.3, 1);
  ASSERT_EQ(m.truth.size(), 420u);
  auto const ransac = homography_ransac(3.0);
  math::RANSACResult const r = ransac.run(m.p1, m.p2);
  EXPECT_EQ(r.inliers, m.truth);
  EXPECT_EQ(ransac.inlier_indices(r.H, m.p1, m.p2), m.truth);
  EXPECT_LT(max_map_difference(Matrix3x3(r.H), H), 0.2);
  // The adaptive stop: (1 - 0.6^4)^k <= 1e-3 needs k >= 50 at the true inlier ratio; the
  // first good sample brings the estimate close to it.
  EXPECT_GE(r.iterations, 4);
  EXPECT_LE(r.iterations, 200);
  // operator() returns the same transform.
  Matrix<double> const H2 = ransac(m.p1, m.p2);
  EXPECT_EQ(H2, r.H);
}

TEST(RANSAC, SeedReproducibility) {
  Matches const m = vw::test::matches(known_homography(), 300, 0.4, 0.5, 2);
  auto a = homography_ransac(2.0), b = homography_ransac(2.0);
  EXPECT_EQ(a.seed(), HomographyRansac::default_seed);
  math::RANSACResult const ra = a.run(m.p1, m.p2), rb = b.run(m.p1, m.p2);
  EXPECT_EQ(ra.H, rb.H);  // bit for bit
  EXPECT_EQ(ra.iterations, rb.iterations);
  EXPECT_EQ(a.run(m.p1, m.p2).H, ra.H);  // each call restarts from the seed
  // Another seed draws other samples (so other fits are tried) and still finds the inliers.
  RecordingFit rec1, rec2;
  math::RandomSampleConsensus<RecordingFit, math::InterestPointErrorMetric> s1(rec1, {}, 3.0), s2(rec2, {}, 3.0);
  s2.set_seed(12345);
  auto const r1 = s1.run(m.p1, m.p2, 20), r2 = s2.run(m.p1, m.p2, 20);
  EXPECT_NE(rec1.samples->front(), rec2.samples->front());
  EXPECT_EQ(r1.inliers, m.truth);
  EXPECT_EQ(r2.inliers, m.truth);
}

TEST(RANSAC, SamplesAreDistinct) {
  Matches const m = vw::test::matches(known_homography(), 40, 0.4, 0.3, 3);
  RecordingFit rec;
  math::RandomSampleConsensus<RecordingFit, math::InterestPointErrorMetric> ransac(rec, {}, 2.0);
  auto const r = ransac.run(m.p1, m.p2, 500);
  EXPECT_EQ(r.iterations, 500);
  std::set<std::vector<double>> seen;
  std::size_t minimal = 0;
  for (auto s : *rec.samples) {
    if (s.size() != 4) continue;  // the refits on the inliers
    ++minimal;
    std::sort(s.begin(), s.end());
    EXPECT_EQ(std::adjacent_find(s.begin(), s.end()), s.end()) << "a point drawn twice";
    EXPECT_TRUE(seen.insert(s).second) << "a sample drawn twice";
  }
  EXPECT_EQ(minimal, 500u);
}

TEST(RANSAC, SmallSetsAreSearchedExhaustively) {
  // 7 pairs, 4 per sample: all C(7, 4) = 35 samples, each once.
  Matches const m = vw::test::matches(known_homography(), 7, 0.0, 0.0, 4);
  RecordingFit rec;
  math::RandomSampleConsensus<RecordingFit, math::InterestPointErrorMetric> ransac(rec, {}, 1.0);
  auto const r = ransac.run(m.p1, m.p2);
  EXPECT_EQ(r.iterations, 35);
  std::set<std::vector<double>> seen;
  for (auto s : *rec.samples)
    if (s.size() == 4) {
      std::sort(s.begin(), s.end());
      seen.insert(s);
    }
  EXPECT_EQ(seen.size(), 35u);
  EXPECT_EQ(r.inliers.size(), 7u);
}

TEST(RANSAC, FixedIterationsAndAdaptiveCap) {
  Matches const m = vw::test::matches(known_homography(), 200, 0.4, 0.3, 5);
  auto ransac = homography_ransac(2.0);
  EXPECT_EQ(ransac.run(m.p1, m.p2, 73).iterations, 73);
  ransac.set_max_iterations(3);
  EXPECT_LE(ransac.run(m.p1, m.p2).iterations, 3);
  EXPECT_THROW(ransac.set_max_iterations(0), ArgumentErr);
  EXPECT_THROW(ransac.set_confidence(1.0), ArgumentErr);
  EXPECT_THROW(ransac.run(m.p1, m.p2, -1), ArgumentErr);
  // A higher confidence needs more samples.
  auto sure = homography_ransac(2.0), loose = homography_ransac(2.0);
  sure.set_confidence(0.999999);
  loose.set_confidence(0.9);
  EXPECT_GT(sure.run(m.p1, m.p2).iterations, loose.run(m.p1, m.p2).iterations);
  EXPECT_EQ(math::detail::adaptive_iterations(60, 100, 4, 0.999, 10000), 50u);
  EXPECT_EQ(math::detail::adaptive_iterations(100, 100, 4, 0.999, 10000), 1u);
  EXPECT_EQ(math::detail::adaptive_iterations(1, 1000, 4, 0.999, 10000), 10000u);
}

TEST(RANSAC, VectorizedAndPlainMetricsAgree) {
  Matches const m = vw::test::matches(known_homography(), 300, 0.4, 0.5, 6);
  auto const fast = homography_ransac(2.0).run(m.p1, m.p2);
  math::RandomSampleConsensus<math::HomographyFittingFunctor, PlainMetric> plain({}, {}, 2.0);
  auto const slow = plain.run(m.p1, m.p2);
  EXPECT_EQ(fast.H, slow.H);
  EXPECT_EQ(fast.inliers, slow.inliers);
  EXPECT_EQ(fast.iterations, slow.iterations);
}

TEST(RANSAC, OtherFunctorsAndPointTypes) {
  // A similarity with Vector2 points and 30 % outliers, through the free function.
  Matrix3x3 const S(1.2 * std::cos(0.3), -1.2 * std::sin(0.3), 15, 1.2 * std::sin(0.3),
                    1.2 * std::cos(0.3), -8, 0, 0, 1);
  Matches const m = vw::test::matches(S, 100, 0.3, 0.2, 7);
  std::vector<Vector2> a, b;
  for (std::size_t i = 0; i < m.p1.size(); ++i) {
    a.emplace_back(m.p1[i](0), m.p1[i](1));
    b.emplace_back(m.p2[i](0), m.p2[i](1));
  }
  Matrix<double> const H = math::ransac(a, b, math::SimilarityFittingFunctor(),
                                        math::InterestPointErrorMetric(), 2.0);
  EXPECT_LT(max_map_difference(Matrix3x3(H), S), 0.2);
  math::RandomSampleConsensus<math::TranslationFittingFunctor, math::InterestPointErrorMetric> t({}, {}, 2.0);
  Matrix3x3 const T(1, 0, 5, 0, 1, -7, 0, 0, 1);
  Matches const mt = vw::test::matches(T, 50, 0.4, 0.1, 8);
  EXPECT_EQ(t.run(mt.p1, mt.p2).inliers, mt.truth);
  // The default threshold of the free function is 50 pixels.
  EXPECT_LT(max_map_difference(Matrix3x3(math::ransac(mt.p1, mt.p2, math::TranslationFittingFunctor(),
                                                      math::L2NormErrorMetric())), T), 0.1);
}

TEST(RANSAC, InliersAsContainers) {
  Matches const m = vw::test::matches(known_homography(), 100, 0.4, 0.3, 9);
  auto const ransac = homography_ransac(2.0);
  Matrix<double> const H = ransac(m.p1, m.p2);
  std::vector<Vector3> in1 = {Vector3()}, in2;
  ransac.inliers(H, m.p1, m.p2, in1, in2);
  ASSERT_EQ(in1.size(), m.truth.size());
  ASSERT_EQ(in2.size(), m.truth.size());
  for (std::size_t k = 0; k < m.truth.size(); ++k) {
    EXPECT_EQ(in1[k], m.p1[m.truth[k]]);
    EXPECT_EQ(in2[k], m.p2[m.truth[k]]);
  }
}

TEST(RANSAC, Errors) {
  auto const ransac = homography_ransac(2.0);
  auto const p = vw::test::image_points(10, 10);
  auto const q = vw::test::image_points(9, 11);
  EXPECT_THAT(ransac_error([&] { ransac(p, q); }), testing::HasSubstr("differ in size (10 and 9)"));
  EXPECT_THAT(ransac_error([&] { ransac.inlier_indices(Matrix<double>(Matrix3x3()), p, q); }),
              testing::HasSubstr("differ in size"));
  std::vector<Vector3> const none;
  EXPECT_THAT(ransac_error([&] { ransac(none, none); }), testing::HasSubstr("no point pairs"));
  auto const three = vw::test::image_points(3, 12);
  EXPECT_THAT(ransac_error([&] { ransac(three, three); }),
              testing::HasSubstr("3 point pairs, fewer than the 4 a minimal fit needs"));
  // Every sample degenerate (the first set is one point): no fit at all.
  std::vector<Vector3> const same(8, Vector3(5, 5, 1));
  EXPECT_THAT(ransac_error([&] { ransac(same, vw::test::image_points(8, 13)); }),
              testing::HasSubstr("no fit reached the minimum of 4 inliers (the best of 70 samples had 0"));
  // Fits that explain no pair but their own sample's: unrelated sets, a threshold below
  // what the rounding of the fit leaves even on its own points.
  auto const a = vw::test::image_points(30, 13), b = vw::test::image_points(30, 14);
  auto strict = homography_ransac(1e-300);
  strict.set_max_iterations(200);
  EXPECT_THAT(ransac_error([&] { strict(a, b); }),
              testing::HasSubstr("no fit reached the minimum of 4 inliers"));
  EXPECT_THROW(homography_ransac(0), ArgumentErr);
  EXPECT_THROW(homography_ransac(-1), ArgumentErr);
  // RANSACErr is a vw::Exception with its own name.
  try {
    ransac(none, none);
  } catch (Exception const& e) {
    EXPECT_STREQ(e.name(), "vw::RANSACErr");
  }
}

// §11.7, the construction and the use, as the guide writes them (inputs built here instead
// of by iplist_to_vectorlist, which belongs to the InterestPoint module).
TEST(RANSAC, GuideListings) {
  Matrix3x3 const S(0.9, -0.1, 4, 0.1, 0.9, -2, 0, 0, 1);
  Matches const m = vw::test::matches(S, 60, 0.25, 0.2, 15);
  int inlier_threshold = 3;
  // clang-format off
  vw::math::RandomSampleConsensus<math::SimilarityFittingFunctor,math::InterestPointErrorMetric > ransac(vw::math::SimilarityFittingFunctor(),vw::math::InterestPointErrorMetric(), inlier_threshold );
  std::vector<Vector3> ransac_ip1 = m.p1;
  std::vector<Vector3> ransac_ip2 = m.p2;

  Matrix<double> H(ransac(ransac_ip1,ransac_ip2));
  std::vector<int> indices = ransac.inlier_indices(H,ransac_ip1,ransac_ip2);
  // clang-format on
  EXPECT_EQ(indices, m.truth);
  EXPECT_LT(max_map_difference(Matrix3x3(H), S), 0.2);
}

// One object used from several threads at once (run is const and keeps its state local):
// every thread gets the single-threaded answer.
TEST(RANSACConcurrency, SharedObjectFromThreads) {
  Matches const m = vw::test::matches(known_homography(), 300, 0.4, 0.3, 16);
  auto const ransac = homography_ransac(2.0);
  math::RANSACResult const want = ransac.run(m.p1, m.p2);
  std::vector<math::RANSACResult> got(4);
  std::vector<std::thread> threads;
  for (std::size_t t = 0; t < got.size(); ++t)
    threads.emplace_back([&, t] { got[t] = ransac.run(m.p1, m.p2); });
  for (auto& t : threads) t.join();
  for (auto const& r : got) {
    EXPECT_EQ(r.H, want.H);
    EXPECT_EQ(r.inliers, want.inliers);
  }
}
