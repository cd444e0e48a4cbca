// The TIFF driver: exact round trips of every channel type, pixel format, layout and
// compression (blocks written in shuffled order), partial reads, files made with libtiff
// directly (planar, 1/4-bit, palette, MINISWHITE, both byte orders, multi-sample), BigTIFF,
// when the file appears, bad input, concurrent reads, and files of other software (skimage's
// test images, gdal_translate's output) compared with what GDAL reads.
#include <vw/FileIO.h>
#include <vw/Core/Exception.h>

#include <gtest/gtest.h>

#include "ChannelValue.h"
#include "ScratchDirTest.h"
#define TIFF_DISABLE_DEPRECATED  // libtiff's int32 etc. would clash with vw's
#include <tiffio.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

// Specs are built with designated initializers that leave the other fields at their defaults.
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"

using namespace vw;
namespace fs = std::filesystem;

namespace {

fs::path make_temp_dir(std::string const& tag) {
  auto const* info = ::testing::UnitTest::GetInstance()->current_test_info();
  fs::path dir = fs::temp_directory_path() /
                 ("vw_tiff_" + tag + "_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

using TIFFTest = NamedScratchDirTest<"tiff">;

// An owned image of any format, contiguous (ImageBuffer::contiguous layout).
struct Raw {
  ImageFormat format;
  std::vector<unsigned char> bytes;
  explicit Raw(ImageFormat const& f)
      : format(f), bytes(std::size_t(f.cols) * f.rows * f.planes * channel_size(f.channel_type) *
                         std::size_t(num_channels(f.pixel_format))) {}
  ImageBuffer buffer() { return ImageBuffer::contiguous(bytes.data(), format); }
};

Raw noise(ImageFormat const& f, unsigned seed) {
  Raw r(f);
  std::mt19937 rng(seed);
  for (auto& b : r.bytes) b = static_cast<unsigned char>(rng());
  return r;
}

// Options for a tiled file of w x h tiles.
ImageWriteOptions tiled_options(int32 w, int32 h) {
  ImageWriteOptions opt;
  opt.tiled = true;
  opt.block_size = Vector2i(w, h);
  return opt;
}

// One channel value of a buffer as a double.
double value_at(ImageBuffer const& b, int32 x, int32 y, int32 p, int32 c) {
  auto const* q = static_cast<unsigned char const*>(b.data) + x * b.cstride + y * b.rstride + p * b.pstride +
                  c * std::ptrdiff_t(channel_size(b.format.channel_type));
  return channel_value(q, b.format.channel_type);
}

// Writes src through res the way write_image streams: one write() per block of
// block_write_size(), in a shuffled order, then flush().
ImageBuffer region(ImageBuffer const& src, BBox2i const& bb) {
  ImageBuffer part = src;
  part.data = static_cast<unsigned char*>(src.data) + bb.min()(0) * src.cstride + bb.min()(1) * src.rstride;
  part.format.cols = bb.width();
  part.format.rows = bb.height();
  return part;
}

void write_blocks(DiskImageResource& res, ImageBuffer const& src, unsigned seed) {
  Vector2i const b = res.block_write_size();
  std::vector<BBox2i> blocks;
  for (int32 y = 0; y < res.rows(); y += b(1))
    for (int32 x = 0; x < res.cols(); x += b(0))
      blocks.emplace_back(x, y, std::min(b(0), res.cols() - x), std::min(b(1), res.rows() - y));
  std::shuffle(blocks.begin(), blocks.end(), std::mt19937(seed));
  for (BBox2i const& bb : blocks) res.write(region(src, bb), bb);
  res.flush();
}

Raw read_all(DiskImageResource const& res) {
  Raw r(res.format());
  res.read(r.buffer(), BBox2i(0, 0, res.cols(), res.rows()));
  return r;
}

// ---- Files written with libtiff directly -------------------------------------------------

struct Spec {
  uint32 w = 1, h = 1;
  uint16 spp = 1, bps = 8, sf = SAMPLEFORMAT_UINT, photometric = PHOTOMETRIC_MINISBLACK;
  uint16 planar = PLANARCONFIG_CONTIG, compression = COMPRESSION_NONE;
  uint32 tile = 0;  // tile side, 0 for strips
  uint32 rps = 1;
  std::vector<uint16> extra;
  std::vector<uint16> colormap;  // r, g, b runs for palette files
  char const* mode = "w";
};

// Sample s of pixel (x, y) as raw bits (low bps bits used).
using SampleFn = std::function<uint64(uint32, uint32, uint16)>;

// Packs samples into TIFF rows (native byte order; sub-byte samples high bits first).
void pack_row(std::vector<unsigned char>& out, std::size_t offset, Spec const& s, uint32 x0, uint32 cols,
              uint32 y, uint16 first_sample, uint16 nsamples, SampleFn const& f) {
  std::size_t bit = 0;
  for (uint32 x = x0; x < x0 + cols; ++x)
    for (uint16 k = 0; k < nsamples; ++k) {
      uint64 const v = (x < s.w && y < s.h) ? f(x, y, uint16(first_sample + k)) : 0;
      if (s.bps >= 8) {
        std::memcpy(&out[offset + bit / 8], &v, s.bps / 8);  // little-endian host
      } else {
        out[offset + bit / 8] |= static_cast<unsigned char>((v & ((1u << s.bps) - 1)) << (8 - s.bps - bit % 8));
      }
      bit += s.bps;
    }
}

void make_tiff(std::string const& file, Spec const& s, SampleFn const& f) {
  TIFF* t = TIFFOpen(file.c_str(), s.mode);
  ASSERT_NE(t, nullptr);
  TIFFSetField(t, TIFFTAG_IMAGEWIDTH, s.w);
  TIFFSetField(t, TIFFTAG_IMAGELENGTH, s.h);
  TIFFSetField(t, TIFFTAG_SAMPLESPERPIXEL, s.spp);
  TIFFSetField(t, TIFFTAG_BITSPERSAMPLE, s.bps);
  TIFFSetField(t, TIFFTAG_SAMPLEFORMAT, s.sf);
  TIFFSetField(t, TIFFTAG_PHOTOMETRIC, s.photometric);
  TIFFSetField(t, TIFFTAG_PLANARCONFIG, s.planar);
  TIFFSetField(t, TIFFTAG_COMPRESSION, s.compression);
  if (!s.extra.empty()) TIFFSetField(t, TIFFTAG_EXTRASAMPLES, uint16(s.extra.size()), s.extra.data());
  if (!s.colormap.empty()) {
    std::size_t const n = s.colormap.size() / 3;
    TIFFSetField(t, TIFFTAG_COLORMAP, s.colormap.data(), s.colormap.data() + n, s.colormap.data() + 2 * n);
  }
  bool const sep = s.planar == PLANARCONFIG_SEPARATE;
  uint16 const tplanes = sep ? s.spp : 1, per = sep ? 1 : s.spp;
  if (s.tile) {
    TIFFSetField(t, TIFFTAG_TILEWIDTH, s.tile);
    TIFFSetField(t, TIFFTAG_TILELENGTH, s.tile);
    std::size_t const row = (std::size_t(s.tile) * per * s.bps + 7) / 8;
    for (uint16 p = 0; p < tplanes; ++p)
      for (uint32 ty = 0; ty < s.h; ty += s.tile)
        for (uint32 tx = 0; tx < s.w; tx += s.tile) {
          std::vector<unsigned char> buf(row * s.tile, 0);
          for (uint32 y = 0; y < s.tile; ++y)
            pack_row(buf, y * row, s, tx, s.tile, ty + y, uint16(sep ? p : 0), per, f);
          ASSERT_GE(TIFFWriteEncodedTile(t, TIFFComputeTile(t, tx, ty, 0, p), buf.data(), tmsize_t(buf.size())), 0);
        }
  } else {
    TIFFSetField(t, TIFFTAG_ROWSPERSTRIP, s.rps);
    std::size_t const row = (std::size_t(s.w) * per * s.bps + 7) / 8;
    for (uint16 p = 0; p < tplanes; ++p)
      for (uint32 y0 = 0; y0 < s.h; y0 += s.rps) {
        uint32 const rows = std::min(s.rps, s.h - y0);
        std::vector<unsigned char> buf(row * rows, 0);
        for (uint32 y = 0; y < rows; ++y) pack_row(buf, y * row, s, 0, s.w, y0 + y, uint16(sep ? p : 0), per, f);
        ASSERT_GE(TIFFWriteEncodedStrip(t, TIFFComputeStrip(t, y0, p), buf.data(), tmsize_t(buf.size())), 0);
      }
  }
  TIFFClose(t);
}

// A classic little-endian TIFF with one IFD of the given (tag, type, value) entries (values
// fit in 4 bytes) followed by `data`; offsets in entries are relative to the file start.
struct Entry {
  uint16 tag, type;
  uint32 count, value;
};
std::vector<char> hand_made_tiff(std::vector<Entry> entries, std::vector<char> const& data) {
  std::sort(entries.begin(), entries.end(), [](Entry const& a, Entry const& b) { return a.tag < b.tag; });
  std::vector<char> out;
  auto put = [&](uint64 v, int n) { for (int i = 0; i < n; ++i) out.push_back(char((v >> (8 * i)) & 0xff)); };
  put('I', 1); put('I', 1); put(42, 2); put(8, 4);
  put(entries.size(), 2);
  for (Entry const& e : entries) {
    put(e.tag, 2); put(e.type, 2); put(e.count, 4);
    if (e.type == TIFF_SHORT && e.count == 1) { put(e.value, 2); put(0, 2); }
    else put(e.value, 4);
  }
  put(0, 4);
  out.insert(out.end(), data.begin(), data.end());
  return out;
}
// Where hand_made_tiff puts `data` for n entries.
uint32 data_offset(std::size_t n) { return uint32(8 + 2 + 12 * n + 4); }

std::vector<Entry> gray_strip_entries(uint32 w, uint32 h, uint32 offset, uint32 count) {
  return {{TIFFTAG_IMAGEWIDTH, TIFF_LONG, 1, w},      {TIFFTAG_IMAGELENGTH, TIFF_LONG, 1, h},
          {TIFFTAG_BITSPERSAMPLE, TIFF_SHORT, 1, 8}, {TIFFTAG_COMPRESSION, TIFF_SHORT, 1, 1},
          {TIFFTAG_PHOTOMETRIC, TIFF_SHORT, 1, 1},   {TIFFTAG_STRIPOFFSETS, TIFF_LONG, 1, offset},
          {TIFFTAG_ROWSPERSTRIP, TIFF_LONG, 1, h},   {TIFFTAG_STRIPBYTECOUNTS, TIFF_LONG, 1, count}};
}

void spit(std::string const& file, std::vector<char> const& bytes, std::size_t n = std::size_t(-1)) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), std::streamsize(std::min(n, bytes.size())));
}

std::vector<char> slurp(std::string const& file) {
  std::ifstream in(file, std::ios::binary);
  return std::vector<char>(std::istreambuf_iterator<char>(in), {});
}

