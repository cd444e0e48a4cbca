// The PNG driver through read_image/write_image and DiskImageResource: exact round trips,
// conversions on read, palette files, and bad input (truncated, garbage, absurd headers,
// unknown extensions, failed writes).
#include <vw/FileIO.h>
#include <vw/Core/Exception.h>

#include <gtest/gtest.h>

#include "ScratchDirTest.h"
#include <png.h>

#include <csetjmp>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <unistd.h>

using namespace vw;
namespace fs = std::filesystem;

namespace {

using PNGTest = NamedScratchDirTest<"png">;

template <class P> ImageView<P> noise_image(int cols, int rows, unsigned seed) {
  using T = PixelChannelType_t<P>;
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> dist(0, std::numeric_limits<T>::max());
  ImageView<P> img(cols, rows);
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < cols; ++x) {
      P p;
      for (std::size_t c = 0; c < PixelNumChannels_v<P>; ++c) p[c] = T(dist(rng));
      img(x, y) = p;
    }
  return img;
}

template <class P> void expect_round_trip(std::string const& file) {
  ImageView<P> img = noise_image<P>(37, 23, 7);
  write_image(file, img);
  auto res = DiskImageResource::open(file);
  EXPECT_EQ(res->pixel_format(), PixelFormatID_v<P>);
  EXPECT_EQ(res->channel_type(), ChannelTypeID_v<PixelChannelType_t<P>>);
  EXPECT_EQ(res->cols(), 37);
  EXPECT_EQ(res->rows(), 23);
  ImageView<P> back;
  read_image(back, file);
  ASSERT_EQ(back.cols(), 37);
  ASSERT_EQ(back.rows(), 23);
  for (int y = 0; y < 23; ++y)
    for (int x = 0; x < 37; ++x) ASSERT_EQ(back(x, y), img(x, y)) << x << "," << y;
}

// A PNG written directly with libpng: rows (already packed for bit_depth and color_type; none:
// the file ends after its header chunks), a palette, tRNS entries for it or a transparent
// colour. Returns false on a libpng error.
struct RawPng {
  png_bytepp rows;
  png_uint_32 w, h;
  int bit_depth = 8, color_type = PNG_COLOR_TYPE_GRAY, interlace = PNG_INTERLACE_NONE;
  png_colorp palette = nullptr;
  int npal = 0;
  png_bytep trans = nullptr;  // palette transparency, ntrans entries
  int ntrans = 0;
  png_color_16p trans_color = nullptr;
};
bool write_png_c(std::FILE* fp, RawPng const& p) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  if (!png) return false;
  png_infop info = png_create_info_struct(png);
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, info ? &info : nullptr);
    return false;
  }
  png_init_io(png, fp);
  png_set_IHDR(png, info, p.w, p.h, p.bit_depth, p.color_type, p.interlace, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  if (p.palette) png_set_PLTE(png, info, p.palette, p.npal);
  if (p.ntrans > 0) png_set_tRNS(png, info, p.trans, p.ntrans, nullptr);
  if (p.trans_color) png_set_tRNS(png, info, nullptr, 0, p.trans_color);
  png_write_info(png, info);
  if (p.rows) {
    png_write_image(png, p.rows);
    png_write_end(png, nullptr);
  }
  png_destroy_write_struct(&png, &info);
  return true;
}

// write_png_c into a new file; false if it cannot be created.
bool write_png_file(std::string const& file, RawPng const& p) {
  std::FILE* fp = std::fopen(file.c_str(), "wb");
  if (!fp) return false;
  bool const ok = write_png_c(fp, p);
  std::fclose(fp);
  return ok;
}

// An 8-bit palette PNG of 3x2 pixels.
RawPng palette_png(png_bytepp rows, png_colorp palette, int npal, png_bytep trans, int ntrans) {
  return {rows, 3, 2, 8, PNG_COLOR_TYPE_PALETTE, PNG_INTERLACE_NONE, palette, npal, trans, ntrans};
}

std::vector<char> slurp(std::string const& file) {
  std::ifstream in(file, std::ios::binary);
  return std::vector<char>(std::istreambuf_iterator<char>(in), {});
}

void spit(std::string const& file, char const* data, std::size_t n) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(data, std::streamsize(n));
}

} // namespace

