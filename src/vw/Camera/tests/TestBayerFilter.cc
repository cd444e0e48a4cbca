// Tests of vw/Camera/BayerFilter.h: quality against bilinear on real photographs, exact
// known answers, the SIMD kernels against plain ones, the four patterns' consistency, tiled
// rasterization, and the region of the mosaic a region reads (source_bbox).
#include <vw/Camera/BayerFilter.h>
#include <vw/Core/Exception.h>
#include <vw/FileIO/ReadWrite.h>
#include <vw/Image/Algorithms.h>
#include <vw/Image/EdgeExtension.h>
#include <vw/Image/Manipulation.h>
#include <vw/Image/Rasterize.h>

#include "CameraTestSupport.h"
#include "BayerTestUtils.h"

#include <gtest/gtest.h>
#include <hwy/targets.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <random>
#include <string>
#include <type_traits>

using namespace vw;
using namespace vw::camera;
using namespace vw::camera::test;

namespace {

constexpr BayerPattern kPatterns[] = {BayerPattern::RGGB, BayerPattern::BGGR, BayerPattern::GRBG,
                                      BayerPattern::GBRG};

template <class T> ImageView<PixelRGB<T>> demosaic(ImageView<T> const& m, BayerPattern p) {
  ImageView<PixelRGB<T>> out = inverse_bayer_filter(m, p);
  return out;
}

template <class V> concept CanDemosaic = requires(V const& v) { inverse_bayer_filter(v); };

} // namespace

// Also at least the PSNR the scalar kernels had (the lowest over the four patterns, rounded
// down to 0.01 dB; the kernels' integers have not changed since, so neither have these).
TEST(BayerFilter, BeatsBilinearOnPhotographs) {
  if (!std::filesystem::exists(data_file("fruits.jpg"))) GTEST_SKIP() << "no " << data_file("fruits.jpg");
  struct Photo { char const* name; double min_psnr; };
  for (auto [name, min_psnr] : {Photo{"fruits.jpg", 37.03}, Photo{"baboon.jpg", 25.31}, Photo{"building.jpg", 39.51}}) {
    ImageView<PixelRGB<uint8_t>> full;
    read_image(full, data_file(name));
    ImageView<PixelRGB<uint8_t>> rgb = crop(full, 0, 0, std::min(full.cols(), 320), std::min(full.rows(), 240));
    for (BayerPattern p : kPatterns) {
      ImageView<uint8_t> m = mosaic(rgb, p);
      double const ours = psnr(rgb, demosaic(m, p), 2);
      double const bilinear = psnr(rgb, bilinear_demosaic(m, p), 2);
      RecordProperty(std::string(name) + "_" + std::to_string(int(p)), std::to_string(ours));
      std::printf("%-13s pattern %d  PSNR ours %.2f dB  bilinear %.2f dB\n", name, int(p), ours, bilinear);
      EXPECT_GE(ours, bilinear + 1.5) << name << " pattern " << int(p);
      EXPECT_GE(ours, min_psnr) << name << " pattern " << int(p);
    }
  }
}

TEST(BayerFilter, FlatColourIsExact) {
  for (BayerPattern p : kPatterns) {
    for (auto c : {PixelRGB<uint8_t>(200, 17, 96), PixelRGB<uint8_t>(255, 0, 255), PixelRGB<uint8_t>(0, 255, 1)}) {
      ImageView<PixelRGB<uint8_t>> flat(9, 7);
      std::fill(flat.begin(), flat.end(), c);
      ImageView<PixelRGB<uint8_t>> out = demosaic(mosaic(flat, p), p);
      for (int32 y = 0; y < 7; ++y)
        for (int32 x = 0; x < 9; ++x) ASSERT_EQ(out(x, y), c) << x << "," << y << " pattern " << int(p);
    }
    ImageView<PixelRGB<float>> flatf(6, 5);
    std::fill(flatf.begin(), flatf.end(), PixelRGB<float>(0.25f, 0.75f, -1.5f));
    ImageView<PixelRGB<float>> outf = demosaic(mosaic(flatf, p), p);
    for (auto const& px : outf) ASSERT_EQ(px, PixelRGB<float>(0.25f, 0.75f, -1.5f));
    ImageView<PixelRGB<uint16_t>> flat16(5, 6);
    std::fill(flat16.begin(), flat16.end(), PixelRGB<uint16_t>(65535, 1000, 40000));
    ImageView<PixelRGB<uint16_t>> out16 = demosaic(mosaic(flat16, p), p);
    for (auto const& px : out16) ASSERT_EQ(px, PixelRGB<uint16_t>(65535, 1000, 40000));
  }
}

