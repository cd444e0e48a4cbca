#include <vw/Stereo/SemiGlobalMatcher.h>

#include <vw/Core/Exception.h>
#include <vw/Image/ImageMath.h>
#include <vw/Image/Rasterize.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

using namespace vw;
using namespace vw::stereo;

namespace {

// A smooth texture with detail at many scales: a sum of random plane waves, defined at any
// real position, so a shifted copy is exact (no interpolation error).
struct Texture {
  struct Wave {
    float fx, fy, phase, amp;
  };
  std::vector<Wave> waves;
  explicit Texture(unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> f(-1.3f, 1.3f), ph(0.0f, 6.2832f), a(0.3f, 1.0f);
    for (int i = 0; i < 24; ++i) waves.push_back({f(rng), f(rng), ph(rng), a(rng)});
  }
  float operator()(double x, double y) const {
    double v = 0;
    for (Wave const& w : waves) v += w.amp * std::sin(w.fx * x + w.fy * y + w.phase);
    return float(v);
  }
};

struct Pair {
  ImageView<float> left, right;
};

// left(x, y) = T(x, y), right(x, y) = T(x - dx, y - dy): left(x, y) + (dx, dy) = right.
Pair shifted_pair(int cols, int rows, double dx, double dy, unsigned seed = 1) {
  Texture const t(seed);
  Pair p{ImageView<float>(cols, rows), ImageView<float>(cols, rows)};
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < cols; ++x) p.left(x, y) = t(x, y), p.right(x, y) = t(x - dx, y - dy);
  return p;
}

struct Score {
  double density = 0, mean_error = 0, max_error = 0;
};

// Over the pixels `border` (or bx, by) away from the edges: their matches are inside.
Score score(ImageView<PixelMask<Vector2f>> const& d, double dx, double dy, int bx, int by) {
  Score s;
  long total = 0, valid = 0;
  for (int y = by; y < d.rows() - by; ++y)
    for (int x = bx; x < d.cols() - bx; ++x) {
      ++total;
      if (!d(x, y).valid()) continue;
      ++valid;
      double const e = std::max(std::abs(d(x, y).child().x() - dx), std::abs(d(x, y).child().y() - dy));
      s.mean_error += e;
      s.max_error = std::max(s.max_error, e);
    }
  s.density = double(valid) / double(total);
  s.mean_error /= std::max(1L, valid);
  return s;
}
Score score(ImageView<PixelMask<Vector2f>> const& d, double dx, double dy, int border) {
  return score(d, dx, dy, border, border);
}

bool same(ImageView<PixelMask<Vector2f>> const& a, ImageView<PixelMask<Vector2f>> const& b) {
  if (a.cols() != b.cols() || a.rows() != b.rows()) return false;
  for (int y = 0; y < a.rows(); ++y)
    for (int x = 0; x < a.cols(); ++x) {
      if (a(x, y).valid() != b(x, y).valid()) return false;
      if (a(x, y).valid() && !(a(x, y).child() == b(x, y).child())) return false;
    }
  return true;
}

SemiGlobalOptions small_options() {
  SemiGlobalOptions o;
  o.speckle_size = 20;
  o.median = true;
  return o;
}

}  // namespace

TEST(SemiGlobalMatcher, RecoversAnIntegerShift) {
  Pair const p = shifted_pair(120, 80, -7, 0);
  ImageView<PixelMask<Vector2f>> const d = semi_global_matching(p.left, p.right, BBox2i(-16, 0, 16, 0), small_options());
  Score const s = score(d, -7, 0, 20);
  EXPECT_GT(s.density, 0.97);
  EXPECT_LT(s.max_error, 0.5);  // every pixel on the right integer
  EXPECT_LT(s.mean_error, 0.1);
}