template <class E, class F> void expect_error_naming(std::string const& file, F&& f) {
  try {
    f();
    ADD_FAILURE() << "no exception for " << file;
  } catch (E const& e) {
    EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
  }
}

} // namespace

// ---- Round trips -------------------------------------------------------------------------

namespace {
struct Case {
  PixelFormatEnum pf;
  int32 planes;
};
void round_trip_all(TIFFTest& t, std::string const& compression) {
  ChannelTypeEnum const types[] = {VW_CHANNEL_INT8,   VW_CHANNEL_UINT8,  VW_CHANNEL_INT16, VW_CHANNEL_UINT16,
                                   VW_CHANNEL_INT32,  VW_CHANNEL_UINT32, VW_CHANNEL_INT64, VW_CHANNEL_UINT64,
                                   VW_CHANNEL_FLOAT32, VW_CHANNEL_FLOAT64};
  Case const cases[] = {{VW_PIXEL_GRAY, 1}, {VW_PIXEL_GRAYA, 1}, {VW_PIXEL_RGB, 1}, {VW_PIXEL_RGBA, 1},
                        {VW_PIXEL_SCALAR, 1}, {VW_PIXEL_SCALAR, 3}};
  unsigned seed = 1;
  for (ChannelTypeEnum type : types)
    for (Case const& c : cases)
      for (bool tiled : {false, true}) {
        SCOPED_TRACE(std::string(channel_type_name(type)) + " " + pixel_format_name(c.pf) + " x" +
                     std::to_string(c.planes) + (tiled ? " tiles " : " strips ") + compression);
        ImageFormat f{37, 45, c.planes, c.pf, type};
        ImageWriteOptions opt;
        opt.compression = compression;
        opt.tiled = tiled;
        opt.block_size = tiled ? Vector2i(16, 32) : Vector2i(16, 7);
        std::string const file = t.path("rt.tif");
        Raw src = noise(f, ++seed);
        if (type == VW_CHANNEL_FLOAT32 || type == VW_CHANNEL_FLOAT64) {  // some runs of equal values
          for (std::size_t i = 0; i + 64 < src.bytes.size(); i += 256) std::memset(&src.bytes[i], 0, 64);
        }
        {
          auto res = DiskImageResource::create(file, f, opt);
          EXPECT_EQ(res->block_write_size(), tiled ? Vector2i(16, 32) : Vector2i(37, 7));
          write_blocks(*res, src.buffer(), seed);
        }
        auto res = DiskImageResource::open(file);
        ASSERT_EQ(res->format().cols, 37);
        ASSERT_EQ(res->format().rows, 45);
        ASSERT_EQ(res->planes(), c.planes);
        // One scalar plane is indistinguishable from gray in a TIFF.
        ASSERT_EQ(res->pixel_format(), c.pf == VW_PIXEL_SCALAR && c.planes == 1 ? VW_PIXEL_GRAY : c.pf);
        ASSERT_EQ(res->channel_type(), type);
        EXPECT_EQ(dynamic_cast<DiskImageResourceTIFF&>(*res).is_tiled(), tiled);
        Raw back = read_all(*res);
        ASSERT_TRUE(back.bytes == src.bytes);
      }
}
} // namespace

TEST_F(TIFFTest, RoundTripEveryTypeAndFormatUncompressed) { round_trip_all(*this, "none"); }
TEST_F(TIFFTest, RoundTripEveryTypeAndFormatLZW) { round_trip_all(*this, "lzw"); }
TEST_F(TIFFTest, RoundTripEveryTypeAndFormatDeflate) { round_trip_all(*this, "Deflate"); }
TEST_F(TIFFTest, RoundTripEveryTypeAndFormatPackBits) { round_trip_all(*this, "packbits"); }

TEST_F(TIFFTest, ReadImageWriteImageThroughTheRegistry) {
  ImageView<PixelRGB<uint8>> img(300, 200);
  for (int y = 0; y < 200; ++y)
    for (int x = 0; x < 300; ++x) img(x, y) = PixelRGB<uint8>(uint8(x), uint8(y), uint8(x ^ y));
  ImageView<PixelRGB<uint8>> const copy = img;  // shares data: checked below for changes
  std::vector<PixelRGB<uint8>> before(img.data(), img.data() + 300 * 200);
  for (std::string const ext : {".tif", ".TIFF"}) {
    write_image(path("a" + ext), img);
    ImageView<PixelRGB<uint8>> back;
    read_image(back, path("a" + ext));
    ASSERT_EQ(back.cols(), 300);
    for (int y = 0; y < 200; ++y)
      for (int x = 0; x < 300; ++x) ASSERT_EQ(back(x, y), img(x, y));
  }
  // Conversions on read: RGB uint8 into gray float, and a predictor never touches the source.
  ImageFormat f{300, 200, 1, VW_PIXEL_RGB, VW_CHANNEL_UINT8};
  ImageWriteOptions opt;
  opt.compression = "lzw";
  DiskImageResourceTIFF res(path("p.tif"), f, opt);
  write_image(res, img);
  EXPECT_TRUE(std::equal(before.begin(), before.end(), copy.data()));
  ImageView<PixelGray<float>> g;
  read_image(g, path("p.tif"));
  EXPECT_NEAR(g(10, 20).v(), (0.299 * 10 + 0.587 * 20 + 0.114 * (10 ^ 20)) / 255.0, 1e-5);
}

TEST_F(TIFFTest, PartialReadsDecodeOnlyWhatTheyNeedAndMatch) {
  ImageFormat f{100, 70, 1, VW_PIXEL_RGB, VW_CHANNEL_UINT16};
  Raw src = noise(f, 3);
  ImageWriteOptions opt = tiled_options(32, 16);
  opt.compression = "deflate";
  auto w = DiskImageResource::create(path("t.tif"), f, opt);
  write_blocks(*w, src.buffer(), 1);
  auto res = DiskImageResource::open(path("t.tif"));
  EXPECT_EQ(res->native_block_size(), Vector2i(32, 16));
  for (BBox2i bb : {BBox2i(3, 4, 5, 6), BBox2i(30, 10, 40, 30), BBox2i(0, 0, 32, 16), BBox2i(64, 64, 36, 6),
                    BBox2i(99, 69, 1, 1), BBox2i(0, 20, 100, 20), BBox2i(10, 10, 0, 5)}) {
    SCOPED_TRACE(::testing::Message() << bb.min()(0) << "," << bb.min()(1) << " " << bb.width() << "x" << bb.height());
    ImageFormat pf = f;
    pf.cols = bb.width();
    pf.rows = bb.height();
    Raw part(pf);
    res->read(part.buffer(), bb);
    for (int y = 0; y < bb.height() && bb.width() > 0; ++y)
      ASSERT_EQ(0, std::memcmp(&part.bytes[std::size_t(y) * bb.width() * 6],
                               &src.bytes[(std::size_t(y + bb.min()(1)) * 100 + bb.min()(0)) * 6],
                               std::size_t(bb.width()) * 6));
  }
  // A damaged tile far from the region read does not matter: only the tiles read are decoded.
  auto bytes = slurp(path("t.tif"));
  TIFF* t = TIFFOpen(path("t.tif").c_str(), "r");
  ASSERT_NE(t, nullptr);
  uint64 const off = TIFFGetStrileOffset(t, TIFFComputeTile(t, 96, 64, 0, 0));
  uint64 const n = TIFFGetStrileByteCount(t, TIFFComputeTile(t, 96, 64, 0, 0));
  TIFFClose(t);
  for (uint64 i = 0; i < n; ++i) bytes[off + i] = char(0x5a);
  spit(path("d.tif"), bytes);
  auto damaged = DiskImageResource::open(path("d.tif"));
  ImageFormat pf = f;
  pf.cols = pf.rows = 10;
  Raw part(pf);
  EXPECT_NO_THROW(damaged->read(part.buffer(), BBox2i(0, 0, 10, 10)));
  expect_error_naming<IOErr>(path("d.tif"), [&] { damaged->read(part.buffer(), BBox2i(90, 60, 10, 10)); });
}

TEST_F(TIFFTest, StripsReportBlocksOfAtLeast64KB) {
  make_tiff(path("s.tif"), Spec{.w = 100, .h = 2000, .rps = 1}, [](uint32 x, uint32 y, uint16) { return (x + y) & 0xff; });
  auto res = DiskImageResource::open(path("s.tif"));
  EXPECT_EQ(res->native_block_size(), Vector2i(100, 656));  // ceil(65536 / 100) one-row strips
  Raw all = read_all(*res);
  EXPECT_EQ(all.bytes[1999 * 100 + 7], (7 + 1999) & 0xff);
  // One big uncompressed strip (which libtiff may present as many smaller ones).
  auto v = [](uint32 x, uint32 y, uint16 s) { return (x * 3 + y * 5 + s) & 0xff; };
  make_tiff(path("one.tif"), Spec{.w = 300, .h = 280, .spp = 3, .photometric = PHOTOMETRIC_RGB, .rps = 280}, v);
  auto one = DiskImageResource::open(path("one.tif"));
  EXPECT_GE(int64(one->native_block_size()(0)) * one->native_block_size()(1) * 3, 65536);
  ImageView<PixelRGB<uint8>> img;
  read_image(img, *one);
  ImageView<PixelRGB<uint8>> part(20, 30);
  one->read(image_buffer_of(part), BBox2i(250, 240, 20, 30));
  for (uint32 y = 0; y < 280; ++y)
    for (uint32 x = 0; x < 300; ++x)
      ASSERT_EQ(img(x, y), PixelRGB<uint8>(uint8(v(x, y, 0)), uint8(v(x, y, 1)), uint8(v(x, y, 2))));
  for (int y = 0; y < 30; ++y)
    for (int x = 0; x < 20; ++x) ASSERT_EQ(part(x, y), img(x + 250, y + 240));
}

// ---- Files made with libtiff -------------------------------------------------------------