TEST_F(PNGTest, RoundTripGray8) { expect_round_trip<PixelGray<uint8>>(path("g8.png")); }
TEST_F(PNGTest, RoundTripGrayA8) { expect_round_trip<PixelGrayA<uint8>>(path("ga8.png")); }
TEST_F(PNGTest, RoundTripRGB8) { expect_round_trip<PixelRGB<uint8>>(path("rgb8.png")); }
TEST_F(PNGTest, RoundTripRGBA8) { expect_round_trip<PixelRGBA<uint8>>(path("rgba8.png")); }
TEST_F(PNGTest, RoundTripGray16) { expect_round_trip<PixelGray<uint16>>(path("g16.png")); }
TEST_F(PNGTest, RoundTripGrayA16) { expect_round_trip<PixelGrayA<uint16>>(path("ga16.png")); }
TEST_F(PNGTest, RoundTripRGB16) { expect_round_trip<PixelRGB<uint16>>(path("rgb16.png")); }
TEST_F(PNGTest, RoundTripRGBA16) { expect_round_trip<PixelRGBA<uint16>>(path("rgba16.png")); }

TEST_F(PNGTest, ExtensionIsCaseInsensitive) {
  expect_round_trip<PixelRGB<uint8>>(path("upper.PNG"));
}

TEST_F(PNGTest, CompressionLevelsGiveTheSamePixels) {
  auto img = noise_image<PixelGray<uint8>>(50, 40, 3);
  for (int level : {0, 9}) {
    ImageFormat f{50, 40, 1, VW_PIXEL_GRAY, VW_CHANNEL_UINT8};
    DiskImageResourcePNG res(path("c.png"), f);
    res.set_compression_level(level);
    write_image(res, img);
    ImageView<PixelGray<uint8>> back;
    read_image(back, path("c.png"));
    for (int y = 0; y < 40; ++y)
      for (int x = 0; x < 50; ++x) ASSERT_EQ(back(x, y), img(x, y));
  }
  ImageFormat f{1, 1, 1, VW_PIXEL_GRAY, VW_CHANNEL_UINT8};
  DiskImageResourcePNG res(path("d.png"), f);
  EXPECT_THROW(res.set_compression_level(10), ArgumentErr);
}

TEST_F(PNGTest, ReadIntoFloatRescales) {
  ImageView<PixelGray<uint8>> img(2, 1);
  img(0, 0) = PixelGray<uint8>(255);
  img(1, 0) = PixelGray<uint8>(51);
  write_image(path("f.png"), img);
  ImageView<PixelGray<float>> f;
  read_image(f, path("f.png"));
  EXPECT_FLOAT_EQ(f(0, 0).v(), 1.0f);
  EXPECT_FLOAT_EQ(f(1, 0).v(), 0.2f);
  ImageView<float> s;
  read_image(s, path("f.png"));
  EXPECT_FLOAT_EQ(s(0, 0), 1.0f);
}

TEST_F(PNGTest, RGBIntoGrayAFloatIsGrayWithOpaqueAlpha) {
  ImageView<PixelRGB<uint8>> img(1, 1);
  img(0, 0) = PixelRGB<uint8>(255, 255, 0);
  write_image(path("rgb.png"), img);
  ImageView<PixelGrayA<float>> ga;
  read_image(ga, path("rgb.png"));
  EXPECT_NEAR(ga(0, 0).v(), 0.299f + 0.587f, 1e-5);
  EXPECT_FLOAT_EQ(ga(0, 0).a(), 1.0f);
}

TEST_F(PNGTest, FloatImageWritesAs16BitAndReadsBack) {
  ImageView<PixelRGBA<float>> img(2, 1);
  img(0, 0) = PixelRGBA<float>(0.0f, 0.25f, 0.5f, 1.0f);
  img(1, 0) = PixelRGBA<float>(1.0f, 0.75f, 0.125f, 0.5f);
  write_image(path("float.png"), img);
  auto res = DiskImageResource::open(path("float.png"));
  EXPECT_EQ(res->pixel_format(), VW_PIXEL_RGBA);  // PNG keeps alpha
  EXPECT_EQ(res->channel_type(), VW_CHANNEL_UINT16);
  ImageView<PixelRGBA<float>> back;
  read_image(back, path("float.png"));
  for (int x = 0; x < 2; ++x)
    for (int c = 0; c < 4; ++c) EXPECT_NEAR(back(x, 0)[c], img(x, 0)[c], 1.0 / 65535);
}