// One red sample of 160 on black (RGGB, far from the edges): the kernels' weights, read
// back (in sixteenths of 160: 10 per sixteenth).
TEST(BayerFilter, ImpulseResponseIsTheKernels) {
  ImageView<float> m(11, 11);
  std::fill(m.begin(), m.end(), 0.0f);
  m(4, 4) = 160;
  ImageView<PixelRGB<float>> out = demosaic(m, BayerPattern::RGGB);
  EXPECT_EQ(out(4, 4), PixelRGB<float>(160, 80, 120));  // R itself; G 8/16; B 12/16
  EXPECT_EQ(out(5, 4), PixelRGB<float>(80, 0, 0));      // G in an R row: R from h1 (8/16)
  EXPECT_EQ(out(4, 5), PixelRGB<float>(80, 0, 0));      // G in a B row: R from v1 (8/16)
  EXPECT_EQ(out(5, 5), PixelRGB<float>(40, 0, 0));      // B pixel: R from a diagonal (4/16)
  EXPECT_EQ(out(6, 4), PixelRGB<float>(0, -20, -30));   // next R: G -2/16, B -3/16
  EXPECT_EQ(out(6, 6), PixelRGB<float>(0, 0, 0));       // R diagonal at distance 2: no tap
  EXPECT_EQ(out(6, 5), PixelRGB<float>(0, 0, 0));       // (-2, -1): no tap
  // One green sample of 160 at (5, 4), in an R row: the asymmetric green kernels.
  std::fill(m.begin(), m.end(), 0.0f);
  m(5, 4) = 160;
  out = demosaic(m, BayerPattern::RGGB);
  EXPECT_EQ(out(5, 4), PixelRGB<float>(100, 160, 100));  // c: 10/16 in both chroma kernels
  EXPECT_EQ(out(4, 4), PixelRGB<float>(0, 40, 0));       // R pixel: G from a1 (4/16)
  EXPECT_EQ(out(6, 5), PixelRGB<float>(-20, 0, -20));    // G in a B row, diagonal: -2/16 both
  EXPECT_EQ(out(7, 4), PixelRGB<float>(-20, 0, 10));     // G in an R row, h2: R -2/16, B +1/16
  EXPECT_EQ(out(5, 6), PixelRGB<float>(10, 0, -20));     // G in an R row, v2: R +1/16, B -2/16
  EXPECT_EQ(out(5, 7), PixelRGB<float>(0, 0, 0));        // distance 3: no tap
}

// Integer results are the floating ones rounded (halves up) and saturated.
TEST(BayerFilter, IntegersRoundAndSaturate) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> u(0, 1);
  ImageView<uint8_t> m(23, 19);
  for (auto& v : m) v = u(rng) ? 255 : 0;  // hard edges everywhere: overshoots both ways
  ImageView<float> mf(23, 19);
  for (int32 y = 0; y < 19; ++y)
    for (int32 x = 0; x < 23; ++x) mf(x, y) = m(x, y);
  for (BayerPattern p : kPatterns) {
    ImageView<PixelRGB<uint8_t>> out = demosaic(m, p);
    ImageView<PixelRGB<float>> outf = demosaic(mf, p);
    int clipped = 0;
    for (int32 y = 0; y < 19; ++y)
      for (int32 x = 0; x < 23; ++x)
        for (int c = 0; c < 3; ++c) {
          float const f = std::floor(outf(x, y)[c] + 0.5f);
          clipped += f < 0 || f > 255;
          ASSERT_EQ(out(x, y)[c], uint8_t(std::clamp(f, 0.0f, 255.0f))) << x << "," << y << " c" << c;
        }
    EXPECT_GT(clipped, 0);
  }
}