TEST_F(TIFFTest, PlanarSeparateStripsAndTiles) {
  auto f = [](uint32 x, uint32 y, uint16 s) { return uint64(x * 1000 + y * 10 + s); };
  for (uint32 tile : {0u, 16u}) {
    SCOPED_TRACE(tile);
    make_tiff(path("rgb.tif"), Spec{.w = 40, .h = 35, .spp = 3, .bps = 16, .photometric = PHOTOMETRIC_RGB,
                                    .planar = PLANARCONFIG_SEPARATE, .compression = COMPRESSION_LZW,
                                    .tile = tile, .rps = 6}, f);
    auto res = DiskImageResource::open(path("rgb.tif"));
    EXPECT_EQ(res->pixel_format(), VW_PIXEL_RGB);
    EXPECT_EQ(res->channel_type(), VW_CHANNEL_UINT16);
    ImageView<PixelRGB<uint16>> img;
    read_image(img, *res);
    for (uint32 y = 0; y < 35; ++y)
      for (uint32 x = 0; x < 40; ++x)
        ASSERT_EQ(img(x, y), PixelRGB<uint16>(uint16(f(x, y, 0)), uint16(f(x, y, 1)), uint16(f(x, y, 2))));
    // Five planar float samples: scalar with five planes.
    make_tiff(path("five.tif"), Spec{.w = 21, .h = 18, .spp = 5, .bps = 32, .sf = SAMPLEFORMAT_IEEEFP,
                                     .planar = PLANARCONFIG_SEPARATE, .tile = tile, .rps = 4,
                                     .extra = {0, 0, 0, 0}},
              [](uint32 x, uint32 y, uint16 s) {
                float v = float(x) + 0.5f * float(y) - float(s);
                uint32 bits;
                std::memcpy(&bits, &v, 4);
                return uint64(bits);
              });
    auto five = DiskImageResource::open(path("five.tif"));
    EXPECT_EQ(five->pixel_format(), VW_PIXEL_SCALAR);
    EXPECT_EQ(five->planes(), 5);
    ImageView<float> planes;
    read_image(planes, *five);
    ASSERT_EQ(planes.planes(), 5);
    for (int p = 0; p < 5; ++p)
      for (int y = 0; y < 18; ++y)
        for (int x = 0; x < 21; ++x) ASSERT_EQ(planes(x, y, p), float(x) + 0.5f * float(y) - float(p));
  }
}

TEST_F(TIFFTest, ContiguousMultiSampleIsScalarWithPlanes) {
  make_tiff(path("m.tif"), Spec{.w = 9, .h = 7, .spp = 6, .bps = 8, .rps = 3, .extra = {0, 0, 0, 0, 0}},
            [](uint32 x, uint32 y, uint16 s) { return uint64(x + 10 * y + 100 * s) & 0xff; });
  auto res = DiskImageResource::open(path("m.tif"));
  EXPECT_EQ(res->pixel_format(), VW_PIXEL_SCALAR);
  ASSERT_EQ(res->planes(), 6);
  ImageView<uint8> img;
  read_image(img, *res);
  for (int p = 0; p < 6; ++p)
    for (int y = 0; y < 7; ++y)
      for (int x = 0; x < 9; ++x) ASSERT_EQ(img(x, y, p), (x + 10 * y + 100 * p) & 0xff);
  // Two samples with no EXTRASAMPLES are gray + alpha; RGB with a 4th unspecified sample is RGBA.
  make_tiff(path("ga.tif"), Spec{.w = 2, .h = 1, .spp = 2}, [](uint32 x, uint32, uint16 s) { return 40 * x + s; });
  EXPECT_EQ(DiskImageResource::open(path("ga.tif"))->pixel_format(), VW_PIXEL_GRAYA);
  make_tiff(path("rgbx.tif"), Spec{.w = 2, .h = 1, .spp = 4, .photometric = PHOTOMETRIC_RGB, .extra = {0}},
            [](uint32, uint32, uint16 s) { return s; });
  EXPECT_EQ(DiskImageResource::open(path("rgbx.tif"))->pixel_format(), VW_PIXEL_RGBA);
}

TEST_F(TIFFTest, BilevelAndFourBitGrayExpandToEightBits) {
  auto bit = [](uint32 x, uint32 y, uint16) { return uint64((x * 7 + y * 3) % 5 == 0); };
  for (uint32 tile : {0u, 16u}) {
    make_tiff(path("b.tif"), Spec{.w = 21, .h = 19, .bps = 1, .compression = COMPRESSION_PACKBITS, .tile = tile, .rps = 4}, bit);
    ImageView<PixelGray<uint8>> img;
    read_image(img, path("b.tif"));
    for (uint32 y = 0; y < 19; ++y)
      for (uint32 x = 0; x < 21; ++x) ASSERT_EQ(img(x, y).v(), bit(x, y, 0) * 255) << x << "," << y;
  }
  // MINISWHITE bilevel (fax style): 1 is black.
  make_tiff(path("w.tif"), Spec{.w = 13, .h = 3, .bps = 1, .photometric = PHOTOMETRIC_MINISWHITE, .rps = 3}, bit);
  ImageView<PixelGray<uint8>> w;
  read_image(w, path("w.tif"));
  for (uint32 y = 0; y < 3; ++y)
    for (uint32 x = 0; x < 13; ++x) ASSERT_EQ(w(x, y).v(), (1 - bit(x, y, 0)) * 255);
  make_tiff(path("g4.tif"), Spec{.w = 5, .h = 2, .bps = 4, .rps = 2}, [](uint32 x, uint32 y, uint16) { return x + 5 * y; });
  ImageView<PixelGray<uint8>> g;
  read_image(g, path("g4.tif"));
  for (uint32 y = 0; y < 2; ++y)
    for (uint32 x = 0; x < 5; ++x) ASSERT_EQ(g(x, y).v(), (x + 5 * y) * 17);
}

TEST_F(TIFFTest, MinIsWhiteIsInverted) {
  make_tiff(path("w16.tif"), Spec{.w = 6, .h = 4, .bps = 16, .photometric = PHOTOMETRIC_MINISWHITE, .rps = 2},
            [](uint32 x, uint32 y, uint16) { return 1000 * x + y; });
  auto res = DiskImageResource::open(path("w16.tif"));
  EXPECT_EQ(res->pixel_format(), VW_PIXEL_GRAY);
  ImageView<PixelGray<uint16>> img;
  read_image(img, *res);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 6; ++x) ASSERT_EQ(img(x, y).v(), 65535 - (1000 * x + y));
  // Gray + alpha: the alpha is not inverted.
  make_tiff(path("wa.tif"), Spec{.w = 3, .h = 1, .spp = 2, .photometric = PHOTOMETRIC_MINISWHITE,
                                 .extra = {EXTRASAMPLE_UNASSALPHA}},
            [](uint32 x, uint32, uint16 s) { return s == 0 ? 10 * x : 200 + x; });
  ImageView<PixelGrayA<uint8>> ga;
  read_image(ga, path("wa.tif"));
  for (int x = 0; x < 3; ++x) EXPECT_EQ(ga(x, 0), PixelGrayA<uint8>(uint8(255 - 10 * x), uint8(200 + x)));
}

TEST_F(TIFFTest, PaletteExpandsToRGB) {
  std::vector<uint16> map(3 * 256, 0);
  for (int i = 0; i < 256; ++i) {
    map[i] = uint16(i * 257);
    map[256 + i] = uint16((255 - i) * 257);
    map[512 + i] = uint16((i * 3 % 256) * 257);
  }
  make_tiff(path("p8.tif"), Spec{.w = 16, .h = 16, .photometric = PHOTOMETRIC_PALETTE,
                                 .compression = COMPRESSION_ADOBE_DEFLATE, .rps = 5, .colormap = map},
            [](uint32 x, uint32 y, uint16) { return x + 16 * y; });
  auto res = DiskImageResource::open(path("p8.tif"));
  EXPECT_EQ(res->pixel_format(), VW_PIXEL_RGB);
  EXPECT_EQ(res->channel_type(), VW_CHANNEL_UINT8);
  ImageView<PixelRGB<uint8>> img;
  read_image(img, *res);
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x) {
      int const i = x + 16 * y;
      ASSERT_EQ(img(x, y), PixelRGB<uint8>(uint8(i), uint8(255 - i), uint8(i * 3 % 256)));
    }
  // A 4-bit palette whose entries are true 16-bit values reads as RGB uint16.
  std::vector<uint16> map4(3 * 16);
  for (int i = 0; i < 48; ++i) map4[i] = uint16(i * 1000 + 1);
  make_tiff(path("p4.tif"), Spec{.w = 7, .h = 3, .bps = 4, .photometric = PHOTOMETRIC_PALETTE, .tile = 16, .colormap = map4},
            [](uint32 x, uint32 y, uint16) { return (x + y) % 16; });
  auto res4 = DiskImageResource::open(path("p4.tif"));
  EXPECT_EQ(res4->channel_type(), VW_CHANNEL_UINT16);
  ImageView<PixelRGB<uint16>> img4;
  read_image(img4, *res4);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 7; ++x) {
      int const i = (x + y) % 16;
      ASSERT_EQ(img4(x, y), PixelRGB<uint16>(map4[i], map4[16 + i], map4[32 + i]));
    }
}

TEST_F(TIFFTest, BothByteOrders) {
  for (char const* mode : {"wb", "wl"}) {
    SCOPED_TRACE(mode);
    make_tiff(path("i16.tif"), Spec{.w = 11, .h = 5, .bps = 16, .sf = SAMPLEFORMAT_INT, .rps = 2, .mode = mode},
              [](uint32 x, uint32 y, uint16) { return uint64(uint16(int16(x * 1000 - y * 3000))); });
    ImageView<int16> i16;
    read_image(i16, path("i16.tif"));
    for (int y = 0; y < 5; ++y)
      for (int x = 0; x < 11; ++x) ASSERT_EQ(i16(x, y), int16(x * 1000 - y * 3000));
    make_tiff(path("f64.tif"), Spec{.w = 4, .h = 3, .spp = 3, .bps = 64, .sf = SAMPLEFORMAT_IEEEFP,
                                    .photometric = PHOTOMETRIC_RGB, .compression = COMPRESSION_ADOBE_DEFLATE,
                                    .tile = 16, .mode = mode},
              [](uint32 x, uint32 y, uint16 s) {
                double v = x * 0.25 - y * 1e10 + s;
                uint64 b;
                std::memcpy(&b, &v, 8);
                return b;
              });
    ImageView<PixelRGB<double>> f64;
    read_image(f64, path("f64.tif"));
    for (int y = 0; y < 3; ++y)
      for (int x = 0; x < 4; ++x)
        for (int s = 0; s < 3; ++s) ASSERT_EQ(f64(x, y)[s], x * 0.25 - y * 1e10 + s);
    auto bytes = slurp(path("f64.tif"));
    EXPECT_EQ(bytes[0], mode[1] == 'b' ? 'M' : 'I');
  }
}

// ---- BigTIFF, options, when the file appears ----------------------------------------------

TEST_F(TIFFTest, BigTIFFForcedOnASmallImage) {
  ImageFormat f{50, 40, 1, VW_PIXEL_RGBA, VW_CHANNEL_UINT8};
  Raw src = noise(f, 9);
  for (bool big : {false, true}) {
    ImageWriteOptions opt = tiled_options(16, 16);
    opt.compression = "lzw";
    DiskImageResourceTIFF res(path("b.tif"), f, opt);
    res.set_bigtiff(big);
    write_blocks(res, src.buffer(), 4);
    EXPECT_THROW(res.set_bigtiff(true), ArgumentErr);
    auto bytes = slurp(path("b.tif"));
    ASSERT_GT(bytes.size(), 8u);
    EXPECT_EQ(int(bytes[2]), big ? 43 : 42);
    EXPECT_TRUE(read_all(*DiskImageResource::open(path("b.tif"))).bytes == src.bytes);
  }
}

