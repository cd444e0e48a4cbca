// The JPEG driver through read_image/write_image and DiskImageResource: near-lossless round
// trips at quality 100, the quality setting, conversions on read, alpha dropped on write,
// and bad input (truncated, garbage, empty, absurd headers, failed writes).
#include <vw/FileIO.h>
#include <vw/FileIO/DiskImageResourceJPEG.h>
#include <vw/Core/Exception.h>

#include <gtest/gtest.h>

#include "ScratchDirTest.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include <unistd.h>

using namespace vw;
namespace fs = std::filesystem;

namespace {

using JPEGTest = NamedScratchDirTest<"jpeg">;

ImageView<PixelRGB<uint8>> rgb_gradient(int cols, int rows) {
  ImageView<PixelRGB<uint8>> img(cols, rows);
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < cols; ++x)
      img(x, y) = PixelRGB<uint8>(uint8(40 + x * 2), uint8(60 + y * 2), uint8(100 + (x + y) / 2));
  return img;
}

ImageView<PixelRGB<uint8>> rgb_noise(int cols, int rows, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> dist(0, 255);
  ImageView<PixelRGB<uint8>> img(cols, rows);
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < cols; ++x)
      img(x, y) = PixelRGB<uint8>(uint8(dist(rng)), uint8(dist(rng)), uint8(dist(rng)));
  return img;
}

std::vector<char> file_bytes(std::string const& file) {
  std::ifstream in(file, std::ios::binary);
  return std::vector<char>((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void put_bytes(std::string const& file, std::vector<char> const& bytes) {
  std::ofstream out(file, std::ios::binary);
  out.write(bytes.data(), std::streamsize(bytes.size()));
}

// Writes img, 8-bit of pixel format pf, to file through a DiskImageResourceJPEG at `quality`.
template <class ViewT> void write_jpeg(std::string const& file, ViewT const& img, PixelFormatEnum pf, int quality) {
  DiskImageResourceJPEG res(file, ImageFormat{img.cols(), img.rows(), 1, pf, VW_CHANNEL_UINT8});
  res.set_quality(quality);
  write_image(res, img);
}

void expect_ioerr_naming(std::string const& file) {
  ImageView<PixelRGB<uint8>> back;
  try {
    read_image(back, file);
    ADD_FAILURE() << "no IOErr for " << file;
  } catch (IOErr const& e) {
    EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
  }
}

} // namespace

TEST_F(JPEGTest, RegistryKnowsJPEG) {
  EXPECT_TRUE(DiskImageResource::has_file_type(".jpg"));
  EXPECT_TRUE(DiskImageResource::has_file_type(".jpeg"));
  EXPECT_TRUE(DiskImageResource::has_file_type("JPG"));
  EXPECT_TRUE(DiskImageResource::has_file_type(".JPEG"));
}

TEST_F(JPEGTest, RoundTripRGBQuality100) {
  ImageView<PixelRGB<uint8>> img = rgb_gradient(48, 40);
  write_jpeg(path("rgb.jpg"), img, VW_PIXEL_RGB, 100);
  auto res = DiskImageResource::open(path("rgb.jpg"));
  EXPECT_EQ(res->pixel_format(), VW_PIXEL_RGB);
  EXPECT_EQ(res->channel_type(), VW_CHANNEL_UINT8);
  EXPECT_EQ(res->cols(), 48);
  EXPECT_EQ(res->rows(), 40);
  ImageView<PixelRGB<uint8>> back;
  read_image(back, path("rgb.jpg"));
  ASSERT_EQ(back.cols(), 48);
  ASSERT_EQ(back.rows(), 40);
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 48; ++x)
      for (int c = 0; c < 3; ++c)
        ASSERT_LE(std::abs(int(back(x, y)[c]) - int(img(x, y)[c])), 3) << x << "," << y;
}

TEST_F(JPEGTest, RoundTripGrayQuality100) {
  ImageView<PixelGray<uint8>> img(37, 23);
  for (int y = 0; y < 23; ++y)
    for (int x = 0; x < 37; ++x) img(x, y) = PixelGray<uint8>(uint8(20 + 3 * x + 2 * y));
  write_jpeg(path("g.JPEG"), img, VW_PIXEL_GRAY, 100);
  auto res = DiskImageResource::open(path("g.JPEG"));
  EXPECT_EQ(res->pixel_format(), VW_PIXEL_GRAY);
  ImageView<PixelGray<uint8>> back;
  read_image(back, path("g.JPEG"));
  ASSERT_EQ(back.cols(), 37);
  ASSERT_EQ(back.rows(), 23);
  for (int y = 0; y < 23; ++y)
    for (int x = 0; x < 37; ++x) ASSERT_LE(std::abs(int(back(x, y).v()) - int(img(x, y).v())), 3);
}

TEST_F(JPEGTest, QualitySetting) {
  ImageView<PixelRGB<uint8>> img = rgb_noise(64, 64, 3);
  ImageFormat f{64, 64, 1, VW_PIXEL_RGB, VW_CHANNEL_UINT8};
  {
    DiskImageResourceJPEG res(path("q95.jpg"), f);
    EXPECT_EQ(res.quality(), 95);
    write_image(res, img);
  }
  write_jpeg(path("q50.jpg"), img, VW_PIXEL_RGB, 50);
  EXPECT_LT(fs::file_size(path("q50.jpg")), fs::file_size(path("q95.jpg")));
  DiskImageResourceJPEG res(path("x.jpg"), f);
  EXPECT_THROW(res.set_quality(0), ArgumentErr);
  EXPECT_THROW(res.set_quality(101), ArgumentErr);
  EXPECT_NO_THROW(res.set_quality(1));
  EXPECT_NO_THROW(res.set_quality(100));
}

TEST_F(JPEGTest, ReadIntoFloatRescales) {
  ImageView<PixelRGB<uint8>> img(16, 16);
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x) img(x, y) = PixelRGB<uint8>(255, 255, 255);
  write_image(path("white.jpg"), img);
  ImageView<PixelRGB<float>> f;
  read_image(f, path("white.jpg"));
  ASSERT_EQ(f.cols(), 16);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(f(5, 5)[c], 1.0f, 2.0 / 255);
    EXPECT_LE(f(5, 5)[c], 1.0f);
  }
}