// Cropping the mosaic by one column (row) turns RGGB into GRBG (GBRG); away from the edges
// the demosaiced crops agree exactly.
TEST(BayerFilter, PatternsAgreeUpToTheShift) {
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> u(0, 255);
  ImageView<uint8_t> m(40, 30);
  for (auto& v : m) v = uint8_t(u(rng));
  struct Case { BayerPattern base; int dx, dy; BayerPattern shifted; };
  Case const cases[] = {{BayerPattern::RGGB, 1, 0, BayerPattern::GRBG}, {BayerPattern::RGGB, 0, 1, BayerPattern::GBRG},
                        {BayerPattern::RGGB, 1, 1, BayerPattern::BGGR}, {BayerPattern::BGGR, 1, 0, BayerPattern::GBRG},
                        {BayerPattern::GRBG, 1, 1, BayerPattern::GBRG}, {BayerPattern::GBRG, 0, 1, BayerPattern::RGGB}};
  for (Case const& k : cases) {
    ImageView<PixelRGB<uint8_t>> whole = demosaic(m, k.base);
    ImageView<uint8_t> shifted = crop(m, k.dx, k.dy, 40 - k.dx, 30 - k.dy);
    ImageView<PixelRGB<uint8_t>> part = demosaic(shifted, k.shifted);
    for (int32 y = 2; y < part.rows() - 2; ++y)
      for (int32 x = 2; x < part.cols() - 2; ++x)
        ASSERT_EQ(part(x, y), whole(x + k.dx, y + k.dy)) << x << "," << y;
  }
}

TEST(BayerFilter, TiledParallelEqualsWhole) {
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> u(0, 65535);
  ImageView<uint16_t> m(61, 47);
  for (auto& v : m) v = uint16_t(u(rng));
  for (BayerPattern p : kPatterns) {
    auto view = inverse_bayer_filter(m, p);
    auto const whole = view.prerasterize(BBox2i(0, 0, 61, 47));
    for (int32 tile_rows : {1, 2, 5, 64}) {
      ImageView<PixelRGB<uint16_t>> tiled(61, 47);
      RasterizeOptions opt;
      opt.num_threads = 2;
      opt.tile_size = Vector2i(0, tile_rows);
      rasterize(view, tiled, opt);
      for (int32 y = 0; y < 47; ++y)
        for (int32 x = 0; x < 61; ++x) ASSERT_EQ(tiled(x, y), whole(x, y)) << tile_rows;
    }
    // A region starting at odd coordinates, and single pixels.
    ImageView<PixelRGB<uint16_t>> region = crop(view, 3, 5, 17, 11);
    for (int32 y = 0; y < 11; ++y)
      for (int32 x = 0; x < 17; ++x) ASSERT_EQ(region(x, y), whole(x + 3, y + 5));
    EXPECT_EQ(view(0, 0), whole(0, 0));
    EXPECT_EQ(view(60, 46), whole(60, 46));
  }
}

TEST(BayerFilter, TinyImagesAndPixelTypes) {
  for (int32 w : {1, 2, 3})
    for (int32 h : {1, 2, 3}) {
      ImageView<PixelGray<uint8_t>> m(w, h);
      for (auto& v : m) v = PixelGray<uint8_t>(90);
      ImageView<PixelRGB<uint8_t>> out = inverse_bayer_filter(m, BayerPattern::GBRG);
      ASSERT_EQ(out.cols(), w);
      for (auto const& px : out) ASSERT_EQ(px, PixelRGB<uint8_t>(90, 90, 90)) << w << "x" << h;
    }
  ImageView<int32_t> wide(4, 4);
  std::fill(wide.begin(), wide.end(), -2000000000);
  ImageView<PixelRGB<int32_t>> wout = inverse_bayer_filter(wide);
  EXPECT_EQ(wout(1, 2), PixelRGB<int32_t>(-2000000000, -2000000000, -2000000000));
}

TEST(BayerFilter, RejectsMultiChannelInput) {
  EXPECT_THROW(inverse_bayer_filter(ImageView<uint8_t>(4, 4, 3)), ArgumentErr);
  static_assert(!CanDemosaic<ImageView<PixelRGB<uint8_t>>>);
  static_assert(CanDemosaic<ImageView<PixelGray<float>>>);
  ImageView<uint8_t> empty;
  EXPECT_THROW(ImageView<PixelRGB<uint8_t>>(inverse_bayer_filter(empty).prerasterize(BBox2i(0, 0, 1, 1))),
               ArgumentErr);
}