TEST_F(TIFFTest, CompressionTagsPredictorAndLevel) {
  ImageFormat f{128, 96, 1, VW_PIXEL_RGB, VW_CHANNEL_UINT16};
  Raw src(f);
  for (std::size_t i = 0; i < src.bytes.size() / 2; ++i) {
    uint16 const v = uint16((i % 384) * 50 + (i / 384) * 7);
    std::memcpy(&src.bytes[2 * i], &v, 2);
  }
  struct C { std::string name; int level; uint16 tag, predictor; };
  std::map<std::string, std::uintmax_t> sizes;
  for (C const& c : {C{"", -1, COMPRESSION_NONE, PREDICTOR_NONE}, C{"LZW", -1, COMPRESSION_LZW, PREDICTOR_HORIZONTAL},
                     C{"deflate", 1, COMPRESSION_ADOBE_DEFLATE, PREDICTOR_HORIZONTAL},
                     C{"deflate", 9, COMPRESSION_ADOBE_DEFLATE, PREDICTOR_HORIZONTAL},
                     C{"packbits", -1, COMPRESSION_PACKBITS, PREDICTOR_NONE}}) {
    std::string const file = path(c.name + std::to_string(c.level) + ".tif");
    ImageWriteOptions opt;
    opt.compression = c.name;
    opt.compression_level = c.level;
    auto w = DiskImageResource::create(file, f, opt);
    write_blocks(*w, src.buffer(), 1);
    TIFF* t = TIFFOpen(file.c_str(), "r");
    ASSERT_NE(t, nullptr);
    uint16 tag = 0, predictor = PREDICTOR_NONE;
    TIFFGetField(t, TIFFTAG_COMPRESSION, &tag);
    if (tag == COMPRESSION_LZW || tag == COMPRESSION_ADOBE_DEFLATE)  // the codecs that have it
      TIFFGetFieldDefaulted(t, TIFFTAG_PREDICTOR, &predictor);
    TIFFClose(t);
    EXPECT_EQ(tag, c.tag) << file;
    EXPECT_EQ(predictor, c.predictor) << file;
    EXPECT_TRUE(read_all(*DiskImageResource::open(file)).bytes == src.bytes) << file;
    sizes[c.name + std::to_string(c.level)] = fs::file_size(file);
  }
  EXPECT_LT(sizes["deflate9"], sizes["deflate1"]);
  EXPECT_LT(sizes["deflate1"], sizes["-1"] / 4);  // smooth data: the predictor pays
  EXPECT_LT(sizes["LZW-1"], sizes["-1"] / 2);
  // Floating-point data gets the floating-point predictor.
  ImageWriteOptions opt;
  opt.compression = "deflate";
  auto w = DiskImageResource::create(path("f.tif"), ImageFormat{8, 8, 1, VW_PIXEL_GRAY, VW_CHANNEL_FLOAT32}, opt);
  write_blocks(*w, noise(ImageFormat{8, 8, 1, VW_PIXEL_GRAY, VW_CHANNEL_FLOAT32}, 1).buffer(), 1);
  TIFF* t = TIFFOpen(path("f.tif").c_str(), "r");
  ASSERT_NE(t, nullptr);
  uint16 predictor = 0;
  TIFFGetFieldDefaulted(t, TIFFTAG_PREDICTOR, &predictor);
  TIFFClose(t);
  EXPECT_EQ(predictor, PREDICTOR_FLOATINGPOINT);
}

TEST_F(TIFFTest, BadOptionsAreArgumentErrNamingTheFile) {
  ImageFormat f{64, 64, 1, VW_PIXEL_GRAY, VW_CHANNEL_UINT8};
  ImageWriteOptions opt;
  opt.compression = "jpeg2000";
  expect_error_naming<ArgumentErr>(path("o.tif"), [&] { DiskImageResource::create(path("o.tif"), f, opt); });
  opt.compression = "deflate";
  opt.compression_level = 12;
  expect_error_naming<ArgumentErr>(path("o.tif"), [&] { DiskImageResource::create(path("o.tif"), f, opt); });
  opt.compression_level = 9;
  opt.tiled = true;
  opt.block_size = Vector2i(20, 32);
  expect_error_naming<ArgumentErr>(path("o.tif"), [&] { DiskImageResource::create(path("o.tif"), f, opt); });
  opt.tiled = false;
  opt.block_size = Vector2i(20, 0);
  expect_error_naming<ArgumentErr>(path("o.tif"), [&] { DiskImageResource::create(path("o.tif"), f, opt); });
  ImageFormat rgb2{8, 8, 2, VW_PIXEL_RGB, VW_CHANNEL_UINT8};
  expect_error_naming<ArgumentErr>(path("o.tif"), [&] { DiskImageResource::create(path("o.tif"), rgb2, {}); });
  // Regions not on the block grid.
  opt = {};
  opt.block_size = Vector2i(64, 16);
  auto res = DiskImageResource::create(path("o.tif"), f, opt);
  Raw src = noise(ImageFormat{64, 10, 1, VW_PIXEL_GRAY, VW_CHANNEL_UINT8}, 1);
  expect_error_naming<ArgumentErr>(path("o.tif"), [&] { res->write(src.buffer(), BBox2i(0, 3, 64, 10)); });
  EXPECT_EQ(entries(), 0);
}

