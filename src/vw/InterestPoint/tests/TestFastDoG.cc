// FastDoGDetector, DoGScaleSpace and GradientHistogramDescriptor on synthetic images rendered
// analytically (sums of Gaussian blobs, so that rotated and scaled copies are exact, with no
// resampling): blob positions and scales, orientations, descriptor invariance, thread-count
// independence, the stand-alone descriptor generator, tiling.
#include <vw/Core/Exception.h>
#include <vw/InterestPoint/FastDoG.h>
#include <vw/InterestPoint/GradientDescriptor.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <list>
#include <random>
#include <vector>

namespace {
using namespace vw;
using namespace vw::ip;

constexpr double kPi = 3.14159265358979323846;

struct Blob {
  double x, y, sigma, amplitude;
};

// background + sum of blobs, sampled at T(x, y) = s R(theta) ((x, y) - c_out) + c_in: the
// image of the blobs rotated by theta about c_in, scaled by 1/s and moved to c_out.
ImageView<float> render(int w, int h, std::vector<Blob> const& blobs, double theta = 0, double s = 1,
                        double cx_in = 0, double cy_in = 0, double cx_out = 0, double cy_out = 0) {
  ImageView<float> im(w, h);
  double const c = std::cos(theta), sn = std::sin(theta);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      double const dx = x - cx_out, dy = y - cy_out;
      // Inverse of the forward map p_out = R(theta) (p_in - c_in) / s + c_out.
      double const u = s * (c * dx + sn * dy) + cx_in, v = s * (-sn * dx + c * dy) + cy_in;
      double val = 0.3;
      for (Blob const& b : blobs) {
        double const r2 = (u - b.x) * (u - b.x) + (v - b.y) * (v - b.y);
        if (r2 < 25 * b.sigma * b.sigma) val += b.amplitude * std::exp(-r2 / (2 * b.sigma * b.sigma));
      }
      im(x, y) = float(val);
    }
  return im;
}

std::vector<Blob> texture(int n, double w, double h, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(0, w), uy(0, h), us(1.5, 5), ua(-0.25, 0.25);
  std::vector<Blob> b;
  for (int i = 0; i < n; ++i) b.push_back({ux(rng), uy(rng), us(rng), ua(rng)});
  return b;
}

InterestPoint const* nearest(std::vector<InterestPoint> const& pts, double x, double y) {
  InterestPoint const* best = nullptr;
  double bd = 1e300;
  for (auto const& p : pts) {
    double const d = std::hypot(p.x - x, p.y - y);
    if (d < bd) bd = d, best = &p;
  }
  return best;
}

float distance(InterestPoint const& a, InterestPoint const& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += double(a.descriptor[i] - b.descriptor[i]) * (a.descriptor[i] - b.descriptor[i]);
  return float(std::sqrt(s));
}

TEST(FastDoG, FindsGaussianBlobsAtTheirPositionsAndScales) {
  std::vector<Blob> const blobs{{40.3, 50.7, 2.5, 0.5}, {120.6, 60.2, 4.0, -0.5}, {70.45, 140.8, 6.0, 0.5}};
  ImageView<float> const im = render(192, 192, blobs);
  FastDoGParams prm;
  prm.describe = false;
  std::vector<InterestPoint> const pts = FastDoGDetector(prm).process_image(im);
  for (Blob const& b : blobs) {
    InterestPoint const* p = nearest(pts, b.x, b.y);
    ASSERT_NE(p, nullptr);
    EXPECT_NEAR(p->x, b.x, 0.1) << *p;
    EXPECT_NEAR(p->y, b.y, 0.1) << *p;
    EXPECT_NEAR(p->scale, b.sigma, 0.1 * b.sigma) << *p;
    EXPECT_EQ(p->polarity, b.amplitude > 0);
    EXPECT_EQ(p->ix, int(std::lround(p->x)));
    EXPECT_EQ(p->iy, int(std::lround(p->y)));
    EXPECT_GT(p->interest, 0.f);
    EXPECT_LE(p->scale_lvl, 3u);
  }
}