namespace {

/// Malvar's kernels written out per pixel and per colour, as in the header's table, with
/// the reflection at every edge: the reference the library's SIMD and scalar paths must
/// match exactly.
template <class T> ImageView<PixelRGB<T>> plain_malvar(ImageView<T> const& m, BayerPattern p) {
  int32 const W = m.cols(), H = m.rows();
  auto at = [&](int32 x, int32 y) {
    return double(m(ReflectEdgeExtension::map(x, W), ReflectEdgeExtension::map(y, H)));
  };
  auto finish = [](double sixteenths) {
    if constexpr (std::is_floating_point_v<T>) return T(sixteenths / 16);
    else {
      // double(max) of a 64-bit type is 2^63 or 2^64, one more than max: compare, then convert.
      double const r = std::floor(sixteenths / 16 + 0.5);
      if (r >= double(std::numeric_limits<T>::max())) return std::numeric_limits<T>::max();
      if (r <= double(std::numeric_limits<T>::min())) return std::numeric_limits<T>::min();
      return T(r);
    }
  };
  ImageView<PixelRGB<T>> out(W, H);
  for (int32 y = 0; y < H; ++y)
    for (int32 x = 0; x < W; ++x) {
      double const c = at(x, y);
      double const h1 = at(x - 1, y) + at(x + 1, y), v1 = at(x, y - 1) + at(x, y + 1);
      double const h2 = at(x - 2, y) + at(x + 2, y), v2 = at(x, y - 2) + at(x, y + 2);
      double const d = at(x - 1, y - 1) + at(x + 1, y - 1) + at(x - 1, y + 1) + at(x + 1, y + 1);
      int const here = bayer_color(p, x, y);
      PixelRGB<T>& o = out(x, y);
      o[here] = m(x, y);
      if (here == 1) {
        int const beside = bayer_color(p, x + 1, y);
        o[beside] = finish(10 * c + 8 * h1 - 2 * d - 2 * h2 + v2);
        o[2 - beside] = finish(10 * c + 8 * v1 - 2 * d - 2 * v2 + h2);
      } else {
        o[1] = finish(8 * c + 4 * (h1 + v1) - 2 * (h2 + v2));
        o[2 - here] = finish(12 * c + 4 * d - 3 * (h2 + v2));
      }
    }
  return out;
}

template <class T> ImageView<T> random_mosaic(int32 w, int32 h, unsigned seed) {
  std::mt19937 rng(seed);
  ImageView<T> m(w, h);
  if constexpr (std::is_floating_point_v<T>) {
    std::uniform_real_distribution<T> u(-1, 1);
    for (auto& v : m) v = u(rng);
  } else {
    // Mostly extremes and a few mid values: every kernel saturates both ways somewhere.
    std::uniform_int_distribution<int> pick(0, 3);
    std::uniform_int_distribution<long long> u(std::numeric_limits<T>::min(), std::numeric_limits<T>::max());
    for (auto& v : m) {
      int const k = pick(rng);
      v = k == 0 ? std::numeric_limits<T>::min() : k == 1 ? std::numeric_limits<T>::max() : T(u(rng));
    }
  }
  return m;
}

/// Exactly the reference for channels up to 32 bits. 64-bit ones sum in double, in another
/// order than the reference: they agree to the rounding of a sum of 28 samples (2^-52 of
/// 28 * 2^63, over 16), and the pixel's own sample is exact.
template <class T> bool same_pixel(PixelRGB<T> const& got, PixelRGB<T> const& want, int own) {
  if constexpr (sizeof(T) < 8) {
    return got == want;
  } else {
    for (int c = 0; c < 3; ++c)
      if (c == own ? got[c] != want[c] : std::abs(double(got[c]) - double(want[c])) > 65536.0) return false;
    return true;
  }
}

template <class T> void expect_matches_reference(int32 w, int32 h, unsigned seed) {
  ImageView<T> const m = random_mosaic<T>(w, h, seed);
  for (BayerPattern p : kPatterns) {
    ImageView<PixelRGB<T>> const want = plain_malvar(m, p);
    ImageView<PixelRGB<T>> const got = inverse_bayer_filter(m, p);
    for (int32 y = 0; y < h; ++y)
      for (int32 x = 0; x < w; ++x)
        ASSERT_TRUE(same_pixel(got(x, y), want(x, y), bayer_color(p, x, y)))
            << got(x, y) << " for " << want(x, y) << ", " << w << "x" << h << " at " << x << "," << y
            << " pattern " << int(p);
    // A region at odd coordinates: its rows start at a green pixel and end anywhere.
    if (w > 5 && h > 3) {
      BBox2i const r(3, 1, w - 5, h - 3);
      auto const part = inverse_bayer_filter(m, p).prerasterize(r);
      for (int32 y = r.min().y(); y < r.max().y(); ++y)
        for (int32 x = r.min().x(); x < r.max().x(); ++x)
          ASSERT_TRUE(same_pixel(part(x, y), want(x, y), bayer_color(p, x, y))) << "region, at " << x << "," << y;
    }
  }
}

} // namespace