TEST_F(TIFFTest, FileAppearsOnlyWhenCompleteAndFlushed) {
  ImageFormat f{40, 40, 1, VW_PIXEL_GRAY, VW_CHANNEL_UINT16};
  Raw src = noise(f, 5);
  ImageWriteOptions opt = tiled_options(16, 16);
  {
    auto res = DiskImageResource::create(path("c.tif"), f, opt);
    EXPECT_EQ(res->block_write_size(), Vector2i(16, 16));
    // Two rows of tiles (a region of 3x2 blocks, the last one clipped) in one call.
    ImageBuffer top = src.buffer();
    top.format.rows = 32;
    res->write(top, BBox2i(0, 0, 40, 32));
    EXPECT_FALSE(fs::exists(path("c.tif")));
    try {
      res->flush();
      ADD_FAILURE() << "flush of an incomplete file";
    } catch (IOErr const& e) {
      EXPECT_NE(std::string(e.what()).find("3 of 9 blocks"), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(path("c.tif")));
  }  // destroyed incomplete: nothing left
  EXPECT_EQ(entries(), 0);
  {
    auto res = DiskImageResource::create(path("c.tif"), f, opt);
    write_blocks(*res, src.buffer(), 11);
    EXPECT_TRUE(fs::exists(path("c.tif")));
    EXPECT_NO_THROW(res->flush());  // again: nothing to do
    EXPECT_THROW(res->write(src.buffer(), BBox2i(0, 0, 40, 40)), ArgumentErr);
  }
  EXPECT_EQ(entries(), 1);
  EXPECT_TRUE(read_all(*DiskImageResource::open(path("c.tif"))).bytes == src.bytes);
  // Everything written, never flushed: the destination stays as it was.
  Raw other = noise(f, 6);
  {
    auto res = DiskImageResource::create(path("c.tif"), f, opt);
    res->write(other.buffer(), BBox2i(0, 0, 40, 40));
  }
  EXPECT_EQ(entries(), 1);
  EXPECT_TRUE(read_all(*DiskImageResource::open(path("c.tif"))).bytes == src.bytes);
}

TEST_F(TIFFTest, FailedWriteLeavesNoFile) {
  ImageView<PixelGray<uint8>> img(8, 8);
  std::string const missing = path("no_such_dir/out.tif");
  expect_error_naming<IOErr>(missing, [&] { write_image(missing, img); });
  EXPECT_FALSE(fs::exists(missing));
  fs::create_directories(dir / "target.tif");  // rename onto a folder fails at commit
  EXPECT_THROW(write_image(path("target.tif"), img), IOErr);
  EXPECT_EQ(entries(), 1);
}

// ---- Bad input ---------------------------------------------------------------------------

TEST_F(TIFFTest, TruncatedFilesAreIOErrNamingTheFile) {
  ImageFormat f{64, 64, 1, VW_PIXEL_RGB, VW_CHANNEL_UINT8};
  Raw src = noise(f, 2);
  for (std::string const compression : {"none", "deflate"}) {
    ImageWriteOptions opt;
    opt.compression = compression;
    opt.block_size = Vector2i(64, 8);
    auto w = DiskImageResource::create(path("full.tif"), f, opt);
    write_blocks(*w, src.buffer(), 1);
    auto bytes = slurp(path("full.tif"));
    // The directory comes last: cutting the file loses it.
    spit(path("cut.tif"), bytes, bytes.size() - 40);
    expect_error_naming<IOErr>(path("cut.tif"), [&] { DiskImageResource::open(path("cut.tif")); });
    spit(path("tiny.tif"), bytes, 6);
    expect_error_naming<IOErr>(path("tiny.tif"), [&] { DiskImageResource::open(path("tiny.tif")); });
    // Strip data cut short under an intact directory: libtiff's own file, strips at the start.
    make_tiff(path("lt.tif"), Spec{.w = 64, .h = 64, .spp = 3, .photometric = PHOTOMETRIC_RGB,
                                   .compression = uint16(compression == "none" ? COMPRESSION_NONE : COMPRESSION_ADOBE_DEFLATE),
                                   .rps = 8},
              [](uint32 x, uint32 y, uint16 s) { return (x * y + s * 77) & 0xff; });
    auto lt = slurp(path("lt.tif"));
    TIFF* t = TIFFOpen(path("lt.tif").c_str(), "r");
    ASSERT_NE(t, nullptr);
    uint64 const last = TIFFGetStrileOffset(t, 7);
    TIFFClose(t);
    // Drop the bytes of the last strip but keep the directory after it: move it up.
    std::vector<char> broken(lt.begin(), lt.begin() + std::ptrdiff_t(last + 3));
    spit(path("short.tif"), broken);
    // Directory lost too: IOErr at open or at read.
    expect_error_naming<IOErr>(path("short.tif"), [&] {
      auto r = DiskImageResource::open(path("short.tif"));
      read_all(*r);
    });
  }
}

TEST_F(TIFFTest, GarbageAndEmptyFilesAreIOErr) {
  std::mt19937 rng(1);
  std::vector<char> junk(4096);
  for (auto& c : junk) c = char(rng());
  spit(path("junk.tif"), junk);
  expect_error_naming<IOErr>(path("junk.tif"), [&] { DiskImageResource::open(path("junk.tif")); });
  junk[0] = junk[1] = 'I';
  junk[2] = 42;
  junk[3] = 0;
  spit(path("junk2.tif"), junk);
  expect_error_naming<IOErr>(path("junk2.tif"), [&] { DiskImageResource::open(path("junk2.tif")); });
  spit(path("empty.tif"), junk, 0);
  expect_error_naming<IOErr>(path("empty.tif"), [&] { DiskImageResource::open(path("empty.tif")); });
  expect_error_naming<IOErr>(path("missing.tif"), [&] { DiskImageResource::open(path("missing.tif")); });
}

TEST_F(TIFFTest, LyingHeadersAreIOErrBeforeAllocating) {
  std::vector<char> pixels(64, 7);
  // A valid hand-made 8x8 file first, so the variants below fail for their one lie.
  auto good = hand_made_tiff(gray_strip_entries(8, 8, data_offset(8), 64), pixels);
  spit(path("good.tif"), good);
  Raw ok = read_all(*DiskImageResource::open(path("good.tif")));
  EXPECT_EQ(ok.bytes, std::vector<unsigned char>(64, 7));

  spit(path("huge.tif"), hand_made_tiff(gray_strip_entries(1000000000, 1000000000, data_offset(8), 64), pixels));
  expect_error_naming<IOErr>(path("huge.tif"), [&] { DiskImageResource::open(path("huge.tif")); });
  // 100000 x 100000 in one strip of 64 bytes: the strip would be 10 GB.
  spit(path("big.tif"), hand_made_tiff(gray_strip_entries(100000, 100000, data_offset(8), 64), pixels));
  expect_error_naming<IOErr>(path("big.tif"), [&] {
    auto r = DiskImageResource::open(path("big.tif"));
    Raw one(ImageFormat{1, 1, 1, VW_PIXEL_GRAY, VW_CHANNEL_UINT8});
    r->read(one.buffer(), BBox2i(0, 0, 1, 1));
  });
  // Strip offset past the end of the file.
  spit(path("off.tif"), hand_made_tiff(gray_strip_entries(8, 8, 100000, 64), pixels));
  expect_error_naming<IOErr>(path("off.tif"), [&] { read_all(*DiskImageResource::open(path("off.tif"))); });
  // A byte count running past the end, from a strip that has only half its bytes.
  spit(path("cnt.tif"), hand_made_tiff(gray_strip_entries(8, 8, data_offset(8) + 32, 6400), pixels));
  expect_error_naming<IOErr>(path("cnt.tif"), [&] { read_all(*DiskImageResource::open(path("cnt.tif"))); });
  // Missing required tags: no image length; no strip offsets.
  auto no_length = gray_strip_entries(8, 8, data_offset(7), 64);
  no_length.erase(no_length.begin() + 1);
  spit(path("nolen.tif"), hand_made_tiff(no_length, pixels));
  expect_error_naming<IOErr>(path("nolen.tif"), [&] { read_all(*DiskImageResource::open(path("nolen.tif"))); });
  auto no_offsets = gray_strip_entries(8, 8, data_offset(7), 64);
  no_offsets.erase(no_offsets.begin() + 5);
  spit(path("nooff.tif"), hand_made_tiff(no_offsets, pixels));
  expect_error_naming<IOErr>(path("nooff.tif"), [&] { read_all(*DiskImageResource::open(path("nooff.tif"))); });
  // 12-bit samples: not a layout this driver reads.
  auto twelve = gray_strip_entries(8, 8, data_offset(8), 64);
  twelve[2].value = 12;
  spit(path("b12.tif"), hand_made_tiff(twelve, pixels));
  expect_error_naming<IOErr>(path("b12.tif"), [&] { DiskImageResource::open(path("b12.tif")); });
}

TEST_F(TIFFTest, BrokenTileOffsetIsIOErr) {
  ImageFormat f{64, 64, 1, VW_PIXEL_GRAY, VW_CHANNEL_UINT8};
  Raw src = noise(f, 8);
  ImageWriteOptions opt = tiled_options(32, 32);
  auto w = DiskImageResource::create(path("t.tif"), f, opt);
  write_blocks(*w, src.buffer(), 3);
  // Point tile 3's offset past the end of the file: find the TileOffsets array through the
  // (classic, little-endian) directory.
  auto bytes = slurp(path("t.tif"));
  auto u32 = [&](std::size_t at) { uint32 v; std::memcpy(&v, &bytes.at(at + 3) - 3, 4); return v; };
  auto u16 = [&](std::size_t at) { uint16 v; std::memcpy(&v, &bytes.at(at + 1) - 1, 2); return v; };
  ASSERT_EQ(bytes[0], 'I');
  std::size_t const ifd = u32(4);
  bool patched = false;
  for (uint16 i = 0; i < u16(ifd); ++i) {
    std::size_t const e = ifd + 2 + 12 * std::size_t(i);
    if (u16(e) == TIFFTAG_TILEOFFSETS && u16(e + 2) == TIFF_LONG && u32(e + 4) == 4) {
      uint32 const far = uint32(bytes.size() + 1000000);
      std::memcpy(&bytes.at(u32(e + 8) + 3 * 4), &far, 4);
      patched = true;
    }
  }
  ASSERT_TRUE(patched);
  spit(path("bad.tif"), bytes);
  auto res = DiskImageResource::open(path("bad.tif"));
  Raw part(ImageFormat{32, 32, 1, VW_PIXEL_GRAY, VW_CHANNEL_UINT8});
  EXPECT_NO_THROW(res->read(part.buffer(), BBox2i(0, 0, 32, 32)));
  try {
    read_all(*res);
    FAIL() << "no exception";
  } catch (IOErr const& e) {
    std::string const what = e.what();
    EXPECT_NE(what.find(path("bad.tif")), std::string::npos) << what;
    EXPECT_NE(what.find("past the end"), std::string::npos) << what;
  }
}

TEST_F(TIFFTest, RegionOutOfRangeIsArgumentErr) {
  make_tiff(path("r.tif"), Spec{.w = 10, .h = 10, .rps = 10}, [](uint32, uint32, uint16) { return 1; });
  auto res = DiskImageResource::open(path("r.tif"));
  Raw part(ImageFormat{5, 5, 1, VW_PIXEL_GRAY, VW_CHANNEL_UINT8});
  expect_error_naming<ArgumentErr>(path("r.tif"), [&] { res->read(part.buffer(), BBox2i(8, 8, 5, 5)); });
  expect_error_naming<ArgumentErr>(path("r.tif"), [&] { res->read(part.buffer(), BBox2i(-1, 0, 5, 5)); });
  expect_error_naming<ArgumentErr>(path("r.tif"), [&] { res->read(part.buffer(), BBox2i(0, 0, 4, 5)); });
  expect_error_naming<ArgumentErr>(path("r.tif"), [&] { res->write(part.buffer(), BBox2i(0, 0, 5, 5)); });
}

TEST_F(TIFFTest, LibtiffPrintsNothing) {
  std::vector<char> pixels(64, 7);
  spit(path("off.tif"), hand_made_tiff(gray_strip_entries(8, 8, 100000, 64), pixels));
  std::mt19937 rng(3);
  std::vector<char> junk(300);
  for (auto& c : junk) c = char(rng());
  junk[0] = junk[1] = 'I';
  junk[2] = 42;
  junk[3] = junk[5] = junk[6] = junk[7] = 0;
  junk[4] = 8;
  spit(path("junk.tif"), junk);
  ::testing::internal::CaptureStderr();
  for (char const* name : {"off.tif", "junk.tif"}) {
    try {
      read_all(*DiskImageResource::open(path(name)));
    } catch (IOErr const&) {
    }
  }
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
}

// ---- Concurrency -------------------------------------------------------------------------

TEST(TIFFConcurrency, ManyThreadsReadingRegionsGetTheSamePixels) {
  fs::path const dir = make_temp_dir("c");
  ImageFormat f{320, 240, 1, VW_PIXEL_RGB, VW_CHANNEL_UINT8};
  Raw src = noise(f, 12);
  for (int i = 0; i < 320 * 240 * 3; i += 7) src.bytes[i] = 0;  // something deflate can shrink
  for (bool tiled : {true, false}) {
    std::string const file = (dir / (tiled ? "t.tif" : "s.tif")).string();
    ImageWriteOptions opt;
    opt.tiled = tiled;
    opt.block_size = Vector2i(32, 16);
    opt.compression = "deflate";
    {
      auto w = DiskImageResource::create(file, f, opt);
      write_blocks(*w, src.buffer(), 2);
    }
    auto res = DiskImageResource::open(file);
    std::atomic<int> mismatches{0}, errors{0};
    std::vector<std::thread> threads;
    for (int t = 0; t < 6; ++t)
      threads.emplace_back([&, t] {
        std::mt19937 rng(100 + t);
        for (int i = 0; i < 40; ++i) {
          int32 const x = int32(rng() % 300), y = int32(rng() % 220);
          int32 const w = 1 + int32(rng() % (320 - x)), h = 1 + int32(rng() % (240 - y));
          Raw part(ImageFormat{w, h, 1, VW_PIXEL_RGB, VW_CHANNEL_UINT8});
          try {
            res->read(part.buffer(), BBox2i(x, y, w, h));
          } catch (...) {
            ++errors;
            continue;
          }
          for (int32 r = 0; r < h; ++r)
            if (std::memcmp(&part.bytes[std::size_t(r) * w * 3], &src.bytes[(std::size_t(y + r) * 320 + x) * 3],
                            std::size_t(w) * 3) != 0)
              ++mismatches;
        }
      });
    for (auto& th : threads) th.join();
    EXPECT_EQ(errors.load(), 0);
    EXPECT_EQ(mismatches.load(), 0);
  }
  fs::remove_all(dir);
}

TEST(TIFFConcurrency, DeflateBlocksAreCompressedInParallelAndDecodeExactly) {
  fs::path const dir = make_temp_dir("p");
  for (ChannelTypeEnum type : {VW_CHANNEL_UINT8, VW_CHANNEL_UINT16, VW_CHANNEL_INT32}) {
    ImageFormat f{300, 200, 1, VW_PIXEL_RGB, type};
    Raw src = noise(f, 21);
    for (std::size_t i = 0; i < src.bytes.size(); i += 5) src.bytes[i] = 0;
    for (bool tiled : {true, false}) {
      std::string const file = (dir / (tiled ? "t.tif" : "s.tif")).string();
      ImageWriteOptions opt;
      opt.tiled = tiled;
      opt.block_size = Vector2i(32, 16);
      opt.compression = "deflate";
      {
        auto w = DiskImageResource::create(file, f, opt);
        ASSERT_TRUE(w->concurrent_writes());
        // Blocks from 4 threads at once, as write_image hands them over.
        BlockGrid const grid(f.cols, f.rows, w->block_write_size());
        std::atomic<std::size_t> next{0};
        std::vector<std::thread> threads;
        for (int t = 0; t < 4; ++t)
          threads.emplace_back([&] {
            for (std::size_t k; (k = next++) < grid.size();) {
              BBox2i const b = grid.bbox(k);
              w->write(region(src.buffer(), b), b);
            }
          });
        for (auto& th : threads) th.join();
        w->flush();
      }
      auto res = DiskImageResource::open(file);
      Raw back(f);
      res->read(back.buffer(), BBox2i(0, 0, f.cols, f.rows));
      EXPECT_EQ(back.bytes, src.bytes) << channel_type_name(type) << (tiled ? " tiled" : " strips");
    }
  }
  ImageFormat lzw{64, 64, 1, VW_PIXEL_GRAY, VW_CHANNEL_UINT8};
  ImageWriteOptions opt;
  opt.compression = "lzw";
  EXPECT_FALSE(DiskImageResource::create((dir / "l.tif").string(), lzw, opt)->concurrent_writes());
  fs::remove_all(dir);
}

// ---- Files of other software -------------------------------------------------------------

namespace {

bool have_gdal() { return std::system("gdal_translate --version > /dev/null 2>&1") == 0; }

int run(std::string const& command) { return std::system((command + " > /dev/null 2>&1").c_str()); }

// An ENVI raw dump made by gdal_translate, with its header's layout.
struct Envi {
  int32 samples = 0, lines = 0, bands = 0, type = 0;
  std::string interleave;
  bool big_endian = false;
  std::vector<char> data;
  std::size_t size() const {
    switch (type) {
      case 1: return 1;
      case 2: case 12: return 2;
      case 3: case 4: case 13: return 4;
      default: return 8;
    }
  }
  double at(int32 x, int32 y, int32 b) const {
    std::size_t i;
    if (interleave == "bsq") i = (std::size_t(b) * lines + y) * samples + x;
    else if (interleave == "bil") i = (std::size_t(y) * bands + b) * samples + x;
    else i = (std::size_t(y) * samples + x) * bands + b;
    unsigned char q[8];
    std::memcpy(q, &data[i * size()], size());
    if (big_endian) std::reverse(q, q + size());
    auto get = [&q](auto v) { std::memcpy(&v, q, sizeof v); return double(v); };
    switch (type) {
      case 1: return get(uint8());
      case 2: return get(int16());
      case 3: return get(int32());
      case 4: return get(float32());
      case 5: return get(float64());
      case 12: return get(uint16());
      case 13: return get(uint32());
      case 14: return get(int64());
      default: return get(uint64());
    }
  }
};

Envi gdal_envi(std::string const& source, std::string const& out) {
  Envi e;
  if (run("gdal_translate -of ENVI '" + source + "' '" + out + "'") != 0) return e;
  std::ifstream hdr(fs::path(out).replace_extension(".hdr"));
  std::string line;
  while (std::getline(hdr, line)) {
    auto eq = line.find('=');
    if (eq == std::string::npos) continue;
    std::string key = line.substr(0, eq), value = line.substr(eq + 1);
    key.erase(key.find_last_not_of(' ') + 1);
    value.erase(0, value.find_first_not_of(' '));
    if (key == "samples") e.samples = std::stoi(value);
    else if (key == "lines") e.lines = std::stoi(value);
    else if (key == "bands") e.bands = std::stoi(value);
    else if (key == "data type") e.type = std::stoi(value);
    else if (key == "interleave") e.interleave = value.substr(0, 3);
    else if (key == "byte order") e.big_endian = std::stoi(value) == 1;
  }
  e.data = slurp(out);
  return e;
}

// Every value of our reading of `file` against GDAL's, within tol.
void expect_same_as_gdal(std::string const& file, std::string const& envi, double tol = 0) {
  Envi const e = gdal_envi(file, envi);
  ASSERT_GT(e.samples, 0) << "gdal_translate failed on " << file;
  auto res = DiskImageResource::open(file);
  ASSERT_EQ(res->cols(), e.samples);
  ASSERT_EQ(res->rows(), e.lines);
  int32 const channels = num_channels(res->pixel_format());
  ASSERT_EQ(channels * res->planes(), e.bands);
  ASSERT_EQ(e.data.size(), std::size_t(e.samples) * e.lines * e.bands * e.size());
  Raw ours = read_all(*res);
  ImageBuffer b = ours.buffer();
  int bad = 0;
  for (int32 band = 0; band < e.bands; ++band)
    for (int32 y = 0; y < e.lines; ++y)
      for (int32 x = 0; x < e.samples; ++x) {
        double const a = value_at(b, x, y, band / channels, band % channels), g = e.at(x, y, band);
        if (!(std::abs(a - g) <= tol) && !(std::isnan(a) && std::isnan(g)) && ++bad < 5)
          ADD_FAILURE() << file << " band " << band << " (" << x << "," << y << "): " << a << " vs GDAL " << g;
      }
  EXPECT_EQ(bad, 0);
}

std::string skimage(std::string const& name) {
  return (fs::path(VW_TEST_DATA_DIR) / "skimage" / name).string();
}

} // namespace

TEST_F(TIFFTest, SkimageFilesMatchGDAL) {
  if (!fs::exists(skimage("chessboard_GRAY_U16.tif"))) GTEST_SKIP() << "no skimage test data in " VW_TEST_DATA_DIR;
  if (!have_gdal()) GTEST_SKIP() << "gdal_translate is not installed";
  for (char const* name : {"chessboard_GRAY_U16.tif", "chessboard_GRAY_U16B.tif", "multipage.tif",
                           "multipage_rgb.tif", "_blobs_3d_fiji_skeleton.tif"}) {
    SCOPED_TRACE(name);
    expect_same_as_gdal(skimage(name), path(std::string(name) + ".envi"));
  }
  auto res = DiskImageResource::open(skimage("multipage_rgb.tif"));
  EXPECT_EQ(res->pixel_format(), VW_PIXEL_RGB);
  EXPECT_EQ(res->channel_type(), VW_CHANNEL_FLOAT64);
  // The 16-bit chessboard holds the 8-bit PNG's pixels scaled to 16 bits, or the same values.
  ImageView<PixelGray<uint16>> tif16;
  read_image(tif16, skimage("chessboard_GRAY_U16.tif"));
  ImageView<PixelGray<uint8>> png;
  read_image(png, skimage("chessboard_GRAY.png"));
  ASSERT_EQ(png.cols(), tif16.cols());
  int same = 0, scaled = 0;
  for (int y = 0; y < png.rows(); ++y)
    for (int x = 0; x < png.cols(); ++x) {
      same += tif16(x, y).v() == png(x, y).v();
      scaled += tif16(x, y).v() == png(x, y).v() * 257;
    }
  EXPECT_TRUE(same == png.cols() * png.rows() || scaled == png.cols() * png.rows()) << same << " " << scaled;
}

TEST_F(TIFFTest, GdalTranslateOutputMatchesTheSourcePNG) {
  if (!fs::exists(skimage("astronaut.png"))) GTEST_SKIP() << "no skimage test data in " VW_TEST_DATA_DIR;
  if (!have_gdal()) GTEST_SKIP() << "gdal_translate is not installed";
  ImageView<PixelRGB<uint8>> png;
  read_image(png, skimage("astronaut.png"));
  std::vector<std::string> const variants = {
      "-co TILED=YES -co COMPRESS=DEFLATE", "-co COMPRESS=LZW -co PREDICTOR=2",
      "-co INTERLEAVE=BAND -co COMPRESS=PACKBITS", "-co TILED=YES -co BLOCKXSIZE=64 -co BLOCKYSIZE=32 -co INTERLEAVE=BAND",
      "-co BIGTIFF=YES -co ENDIANNESS=BIG", "-co COMPRESS=DEFLATE -co PREDICTOR=2 -co BLOCKYSIZE=1"};
  int i = 0;
  for (std::string const& co : variants) {
    SCOPED_TRACE(co);
    std::string const out = path("g" + std::to_string(i++) + ".tif");
    ASSERT_EQ(run("gdal_translate " + co + " '" + skimage("astronaut.png") + "' '" + out + "'"), 0);
    ImageView<PixelRGB<uint8>> tif;
    read_image(tif, out);
    ASSERT_EQ(tif.cols(), png.cols());
    ASSERT_EQ(tif.rows(), png.rows());
    for (int y = 0; y < png.rows(); ++y)
      for (int x = 0; x < png.cols(); ++x) ASSERT_EQ(tif(x, y), png(x, y)) << x << "," << y;
  }
  // JPEG in TIFF (YCbCr): read as RGB, the same pixels GDAL decodes (within rounding).
  std::string const jpeg = path("j.tif");
  ASSERT_EQ(run("gdal_translate -co COMPRESS=JPEG -co PHOTOMETRIC=YCBCR -co TILED=YES '" + skimage("astronaut.png") +
                "' '" + jpeg + "'"), 0);
  EXPECT_EQ(DiskImageResource::open(jpeg)->pixel_format(), VW_PIXEL_RGB);
  expect_same_as_gdal(jpeg, path("j.envi"), 2);
}

TEST_F(TIFFTest, GDALReadsWhatWeWrite) {
  if (!have_gdal()) GTEST_SKIP() << "gdal_translate is not installed";
  struct W { ImageFormat f; std::string compression; bool tiled; };
  std::vector<W> const cases = {{{70, 50, 1, VW_PIXEL_RGB, VW_CHANNEL_UINT8}, "deflate", true},
                                {{70, 50, 1, VW_PIXEL_GRAYA, VW_CHANNEL_INT16}, "lzw", false},
                                {{70, 50, 4, VW_PIXEL_SCALAR, VW_CHANNEL_FLOAT32}, "deflate", true},
                                {{70, 50, 1, VW_PIXEL_RGBA, VW_CHANNEL_UINT16}, "packbits", false},
                                {{70, 50, 1, VW_PIXEL_GRAY, VW_CHANNEL_FLOAT64}, "lzw", true}};
  int i = 0;
  for (W const& c : cases) {
    std::string const file = path("w" + std::to_string(i++) + ".tif");
    SCOPED_TRACE(file);
    Raw src = noise(c.f, unsigned(i));
    if (channel_type_is_float(c.f.channel_type))  // finite values, so NaN payloads do not matter
      for (std::size_t k = 0; k < src.bytes.size(); k += channel_size(c.f.channel_type))
        src.bytes[k + channel_size(c.f.channel_type) - 1] &= 0x3f;
    ImageWriteOptions opt;
    opt.compression = c.compression;
    opt.tiled = c.tiled;
    opt.block_size = Vector2i(32, 16);
    auto w = DiskImageResource::create(file, c.f, opt);
    write_blocks(*w, src.buffer(), 7);
    expect_same_as_gdal(file, file + ".envi");
  }
}

// Makes the seeds of the fuzz corpus (fuzz/corpus/tiff/): tiny files of each layout this
// driver reads, and checks that every one decodes. They go to a scratch folder, or to
// $VW_TIFF_CORPUS when set, which regenerates the committed corpus:
//   VW_TIFF_CORPUS=fuzz/corpus/tiff vwFileIO_TestTIFF --gtest_filter=TIFFTest.FuzzCorpusSeedsDecode
TEST_F(TIFFTest, FuzzCorpusSeedsDecode) {
  char const* out = std::getenv("VW_TIFF_CORPUS");
  fs::path const dir = out ? fs::path(out) : fs::path(path("corpus"));
  fs::create_directories(dir);
  auto file = [&](char const* name) { return (dir / name).string(); };
  struct Ours { char const* name; ImageFormat f; char const* compression; bool tiled; bool big; };
  for (Ours const& o : {Ours{"gray8_strips.tif", {9, 7, 1, VW_PIXEL_GRAY, VW_CHANNEL_UINT8}, "none", false, false},
                        Ours{"rgb8_tiles_lzw.tif", {20, 18, 1, VW_PIXEL_RGB, VW_CHANNEL_UINT8}, "lzw", true, false},
                        Ours{"rgba16_deflate.tif", {11, 9, 1, VW_PIXEL_RGBA, VW_CHANNEL_UINT16}, "deflate", false, false},
                        Ours{"graya_i16_packbits.tif", {10, 6, 1, VW_PIXEL_GRAYA, VW_CHANNEL_INT16}, "packbits", false, false},
                        Ours{"scalar3_f32_planar_lzw.tif", {8, 8, 3, VW_PIXEL_SCALAR, VW_CHANNEL_FLOAT32}, "lzw", true, false},
                        Ours{"f64_deflate.tif", {5, 5, 1, VW_PIXEL_GRAY, VW_CHANNEL_FLOAT64}, "deflate", false, false},
                        Ours{"bigtiff_tiles.tif", {17, 17, 1, VW_PIXEL_GRAY, VW_CHANNEL_UINT32}, "deflate", true, true}}) {
    ImageWriteOptions opt;
    opt.compression = o.compression;
    opt.tiled = o.tiled;
    opt.block_size = Vector2i(16, 4);
    if (o.tiled) opt.block_size = Vector2i(16, 16);
    DiskImageResourceTIFF res(file(o.name), o.f, opt);
    res.set_bigtiff(o.big);
    Raw src = noise(o.f, 1);
    for (std::size_t i = 0; i < src.bytes.size(); i += 3) src.bytes[i] = 0;
    write_blocks(res, src.buffer(), 1);
  }
  auto bit = [](uint32 x, uint32 y, uint16) { return uint64((x + y) % 3 == 0); };
  make_tiff(file("bilevel.tif"), Spec{.w = 19, .h = 5, .bps = 1, .rps = 2}, bit);
  make_tiff(file("miniswhite_tiles.tif"), Spec{.w = 19, .h = 5, .bps = 1, .photometric = PHOTOMETRIC_MINISWHITE, .tile = 16}, bit);
  std::vector<uint16> map(48);
  for (int i = 0; i < 48; ++i) map[i] = uint16(i * 1000);
  make_tiff(file("palette4.tif"), Spec{.w = 7, .h = 3, .bps = 4, .photometric = PHOTOMETRIC_PALETTE, .rps = 3, .colormap = map},
            [](uint32 x, uint32 y, uint16) { return (x + y) % 16; });
  make_tiff(file("rgb_planar_be.tif"), Spec{.w = 6, .h = 5, .spp = 3, .bps = 16, .photometric = PHOTOMETRIC_RGB,
                                            .planar = PLANARCONFIG_SEPARATE, .rps = 2, .mode = "wb"},
            [](uint32 x, uint32 y, uint16 s) { return x * 100 + y + s; });
  make_tiff(file("five_samples.tif"), Spec{.w = 4, .h = 4, .spp = 5, .bps = 8, .sf = SAMPLEFORMAT_INT, .rps = 4,
                                           .extra = {0, 0, 0, 0}},
            [](uint32 x, uint32 y, uint16 s) { return x + y + s; });
  if (have_gdal()) {
    std::string const png = (dir / "src.png").string();
    ImageView<PixelRGB<uint8>> img(16, 16);
    for (int y = 0; y < 16; ++y)
      for (int x = 0; x < 16; ++x) img(x, y) = PixelRGB<uint8>(uint8(x * 16), uint8(y * 16), 128);
    write_image(png, img);
    run("gdal_translate -co COMPRESS=JPEG -co PHOTOMETRIC=YCBCR '" + png + "' '" + file("jpeg_ycbcr.tif") + "'");
    fs::remove(png);
  }
  int seeds = 0;
  for (auto const& entry : fs::directory_iterator(dir)) {
    EXPECT_NO_THROW(read_all(*DiskImageResource::open(entry.path().string()))) << entry.path();
    ++seeds;
  }
  EXPECT_GE(seeds, 12);
}

// ---- Masked and multi-channel pixels, nodata, GeoTIFF, rescaling -------------------------

namespace {

std::string capture(std::string const& command) {
  std::string out;
  if (FILE* p = ::popen((command + " 2>&1").c_str(), "r")) {
    char buf[4096];
    std::size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
    ::pclose(p);
  }
  return out;
}
bool have_gdal_tools() { return std::system("command -v gdalinfo >/dev/null 2>&1 && command -v gdal_translate >/dev/null 2>&1") == 0; }

// gdalinfo's coordinate system (the WKT block) and geotransform lines.
std::string georeferencing(std::string const& file) {
  std::string const info = capture("gdalinfo \"" + file + "\"");
  auto const crs = info.find("Coordinate System is:");
  auto const end = info.find("Data axis to CRS axis mapping");
  auto const origin = info.find("Origin = ");
  auto const size = info.find("Pixel Size = ");
  if (crs == std::string::npos || end == std::string::npos || origin == std::string::npos || size == std::string::npos)
    return "(no georeferencing in: " + info + ")";
  return info.substr(crs, end - crs) + info.substr(origin, info.find('\n', origin) - origin) + "\n" +
         info.substr(size, info.find('\n', size) - size);
}

// The GeoTIFF and nodata tests' hand-made file: a 2x1 8-bit gray TIFF written with libtiff
// itself, with the extra tags `tags(tif)` sets (the vw tags are registered with libtiff first,
// as a write_image does).
template <class SetTags> void tiny_tiff_with(TIFFTest& t, std::string const& file, SetTags&& tags) {
  write_image(t.path("registers_the_tags.tif"), ImageView<uint8>(1, 1));
  TIFF* tif = TIFFOpen(file.c_str(), "w");
  ASSERT_TRUE(tif);
  TIFFSetField(tif, TIFFTAG_IMAGEWIDTH, 2u);
  TIFFSetField(tif, TIFFTAG_IMAGELENGTH, 1u);
  TIFFSetField(tif, TIFFTAG_SAMPLESPERPIXEL, uint16(1));
  TIFFSetField(tif, TIFFTAG_BITSPERSAMPLE, uint16(8));
  TIFFSetField(tif, TIFFTAG_PHOTOMETRIC, PHOTOMETRIC_MINISBLACK);
  TIFFSetField(tif, TIFFTAG_ROWSPERSTRIP, 1u);
  tags(tif);
  unsigned char row[2] = {1, 2};
  TIFFWriteScanline(tif, row, 0, 0);
  TIFFClose(tif);
}

// Opening file is an IOErr naming it and saying `reason`.
void expect_open_ioerr(std::string const& file, std::string const& reason) {
  try {
    DiskImageResource::open(file);
    ADD_FAILURE() << "no error opening " << file << " (expected: " << reason << ")";
  } catch (IOErr const& e) {
    EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(reason), std::string::npos) << e.what();
  }
}

// The GeoTIFF tests' georeferencing: UTM zone 11N, 30 m pixels.
GeoTIFFTags utm_tags() {
  GeoTIFFTags tags;
  tags.model_tiepoint = {0, 0, 0, 500000, 4000000, 0};
  tags.model_pixel_scale = {30, 30, 0};
  tags.geo_key_directory = {1, 1, 0, 3, 1024, 0, 1, 1, 1025, 0, 1, 1, 3072, 0, 1, 32611};
  tags.geo_ascii_params = "WGS 84 / UTM zone 11N|";
  return tags;
}

ImageView<int16> small_dem() {
  ImageView<int16> dem(10, 8);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 10; ++x) dem(x, y) = int16(100 * x - 30 * y + (x == 3 && y == 2 ? -1000 : 0));
  return dem;
}

} // namespace