TEST_F(JPEGTest, IntoGrayAFloatIsGrayWithOpaqueAlpha) {
  ImageView<PixelGray<uint8>> img(8, 8);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) img(x, y) = PixelGray<uint8>(102);
  write_image(path("g.jpg"), img);
  ImageView<PixelGrayA<float>> ga;
  read_image(ga, path("g.jpg"));
  EXPECT_NEAR(ga(3, 3).v(), 0.4f, 2.0 / 255);
  EXPECT_FLOAT_EQ(ga(3, 3).a(), 1.0f);
  write_image(path("rgb.jpg"), rgb_gradient(8, 8));
  read_image(ga, path("rgb.jpg"));
  EXPECT_FLOAT_EQ(ga(3, 3).a(), 1.0f);
}

TEST_F(JPEGTest, RGBAWritesAsRGBWithAlphaDropped) {
  ImageView<PixelRGBA<uint8>> img(16, 16);
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x) img(x, y) = PixelRGBA<uint8>(200, 100, 50, 255);
  write_image(path("rgba.jpg"), img);
  auto res = DiskImageResource::open(path("rgba.jpg"));
  EXPECT_EQ(res->pixel_format(), VW_PIXEL_RGB);
  ImageView<PixelRGB<uint8>> back;
  read_image(back, path("rgba.jpg"));
  EXPECT_LE(std::abs(int(back(4, 4).r()) - 200), 3);
  EXPECT_LE(std::abs(int(back(4, 4).g()) - 100), 3);
  EXPECT_LE(std::abs(int(back(4, 4).b()) - 50), 3);
  ImageView<PixelRGBA<uint8>> back4;
  read_image(back4, path("rgba.jpg"));
  EXPECT_EQ(back4(4, 4).a(), 255);
}

TEST_F(JPEGTest, TruncatedFileIsIOErrNamingTheFile) {
  write_image(path("full.jpg"), rgb_noise(64, 64, 5));
  std::vector<char> bytes = file_bytes(path("full.jpg"));
  ASSERT_GT(bytes.size(), 1000u);
  bytes.resize(bytes.size() / 2);
  put_bytes(path("half.jpg"), bytes);
  expect_ioerr_naming(path("half.jpg"));
  bytes.resize(20);
  put_bytes(path("tiny.jpg"), bytes);
  expect_ioerr_naming(path("tiny.jpg"));
}