// The SIMD pair kernels (uint8, uint16) and the scalar path (the edges, the other types)
// give exactly the kernels of the header, at every width around the vector lengths.
TEST(BayerFilter, MatchesThePlainKernels) {
  unsigned seed = 1;
  for (int32 w : {1, 2, 3, 4, 5, 6, 7, 8, 9, 13, 31, 32, 33, 36, 63, 64, 65, 66, 67, 70, 129, 131, 200})
    for (int32 h : {1, 2, 5, 9}) {
      expect_matches_reference<uint8_t>(w, h, ++seed);
      expect_matches_reference<uint16_t>(w, h, ++seed);
    }
  for (int32 w : {1, 3, 8, 37})
    for (int32 h : {2, 7}) {
      expect_matches_reference<int8_t>(w, h, ++seed);
      expect_matches_reference<int16_t>(w, h, ++seed);
      expect_matches_reference<uint32_t>(w, h, ++seed);
      expect_matches_reference<int64_t>(w, h, ++seed);
    }
  // Floating point: the same sums, which may round differently in the last bit.
  ImageView<float> const mf = random_mosaic<float>(37, 11, 99);
  for (BayerPattern p : kPatterns) {
    ImageView<PixelRGB<float>> const want = plain_malvar(mf, p), got = inverse_bayer_filter(mf, p);
    for (int32 y = 0; y < 11; ++y)
      for (int32 x = 0; x < 37; ++x)
        for (int c = 0; c < 3; ++c) ASSERT_NEAR(got(x, y)[c], want(x, y)[c], 1e-6f) << x << "," << y;
  }
}

// The same on every instruction set the kernels were compiled for that this CPU runs (the
// rest of the tests see only the best one).
TEST(BayerFilter, EveryInstructionSetGivesThePlainKernels) {
  int64_t const runnable = camera::detail::bayer_simd_targets() & hwy::SupportedTargets();
  int tried = 0;
  for (int64_t bits = runnable; bits != 0; bits &= bits - 1) {
    int64_t const target = bits & -bits;
    hwy::SetSupportedTargetsForTest(target);
    SCOPED_TRACE(hwy::TargetName(target));
    unsigned seed = 500;
    for (int32 w : {7, 33, 67, 131})
      for (int32 h : {1, 6}) {
        expect_matches_reference<uint8_t>(w, h, ++seed);
        expect_matches_reference<uint16_t>(w, h, ++seed);
      }
    ++tried;
  }
  hwy::SetSupportedTargetsForTest(0);
  EXPECT_GE(tried, 1);
  std::printf("instruction sets tried: %d\n", tried);
}

// source_bbox(out) is the 5x5 neighbourhood of out, reflected at the edges: known answers.
TEST(BayerFilter, SourceBBox) {
  ImageView<uint8_t> m(40, 30);
  auto const v = inverse_bayer_filter(m);
  EXPECT_EQ(v.source_bbox(BBox2i(10, 12, 5, 3)), BBox2i(8, 10, 9, 7));
  EXPECT_EQ(v.source_bbox(BBox2i(0, 0, 3, 1)), BBox2i(0, 0, 5, 3));     // -2, -1 read 2, 1
  EXPECT_EQ(v.source_bbox(BBox2i(39, 29, 1, 1)), BBox2i(37, 27, 3, 3));  // 40, 41 read 38, 37
  EXPECT_EQ(v.source_bbox(BBox2i(0, 0, 40, 30)), BBox2i(0, 0, 40, 30));
  EXPECT_EQ(v.source_bbox(BBox2i(1, 28, 1, 2)), BBox2i(0, 26, 4, 4));
  EXPECT_TRUE(v.source_bbox(BBox2i()).empty());
  ImageView<uint8_t> one(1, 1), two(2, 3);
  EXPECT_EQ(inverse_bayer_filter(one).source_bbox(BBox2i(0, 0, 1, 1)), BBox2i(0, 0, 1, 1));
  EXPECT_EQ(inverse_bayer_filter(two).source_bbox(BBox2i(1, 0, 1, 1)), BBox2i(0, 0, 2, 3));
}