TEST_F(PNGTest, PaletteExpandsToRGBAndRGBA) {
  png_color palette[3] = {{255, 0, 0}, {0, 255, 0}, {0, 0, 255}};
  png_byte idx[2][3] = {{0, 1, 2}, {2, 1, 0}};
  png_bytep rows[2] = {idx[0], idx[1]};
  ASSERT_TRUE(write_png_file(path("pal.png"), palette_png(rows, palette, 3, nullptr, 0)));
  auto res = DiskImageResource::open(path("pal.png"));
  EXPECT_EQ(res->pixel_format(), VW_PIXEL_RGB);
  EXPECT_EQ(res->channel_type(), VW_CHANNEL_UINT8);
  ImageView<PixelRGB<uint8>> rgb;
  read_image(rgb, path("pal.png"));
  EXPECT_EQ(rgb(0, 0), PixelRGB<uint8>(255, 0, 0));
  EXPECT_EQ(rgb(1, 0), PixelRGB<uint8>(0, 255, 0));
  EXPECT_EQ(rgb(0, 1), PixelRGB<uint8>(0, 0, 255));

  png_byte trans[3] = {255, 128, 0};
  ASSERT_TRUE(write_png_file(path("palt.png"), palette_png(rows, palette, 3, trans, 3)));
  auto rest = DiskImageResource::open(path("palt.png"));
  EXPECT_EQ(rest->pixel_format(), VW_PIXEL_RGBA);
  ImageView<PixelRGBA<uint8>> rgba;
  read_image(rgba, path("palt.png"));
  EXPECT_EQ(rgba(0, 0), PixelRGBA<uint8>(255, 0, 0, 255));
  EXPECT_EQ(rgba(1, 0), PixelRGBA<uint8>(0, 255, 0, 128));
  EXPECT_EQ(rgba(2, 0), PixelRGBA<uint8>(0, 0, 255, 0));
}

TEST_F(PNGTest, PartialRead) {
  auto img = noise_image<PixelRGB<uint8>>(10, 8, 5);
  write_image(path("p.png"), img);
  auto res = DiskImageResource::open(path("p.png"));
  ImageView<PixelRGB<uint8>> part(4, 3);
  res->read(image_buffer_of(part), BBox2i(2, 3, 4, 3));
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 4; ++x) EXPECT_EQ(part(x, y), img(x + 2, y + 3));
}

TEST_F(PNGTest, TruncatedFileIsIOErrNamingTheFile) {
  auto img = noise_image<PixelRGB<uint8>>(64, 64, 11);
  write_image(path("full.png"), img);
  auto bytes = slurp(path("full.png"));
  ASSERT_GT(bytes.size(), 100u);
  spit(path("half.png"), bytes.data(), bytes.size() / 2);
  ImageView<PixelRGB<uint8>> back;
  try {
    read_image(back, path("half.png"));
    FAIL() << "no exception";
  } catch (IOErr const& e) {
    EXPECT_NE(std::string(e.what()).find(path("half.png")), std::string::npos) << e.what();
  }
  // Cut inside the header too.
  spit(path("tiny.png"), bytes.data(), 20);
  EXPECT_THROW(read_image(back, path("tiny.png")), IOErr);
}