TEST(FastDoG, OrientationOfAnEdgeIsItsGradientDirection) {
  // A soft straight edge rising along direction theta: every gradient points along theta.
  for (double theta : {0.6, -2.0, 3.0}) {
    ImageView<float> im(64, 64);
    for (int y = 0; y < 64; ++y)
      for (int x = 0; x < 64; ++x)
        im(x, y) = float(0.5 + 0.3 * std::tanh(((x - 32) * std::cos(theta) + (y - 32) * std::sin(theta)) / 4));
    DoGScaleSpace const space(im, DoGScaleSpaceParams{}, false, 1);
    ScaleSpaceOctave const& o = space.octave(1);  // source resolution
    std::vector<float> const ori = dominant_orientations(o.mag[1], o.ang[1], 32, 32, space.plane_sigma(1));
    ASSERT_EQ(ori.size(), 1u);
    EXPECT_NEAR(std::remainder(ori[0] - theta, 2 * kPi), 0, 0.02) << theta;
  }
}

TEST(FastDoG, OrientationFollowsTheImageRotation) {
  // An off-centre pair of blobs has one dominant direction; rotating the image by 90 degrees
  // (exactly, by rendering) turns it by 90 degrees.
  std::vector<Blob> const pair{{64, 64, 5, 0.5}, {69, 61, 2.5, 0.25}};
  ImageView<float> const a = render(128, 128, pair);
  ImageView<float> const b = render(128, 128, pair, kPi / 2, 1, 64, 64, 64, 64);
  FastDoGParams prm;
  prm.describe = false;
  auto const pa = FastDoGDetector(prm).process_image(a), pb = FastDoGDetector(prm).process_image(b);
  InterestPoint const* p = nearest(pa, 64, 64);
  InterestPoint const* q = nearest(pb, 64, 64);
  ASSERT_TRUE(p && q);
  EXPECT_NEAR(std::remainder(q->orientation - p->orientation - kPi / 2, 2 * kPi), 0, 0.02);
}

// Describes the points found in the texture in a copy rotated by theta and scaled by `scale`,
// at their mapped positions, scales and orientations; the measure is the descriptor distance
// (unit-L2 descriptors: 0 = identical, sqrt(2) = orthogonal) between each point's two
// descriptors, against its distance to the nearest other point's descriptor.
void expect_invariant(double theta, double scale, double max_median, double min_nn_share) {
  std::vector<Blob> const blobs = texture(400, 200, 200, 7);
  ImageView<float> const a = render(200, 200, blobs);
  double const c0 = 100, out_size = 200 * scale, c1 = out_size / 2;
  ImageView<float> const b = render(int(out_size), int(out_size), blobs, theta, 1 / scale, c0, c0, c1, c1);
  FastDoGParams prm;
  std::vector<InterestPoint> pa = FastDoGDetector(prm).process_image(a);
  // Keep points whose support stays inside both images.
  std::erase_if(pa, [&](InterestPoint const& p) { return std::hypot(p.x - c0, p.y - c0) + 12 * p.scale > 95; });
  ASSERT_GT(pa.size(), 30u);
  std::vector<InterestPoint> pb;
  for (InterestPoint const& p : pa) {
    double const dx = p.x - c0, dy = p.y - c0;
    InterestPoint q(float(scale * (std::cos(theta) * dx - std::sin(theta) * dy) + c1),
                    float(scale * (std::sin(theta) * dx + std::cos(theta) * dy) + c1), float(p.scale * scale));
    q.orientation = float(std::remainder(p.orientation + theta, 2 * kPi));
    pb.push_back(q);
  }
  generate_descriptors(pb, b, GradientHistogramDescriptor{});
  std::vector<float> own;
  int nn_ok = 0;
  for (std::size_t i = 0; i < pa.size(); ++i) {
    float const d = distance(pa[i], pb[i]);
    own.push_back(d);
    bool best = true;
    for (std::size_t j = 0; j < pb.size() && best; ++j)
      if (j != i && distance(pa[i], pb[j]) < d) best = false;
    nn_ok += best;
  }
  std::sort(own.begin(), own.end());
  float const median = own[own.size() / 2];
  double const share = double(nn_ok) / double(pa.size());
  EXPECT_LT(median, max_median) << "rotation " << theta << " scale " << scale;
  EXPECT_GE(share, min_nn_share) << "rotation " << theta << " scale " << scale;
}

