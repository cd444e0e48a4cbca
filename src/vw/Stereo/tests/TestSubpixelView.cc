#include <vw/Stereo/SubpixelView.h>

#include <vw/Core/Exception.h>
#include <vw/Core/Log.h>
#include <vw/Image/Algorithms.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/Manipulation.h>
#include <vw/Image/PixelTypes.h>
#include <vw/Image/Rasterize.h>

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <sstream>

using namespace vw;
using namespace vw::stereo;

namespace {
using Disparity = ImageView<PixelMask<Vector2f>>;
using Field = std::function<Vector2f(double x, double y)>;

constexpr int kSize = 72;
constexpr int kKernel = 15;
constexpr int kBorder = 14;  // pixels this close to the edge are not scored

/// A smooth texture: a sum of plane waves of wavelengths 6-20 px in random directions.
struct Texture {
  std::vector<double> kx, ky, phase;
  Texture() {
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(0, 1);
    for (int k = 0; k < 14; ++k) {
      double const lambda = 6 + 14 * u(rng), theta = 2 * M_PI * u(rng);
      kx.push_back(2 * M_PI * std::cos(theta) / lambda);
      ky.push_back(2 * M_PI * std::sin(theta) / lambda);
      phase.push_back(2 * M_PI * u(rng));
    }
  }
  float operator()(double x, double y) const {
    double s = 0;
    for (std::size_t k = 0; k < kx.size(); ++k) s += std::sin(kx[k] * x + ky[k] * y + phase[k]);
    return float(0.5 + 0.08 * s);
  }
};

/// left(x, y) = f(x, y) and right(x + d(x, y)) = left(x, y), for d = (c + g x, e + h y):
/// right(X, Y) = f((X - c) / (1 + g), (Y - e) / (1 + h)).
struct Pair {
  ImageView<PixelGray<float>> left, right;
  double c, g, e, h;
  Vector2f truth(int x, int y) const { return Vector2f(float(c + g * x), float(e + h * y)); }
};

Pair make_pair(double c, double g, double e, double h, int size = kSize) {
  Texture const f;
  Pair p{ImageView<PixelGray<float>>(size, size), ImageView<PixelGray<float>>(size, size), c, g, e, h};
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      p.left(x, y) = f(x, y);
      p.right(x, y) = f((x - c) / (1 + g), (y - e) / (1 + h));
    }
  return p;
}

/// The true disparity rounded: what an exact integer correlator gives.
Disparity integer_input(Pair const& p) {
  Disparity d(p.left.cols(), p.left.rows());
  for (int y = 0; y < d.rows(); ++y)
    for (int x = 0; x < d.cols(); ++x) {
      Vector2f const t = p.truth(x, y);
      d(x, y) = PixelMask<Vector2f>(Vector2f(std::round(t.x()), std::round(t.y())));
    }
  return d;
}

struct Score {
  double mean_error = 0;  // mean of |error| over both components of the scored valid pixels
  double valid = 0;       // share of scored pixels that are valid
};

Score score(Disparity const& d, Pair const& p, int border = kBorder) {
  double sum = 0;
  int64 n = 0, total = 0;
  for (int y = border; y < d.rows() - border; ++y)
    for (int x = border; x < d.cols() - border; ++x) {
      ++total;
      if (!d(x, y).valid()) continue;
      Vector2f const t = p.truth(x, y);
      sum += std::abs(d(x, y).child().x() - t.x()) + std::abs(d(x, y).child().y() - t.y());
      n += 2;
    }
  return {n ? sum / n : HUGE_VAL, double(n / 2) / double(total)};
}

Disparity refine(Disparity const& d, Pair const& p, int mode, bool do_h = true, bool do_v = true, int kernel = kKernel) {
  return SubpixelView<LogStereoPreprocessingFilter>(d, p.left, p.right, kernel, kernel, do_h, do_v, mode,
                                                    LogStereoPreprocessingFilter(1.5));
}