// Rasterizing a region from only source_bbox(region) of the mosaic (everything else
// scrambled) gives the pixels of the whole image's demosaic, at the borders too; and the
// region the view asks its child for is exactly source_bbox.
TEST(BayerFilter, SourceBBoxIsAllItReads) {
  // Mid-range samples: no kernel saturates, so every sample read shows in some output.
  std::mt19937 rng(23);
  std::uniform_int_distribution<int> mid(20000, 45000), u(0, 65535);
  ImageView<uint16_t> m(41, 29);
  for (auto& v : m) v = uint16_t(mid(rng));
  for (BayerPattern p : kPatterns) {
    ImageView<PixelRGB<uint16_t>> const whole = inverse_bayer_filter(m, p);
    for (BBox2i const& out : {BBox2i(0, 0, 1, 1), BBox2i(0, 0, 41, 29), BBox2i(5, 7, 9, 4), BBox2i(38, 0, 3, 29),
                              BBox2i(0, 26, 41, 3), BBox2i(1, 1, 2, 2), BBox2i(40, 28, 1, 1), BBox2i(20, 3, 1, 25)}) {
      BBox2i const src = inverse_bayer_filter(m, p).source_bbox(out);
      ImageView<uint16_t> scrambled = copy(m);
      for (int32 y = 0; y < m.rows(); ++y)
        for (int32 x = 0; x < m.cols(); ++x)
          if (!src.contains(Vector<int32, 2>(x, y))) scrambled(x, y) = uint16_t(u(rng));
      auto const part = inverse_bayer_filter(scrambled, p).prerasterize(out);
      for (int32 y = out.min().y(); y < out.max().y(); ++y)
        for (int32 x = out.min().x(); x < out.max().x(); ++x)
          ASSERT_EQ(part(x, y), whole(x, y)) << out << " at " << x << "," << y;
      // One pixel less on any side changes the result somewhere (so the box is not larger than
      // it reads) unless that side is the image's edge.
      for (int side = 0; side < 4; ++side) {
        BBox2i smaller = src;
        if (side == 0) smaller.min().x() += 1;
        if (side == 1) smaller.min().y() += 1;
        if (side == 2) smaller.max().x() -= 1;
        if (side == 3) smaller.max().y() -= 1;
        if (smaller.empty()) continue;
        ImageView<uint16_t> cut = copy(m);
        for (int32 y = 0; y < m.rows(); ++y)
          for (int32 x = 0; x < m.cols(); ++x)
            if (!smaller.contains(Vector<int32, 2>(x, y))) cut(x, y) = uint16_t(m(x, y) ^ 0x5555);
        auto const c = inverse_bayer_filter(cut, p).prerasterize(out);
        bool differs = false;
        for (int32 y = out.min().y(); y < out.max().y() && !differs; ++y)
          for (int32 x = out.min().x(); x < out.max().x() && !differs; ++x) differs = c(x, y) != whole(x, y);
        EXPECT_TRUE(differs) << out << " side " << side << " of " << src;
      }
    }
  }
}

// A memory destination is written in place (the rasterizer's direct path): a window of a
// larger image gets the region's pixels and nothing around it changes; a destination whose
// pixels are not contiguous (a transposed one) goes through prerasterize and gets the same.
TEST(BayerFilter, RasterizesStraightIntoMemory) {
  static_assert(PrefersDirectRasterize<BayerFilterView<ImageView<uint8_t>>>::value);
  ImageView<uint8_t> const m = random_mosaic<uint8_t>(77, 21, 41);
  auto const view = inverse_bayer_filter(m, BayerPattern::GBRG);
  ImageView<PixelRGB<uint8_t>> const whole = view;
  PixelRGB<uint8_t> const fill(1, 2, 3);
  ImageView<PixelRGB<uint8_t>> big(90, 30);
  std::fill(big.begin(), big.end(), fill);
  BBox2i const region(3, 2, 71, 17);
  view.rasterize(crop(big, 10, 5, 71, 17), region);
  for (int32 y = 0; y < 30; ++y)
    for (int32 x = 0; x < 90; ++x) {
      bool const inside = x >= 10 && x < 81 && y >= 5 && y < 22;
      ASSERT_EQ(big(x, y), inside ? whole(x - 7, y - 3) : fill) << x << "," << y;
    }
  ImageView<PixelRGB<uint8_t>> t(21, 77);
  view.rasterize(transpose(t), BBox2i(0, 0, 77, 21));
  for (int32 y = 0; y < 21; ++y)
    for (int32 x = 0; x < 77; ++x) ASSERT_EQ(t(y, x), whole(x, y));
  EXPECT_THROW(view.rasterize(crop(big, 0, 0, 5, 5), BBox2i(0, 0, 6, 5)), ArgumentErr);
}