TEST_F(PNGTest, GarbageIsIOErr) {
  std::mt19937 rng(1);
  std::vector<char> junk(4096);
  for (auto& c : junk) c = char(rng());
  spit(path("junk.png"), junk.data(), junk.size());
  ImageView<PixelRGB<uint8>> back;
  EXPECT_THROW(read_image(back, path("junk.png")), IOErr);
  // A PNG signature followed by garbage.
  char const sig[8] = {char(0x89), 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  std::memcpy(junk.data(), sig, 8);
  spit(path("junk2.png"), junk.data(), junk.size());
  EXPECT_THROW(read_image(back, path("junk2.png")), IOErr);
  spit(path("empty.png"), junk.data(), 0);
  EXPECT_THROW(read_image(back, path("empty.png")), IOErr);
  EXPECT_THROW(read_image(back, path("missing.png")), IOErr);
}

TEST_F(PNGTest, AbsurdHeaderIsIOErrBeforeAllocating) {
  ASSERT_TRUE(write_png_file(path("huge.png"), {nullptr, 100000, 100000}));  // only a header
  EXPECT_THROW(DiskImageResource::open(path("huge.png")), IOErr);
  ImageView<PixelGray<uint8>> back;
  EXPECT_THROW(read_image(back, path("huge.png")), IOErr);
  EXPECT_EQ(back.cols(), 0);
}

TEST_F(PNGTest, UnknownExtensionIsIOErr) {
  ImageView<PixelGray<uint8>> img(2, 2);
  try {
    write_image(path("x.nosuchformat"), img);
    FAIL() << "no exception";
  } catch (IOErr const& e) {
    std::string const what = e.what();
    EXPECT_NE(what.find("x.nosuchformat"), std::string::npos) << what;
    EXPECT_NE(what.find(".nosuchformat"), std::string::npos) << what;
  }
  EXPECT_THROW(read_image(img, path("noextension")), IOErr);
  EXPECT_FALSE(fs::exists(path("x.nosuchformat")));
}

TEST_F(PNGTest, FailedWriteLeavesNoFile) {
  ImageView<PixelGray<uint8>> img = noise_image<PixelGray<uint8>>(8, 8, 2);
  // The folder does not exist.
  std::string const missing = path("no_such_dir/out.png");
  EXPECT_THROW(write_image(missing, img), IOErr);
  EXPECT_FALSE(fs::exists(missing));
  // The destination is a folder: the temporary is written, the rename fails, and the
  // temporary is removed.
  fs::create_directories(dir / "target.png");
  EXPECT_THROW(write_image(path("target.png"), img), IOErr);
  int entries = 0;
  for (auto const& e : fs::directory_iterator(dir)) {
    (void)e;
    ++entries;
  }
  EXPECT_EQ(entries, 1);  // only target.png/
}

TEST_F(PNGTest, RegistryKnowsPNG) {
  EXPECT_TRUE(DiskImageResource::has_file_type(".png"));
  EXPECT_TRUE(DiskImageResource::has_file_type("PNG"));
  EXPECT_FALSE(DiskImageResource::has_file_type(".nosuchformat"));
}

namespace {
void write_raw(std::string const& file, std::vector<std::vector<png_byte>>& data, int w,
               int bit_depth, int color_type, int interlace = PNG_INTERLACE_NONE,
               png_color_16p trans = nullptr) {
  std::vector<png_bytep> rows;
  for (auto& r : data) rows.push_back(r.data());
  ASSERT_TRUE(write_png_file(file, {rows.data(), png_uint_32(w), png_uint_32(rows.size()), bit_depth, color_type,
                                     interlace, nullptr, 0, nullptr, 0, trans}));
}
} // namespace

TEST_F(PNGTest, LowBitDepthGrayExpandsTo8Bits) {
  // 1 bit: 1,0,1,1,0,0,0,1 | 1,0 (MSB first)
  std::vector<std::vector<png_byte>> d1 = {{0xB1, 0x80}};
  write_raw(path("g1.png"), d1, 10, 1, PNG_COLOR_TYPE_GRAY);
  ImageView<PixelGray<uint8>> g;
  read_image(g, path("g1.png"));
  int const bits[10] = {1, 0, 1, 1, 0, 0, 0, 1, 1, 0};
  ASSERT_EQ(g.cols(), 10);
  for (int x = 0; x < 10; ++x) EXPECT_EQ(g(x, 0).v(), bits[x] * 255) << x;
  // 2 bits: 0,1,2,3
  std::vector<std::vector<png_byte>> d2 = {{0x1B}};
  write_raw(path("g2.png"), d2, 4, 2, PNG_COLOR_TYPE_GRAY);
  read_image(g, path("g2.png"));
  for (int x = 0; x < 4; ++x) EXPECT_EQ(g(x, 0).v(), x * 85) << x;
  // 4 bits: 0, 15, 7
  std::vector<std::vector<png_byte>> d4 = {{0x0F, 0x70}};
  write_raw(path("g4.png"), d4, 3, 4, PNG_COLOR_TYPE_GRAY);
  read_image(g, path("g4.png"));
  EXPECT_EQ(g(0, 0).v(), 0);
  EXPECT_EQ(g(1, 0).v(), 255);
  EXPECT_EQ(g(2, 0).v(), 7 * 17);
}

TEST_F(PNGTest, GrayWithTransparentColorReadsAsGrayA) {
  std::vector<std::vector<png_byte>> d = {{0, 100, 200}};
  png_color_16 trans{};
  trans.gray = 100;
  write_raw(path("gt.png"), d, 3, 8, PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE, &trans);
  auto res = DiskImageResource::open(path("gt.png"));
  EXPECT_EQ(res->pixel_format(), VW_PIXEL_GRAYA);
  ImageView<PixelGrayA<uint8>> ga;
  read_image(ga, path("gt.png"));
  EXPECT_EQ(ga(0, 0), PixelGrayA<uint8>(0, 255));
  EXPECT_EQ(ga(1, 0).a(), 0);
  EXPECT_EQ(ga(2, 0), PixelGrayA<uint8>(200, 255));
}

TEST_F(PNGTest, InterlacedRGBAnd16BitGray) {
  int const w = 9, h = 7;
  std::vector<std::vector<png_byte>> rgb(h, std::vector<png_byte>(w * 3));
  std::vector<std::vector<png_byte>> g16(h, std::vector<png_byte>(w * 2));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      for (int c = 0; c < 3; ++c) rgb[y][x * 3 + c] = png_byte(x * 20 + y * 7 + c * 50);
      int const v = x * 7000 + y * 300;  // big-endian on disk
      g16[y][x * 2] = png_byte(v >> 8);
      g16[y][x * 2 + 1] = png_byte(v & 0xff);
    }
  write_raw(path("i.png"), rgb, w, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_ADAM7);
  ImageView<PixelRGB<uint8>> img;
  read_image(img, path("i.png"));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      ASSERT_EQ(img(x, y), PixelRGB<uint8>(rgb[y][x * 3], rgb[y][x * 3 + 1], rgb[y][x * 3 + 2]));
  write_raw(path("g16.png"), g16, w, 16, PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_ADAM7);
  ImageView<PixelGray<uint16>> gray;
  read_image(gray, path("g16.png"));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) ASSERT_EQ(gray(x, y).v(), x * 7000 + y * 300);
}

