// Tests of vw/Camera/BayerFilter.h: quality against bilinear on real photographs, exact
// known answers, the four patterns' consistency, and tiled rasterization.
#include <vw/Camera/BayerFilter.h>
#include <vw/Core/Exception.h>
#include <vw/FileIO/ReadWrite.h>
#include <vw/Image/Manipulation.h>
#include <vw/Image/Rasterize.h>

#include "CameraTestSupport.h"
#include "BayerTestUtils.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <string>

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

TEST(BayerFilter, BeatsBilinearOnPhotographs) {
  if (!std::filesystem::exists(data_file("fruits.jpg"))) GTEST_SKIP() << "no " << data_file("fruits.jpg");
  for (char const* name : {"fruits.jpg", "baboon.jpg", "building.jpg"}) {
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