TEST(GradientHistogramDescriptor, InvariantToRotationBy90Degrees) { expect_invariant(kPi / 2, 1, 1e-4, 0.99); }
TEST(GradientHistogramDescriptor, InvariantToRotationBy30Degrees) { expect_invariant(kPi / 6, 1, 0.05, 0.95); }
TEST(GradientHistogramDescriptor, InvariantToScaleBy1_5) { expect_invariant(0, 1.5, 0.1, 0.95); }

TEST(GradientHistogramDescriptor, UnitLengthAndRootNormalized) {
  ImageView<float> const im = render(128, 128, texture(150, 128, 128, 3));
  auto const pts = FastDoGDetector().process_image(im);
  ASSERT_FALSE(pts.empty());
  for (InterestPoint const& p : pts) {
    ASSERT_EQ(p.size(), 128u);
    double l2 = 0;
    for (float v : p) {
      EXPECT_GE(v, 0.f);
      l2 += double(v) * v;
    }
    EXPECT_NEAR(l2, 1, 1e-4);  // RootSIFT: sqrt of an L1-normalized histogram
  }
}

TEST(FastDoG, SameResultOnAnyThreadCount) {
  ImageView<float> const im = render(300, 220, texture(500, 300, 220, 11));
  std::vector<std::vector<InterestPoint>> runs;
  for (int t : {1, 2, 3}) {
    FastDoGParams prm;
    prm.num_threads = t;
    runs.push_back(FastDoGDetector(prm).process_image(im));
  }
  ASSERT_GT(runs[0].size(), 50u);
  for (std::size_t r = 1; r < runs.size(); ++r) {
    ASSERT_EQ(runs[r].size(), runs[0].size());
    for (std::size_t i = 0; i < runs[0].size(); ++i) {
      EXPECT_EQ(runs[r][i].x, runs[0][i].x);
      EXPECT_EQ(runs[r][i].y, runs[0][i].y);
      EXPECT_EQ(runs[r][i].scale, runs[0][i].scale);
      EXPECT_EQ(runs[r][i].orientation, runs[0][i].orientation);
      ASSERT_TRUE(std::equal(runs[r][i].begin(), runs[r][i].end(), runs[0][i].begin()));
    }
  }
}

TEST(GradientHistogramDescriptor, StandAloneMatchesTheAttachedOnes) {
  ImageView<float> const im = render(160, 160, texture(200, 160, 160, 5));
  std::vector<InterestPoint> const attached = FastDoGDetector().process_image(im);
  ASSERT_FALSE(attached.empty());
  std::vector<InterestPoint> v = attached;
  std::list<InterestPoint> l(attached.begin(), attached.end());
  for (auto& p : v) p.descriptor = {};
  for (auto& p : l) p.descriptor = {};
  generate_descriptors(v, im, GradientHistogramDescriptor{});
  generate_descriptors(l, im, GradientHistogramDescriptor{});
  auto li = l.begin();
  for (std::size_t i = 0; i < v.size(); ++i, ++li) {
    ASSERT_TRUE(std::equal(v[i].begin(), v[i].end(), attached[i].begin()));
    ASSERT_TRUE(std::equal(li->begin(), li->end(), attached[i].begin()));
  }
}