bool same(Disparity const& a, Disparity const& b) {
  if (a.cols() != b.cols() || a.rows() != b.rows()) return false;
  for (int y = 0; y < a.rows(); ++y)
    for (int x = 0; x < a.cols(); ++x) {
      if (a(x, y).valid() != b(x, y).valid()) return false;
      if (a(x, y).valid() && !(a(x, y).child() == b(x, y).child())) return false;
    }
  return true;
}
}  // namespace

TEST(SubpixelView, TheGuidesListingCompilesAsWritten) {
  Pair const p = make_pair(2.4, 0, 0, 0, 64);
  Disparity const disparity_map_integer = integer_input(p);
  ImageView<PixelGray<float>> const& left_image = p.left;
  ImageView<PixelGray<float>> const& right_image = p.right;
  Disparity disparity_map;
  disparity_map = SubpixelView<LogStereoPreprocessingFilter>(disparity_map_integer, left_image, right_image, 25, 25,
                                                             true, true, 0, LogStereoPreprocessingFilter(1.5), false);
  EXPECT_TRUE(same(disparity_map, disparity_map_integer));  // mode 0: unchanged
  disparity_map = SubpixelView<LogStereoPreprocessingFilter>(disparity_map_integer, left_image, right_image, 25, 25,
                                                             true, true, 1, LogStereoPreprocessingFilter(1.5), false);
  EXPECT_LT(score(disparity_map, p, 13).mean_error, 0.1);
}

TEST(SubpixelView, BadArgumentsAreArgumentErrors) {
  Pair const p = make_pair(1, 0, 0, 0, 32);
  Disparity const d = integer_input(p);
  ImageView<float> const small(31, 32);
  auto make = [&](auto const& l, int mode) {
    SubpixelView<NullStereoPreprocessingFilter>(d, l, p.right, 5, 5, true, true, mode, NullStereoPreprocessingFilter());
  };
  EXPECT_THROW(make(small, 1), ArgumentErr);
  EXPECT_THROW(make(p.left, 4), ArgumentErr);
  EXPECT_THROW(make(p.left, -1), ArgumentErr);
  EXPECT_NO_THROW(make(p.left, 3));
  EXPECT_THROW(SubpixelView<NullStereoPreprocessingFilter>(d, p.left, p.right, 0, 5, true, true, 1,
                                                           NullStereoPreprocessingFilter()),
               ArgumentErr);
}

TEST(SubpixelView, ConstantFractionalShiftsHorizontalAndVertical) {
  for (auto [c, e] : {std::pair{3.3, 0.0}, std::pair{0.0, -2.6}, std::pair{-1.45, 1.7}}) {
    SCOPED_TRACE(testing::Message() << "d = (" << c << ", " << e << ")");
    Pair const p = make_pair(c, 0, e, 0);
    Disparity const in = integer_input(p);
    double const before = score(in, p).mean_error;
    Score const parabola = score(refine(in, p, 1), p), affine = score(refine(in, p, 2), p),
                robust = score(refine(in, p, 3), p);
    EXPECT_GT(before, 0.1);
    EXPECT_LE(parabola.mean_error, 0.1);
    EXPECT_LE(affine.mean_error, 0.05);
    EXPECT_LE(robust.mean_error, 0.05);
    EXPECT_EQ(parabola.valid, 1.0);
    EXPECT_GE(affine.valid, 0.99);
    EXPECT_GE(robust.valid, 0.99);
  }
}

TEST(SubpixelView, SmoothRampsHorizontalAndVertical) {
  // dx from 1.2 to 2.1 across the image, dy from -0.5 to 0.25 down it.
  Pair const p = make_pair(1.2, 0.0125, -0.5, 0.0105);
  Disparity const in = integer_input(p);
  Score const parabola = score(refine(in, p, 1), p), affine = score(refine(in, p, 2), p),
              robust = score(refine(in, p, 3), p);
  EXPECT_LE(parabola.mean_error, 0.1);
  EXPECT_LE(affine.mean_error, 0.05);
  EXPECT_LE(robust.mean_error, 0.05);
  EXPECT_GE(affine.valid, 0.99);
  EXPECT_GE(robust.valid, 0.99);
  // The affine modes follow the slope better than the parabola does.
  EXPECT_LT(affine.mean_error, parabola.mean_error);
}