TEST(SemiGlobalMatcher, FractionalShiftBySubpixelFit) {
  // Census costs lock to whole pixels; the fits on the summed costs take the error of a
  // 0.3-pixel offset from 0.3 (none) to about 0.17 (parabola) and 0.11 (equiangular).
  Pair const p = shifted_pair(120, 80, -5.3, 0, 2);
  for (auto [mode, bound] : {std::pair{SemiGlobalSubpixel::parabola, 0.2}, std::pair{SemiGlobalSubpixel::equiangular, 0.14}}) {
    SemiGlobalOptions o = small_options();
    o.subpixel = mode;
    Score const s = score(semi_global_matching(p.left, p.right, BBox2i(-16, 0, 16, 0), o), -5.3, 0, 20);
    EXPECT_GT(s.density, 0.95) << int(mode);
    EXPECT_LT(s.mean_error, bound) << int(mode);
  }
  // Without the fit the error is the rounding's, about 0.3.
  SemiGlobalOptions o = small_options();
  o.subpixel = SemiGlobalSubpixel::none;
  EXPECT_GT(score(semi_global_matching(p.left, p.right, BBox2i(-16, 0, 16, 0), o), -5.3, 0, 20).mean_error, 0.25);
}

TEST(SemiGlobalMatcher, TwoDimensionalSearch) {
  Pair const p = shifted_pair(90, 70, -3, 2, 3);
  SemiGlobalOptions o = small_options();
  o.subpixel = SemiGlobalSubpixel::none;
  Score const s = score(semi_global_matching(p.left, p.right, BBox2i(-5, -3, 5, 6), o), -3, 2, 12);
  EXPECT_GT(s.density, 0.95);
  EXPECT_LT(s.max_error, 0.01);
}

TEST(SemiGlobalMatcher, CoarseToFineStoresOnlyTheLocalSpread) {
  Pair const p = shifted_pair(160, 96, -37, 0, 4);
  SemiGlobalOptions o = small_options();
  o.pyramid_levels = 2;
  SemiGlobalStats stats;
  ImageView<PixelMask<Vector2f>> const d = semi_global_matching(p.left, p.right, BBox2i(-60, 0, 60, 0), o, &stats);
  Score const s = score(d, -37, 0, 64, 10);
  EXPECT_GT(s.density, 0.97);
  EXPECT_LT(s.mean_error, 0.1);
  EXPECT_EQ(stats.levels, 2);
  // A constant disparity needs about 2 x margin + 1 labels a pixel (16 stored), not the
  // 61 (64 stored) of the whole range.
  EXPECT_LE(stats.labels, 20L * 160 * 96);
}

TEST(SemiGlobalMatcher, EightPathsAndMgm) {
  Pair const p = shifted_pair(120, 80, -6, 0, 5);
  SemiGlobalOptions sgm8 = small_options(), mgm = small_options();
  sgm8.paths = 8;
  mgm.mgm = true;
  ImageView<PixelMask<Vector2f>> const a = semi_global_matching(p.left, p.right, BBox2i(-12, 0, 12, 0), sgm8);
  ImageView<PixelMask<Vector2f>> const b = semi_global_matching(p.left, p.right, BBox2i(-12, 0, 12, 0), mgm);
  ImageView<PixelMask<Vector2f>> const c = semi_global_matching(p.left, p.right, BBox2i(-12, 0, 12, 0), small_options());
  for (auto const* d : {&a, &b, &c}) {
    Score const s = score(*d, -6, 0, 16);
    EXPECT_GT(s.density, 0.95);
    EXPECT_LT(s.mean_error, 0.1);
  }
  // MGM and the diagonals sum other path costs: the sub-pixel offsets differ somewhere.
  EXPECT_FALSE(same(b, c));
  EXPECT_FALSE(same(a, c));
}

TEST(SemiGlobalMatcher, MgmIsSmootherOnNoise) {
  // Independent noise in both images: the winner is noise, and MGM's two-neighbour average
  // leaves fewer isolated disparities than SGM's scan lines (measured as disparity jumps).
  ImageView<float> l(100, 80), r(100, 80);
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> u(0, 1);
  for (float& v : l) v = u(rng);
  for (float& v : r) v = u(rng);
  auto jumps = [](ImageView<PixelMask<Vector2f>> const& d) {
    long n = 0;
    for (int y = 0; y < d.rows(); ++y)
      for (int x = 1; x < d.cols(); ++x) n += std::abs(d(x, y).child().x() - d(x - 1, y).child().x()) > 1.5f;
    return n;
  };
  SemiGlobalOptions o;
  o.lr_threshold = -1, o.uniqueness = 0, o.speckle_size = 0;
  long const sgm = jumps(semi_global_matching(l, r, BBox2i(-20, 0, 20, 0), o));
  o.mgm = true;
  long const mgm = jumps(semi_global_matching(l, r, BBox2i(-20, 0, 20, 0), o));
  EXPECT_LT(mgm, sgm);
}