TEST_F(PNGTest, RGBAWrittenAsGrayCompositesOntoBlack) {
  // A GrayA resource fed RGBA keeps alpha; a gray one drops it (premultiplied: no change).
  ImageView<PixelRGBA<uint8>> img(1, 1);
  img(0, 0) = PixelRGBA<uint8>(100, 100, 100, 128);
  ImageFormat f{1, 1, 1, VW_PIXEL_GRAY, VW_CHANNEL_UINT8};
  DiskImageResourcePNG res(path("gray.png"), f);
  write_image(res, img);
  ImageView<PixelGrayA<uint8>> back;
  read_image(back, path("gray.png"));
  EXPECT_EQ(back(0, 0), PixelGrayA<uint8>(100, 255));
}

// ---- Masked pixels -----------------------------------------------------------------------

TEST_F(PNGTest, MaskedPixelsTravelInAlpha) {
  ImageView<PixelMask<PixelRGB<uint8>>> m(5, 4);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 5; ++x) {
      m(x, y) = PixelMask<PixelRGB<uint8>>(PixelRGB<uint8>(uint8(40 * x), uint8(50 * y), 7));
      if (x == 2 || y == 3) m(x, y).invalidate();
    }
  write_image(path("m.png"), m);
  EXPECT_EQ(DiskImageResource::open(path("m.png"))->pixel_format(), VW_PIXEL_RGBA);
  ImageView<PixelRGBA<uint8>> rgba;
  read_image(rgba, path("m.png"));
  EXPECT_EQ(rgba(2, 0).a(), 0);
  EXPECT_EQ(rgba(1, 0).a(), 255);
  ImageView<PixelMask<PixelRGB<uint8>>> back;
  read_image(back, path("m.png"));
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 5; ++x) {
      EXPECT_EQ(is_valid(back(x, y)), !(x == 2 || y == 3));
      EXPECT_EQ(back(x, y).child(), m(x, y).child());
    }
  // Gray masks become gray+alpha; a PNG without alpha reads all valid.
  ImageView<PixelMask<float>> g(3, 1);
  g(0, 0) = PixelMask<float>(0.2f);
  g(1, 0) = PixelMask<float>(0.4f);
  g(2, 0).invalidate();
  write_image(path("g.png"), g);
  EXPECT_EQ(DiskImageResource::open(path("g.png"))->pixel_format(), VW_PIXEL_GRAYA);
  ImageView<PixelMask<float>> gb;
  read_image(gb, path("g.png"));
  EXPECT_TRUE(is_valid(gb(1, 0)));
  EXPECT_FALSE(is_valid(gb(2, 0)));
  EXPECT_NEAR(gb(1, 0).child(), 0.4f, 0.5 / 255);
  ImageView<PixelGray<uint8>> plain(2, 2);
  write_image(path("p.png"), plain);
  ImageView<PixelMask<PixelGray<uint8>>> pb;
  read_image(pb, path("p.png"));
  EXPECT_TRUE(is_valid(pb(0, 0)) && is_valid(pb(1, 1)));
}