TEST(SubpixelView, InvalidPixelsStayInvalid) {
  Pair const p = make_pair(2.3, 0, 0.6, 0, 48);
  Disparity in = integer_input(p);
  for (int y = 0; y < in.rows(); ++y)
    for (int x = 0; x < in.cols(); ++x)
      if ((x * 7 + y * 3) % 5 == 0) in(x, y).invalidate();
  for (int mode = 0; mode <= 3; ++mode) {
    Disparity const out = refine(in, p, mode);
    int64 wrong = 0;
    for (int y = 0; y < in.rows(); ++y)
      for (int x = 0; x < in.cols(); ++x) wrong += !in(x, y).valid() && out(x, y).valid();
    EXPECT_EQ(wrong, 0) << "mode " << mode;
  }
}

TEST(SubpixelView, UnrefinablePixelsBecomeInvalidAndSpareTheirNeighbours) {
  // A NaN disparity and one far off the right image: invalid, and the other pixels of their
  // tile come out as they do without them.
  Pair const p = make_pair(2.3, 0, 0.6, 0, 48);
  Disparity const clean = integer_input(p);
  Disparity odd = copy(clean);
  odd(20, 20).child().x() = std::numeric_limits<float>::quiet_NaN();
  odd(30, 25).child() = Vector2f(1e8f, -3e7f);
  for (int mode = 1; mode <= 3; ++mode) {
    SCOPED_TRACE(testing::Message() << "mode " << mode);
    Disparity const a = refine(clean, p, mode);
    Disparity b = refine(odd, p, mode);
    EXPECT_FALSE(b(20, 20).valid());
    EXPECT_FALSE(b(30, 25).valid());
    b(20, 20) = a(20, 20);
    b(30, 25) = a(30, 25);
    EXPECT_TRUE(same(a, b));
  }
  // Both axes disabled: nothing changes, like mode 0.
  Disparity const off = refine(odd, p, 2, false, false);
  EXPECT_TRUE(off(30, 25).valid());
  EXPECT_EQ(off(30, 25).child(), odd(30, 25).child());
  EXPECT_TRUE(same(refine(clean, p, 3, false, false), clean));
}

TEST(SubpixelView, DisabledAxesKeepTheInput) {
  Pair const p = make_pair(2.35, 0, -1.3, 0, 64);
  Disparity in = integer_input(p);
  // Fractional inputs on the disabled axis stay exactly as they are.
  for (int y = 0; y < in.rows(); ++y)
    for (int x = 0; x < in.cols(); ++x) in(x, y).child() += Vector2f(0.125f, -0.25f);
  for (int mode = 1; mode <= 3; ++mode) {
    SCOPED_TRACE(testing::Message() << "mode " << mode);
    Disparity const h = refine(in, p, mode, true, false), v = refine(in, p, mode, false, true);
    double err_h = 0, err_v = 0;
    int64 n = 0, kept_h = 0, kept_v = 0;
    for (int y = kBorder; y < in.rows() - kBorder; ++y)
      for (int x = kBorder; x < in.cols() - kBorder; ++x) {
        if (!h(x, y).valid() || !v(x, y).valid()) continue;
        ++n;
        kept_h += h(x, y).child().y() == in(x, y).child().y();
        kept_v += v(x, y).child().x() == in(x, y).child().x();
        err_h += std::abs(h(x, y).child().x() - 2.35);
        err_v += std::abs(v(x, y).child().y() + 1.3);
      }
    ASSERT_GT(n, 0);
    EXPECT_EQ(kept_h, n);
    EXPECT_EQ(kept_v, n);
    // The enabled axis is refined: mode 1 with the other axis at its integer (0.25 off in
    // y, 0.3 in x), so it gets less close than the affine modes, which search both ways
    // only along their axis.
    EXPECT_LE(err_h / n, mode == 1 ? 0.15 : 0.1);
    EXPECT_LE(err_v / n, mode == 1 ? 0.15 : 0.1);
  }
}