TEST(SemiGlobalMatcher, MasksAreRespected) {
  Pair const p = shifted_pair(120, 80, -8, 0, 6);
  ImageView<uint8> lm(120, 80), rm(120, 80);
  for (int y = 0; y < 80; ++y)
    for (int x = 0; x < 120; ++x) lm(x, y) = !(x >= 30 && x < 50 && y >= 20 && y < 40), rm(x, y) = !(x >= 70 && x < 90);
  ImageView<PixelMask<Vector2f>> const d =
      semi_global_matching(p.left, p.right, lm, rm, BBox2i(-16, 0, 16, 0), small_options());
  long valid_elsewhere = 0, total_elsewhere = 0;
  for (int y = 0; y < 80; ++y)
    for (int x = 20; x < 120; ++x) {
      if (!lm(x, y)) {
        EXPECT_FALSE(d(x, y).valid()) << x << "," << y;
      }
      if (d(x, y).valid()) {
        int const xr = int(std::lround(x + d(x, y).child().x()));
        EXPECT_TRUE(rm(xr, y)) << x << "," << y;  // never matched into the masked right band
      }
      if (lm(x, y) && (x - 8 < 70 || x - 8 >= 90) && x > 24) ++total_elsewhere, valid_elsewhere += d(x, y).valid();
    }
  EXPECT_GT(double(valid_elsewhere) / double(total_elsewhere), 0.9);
}

TEST(SemiGlobalMatcher, SameResultForAnyThreadCount) {
  Pair const p = shifted_pair(100, 70, -4.5, 0, 7);
  SemiGlobalOptions o = small_options();
  o.mgm = true;
  o.threads = 1;
  ImageView<PixelMask<Vector2f>> const one = semi_global_matching(p.left, p.right, BBox2i(-10, 0, 10, 0), o);
  o.threads = 2;
  EXPECT_TRUE(same(one, semi_global_matching(p.left, p.right, BBox2i(-10, 0, 10, 0), o)));
  o.threads = 3;
  EXPECT_TRUE(same(one, semi_global_matching(p.left, p.right, BBox2i(-10, 0, 10, 0), o)));
}

TEST(SemiGlobalView, SameOutputForAnyTilingAndThreadCount) {
  Pair const p = shifted_pair(120, 90, -6.25, 0, 8);
  SemiGlobalOptions o = small_options();
  o.block_size = 40;
  o.block_margin = 16;
  auto const view = semi_global_view(p.left, p.right, BBox2i(-12, 0, 12, 0), o);
  ImageView<PixelMask<Vector2f>> const whole = view;
  Score const s = score(whole, -6.25, 0, 14);
  EXPECT_GT(s.density, 0.95);
  EXPECT_LT(s.mean_error, 0.15);
  for (auto [tile, threads] : {std::pair{Vector2i(0, 7), 2}, std::pair{Vector2i(37, 23), 1}, std::pair{Vector2i(16, 16), 2}}) {
    auto const fresh = semi_global_view(p.left, p.right, BBox2i(-12, 0, 12, 0), o);  // no cached blocks
    ImageView<PixelMask<Vector2f>> tiled(120, 90);
    rasterize(fresh, tiled, RasterizeOptions{threads, tile, nullptr});
    EXPECT_TRUE(same(whole, tiled)) << tile.x() << "x" << tile.y() << ", " << threads << " threads";
  }
  // Pixel access agrees with the rasterized view.
  EXPECT_EQ(view(100, 60).valid(), whole(100, 60).valid());
  EXPECT_EQ(view(100, 60).child(), whole(100, 60).child());
}

TEST(SemiGlobalView, MasksAndLazyInputs) {
  Pair const p = shifted_pair(100, 60, -5, 0, 10);
  ImageView<uint8> lm(100, 60), rm(100, 60);
  for (int y = 0; y < 60; ++y)
    for (int x = 0; x < 100; ++x) lm(x, y) = x < 60, rm(x, y) = 1;
  SemiGlobalOptions o = small_options();
  o.block_size = 40;
  ImageView<PixelMask<Vector2f>> const d =
      semi_global_view(p.left * 2.0f, p.right * 2.0f, lm, rm, BBox2i(-10, 0, 10, 0), o);
  for (int y = 0; y < 60; ++y)
    for (int x = 60; x < 100; ++x) EXPECT_FALSE(d(x, y).valid());
  Score const s = score(crop(d, 0, 0, 60, 60), -5, 0, 12);
  EXPECT_GT(s.density, 0.9);
  EXPECT_LT(s.mean_error, 0.1);
}