TEST_F(TIFFTest, MaskedPixelsRoundTripThroughAlpha) {
  ImageView<PixelMask<PixelGray<uint8>>> gray(4, 3);
  ImageView<PixelMask<PixelRGB<float>>> rgb(4, 3);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 4; ++x) {
      gray(x, y) = PixelMask<PixelGray<uint8>>(PixelGray<uint8>(uint8(10 * x + y)));
      rgb(x, y) = PixelMask<PixelRGB<float>>(PixelRGB<float>(0.1f * x, 0.2f * y, 0.5f));
      if ((x + y) % 3 == 0) {
        gray(x, y).invalidate();
        rgb(x, y).invalidate();
      }
    }
  write_image(path("g.tif"), gray);
  write_image(path("c.tif"), rgb);
  EXPECT_EQ(DiskImageResource::open(path("g.tif"))->pixel_format(), VW_PIXEL_GRAYA);
  EXPECT_EQ(DiskImageResource::open(path("c.tif"))->pixel_format(), VW_PIXEL_RGBA);
  ImageView<PixelMask<PixelGray<uint8>>> g2;
  ImageView<PixelMask<PixelRGB<float>>> c2;
  read_image(g2, path("g.tif"));
  read_image(c2, path("c.tif"));
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 4; ++x) {
      EXPECT_EQ(is_valid(g2(x, y)), (x + y) % 3 != 0) << x << "," << y;
      EXPECT_EQ(is_valid(c2(x, y)), (x + y) % 3 != 0) << x << "," << y;
      EXPECT_EQ(g2(x, y).child(), gray(x, y).child());
      EXPECT_EQ(c2(x, y).child(), rgb(x, y).child());
    }
  // A file with neither alpha nor nodata reads all valid.
  write_image(path("plain.tif"), small_dem());
  ImageView<PixelMask<int16>> plain;
  read_image(plain, path("plain.tif"));
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 10; ++x) ASSERT_TRUE(is_valid(plain(x, y)));
  EXPECT_EQ(plain(3, 2).child(), 300 - 60 - 1000);
}