TEST(SubpixelView, SameOutputForAnyTilingAndThreadCount) {
  Pair const p = make_pair(1.2, 0.0125, -0.5, 0.0105, 56);
  Disparity in = integer_input(p);
  in(30, 30).invalidate();
  for (int mode = 1; mode <= 3; ++mode) {
    SCOPED_TRACE(testing::Message() << "mode " << mode);
    SubpixelView<LogStereoPreprocessingFilter> const view(in, p.left, p.right, 11, 9, true, true, mode,
                                                          LogStereoPreprocessingFilter(1.5));
    Disparity whole(56, 56);
    rasterize(view, whole, RasterizeOptions{1, Vector2i(56, 56), nullptr});
    for (Vector2i tile : {Vector2i(16, 16), Vector2i(7, 13), Vector2i(56, 1)}) {
      Disparity tiled(56, 56);
      rasterize(view, tiled, RasterizeOptions{2, tile, nullptr});
      EXPECT_TRUE(same(whole, tiled)) << "tiles " << tile.x() << "x" << tile.y();
    }
    EXPECT_EQ(view(17, 41), whole(17, 41));
  }
}

TEST(SubpixelView, ATileReadsOnlyItsPlannedCrops) {
  // The images are NaN outside the crops the plan names for one tile: that tile's pixels
  // come out the same as from the whole images.
  int const size = 200;
  Pair const p = make_pair(1.2, 0.0095, -0.5, 0.008, size);
  Disparity const in = integer_input(p);
  BBox2i const tile(90, 84, 20, 17);
  for (int mode = 1; mode <= 3; ++mode) {
    SCOPED_TRACE(testing::Message() << "mode " << mode);
    stereo::detail::SubpixelParams params;
    params.kern_w = params.kern_h = kKernel;
    params.mode = mode;
    params.filter_margin = stereo::detail::preprocessing_margin(LogStereoPreprocessingFilter(1.5));
    params.cols = params.rows = size;
    Disparity const tile_in = crop(in, tile);
    stereo::detail::SubpixelPlan const plan = stereo::detail::plan_subpixel_tile(params, tile, copy(tile_in));
    ASSERT_GT(plan.levels, 0);
    // Bounded by the tile, the kernel, the filter's reach and the tile's disparities (here
    // dx rounds to 2, dy to 0), not the image: for the parabola exactly the tile grown by
    // 7 (half kernel) + 7 (Gaussian of 13 taps and the Laplacian), on the right also by the
    // disparity and its ±1; for the pyramid by at most 70.
    if (mode == 1) {
      EXPECT_EQ(plan.left_raw, BBox2i(90 - 14, 84 - 14, 20 + 28, 17 + 28));
      EXPECT_EQ(plan.right_raw, BBox2i(90 + 2 - 1 - 14, 84 - 1 - 14, 20 + 2 + 28, 17 + 2 + 28));
    } else {
      EXPECT_LT(plan.left_raw.width(), 20 + 140);
      EXPECT_LT(plan.right_raw.height(), 17 + 140);
    }
    auto masked = [](ImageView<PixelGray<float>> const& im, BBox2i const& keep) {
      ImageView<PixelGray<float>> out = copy(im);
      for (int y = 0; y < out.rows(); ++y)
        for (int x = 0; x < out.cols(); ++x)
          if (!keep.contains(Vector2i(x, y))) out(x, y) = std::numeric_limits<float>::quiet_NaN();
      return out;
    };
    auto const nl = masked(p.left, plan.left_raw), nr = masked(p.right, plan.right_raw);
    SubpixelView<LogStereoPreprocessingFilter> const full(in, p.left, p.right, kKernel, kKernel, true, true, mode,
                                                          LogStereoPreprocessingFilter(1.5));
    SubpixelView<LogStereoPreprocessingFilter> const part(in, nl, nr, kKernel, kKernel, true, true, mode,
                                                          LogStereoPreprocessingFilter(1.5));
    EXPECT_TRUE(same(copy(full.prerasterize(tile).buffer()), copy(part.prerasterize(tile).buffer())));
  }
}