TEST_F(JPEGTest, GarbageAndEmptyAreIOErr) {
  put_bytes(path("junk.jpg"), std::vector<char>(300, 'x'));
  expect_ioerr_naming(path("junk.jpg"));
  std::vector<char> soi_junk = {char(0xFF), char(0xD8)};
  soi_junk.resize(200, char(0x5A));
  put_bytes(path("junk2.jpg"), soi_junk);
  expect_ioerr_naming(path("junk2.jpg"));
  put_bytes(path("empty.jpg"), {});
  expect_ioerr_naming(path("empty.jpg"));
  expect_ioerr_naming(path("missing.jpg"));
}

TEST_F(JPEGTest, AbsurdHeaderIsIOErrBeforeAllocating) {
  write_image(path("small.jpg"), rgb_gradient(8, 8));
  std::vector<char> bytes = file_bytes(path("small.jpg"));
  std::size_t sof = 0;
  for (std::size_t i = 2; i + 9 < bytes.size(); ++i)
    if (uint8(bytes[i]) == 0xFF && uint8(bytes[i + 1]) == 0xC0) { sof = i; break; }
  ASSERT_NE(sof, 0u);
  auto set_size = [&](int w, int h) {
    bytes[sof + 5] = char(h >> 8); bytes[sof + 6] = char(h & 0xFF);
    bytes[sof + 7] = char(w >> 8); bytes[sof + 8] = char(w & 0xFF);
  };
  // 65000 x 65000: over the pixel limit, refused when the header is read.
  set_size(65000, 65000);
  put_bytes(path("huge.jpg"), bytes);
  EXPECT_THROW(DiskImageResource::open(path("huge.jpg")), IOErr);
  expect_ioerr_naming(path("huge.jpg"));
  // 40000 x 40000 under the limit but with no data: the header opens, reading fails
  // quickly, without allocating the whole image first.
  set_size(40000, 40000);
  put_bytes(path("big.jpg"), bytes);
  auto res = DiskImageResource::open(path("big.jpg"));
  EXPECT_EQ(res->cols(), 40000);
  std::vector<unsigned char> one(3);
  ImageFormat f{1, 1, 1, VW_PIXEL_RGB, VW_CHANNEL_UINT8};
  EXPECT_THROW(res->read(ImageBuffer::contiguous(one.data(), f), BBox2i(0, 0, 1, 1)), IOErr);
}

TEST_F(JPEGTest, UnsupportedCreateFormatsAreArgumentErr) {
  ImageFormat f{4, 4, 2, VW_PIXEL_RGB, VW_CHANNEL_UINT8};
  EXPECT_THROW(DiskImageResourceJPEG(path("p.jpg"), f), ArgumentErr);
  f.planes = 1;
  f.cols = 0;
  EXPECT_THROW(DiskImageResourceJPEG(path("p.jpg"), f), ArgumentErr);
}

TEST_F(JPEGTest, FailedWriteLeavesNoFile) {
  ImageView<PixelRGB<uint8>> img = rgb_gradient(8, 8);
  std::string const missing = path("no_such_dir/out.jpg");
  EXPECT_THROW(write_image(missing, img), IOErr);
  EXPECT_FALSE(fs::exists(missing));
  fs::create_directories(dir / "target.jpg");
  EXPECT_THROW(write_image(path("target.jpg"), img), IOErr);
  int entries = 0;
  for (auto const& e : fs::directory_iterator(dir)) {
    (void)e;
    ++entries;
  }
  EXPECT_EQ(entries, 1);  // only target.jpg/
}

// ---- Masked pixels -----------------------------------------------------------------------

// JPEG has no alpha and no nodata: masked images read all valid, and writing drops the mask
// (invalid pixels keep their values).
TEST_F(JPEGTest, MaskedReadsAllValidAndWritesDropTheMask) {
  ImageView<PixelMask<PixelGray<uint8>>> m(16, 8);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 16; ++x) {
      m(x, y) = PixelMask<PixelGray<uint8>>(PixelGray<uint8>(128));
      if (x < 8) m(x, y).invalidate();
    }
  write_image(path("m.jpg"), m);
  EXPECT_EQ(DiskImageResource::open(path("m.jpg"))->pixel_format(), VW_PIXEL_GRAY);
  ImageView<PixelMask<PixelGray<uint8>>> back;
  read_image(back, path("m.jpg"));
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 16; ++x) {
      ASSERT_TRUE(is_valid(back(x, y)));
      ASSERT_NEAR(back(x, y).child().v(), 128, 1);  // flat gray: JPEG keeps it
    }
}