TEST(SemiGlobalMatcher, MemoryCapNamesTheOption) {
  Pair const p = shifted_pair(200, 100, -3, 0);
  SemiGlobalOptions o;
  o.max_memory_mb = 1;  // 200 x 100 x 208 stored labels x 5 bytes is about 20 MB
  o.pyramid_levels = 0;
  try {
    (void)semi_global_matching(p.left, p.right, BBox2i(-200, 0, 200, 0), o);
    FAIL() << "no exception";
  } catch (ArgumentErr const& e) {
    std::string const what = e.what();
    EXPECT_NE(what.find("max_memory_mb"), std::string::npos) << what;
    EXPECT_NE(what.find(" MB"), std::string::npos) << what;
  }
  o.max_memory_mb = 200;
  EXPECT_NO_THROW((void)semi_global_matching(p.left, p.right, BBox2i(-20, 0, 20, 0), o));
}

TEST(SemiGlobalMatcher, BadInputIsAnArgumentErr) {
  Pair const p = shifted_pair(40, 30, -2, 0);
  ImageView<float> const small(20, 30);
  BBox2i const search(-4, 0, 4, 0);
  EXPECT_THROW((void)semi_global_matching(p.left, small, search), ArgumentErr);
  EXPECT_THROW((void)semi_global_matching(p.left, p.right, BBox2i(0, 0, -1, 0)), ArgumentErr);
  EXPECT_THROW((void)semi_global_matching(p.left, p.right, ImageView<uint8>(3, 3), ImageView<uint8>(), search),
               ArgumentErr);
  auto with = [&](auto change) {
    SemiGlobalOptions o;
    change(o);
    return o;
  };
  EXPECT_THROW((void)semi_global_matching(p.left, p.right, search, with([](auto& o) { o.paths = 6; })), ArgumentErr);
  EXPECT_THROW((void)semi_global_matching(p.left, p.right, search, with([](auto& o) { o.p2 = 3; })), ArgumentErr);
  EXPECT_THROW((void)semi_global_matching(p.left, p.right, search, with([](auto& o) { o.p2 = 9000; })), ArgumentErr);
  EXPECT_THROW((void)semi_global_matching(p.left, p.right, search, with([](auto& o) { o.uniqueness = 1; })),
               ArgumentErr);
  EXPECT_THROW((void)semi_global_matching(p.left, p.right, search, with([](auto& o) { o.census_window = Vector2i(8, 7); })),
               ArgumentErr);
  // A ternary census needs a window of at most 32 neighbours.
  EXPECT_THROW((void)semi_global_matching(p.left, p.right, search, with([](auto& o) { o.ternary_census = true; })),
               ArgumentErr);
  EXPECT_THROW((void)semi_global_view(p.left, p.right, search, with([](auto& o) { o.block_size = 4; })), ArgumentErr);
}

TEST(SemiGlobalMatcher, TernaryCensusAndAdaptiveP2) {
  Pair const p = shifted_pair(120, 80, -6, 0, 11);
  SemiGlobalOptions o = small_options();
  o.ternary_census = true;
  o.census_window = Vector2i(7, 3);
  o.ternary_epsilon = 0.05f;
  Score const t = score(semi_global_matching(p.left, p.right, BBox2i(-12, 0, 12, 0), o), -6, 0, 16);
  EXPECT_GT(t.density, 0.95);
  EXPECT_LT(t.mean_error, 0.1);
  SemiGlobalOptions a = small_options();
  a.p2_gradient_scale = 4;
  ImageView<PixelMask<Vector2f>> const ad = semi_global_matching(p.left, p.right, BBox2i(-12, 0, 12, 0), a);
  Score const s = score(ad, -6, 0, 16);
  EXPECT_GT(s.density, 0.95);
  EXPECT_LT(s.mean_error, 0.1);
  EXPECT_FALSE(same(ad, semi_global_matching(p.left, p.right, BBox2i(-12, 0, 12, 0), small_options())));
}