TEST(FastDoG, TilesGiveTheWholeImagePoints) {
  ImageView<float> const im = render(520, 400, texture(900, 520, 400, 13));
  FastDoGParams whole;
  FastDoGParams tiled;
  tiled.tile_size = 256;
  auto const a = FastDoGDetector(whole).process_image(im);
  auto const b = FastDoGDetector(tiled).process_image(im);
  // Small-scale points away from the image's edges are found the same in tiles.
  int compared = 0;
  for (InterestPoint const& p : a) {
    if (p.scale > 4 || p.x < 40 || p.y < 40 || p.x > 480 || p.y > 360) continue;
    InterestPoint const* q = nearest(b, p.x, p.y);
    ASSERT_NE(q, nullptr);
    EXPECT_NEAR(q->x, p.x, 1e-3);
    EXPECT_NEAR(q->y, p.y, 1e-3);
    EXPECT_NEAR(q->scale, p.scale, 1e-3);
    ++compared;
  }
  EXPECT_GT(compared, 50);
}

TEST(DoGScaleSpace, OctaveSizesAndTheBlurOfEachPlane) {
  // A single bright pixel: plane s of octave o must be a Gaussian of sigma0 2^(s/S) octave
  // pixels (its second moment), and a point at octave pixel x is at x 2^(o - 1) source pixels.
  ImageView<float> im(64, 48);
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 64; ++x) im(x, y) = (x == 32 && y == 24) ? 1.f : 0.f;
  DoGScaleSpaceParams prm;
  prm.keep_gaussians = true;
  DoGScaleSpace const space(im, prm, true, 2);
  ASSERT_EQ(space.octaves(), 5);  // round(log2(48) - 2) + 1
  EXPECT_EQ(space.octave(0).gauss[0].w, 128);
  EXPECT_EQ(space.octave(0).gauss[0].h, 96);
  EXPECT_EQ(space.octave(1).gauss[0].w, 64);
  EXPECT_EQ(space.octave(2).gauss[0].h, 24);
  EXPECT_FLOAT_EQ(space.octave_step(0), 0.5f);
  EXPECT_FLOAT_EQ(space.octave_step(2), 2.f);
  ScaleSpaceOctave const& o = space.octave(0);
  ASSERT_EQ(o.gauss.size(), 6u);
  ASSERT_EQ(o.dog.size(), 5u);
  for (int s = 1; s <= 3; ++s) {
    // The upsampled impulse is a 3x3 tent (variance 1/2 per axis, the bilinear's), blurred
    // further to sigma0 2^(s/S) - with the assumed camera blur of 1 octave pixel removed.
    double sum = 0, m2 = 0;
    for (int y = 0; y < 96; ++y)
      for (int x = 0; x < 128; ++x) sum += o.gauss[s](x, y), m2 += o.gauss[s](x, y) * (x - 64.0) * (x - 64.0);
    double const want = space.plane_sigma(float(s));
    EXPECT_NEAR(std::sqrt(m2 / sum), std::sqrt(want * want - 1 + 0.5), 0.02) << s;
  }
  for (int y = 0; y < 96; ++y)
    for (int x = 0; x < 128; ++x) ASSERT_EQ(o.dog[2](x, y), o.gauss[3](x, y) - o.gauss[2](x, y));
  DoGScaleSpace const lean(im, DoGScaleSpaceParams{}, false, 1);
  EXPECT_TRUE(lean.octave(0).gauss.empty());
  EXPECT_TRUE(lean.octave(0).dog.empty());
  EXPECT_EQ(lean.octave(0).mag[1].w, 128);
  EXPECT_THROW(DoGScaleSpace(im, DoGScaleSpaceParams{0}, false), ArgumentErr);
}

TEST(FastDoG, RejectsMultiPlaneImagesAndAcceptsTinyOnes) {
  EXPECT_THROW(FastDoGDetector().process_image(ImageView<float>(32, 32, 2)), ArgumentErr);
  EXPECT_TRUE(FastDoGDetector().process_image(ImageView<float>(1, 1)).empty());
  EXPECT_TRUE(FastDoGDetector().process_image(ImageView<float>(8, 8)).empty());
}

} // namespace