TEST(SubpixelView, TheMixtureResistsAnOccludingPatch) {
  // A 10 x 10 patch of noise pasted into the right image: the windows that meet it (or the
  // halo its Laplacian of Gaussian spreads) with their centre 2 to 10 px off it are pulled by
  // it in mode 2, less in mode 3, which gives its residuals to the outlier component.
  Pair p = make_pair(1.7, 0, 0.4, 0);
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> u(0.1f, 0.9f);
  int const px = 36, py = 30, side = 10;
  for (int y = py; y < py + side; ++y)
    for (int x = px; x < px + side; ++x) p.right(x, y) = u(rng);
  Disparity const in = integer_input(p);
  Disparity const m2 = refine(in, p, 2), m3 = refine(in, p, 3);
  double e2 = 0, e3 = 0, far3 = 0;
  int64 n = 0, far = 0;
  for (int y = kBorder; y < kSize - kBorder; ++y)
    for (int x = kBorder; x < kSize - kBorder; ++x) {
      int const rx = x + 2, ry = y;  // the window's centre in the right image (d rounds to (2, 0))
      int const off = std::max({px - rx, rx - (px + side - 1), py - ry, ry - (py + side - 1), 0});
      if (off < 2 || !m2(x, y).valid() || !m3(x, y).valid()) continue;
      Vector2f const t = p.truth(x, y);
      double const a3 = std::abs(m3(x, y).child().x() - t.x()) + std::abs(m3(x, y).child().y() - t.y());
      far3 += a3;
      ++far;
      if (off >= 10) continue;
      e2 += std::abs(m2(x, y).child().x() - t.x()) + std::abs(m2(x, y).child().y() - t.y());
      e3 += a3;
      ++n;
    }
  ASSERT_GT(n, 400);
  e2 /= 2 * n;
  e3 /= 2 * n;
  EXPECT_LT(e3, 0.8 * e2) << "mode 2 " << e2 << ", mode 3 " << e3;
  EXPECT_LE(far3 / (2 * far), 0.05);  // and within the bound over every centre off the patch
}

TEST(SubpixelView, TheAffineModesInvalidateWhatDiverges) {
  // A flat square in both images: no texture to lock on; the affine modes give up there,
  // the parabola keeps the integer (its paraboloid has no minimum).
  Pair p = make_pair(2.3, 0, 0, 0);
  for (int y = 14; y < 44; ++y)
    for (int x = 14; x < 50; ++x) p.left(x, y) = p.right(x, y) = 0.5f;
  Disparity const in = integer_input(p);
  Disparity const m1 = refine(in, p, 1), m2 = refine(in, p, 2), m3 = refine(in, p, 3);
  EXPECT_FALSE(m2(30, 29).valid());
  EXPECT_FALSE(m3(30, 29).valid());
  EXPECT_TRUE(m1(30, 29).valid());
  EXPECT_EQ(m1(30, 29).child(), in(30, 29).child());
  // Textured pixels far from the square are refined.
  EXPECT_TRUE(m2(58, 57).valid());
  EXPECT_NEAR(m2(58, 57).child().x(), 2.3, 0.05);
}

TEST(SubpixelView, VerboseReportsProgressOnTheLogOnly) {
  Pair const p = make_pair(2.3, 0, 0, 0, 48);
  Disparity const in = integer_input(p);
  std::ostringstream console;
  system_log().set_console_stream(console);
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  Disparity quiet = SubpixelView<NullStereoPreprocessingFilter>(in, p.left, p.right, 7, 7, true, true, 1,
                                                               NullStereoPreprocessingFilter(), false);
  std::string const after_quiet = console.str();
  Disparity loud = SubpixelView<NullStereoPreprocessingFilter>(in, p.left, p.right, 7, 7, true, true, 1,
                                                              NullStereoPreprocessingFilter(), true);
  std::string const out = testing::internal::GetCapturedStdout(), err = testing::internal::GetCapturedStderr();
  system_log().set_console_stream(std::cout);
  EXPECT_EQ(after_quiet, "");
  EXPECT_NE(console.str().find("SubpixelView: mode 1, 100% done"), std::string::npos) << console.str();
  EXPECT_EQ(out, "");
  EXPECT_EQ(err, "");
}