TEST_F(TIFFTest, VectorPixelsAreChannels) {
  ImageView<Vector<float, 6>> v(5, 4);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 5; ++x)
      for (int c = 0; c < 6; ++c) v(x, y)[c] = float(100 * c + 10 * y + x) + 0.25f;
  write_image(path("v6.tif"), v);
  {
    auto r = DiskImageResource::open(path("v6.tif"));
    EXPECT_EQ(r->planes(), 6);  // six samples, read as six planes of scalars, or one of 6-vectors
  }
  ImageView<Vector<float, 6>> back;
  read_image(back, path("v6.tif"));
  ASSERT_EQ(back.planes(), 1);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 5; ++x) ASSERT_EQ(back(x, y), v(x, y));
  ImageView<float> planes;
  read_image(planes, path("v6.tif"));
  EXPECT_EQ(planes.planes(), 6);
  EXPECT_EQ(planes(2, 3, 4), 400 + 30 + 2 + 0.25f);
  ImageView<Vector<float, 5>> wrong;
  expect_error_naming<ArgumentErr>(path("v6.tif"), [&] { read_image(wrong, path("v6.tif")); });
}

TEST_F(TIFFTest, MaskedDisparityIsAThreeChannelFloatTIFF) {
  ImageView<PixelMask<Vector<float, 2>>> d(6, 5);
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 6; ++x) {
      d(x, y) = PixelMask<Vector<float, 2>>(Vector<float, 2>(x - 2.5f, -0.5f * y));
      if (x == y) d(x, y).invalidate();
    }
  write_image(path("disp.tif"), d);
  TIFF* tif = TIFFOpen(path("disp.tif").c_str(), "r");
  ASSERT_TRUE(tif);
  uint16 spp = 0, bps = 0, fmt = 0, planar = 0;
  TIFFGetField(tif, TIFFTAG_SAMPLESPERPIXEL, &spp);
  TIFFGetField(tif, TIFFTAG_BITSPERSAMPLE, &bps);
  TIFFGetField(tif, TIFFTAG_SAMPLEFORMAT, &fmt);
  TIFFGetFieldDefaulted(tif, TIFFTAG_PLANARCONFIG, &planar);
  TIFFClose(tif);
  EXPECT_EQ(spp, 3);
  EXPECT_EQ(bps, 32);
  EXPECT_EQ(fmt, SAMPLEFORMAT_IEEEFP);
  EXPECT_EQ(planar, PLANARCONFIG_CONTIG);
  ImageView<PixelMask<Vector<float, 2>>> back;
  read_image(back, path("disp.tif"));
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 6; ++x) {
      EXPECT_EQ(is_valid(back(x, y)), x != y);
      EXPECT_EQ(back(x, y).child(), d(x, y).child());
    }
  // Through a DiskImageView too.
  DiskImageView<PixelMask<Vector<float, 2>>> view(path("disp.tif"));
  EXPECT_EQ(view.planes(), 1);
  EXPECT_FALSE(is_valid(view(4, 4)));
  EXPECT_EQ(view(5, 4).child(), (Vector<float, 2>(2.5f, -2.0f)));
}

TEST_F(TIFFTest, NodataIsGDALsTag) {
  ImageView<PixelMask<float>> dem(10, 8);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 10; ++x) {
      dem(x, y) = PixelMask<float>(float(10 * x + y));
      if (x == 7 && y > 3) dem(x, y).invalidate();
    }
  ImageWriteOptions o;
  o.nodata = -9999.5;
  write_image(path("dem.tif"), dem, o);
  auto r = DiskImageResource::open(path("dem.tif"));
  EXPECT_EQ(r->pixel_format(), VW_PIXEL_GRAY);  // no alpha channel needed
  ASSERT_TRUE(r->has_nodata_read());
  EXPECT_EQ(r->nodata_read(), -9999.5);
  ImageView<float> raw;
  read_image(raw, *r);
  EXPECT_EQ(raw(7, 5), -9999.5f);
  EXPECT_EQ(raw(7, 3), 73.0f);
  ImageView<PixelMask<float>> back;
  read_image(back, *r);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 10; ++x) EXPECT_EQ(is_valid(back(x, y)), is_valid(dem(x, y))) << x << "," << y;
  if (!have_gdal_tools()) GTEST_SKIP() << "gdalinfo / gdal_translate are not installed";
  EXPECT_NE(capture("gdalinfo \"" + path("dem.tif") + "\"").find("NoData Value=-9999.5"), std::string::npos);
  // A nodata value gdal_translate set masks the pixels that have it.
  write_image(path("int.tif"), small_dem());
  ASSERT_EQ(std::system(("gdal_translate -q -a_nodata -760 \"" + path("int.tif") + "\" \"" + path("nd.tif") + "\"").c_str()), 0);
  ImageView<PixelMask<int16>> masked;
  read_image(masked, path("nd.tif"));
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 10; ++x) EXPECT_EQ(is_valid(masked(x, y)), !(x == 3 && y == 2)) << x << "," << y;
}

TEST_F(TIFFTest, BadNodataTagIsAnIOErr) {
  for (char const* text : {"abc", "12 m", ""}) {
    tiny_tiff_with(*this, path("bad.tif"), [&](TIFF* tif) { TIFFSetField(tif, TIFFTAG_GDAL_NODATA, text); });
    if (!*text) {  // an empty tag is no tag
      EXPECT_FALSE(DiskImageResource::open(path("bad.tif"))->has_nodata_read());
      continue;
    }
    expect_open_ioerr(path("bad.tif"), "GDAL_NODATA");
  }
}

TEST_F(TIFFTest, GeoTIFFTagsRoundTrip) {
  GeoTIFFTags const tags = utm_tags();
  ImageFormat f;
  f.cols = 10;
  f.rows = 8;
  f.pixel_format = VW_PIXEL_GRAY;
  f.channel_type = VW_CHANNEL_INT16;
  {
    auto r = DiskImageResource::create(path("g.tif"), f);
    auto& t = dynamic_cast<DiskImageResourceTIFF&>(*r);
    EXPECT_TRUE(t.geotiff_tags().empty());
    t.set_geotiff_tags(tags);
    write_image(*r, small_dem());
    EXPECT_THROW(t.set_geotiff_tags(tags), ArgumentErr);  // after the first write
  }
  auto r = DiskImageResource::open(path("g.tif"));
  EXPECT_EQ(dynamic_cast<DiskImageResourceTIFF&>(*r).geotiff_tags(), tags);
  // Malformed directories are refused when set.
  auto w = DiskImageResource::create(path("h.tif"), f);
  GeoTIFFTags bad = tags;
  bad.geo_key_directory.pop_back();
  EXPECT_THROW(dynamic_cast<DiskImageResourceTIFF&>(*w).set_geotiff_tags(bad), ArgumentErr);
}

TEST_F(TIFFTest, TruncatedGeoKeyDirectoryIsAnIOErr) {
  tiny_tiff_with(*this, path("bad.tif"), [](TIFF* tif) {
    uint16 keys[] = {1, 1, 0, 5, 1024, 0, 1, 1};  // claims 5 keys, holds 1
    TIFFSetField(tif, 34735, uint16(8), keys);
  });
  expect_open_ioerr(path("bad.tif"), "GeoKey directory is truncated");
  // The same tags, whole, read back.
  GeoTIFFTags const tags = utm_tags();
  tiny_tiff_with(*this, path("good.tif"), [&](TIFF* tif) {
    TIFFSetField(tif, 34735, uint16(tags.geo_key_directory.size()), tags.geo_key_directory.data());
  });
  auto r = DiskImageResource::open(path("good.tif"));
  EXPECT_EQ(dynamic_cast<DiskImageResourceTIFF&>(*r).geotiff_tags().geo_key_directory, tags.geo_key_directory);
}

TEST_F(TIFFTest, GdalTranslateGeoTIFFSurvivesARewrite) {
  if (!have_gdal_tools()) GTEST_SKIP() << "gdalinfo / gdal_translate are not installed";
  write_image(path("plain.tif"), small_dem());
  ASSERT_EQ(std::system(("gdal_translate -q -a_srs EPSG:32611 -a_ullr 500000 4000000 500300 3999760 -a_nodata -1000 \"" +
                         path("plain.tif") + "\" \"" + path("geo.tif") + "\"").c_str()), 0);
  std::string const expected = georeferencing(path("geo.tif"));
  ASSERT_NE(expected.find("32611"), std::string::npos) << expected;
  ASSERT_NE(expected.find("Pixel Size = (30.000000000000000,-30.000000000000000)"), std::string::npos) << expected;
  std::string const original = capture("gdalinfo \"" + path("geo.tif") + "\"");
  auto const at = original.find("NoData Value=");
  ASSERT_NE(at, std::string::npos) << original;
  std::string const nodata_line = original.substr(at, original.find('\n', at) - at);  // GDAL prints "-1e+03"
  {  // read_image / write_image through the resources
    auto in = DiskImageResource::open(path("geo.tif"));
    auto const& tags = dynamic_cast<DiskImageResourceTIFF&>(*in).geotiff_tags();
    EXPECT_EQ(tags.model_pixel_scale, (std::vector<double>{30, 30, 0}));
    ASSERT_EQ(tags.model_tiepoint.size(), 6u);
    EXPECT_EQ(tags.model_tiepoint[3], 500000);
    EXPECT_EQ(tags.model_tiepoint[4], 4000000);
    EXPECT_GE(tags.geo_key_directory.size(), 4u);
    ImageView<int16> dem;
    read_image(dem, *in);
    auto out = DiskImageResource::create(path("rewritten.tif"), in->format());
    dynamic_cast<DiskImageResourceTIFF&>(*out).set_geotiff_tags(tags);
    out->set_nodata_write(in->nodata_read());
    write_image(*out, dem);
  }
  {  // and as vwconvert does it
    auto in = DiskImageResource::open(path("geo.tif"));
    ImageWriteOptions tiled;
    tiled.tiled = true;
    tiled.block_size = Vector2i(16, 16);
    auto out = DiskImageResource::create(path("converted.tif"), in->format(), tiled);
    copy_resource(*out, *in);
  }
  for (char const* name : {"rewritten.tif", "converted.tif"}) {
    EXPECT_EQ(georeferencing(path(name)), expected) << name;
    std::string const info = capture("gdalinfo \"" + path(name) + "\"");
    EXPECT_NE(info.find(nodata_line), std::string::npos) << name << ":\n" << info;
  }
}

TEST_F(TIFFTest, RescalingIsAChoice) {
  write_image(path("dem.tif"), small_dem());
  ImageView<float> scaled, metres;
  read_image(scaled, path("dem.tif"));
  ImageReadOptions keep;
  keep.rescale = false;
  read_image(metres, path("dem.tif"), keep);
  EXPECT_NEAR(scaled(9, 0), 900.0 / 32767.0, 1e-7);
  EXPECT_EQ(metres(9, 0), 900.0f);
  EXPECT_EQ(metres(3, 2), -760.0f);
  DiskImageView<float> view(path("dem.tif"), keep);
  EXPECT_EQ(view(9, 7), 900.0f - 210.0f);
  // float -> int16 without rescaling: rounded to nearest (halves away from zero), saturated,
  // NaN to the lowest value.
  ImageView<float> f(7, 1);
  float const values[7] = {1.4f, 1.5f, -2.5f, 40000.0f, -1e9f, 1234.0f, std::nanf("")};
  for (int x = 0; x < 7; ++x) f(x, 0) = values[x];
  ImageFormat fmt;
  fmt.cols = 7;
  fmt.rows = 1;
  fmt.pixel_format = VW_PIXEL_GRAY;
  fmt.channel_type = VW_CHANNEL_INT16;
  {
    auto r = DiskImageResource::create(path("i.tif"), fmt);
    r->set_rescale(false);
    write_image(*r, f);
  }
  ImageView<int16> i;
  read_image(i, path("i.tif"));
  int16 const expected[7] = {1, 2, -3, 32767, -32768, 1234, -32768};
  for (int x = 0; x < 7; ++x) EXPECT_EQ(i(x, 0), expected[x]) << values[x];
  // Rescaled (the default), 1.0 is the type's maximum.
  {
    auto r = DiskImageResource::create(path("k.tif"), fmt);
    write_image(*r, f);
  }
  read_image(i, path("k.tif"));
  EXPECT_EQ(i(0, 0), 32767);
  EXPECT_EQ(i(2, 0), -32768);
}
