// The GDAL driver: files made with GDAL's own API (and gdal_translate) read back with their
// values, band layouts, palettes and georeferencing; writes through GTiff, BMP and PNM;
// registration; concurrent reads; and bad input (missing, garbage, truncated, absurd sizes,
// failing sources) as IOErr/ArgumentErr with nothing printed to stderr.
#include <vw/FileIO.h>
#include <vw/Core/Exception.h>

#include <gtest/gtest.h>

#include "ScratchDirTest.h"
#include <gdal.h>
#include <cpl_string.h>
#include <cpl_vsi.h>
#include <ogr_srs_api.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

using namespace vw;
namespace fs = std::filesystem;

namespace {

class GDALTest : public ScratchDirTest {
protected:
  GDALTest() : ScratchDirTest("gdal") {}
  void SetUp() override {
    GDALAllRegister();
    ScratchDirTest::SetUp();
  }
};

// The value fixtures store at (x, y) of band b (0-based): distinct, and signed for signed types.
double fixture_value(int x, int y, int b, GDALDataType t) {
  double v = (x * 7 + y * 13 + b * 29) % 100;
  if (t == GDT_Int16 || t == GDT_Int32 || t == GDT_Int64) v = v * 3 - 150;
  if (t == GDT_Float32 || t == GDT_Float64) v = v / 8 - 5;
  if (t == GDT_UInt16 || t == GDT_UInt32) v = v * 600;
  return v;
}

// A GTiff made by GDAL's API: bands of type t holding fixture_value; band `alpha` (1-based,
// 0 for none) marked as alpha.
void make_tiff(std::string const& file, int w, int h, int bands, GDALDataType t, int alpha = 0,
               char const* const* options = nullptr) {
  GDALDatasetH ds = GDALCreate(GDALGetDriverByName("GTiff"), file.c_str(), w, h, bands, t,
                               const_cast<char**>(options));
  ASSERT_NE(ds, nullptr);
  std::vector<double> row(std::size_t(w) * std::size_t(h));
  for (int b = 0; b < bands; ++b) {
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) row[std::size_t(y) * w + x] = fixture_value(x, y, b, t);
    GDALRasterBandH band = GDALGetRasterBand(ds, b + 1);
    ASSERT_EQ(GDALRasterIO(band, GF_Write, 0, 0, w, h, row.data(), w, h, GDT_Float64, 0, 0), CE_None);
    if (b + 1 == alpha) GDALSetRasterColorInterpretation(band, GCI_AlphaBand);
  }
  GDALClose(ds);
}

// Runs a shell command quietly; false if it failed.
bool run(std::string const& command) { return std::system((command + " >/dev/null 2>&1").c_str()) == 0; }
bool have_gdal_translate() { return run("command -v gdal_translate"); }

template <class T> void expect_channel_type_reads(GDALDataType t, ChannelTypeEnum expected,
                                                  std::string const& file) {
  make_tiff(file, 19, 11, 3, t);
  DiskImageResourceGDAL res(file);
  EXPECT_EQ(res.gdal_driver_name(), "GTiff");
  EXPECT_EQ(res.channel_type(), expected);
  EXPECT_EQ(res.pixel_format(), VW_PIXEL_RGB);
  ImageView<PixelRGB<T>> img;
  read_image(img, res);
  ASSERT_EQ(img.cols(), 19);
  ASSERT_EQ(img.rows(), 11);
  for (int y = 0; y < 11; ++y)
    for (int x = 0; x < 19; ++x)
      for (int c = 0; c < 3; ++c) ASSERT_EQ(double(img(x, y)[c]), fixture_value(x, y, c, t)) << x << "," << y;
  // Through the conversion path: a sub-region into double, no rescaling for float targets
  // of float files; for integer files, the rescaled value.
  ImageView<PixelRGB<double>> part(5, 4);
  res.read(image_buffer_of(part), BBox2i(3, 2, 5, 4));
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 5; ++x) {
      double const v = double(img(x + 3, y + 2)[1]);
      double const want = std::is_floating_point_v<T> ? v : v / double(std::numeric_limits<T>::max());
      ASSERT_NEAR(part(x, y)[1], want, 1e-12);
    }
}

} // namespace

TEST_F(GDALTest, ReadsEveryChannelType) {
  expect_channel_type_reads<uint8>(GDT_Byte, VW_CHANNEL_UINT8, path("u8.tif"));
  expect_channel_type_reads<uint16>(GDT_UInt16, VW_CHANNEL_UINT16, path("u16.tif"));
  expect_channel_type_reads<int16>(GDT_Int16, VW_CHANNEL_INT16, path("i16.tif"));
  expect_channel_type_reads<uint32>(GDT_UInt32, VW_CHANNEL_UINT32, path("u32.tif"));
  expect_channel_type_reads<int32>(GDT_Int32, VW_CHANNEL_INT32, path("i32.tif"));
  expect_channel_type_reads<float>(GDT_Float32, VW_CHANNEL_FLOAT32, path("f32.tif"));
  expect_channel_type_reads<double>(GDT_Float64, VW_CHANNEL_FLOAT64, path("f64.tif"));
#if GDAL_VERSION_NUM >= 3050000
  expect_channel_type_reads<int64>(GDT_Int64, VW_CHANNEL_INT64, path("i64.tif"));
#endif
}

TEST_F(GDALTest, SignedByteIsInt8) {
  char const* opts[] = {"PIXELTYPE=SIGNEDBYTE", nullptr};
  GDALDatasetH ds = GDALCreate(GDALGetDriverByName("GTiff"), path("s8.tif").c_str(), 4, 1, 1, GDT_Byte,
                               const_cast<char**>(opts));
  ASSERT_NE(ds, nullptr);
  signed char values[4] = {-128, -1, 0, 127};
  ASSERT_EQ(GDALRasterIO(GDALGetRasterBand(ds, 1), GF_Write, 0, 0, 4, 1, values, 4, 1, GDT_Byte, 0, 0), CE_None);
  GDALClose(ds);
  DiskImageResourceGDAL res(path("s8.tif"));
  EXPECT_EQ(res.channel_type(), VW_CHANNEL_INT8);
  ImageView<int8> img;
  read_image(img, res);
  EXPECT_EQ(img(0, 0), -128);
  EXPECT_EQ(img(1, 0), -1);
  EXPECT_EQ(img(2, 0), 0);
  EXPECT_EQ(img(3, 0), 127);
}

TEST_F(GDALTest, BandCountsMapToPixelFormats) {
  struct Case { int bands, alpha; PixelFormatEnum format; int planes; };
  for (Case c : {Case{1, 0, VW_PIXEL_GRAY, 1}, Case{2, 2, VW_PIXEL_GRAYA, 1}, Case{2, 0, VW_PIXEL_SCALAR, 2},
                 Case{3, 0, VW_PIXEL_RGB, 1}, Case{4, 4, VW_PIXEL_RGBA, 1}, Case{4, 0, VW_PIXEL_SCALAR, 4},
                 Case{5, 0, VW_PIXEL_SCALAR, 5}}) {
    std::string const file = path("b" + std::to_string(c.bands) + "a" + std::to_string(c.alpha) + ".tif");
    make_tiff(file, 9, 7, c.bands, GDT_UInt16, c.alpha);
    DiskImageResourceGDAL res(file);
    EXPECT_EQ(res.pixel_format(), c.format) << file;
    EXPECT_EQ(res.planes(), c.planes) << file;
    // Every band's value lands at its channel or plane.
    int const ch = num_channels(res.pixel_format());
    std::vector<uint16> data(std::size_t(9 * 7 * ch * c.planes));
    ImageFormat f = res.format();
    res.read(ImageBuffer::contiguous(data.data(), f), BBox2i(0, 0, 9, 7));
    for (int b = 0; b < c.bands; ++b) {
      int const plane = c.planes > 1 ? b : 0, chan = c.planes > 1 ? 0 : b;
      for (int y = 0; y < 7; ++y)
        for (int x = 0; x < 9; ++x)
          ASSERT_EQ(data[std::size_t(plane) * 63 + std::size_t(y * 9 + x) * ch + chan],
                    fixture_value(x, y, b, GDT_UInt16)) << file << " band " << b;
    }
  }
}

TEST_F(GDALTest, PaletteExpandsToRGBAndRGBA) {
  for (bool with_alpha : {false, true}) {
    std::string const file = path(with_alpha ? "pal_a.tif" : "pal.tif");
    GDALDatasetH ds = GDALCreate(GDALGetDriverByName("GTiff"), file.c_str(), 3, 2, 1, GDT_Byte, nullptr);
    ASSERT_NE(ds, nullptr);
    GDALColorTableH ct = GDALCreateColorTable(GPI_RGB);
    GDALColorEntry e0{10, 20, 30, 255}, e1{200, 100, 50, short(with_alpha ? 128 : 255)};
    GDALSetColorEntry(ct, 0, &e0);
    GDALSetColorEntry(ct, 1, &e1);
    GDALRasterBandH band = GDALGetRasterBand(ds, 1);
    GDALSetRasterColorTable(band, ct);
    GDALDestroyColorTable(ct);
    unsigned char idx[6] = {0, 1, 1, 0, 1, 0};
    ASSERT_EQ(GDALRasterIO(band, GF_Write, 0, 0, 3, 2, idx, 3, 2, GDT_Byte, 0, 0), CE_None);
    GDALClose(ds);

    DiskImageResourceGDAL res(file);
    EXPECT_EQ(res.pixel_format(), VW_PIXEL_RGB);  // GTiff palettes have no alpha
    EXPECT_EQ(res.channel_type(), VW_CHANNEL_UINT8);
    ImageView<PixelRGBA<uint8>> img;
    read_image(img, res);
    // GTiff palettes hold 16-bit entries: GDAL gives them back as 8-bit.
    EXPECT_EQ(img(0, 0), PixelRGBA<uint8>(10, 20, 30, 255));
    EXPECT_EQ(img(1, 0), PixelRGBA<uint8>(200, 100, 50, 255));  // GTiff stores no palette alpha
    EXPECT_EQ(img(2, 1), PixelRGBA<uint8>(10, 20, 30, 255));
  }
  // A PNG palette with a transparent entry (through GDAL, not the native PNG driver).
  GDALDatasetH mem = GDALCreate(GDALGetDriverByName("MEM"), "", 2, 1, 1, GDT_Byte, nullptr);
  GDALColorTableH ct = GDALCreateColorTable(GPI_RGB);
  GDALColorEntry e0{1, 2, 3, 255}, e1{4, 5, 6, 0};
  GDALSetColorEntry(ct, 0, &e0);
  GDALSetColorEntry(ct, 1, &e1);
  GDALSetRasterColorTable(GDALGetRasterBand(mem, 1), ct);
  GDALDestroyColorTable(ct);
  unsigned char idx[2] = {0, 1};
  ASSERT_EQ(GDALRasterIO(GDALGetRasterBand(mem, 1), GF_Write, 0, 0, 2, 1, idx, 2, 1, GDT_Byte, 0, 0), CE_None);
  GDALClose(GDALCreateCopy(GDALGetDriverByName("PNG"), path("pal.png").c_str(), mem, FALSE, nullptr, nullptr, nullptr));
  GDALClose(mem);
  DiskImageResourceGDAL res(path("pal.png"));
  EXPECT_EQ(res.gdal_driver_name(), "PNG");
  EXPECT_EQ(res.pixel_format(), VW_PIXEL_RGBA);
  ImageView<PixelRGBA<uint8>> img;
  read_image(img, res);
  EXPECT_EQ(img(0, 0), PixelRGBA<uint8>(1, 2, 3, 255));
  EXPECT_EQ(img(1, 0), PixelRGBA<uint8>(4, 5, 6, 0));
}

TEST_F(GDALTest, ComplexDataIsUnsupported) {
  GDALDatasetH ds = GDALCreate(GDALGetDriverByName("GTiff"), path("c.tif").c_str(), 4, 4, 1, GDT_CFloat32, nullptr);
  ASSERT_NE(ds, nullptr);
  GDALClose(ds);
  try {
    DiskImageResourceGDAL res(path("c.tif"));
    FAIL() << "complex data accepted";
  } catch (IOErr const& e) {
    EXPECT_NE(std::string(e.what()).find("unsupported"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(path("c.tif")), std::string::npos) << e.what();
  }
}

TEST_F(GDALTest, BlockSizeIsGDALs) {
  char const* tiled[] = {"TILED=YES", "BLOCKXSIZE=32", "BLOCKYSIZE=48", nullptr};
  make_tiff(path("t.tif"), 100, 90, 1, GDT_Byte, 0, tiled);
  EXPECT_EQ(DiskImageResourceGDAL(path("t.tif")).native_block_size(), Vector2i(32, 48));
  char const* strips[] = {"BLOCKYSIZE=5", nullptr};
  make_tiff(path("s.tif"), 100, 90, 1, GDT_Byte, 0, strips);
  EXPECT_EQ(DiskImageResourceGDAL(path("s.tif")).native_block_size(), Vector2i(100, 5));
}

TEST_F(GDALTest, RegistryGivesGDALOnlyExtensionsNativeDriversDoNotOwn) {
  auto const& exts = DiskImageResourceGDAL::extensions();
  for (char const* native : {"png", "jpg", "jpeg", "tif", "tiff", "exr", "img"})
    EXPECT_EQ(std::find(exts.begin(), exts.end(), native), exts.end()) << native;
  for (char const* ext : {"vrt", "bmp", "ppm", "pgm", "gif", "ntf", "hgt", "asc"}) {
    EXPECT_NE(std::find(exts.begin(), exts.end(), ext), exts.end()) << ext;
    EXPECT_TRUE(DiskImageResource::has_file_type(ext)) << ext;
  }
  // JPEG 2000 is there exactly when this GDAL has its driver.
  bool const jp2 = GDALGetDriverByName("JP2OpenJPEG") != nullptr;
  EXPECT_EQ(std::find(exts.begin(), exts.end(), "jp2") != exts.end(), jp2);
  EXPECT_EQ(DiskImageResource::has_file_type(".JP2"), jp2);

  // A .png is still the PNG driver's; GDAL can be forced on it.
  write_image(path("x.png"), ImageView<PixelGray<uint8>>(3, 2));
  auto res = DiskImageResource::open(path("x.png"));
  EXPECT_NE(dynamic_cast<DiskImageResourcePNG*>(res.get()), nullptr);
  EXPECT_NE(dynamic_cast<DiskImageResourcePNG*>(DiskImageResourceGDAL::open_any(path("x.png")).get()), nullptr);
  DiskImageResourceGDAL forced(path("x.png"));
  EXPECT_EQ(forced.gdal_driver_name(), "PNG");
  EXPECT_TRUE(DiskImageResourceGDAL::supports(path("x.png")));

  // A .tif goes to the native TIFF driver when there is one; GDAL reads it when forced.
  make_tiff(path("n.tif"), 6, 4, 1, GDT_Int16);
  auto tif = DiskImageResourceGDAL::open_any(path("n.tif"));
  EXPECT_EQ(dynamic_cast<DiskImageResourceGDAL*>(tif.get()) == nullptr, DiskImageResource::has_file_type(".tif"));
  EXPECT_EQ(tif->channel_type(), VW_CHANNEL_INT16);
  EXPECT_EQ(DiskImageResourceGDAL(path("n.tif")).gdal_driver_name(), "GTiff");

  // A file without extension: the registry has no driver, open_any finds GDAL.
  make_tiff(path("noext"), 5, 4, 1, GDT_Byte);
  EXPECT_THROW(DiskImageResource::open(path("noext")), IOErr);
  auto any = DiskImageResourceGDAL::open_any(path("noext"));
  ASSERT_NE(dynamic_cast<DiskImageResourceGDAL*>(any.get()), nullptr);
  EXPECT_EQ(any->cols(), 5);
  std::ofstream(path("text.txt")) << "hello";
  EXPECT_FALSE(DiskImageResourceGDAL::supports(path("text.txt")));
  EXPECT_FALSE(DiskImageResourceGDAL::supports(path("missing.vrt")));
}

TEST_F(GDALTest, ImgWithoutPDSLabelGoesToGDAL) {
  // ".img" is PDS's extension and ERDAS Imagine's: an HFA file made by GDAL reads through
  // the registry (GDAL's HFA driver), a PDS one through the PDS driver.
  make_tiff(path("e.tif"), 7, 5, 1, GDT_UInt16);
  GDALDatasetH src = GDALOpen(path("e.tif").c_str(), GA_ReadOnly);
  ASSERT_NE(src, nullptr);
  GDALClose(GDALCreateCopy(GDALGetDriverByName("HFA"), path("erdas.img").c_str(), src, FALSE, nullptr, nullptr, nullptr));
  GDALClose(src);
  auto res = DiskImageResource::open(path("erdas.img"));
  auto* gdal = dynamic_cast<DiskImageResourceGDAL*>(res.get());
  ASSERT_NE(gdal, nullptr);
  EXPECT_EQ(gdal->gdal_driver_name(), "HFA");
  ImageView<PixelGray<uint16>> im;
  read_image(im, path("erdas.img"));
  ASSERT_EQ(im.cols(), 7);
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 7; ++x) EXPECT_EQ(im(x, y).v(), fixture_value(x, y, 0, GDT_UInt16));

  // From memory an .img is PDS's only (docs/fileio.md); GDAL reads the bytes as a /vsimem/ file.
  std::ifstream in(path("erdas.img"), std::ios::binary);
  std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  try {
    DiskImageResource::open(MemorySource(bytes, "erdas.img"));
    ADD_FAILURE() << "an unlabelled .img opened from memory";
  } catch (IOErr const& e) {
    EXPECT_NE(std::string(e.what()).find("\"erdas.img\": no PDS label"), std::string::npos) << e.what();
  }
  VSILFILE* mem = VSIFileFromMemBuffer("/vsimem/vw_test_erdas.img", bytes.data(), vsi_l_offset(bytes.size()), FALSE);
  ASSERT_NE(mem, nullptr);
  VSIFCloseL(mem);
  {
    ImageView<PixelGray<uint16>> viamem;
    read_image(viamem, DiskImageResourceGDAL("/vsimem/vw_test_erdas.img"));
    ASSERT_EQ(viamem.cols(), 7);
    EXPECT_EQ(viamem(6, 4), im(6, 4));
    EXPECT_EQ(viamem(3, 2), im(3, 2));
  }
  VSIUnlink("/vsimem/vw_test_erdas.img");

  write_image(path("pds.img"), ImageView<PixelGray<uint8>>(3, 2));
  EXPECT_NE(dynamic_cast<DiskImageResourcePDS*>(DiskImageResource::open(path("pds.img")).get()), nullptr);

  // Neither PDS nor anything GDAL knows: the PDS driver's error, naming the file.
  std::ofstream(path("junk.img")) << "not an image at all";
  try {
    DiskImageResource::open(path("junk.img"));
    FAIL() << "junk.img opened";
  } catch (IOErr const& e) {
    EXPECT_NE(std::string(e.what()).find("junk.img"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("PDS label"), std::string::npos) << e.what();
  }
}

template <class P> void expect_gtiff_round_trip(std::string const& file, ImageWriteOptions const& opts) {
  using T = PixelChannelType_t<P>;
  ImageView<P> img(45, 38);
  std::mt19937 rng(3);
  for (int y = 0; y < img.rows(); ++y)
    for (int x = 0; x < img.cols(); ++x)
      for (std::size_t c = 0; c < PixelNumChannels_v<P>; ++c)
        img(x, y)[c] = std::is_floating_point_v<T> ? T(rng() % 1000) / T(7)
                                                   : T(std::numeric_limits<T>::min() + T(rng() % 251));
  ImageFormat f;
  f.cols = img.cols();
  f.rows = img.rows();
  f.pixel_format = PixelFormatID_v<P>;
  f.channel_type = ChannelTypeID_v<T>;
  {
    DiskImageResourceGDAL out(file, f, opts, "GTiff");
    Vector2i const block = out.block_write_size();
    // The blocks in reverse order; nothing appears before the last one is flushed.
    std::vector<BBox2i> boxes;
    for (int y = 0; y < f.rows; y += block.y())
      for (int x = 0; x < f.cols; x += block.x())
        boxes.emplace_back(x, y, std::min(block.x(), f.cols - x), std::min(block.y(), f.rows - y));
    for (auto it = boxes.rbegin(); it != boxes.rend(); ++it) {
      ImageView<P> part(it->width(), it->height());
      for (int y = 0; y < part.rows(); ++y)
        for (int x = 0; x < part.cols(); ++x) part(x, y) = img(x + it->min()(0), y + it->min()(1));
      out.write(image_buffer_of(part), *it);
      out.flush();
      EXPECT_EQ(fs::exists(file), it + 1 == boxes.rend());
    }
  }
  DiskImageResourceGDAL back(file);
  EXPECT_EQ(back.pixel_format(), PixelFormatID_v<P>) << file;
  EXPECT_EQ(back.channel_type(), ChannelTypeID_v<T>) << file;
  ImageView<P> r;
  read_image(r, back);
  for (int y = 0; y < img.rows(); ++y)
    for (int x = 0; x < img.cols(); ++x) ASSERT_EQ(r(x, y), img(x, y)) << file << " " << x << "," << y;
}

TEST_F(GDALTest, GTiffRoundTrips) {
  ImageWriteOptions strips;
  strips.block_size = Vector2i(0, 7);
  ImageWriteOptions tiled;
  tiled.tiled = true;
  tiled.block_size = Vector2i(16, 32);
  tiled.compression = "Deflate";
  tiled.compression_level = 9;
  expect_gtiff_round_trip<PixelGray<uint8>>(path("g8.tif"), strips);
  expect_gtiff_round_trip<PixelGrayA<uint16>>(path("ga16.tif"), tiled);
  expect_gtiff_round_trip<PixelRGB<int16>>(path("rgb16s.tif"), strips);
  expect_gtiff_round_trip<PixelRGBA<uint8>>(path("rgba8.tif"), tiled);
  expect_gtiff_round_trip<PixelGray<int8>>(path("g8s.tif"), tiled);
  expect_gtiff_round_trip<PixelRGB<int32>>(path("rgb32.tif"), tiled);
  expect_gtiff_round_trip<PixelGray<uint32>>(path("g32.tif"), strips);
  expect_gtiff_round_trip<PixelRGB<float>>(path("rgbf.tif"), tiled);
  expect_gtiff_round_trip<PixelGray<double>>(path("gd.tif"), strips);
  ImageWriteOptions lzw;
  lzw.compression = "lzw";
  expect_gtiff_round_trip<PixelRGB<uint8>>(path("lzw.tif"), lzw);
  // GDAL's own reading of the tiled file agrees it is tiled and deflated.
  GDALDatasetH ds = GDALOpen(path("rgba8.tif").c_str(), GA_ReadOnly);
  ASSERT_NE(ds, nullptr);
  int bx = 0, by = 0;
  GDALGetBlockSize(GDALGetRasterBand(ds, 1), &bx, &by);
  EXPECT_EQ(bx, 16);
  EXPECT_EQ(by, 32);
  char const* comp = GDALGetMetadataItem(ds, "COMPRESSION", "IMAGE_STRUCTURE");
  EXPECT_STREQ(comp ? comp : "", "DEFLATE");
  EXPECT_EQ(GDALGetRasterColorInterpretation(GDALGetRasterBand(ds, 4)), GCI_AlphaBand);
  GDALClose(ds);
}

TEST_F(GDALTest, MultiPlaneScalarRoundTrip) {
  ImageView<float> img(6, 5, 7);
  for (int p = 0; p < 7; ++p)
    for (int y = 0; y < 5; ++y)
      for (int x = 0; x < 6; ++x) img(x, y, p) = float(p * 100 + y * 10 + x);
  ImageFormat f{6, 5, 7, VW_PIXEL_SCALAR, VW_CHANNEL_FLOAT32};
  {
    DiskImageResourceGDAL out(path("p7.tif"), f, {}, "GTiff");
    write_image(out, img);
  }
  DiskImageResourceGDAL back(path("p7.tif"));
  EXPECT_EQ(back.planes(), 7);
  EXPECT_EQ(back.pixel_format(), VW_PIXEL_SCALAR);
  ImageView<float> r;
  read_image(r, back);
  for (int p = 0; p < 7; ++p)
    for (int y = 0; y < 5; ++y)
      for (int x = 0; x < 6; ++x) ASSERT_EQ(r(x, y, p), img(x, y, p));
}

TEST_F(GDALTest, WriteImageThroughTheRegistryBMPAndPNM) {
  ImageView<PixelRGB<uint8>> img(13, 9);
  for (int y = 0; y < 9; ++y)
    for (int x = 0; x < 13; ++x) img(x, y) = PixelRGB<uint8>(uint8(x * 19), uint8(y * 23), uint8(x + y));
  for (char const* name : {"a.bmp", "a.ppm"}) {
    write_image(path(name), img);
    auto res = DiskImageResource::open(path(name));
    ASSERT_NE(dynamic_cast<DiskImageResourceGDAL*>(res.get()), nullptr);
    ImageView<PixelRGB<uint8>> back;
    read_image(back, *res);
    for (int y = 0; y < 9; ++y)
      for (int x = 0; x < 13; ++x) ASSERT_EQ(back(x, y), img(x, y)) << name;
  }
  EXPECT_EQ(DiskImageResourceGDAL(path("a.bmp")).gdal_driver_name(), "BMP");
  EXPECT_EQ(DiskImageResourceGDAL(path("a.ppm")).gdal_driver_name(), "PNM");
  // 16-bit gray to PGM keeps 16 bits; float to BMP (bytes only) is rescaled to 8 bits.
  ImageView<PixelGray<uint16>> g(4, 3);
  g(1, 2) = 40000;
  write_image(path("g.pgm"), g);
  ImageView<PixelGray<uint16>> gb;
  read_image(gb, path("g.pgm"));
  EXPECT_EQ(gb(1, 2).v(), 40000);
  EXPECT_EQ(DiskImageResource::open(path("g.pgm"))->channel_type(), VW_CHANNEL_UINT16);
  ImageView<PixelGray<float>> fl(4, 3);
  fl(2, 1) = 1.0f;
  write_image(path("f.bmp"), fl);
  auto fres = DiskImageResource::open(path("f.bmp"));
  EXPECT_EQ(fres->channel_type(), VW_CHANNEL_UINT8);
  ImageView<PixelGray<uint8>> fb;
  read_image(fb, *fres);
  EXPECT_EQ(fb(2, 1).v(), 255);
  EXPECT_EQ(fb(0, 0).v(), 0);
  // A CreateCopy-only driver (GIF) is written through memory.
  ImageView<PixelGray<uint8>> gif(5, 5);
  gif(3, 3) = 200;
  write_image(path("g.gif"), gif);
  ImageView<PixelGray<uint8>> gifback;
  auto gres = DiskImageResource::open(path("g.gif"));
  EXPECT_EQ(DiskImageResourceGDAL(path("g.gif")).gdal_driver_name(), "GIF");
  ImageView<PixelRGB<uint8>> gifrgb;
  read_image(gifrgb, *gres);
  EXPECT_EQ(gifrgb(3, 3), PixelRGB<uint8>(200, 200, 200));
  EXPECT_EQ(gifrgb(0, 0), PixelRGB<uint8>(0, 0, 0));
}

TEST_F(GDALTest, FailedOrUnfinishedWritesLeaveNoFile) {
  ImageFormat f{20, 20, 1, VW_PIXEL_GRAY, VW_CHANNEL_UINT8};
  ImageWriteOptions opts;
  opts.tiled = true;
  opts.block_size = Vector2i(16, 16);
  {
    DiskImageResourceGDAL out(path("part.tif"), f, opts, "GTiff");
    ImageView<uint8> block(16, 16);
    out.write(image_buffer_of(block), BBox2i(0, 0, 16, 16));
    out.flush();
  }
  EXPECT_FALSE(fs::exists(path("part.tif")));
  EXPECT_TRUE(fs::is_empty(dir)) << "temporary files left";
  EXPECT_THROW(DiskImageResourceGDAL(path("no/such/dir/x.tif"), f, {}, "GTiff"), IOErr);
  // Options GDAL cannot honour are ArgumentErr naming the file.
  ImageWriteOptions bad;
  bad.compression = "zstd-ish";
  try {
    DiskImageResourceGDAL out(path("bad.tif"), f, bad, "GTiff");
    FAIL();
  } catch (ArgumentErr const& e) {
    EXPECT_NE(std::string(e.what()).find(path("bad.tif")), std::string::npos) << e.what();
  }
  bad = {};
  bad.tiled = true;
  bad.block_size = Vector2i(10, 10);
  EXPECT_THROW(DiskImageResourceGDAL(path("bad.tif"), f, bad, "GTiff"), ArgumentErr);
  bad = {};
  bad.compression = "deflate";
  EXPECT_THROW(DiskImageResourceGDAL(path("bad.bmp"), f, bad), ArgumentErr);
  EXPECT_THROW(DiskImageResourceGDAL(path("bad.x"), f, {}, "NoSuchDriver"), ArgumentErr);
  EXPECT_THROW(DiskImageResourceGDAL(path("bad.vrt"), f, {}), ArgumentErr);
  // BMP has no 2-band layout: GDAL refuses at creation.
  ImageFormat ga{4, 4, 1, VW_PIXEL_GRAYA, VW_CHANNEL_UINT8};
  EXPECT_THROW(DiskImageResourceGDAL(path("ga.bmp"), ga, {}), ArgumentErr);
  // A write region outside the image.
  DiskImageResourceGDAL out(path("w.tif"), f, {}, "GTiff");
  ImageView<uint8> block(16, 16);
  EXPECT_THROW(out.write(image_buffer_of(block), BBox2i(10, 10, 16, 16)), ArgumentErr);
  ImageView<uint8> small(2, 2);
  EXPECT_THROW(out.read(image_buffer_of(small), BBox2i(0, 0, 2, 2)), ArgumentErr);
  EXPECT_TRUE(fs::is_empty(dir) || !fs::exists(path("w.tif")));
}

TEST_F(GDALTest, GeoreferencingFromGdalTranslate) {
  if (!have_gdal_translate()) GTEST_SKIP() << "gdal_translate is not installed";
  make_tiff(path("plain.tif"), 30, 20, 1, GDT_Int16);
  ASSERT_TRUE(run("gdal_translate -q -a_srs EPSG:32611 -a_ullr 500000 4000000 500300 3999800 -a_nodata -99 " +
                  path("plain.tif") + " " + path("geo.tif")));
  DiskImageResourceGDAL res(path("geo.tif"));
  ASSERT_TRUE(res.has_geotransform());
  auto const& gt = res.geotransform();
  EXPECT_DOUBLE_EQ(gt[0], 500000);
  EXPECT_DOUBLE_EQ(gt[1], 10);
  EXPECT_DOUBLE_EQ(gt[2], 0);
  EXPECT_DOUBLE_EQ(gt[3], 4000000);
  EXPECT_DOUBLE_EQ(gt[4], 0);
  EXPECT_DOUBLE_EQ(gt[5], -10);
  EXPECT_NE(res.projection_wkt().find("UTM zone 11N"), std::string::npos) << res.projection_wkt();
  EXPECT_NE(res.projection_wkt().find("32611"), std::string::npos);
  EXPECT_NE(res.proj4().find("+proj=utm"), std::string::npos) << res.proj4();
  EXPECT_NE(res.proj4().find("+zone=11"), std::string::npos) << res.proj4();
  ASSERT_TRUE(res.nodata(0).has_value());
  EXPECT_EQ(*res.nodata(0), -99);
  EXPECT_THROW(res.nodata(1), ArgumentErr);
  EXPECT_TRUE(res.geo_info().gcps.empty());

  // Without georeferencing: none reported.
  DiskImageResourceGDAL plain(path("plain.tif"));
  EXPECT_FALSE(plain.has_geotransform());
  EXPECT_TRUE(plain.projection_wkt().empty());
  EXPECT_FALSE(plain.nodata(0).has_value());

  // Ground control points.
  ASSERT_TRUE(run("gdal_translate -q -a_srs EPSG:4326 -gcp 0 0 -117 34 -gcp 30 0 -116 34 -gcp 0 20 -117 33.5 " +
                  path("plain.tif") + " " + path("gcp.tif")));
  DiskImageResourceGDAL g(path("gcp.tif"));
  ASSERT_EQ(g.geo_info().gcps.size(), 3u);
  EXPECT_EQ(g.geo_info().gcps[1].pixel, 30);
  EXPECT_EQ(g.geo_info().gcps[1].x, -116);
  EXPECT_EQ(g.geo_info().gcps[2].y, 33.5);
  EXPECT_NE(g.geo_info().gcp_projection_wkt.find("WGS 84"), std::string::npos);
}

TEST_F(GDALTest, GeoreferencingIsWritten) {
  ImageFormat f{10, 10, 1, VW_PIXEL_GRAY, VW_CHANNEL_FLOAT32};
  GdalGeoInfo geo;
  geo.has_geotransform = true;
  geo.geotransform = {100, 0.5, 0, 200, 0, -0.5};
  {
    DiskImageResourceGDAL probe(path("probe.tif"), f, {}, "GTiff");
    // WKT from GDAL for EPSG:4326, by way of a file gdal would make.
    OGRSpatialReferenceH srs = OSRNewSpatialReference(nullptr);
    ASSERT_EQ(OSRImportFromEPSG(srs, 4326), OGRERR_NONE);
    char* wkt = nullptr;
    OSRExportToWkt(srs, &wkt);
    geo.projection_wkt = wkt;
    CPLFree(wkt);
    OSRDestroySpatialReference(srs);
  }
  geo.nodata = {std::optional<double>(-1.5)};
  {
    DiskImageResourceGDAL out(path("geo.tif"), f, {}, "GTiff");
    out.set_geo_info(geo);
    write_image(out, ImageView<float>(10, 10));
  }
  DiskImageResourceGDAL back(path("geo.tif"));
  EXPECT_TRUE(back.has_geotransform());
  EXPECT_EQ(back.geotransform(), geo.geotransform);
  EXPECT_NE(back.projection_wkt().find("WGS 84"), std::string::npos);
  EXPECT_EQ(back.nodata(0), std::optional<double>(-1.5));
  EXPECT_FALSE(fs::exists(path("geo.tif.aux.xml")));
  EXPECT_THROW(back.set_geo_info(geo), ArgumentErr);
}

// Also run under ThreadSanitizer (the suite name ends in Concurrency); GDAL's own lock-order
// reports are suppressed for every test by cmake/tsan-suppressions.txt (the tsan preset).
class GDALConcurrency : public GDALTest {};

TEST_F(GDALConcurrency, ConcurrentReadsAgreeWithOneRead) {
  char const* tiled[] = {"TILED=YES", "BLOCKXSIZE=64", "BLOCKYSIZE=64", "COMPRESS=DEFLATE", nullptr};
  make_tiff(path("big.tif"), 700, 500, 3, GDT_UInt16, 0, tiled);
  DiskImageResourceGDAL res(path("big.tif"));
  ImageView<PixelRGB<uint16>> whole;
  read_image(whole, res);
  std::atomic<int> mismatches{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 8; ++t)
    threads.emplace_back([&, t] {
      std::mt19937 rng{unsigned(t)};
      for (int i = 0; i < 30; ++i) {
        int const x = int(rng() % 600), y = int(rng() % 400), w = 1 + int(rng() % 100), h = 1 + int(rng() % 100);
        ImageView<PixelRGB<uint16>> part(w, h);
        res.read(image_buffer_of(part), BBox2i(x, y, w, h));
        for (int yy = 0; yy < h; ++yy)
          for (int xx = 0; xx < w; ++xx)
            if (part(xx, yy) != whole(x + xx, y + yy)) ++mismatches;
      }
    });
  for (auto& th : threads) th.join();
  EXPECT_EQ(mismatches.load(), 0);
  EXPECT_GE(res.open_handles(), 1);
  EXPECT_LE(res.open_handles(), DiskImageResourceGDAL::max_handles);
  std::printf("%d GDAL handles served 8 threads\n", res.open_handles());
  EXPECT_EQ(whole(699, 499)[2], fixture_value(699, 499, 2, GDT_UInt16));
}

TEST_F(GDALTest, BadInputIsAnExceptionAndPrintsNothing) {
  ::testing::internal::CaptureStderr();
  auto expect_ioerr_naming = [&](std::string const& file) {
    try {
      DiskImageResourceGDAL res(file);
      ImageView<PixelRGB<uint8>> img;
      read_image(img, res);
      ADD_FAILURE() << file << " was read";
    } catch (IOErr const& e) {
      EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
    }
  };
  expect_ioerr_naming(path("missing.bmp"));
  std::ofstream(path("junk.bmp"), std::ios::binary) << "this is not an image at all, only some text";
  expect_ioerr_naming(path("junk.bmp"));
  std::ofstream(path("empty.ppm"), std::ios::binary);
  expect_ioerr_naming(path("empty.ppm"));
  // Truncated files written by GDAL.
  ImageView<PixelRGB<uint8>> img(64, 64);
  for (char const* name : {"t.bmp", "t.ppm"}) {
    write_image(path(name), img);
    fs::resize_file(path(name), fs::file_size(path(name)) / 3);
    expect_ioerr_naming(path(name));
  }
  // A VRT whose source does not exist: opening or RasterIO fails with GDAL's message.
  {
    std::ofstream vrt(path("broken.vrt"));
    vrt << "<VRTDataset rasterXSize=\"10\" rasterYSize=\"10\"><VRTRasterBand dataType=\"Byte\" band=\"1\">"
           "<SimpleSource><SourceFilename relativeToVRT=\"1\">nowhere.tif</SourceFilename>"
           "<SourceBand>1</SourceBand></SimpleSource></VRTRasterBand></VRTDataset>";
  }
  expect_ioerr_naming(path("broken.vrt"));
  // A VRT of 2^31-1 x 2147483000 pixels opens (GDAL holds no data); only reads inside it are allowed.
  {
    std::ofstream vrt(path("huge.vrt"));
    vrt << "<VRTDataset rasterXSize=\"2147483647\" rasterYSize=\"2147483000\">"
           "<VRTRasterBand dataType=\"Float32\" band=\"1\"><NoDataValue>3</NoDataValue></VRTRasterBand></VRTDataset>";
  }
  DiskImageResourceGDAL huge(path("huge.vrt"));
  EXPECT_EQ(huge.cols(), 2147483647);
  EXPECT_EQ(huge.nodata(0), std::optional<double>(3));
  ImageView<float> tile(4, 4);
  huge.read(image_buffer_of(tile), BBox2i(2147483640, 2147482990, 4, 4));
  EXPECT_EQ(tile(0, 0), 3.0f);  // a band without sources reads as its nodata value
  EXPECT_THROW(huge.read(image_buffer_of(tile), BBox2i(0, 2147482998, 4, 4)), ArgumentErr);
  EXPECT_THROW(huge.read(image_buffer_of(tile), BBox2i(-1, 0, 4, 4)), ArgumentErr);
  ImageView<float> wrong(3, 4);
  EXPECT_THROW(huge.read(image_buffer_of(wrong), BBox2i(0, 0, 4, 4)), ArgumentErr);
  // A PNM header claiming far more data than the file has.
  std::ofstream(path("lying.pgm"), std::ios::binary) << "P5\n100000 100000\n255\n" << std::string(100, 'x');
  try {
    DiskImageResourceGDAL res(path("lying.pgm"));
    ImageView<uint8> row(1000, 1);
    res.read(image_buffer_of(row), BBox2i(0, 50000, 1000, 1));
    ADD_FAILURE() << "read past the end of lying.pgm";
  } catch (IOErr const& e) {
    EXPECT_NE(std::string(e.what()).find("lying.pgm"), std::string::npos) << e.what();
  }
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
}

// ---- Multi-channel pixels and nodata -----------------------------------------------------

TEST_F(GDALTest, VectorPixelsAreBandsAndNodataMasks) {
  ImageView<Vector<int16, 5>> v(6, 4);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 6; ++x)
      for (int c = 0; c < 5; ++c) v(x, y)[c] = int16(1000 * c - 100 * y + x);
  for (int c = 0; c < 5; ++c) v(2, 1)[c] = -9;
  ImageFormat f;
  f.cols = 6;
  f.rows = 4;
  f.pixel_format = PixelFormatID_v<Vector<int16, 5>>;
  f.channel_type = VW_CHANNEL_INT16;
  {
    DiskImageResourceGDAL out(path("v.tif"), f, {}, "GTiff");
    EXPECT_EQ(out.planes(), 5);
    out.set_nodata_write(-9);
    write_image(out, v);
  }
  GDALDatasetH ds = GDALOpen(path("v.tif").c_str(), GA_ReadOnly);
  ASSERT_TRUE(ds);
  EXPECT_EQ(GDALGetRasterCount(ds), 5);
  int has = 0;
  EXPECT_EQ(GDALGetRasterNoDataValue(GDALGetRasterBand(ds, 3), &has), -9);
  EXPECT_TRUE(has);
  GDALClose(ds);
  DiskImageResourceGDAL in(path("v.tif"));
  ASSERT_TRUE(in.has_nodata_read());
  EXPECT_EQ(in.nodata_read(), -9);
  ImageView<Vector<int16, 5>> vb;
  read_image(vb, in);
  ASSERT_EQ(vb.planes(), 1);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 6; ++x) EXPECT_EQ(vb(x, y), v(x, y));
  ImageView<PixelMask<Vector<float, 5>>> mb;
  ImageReadOptions keep;
  keep.rescale = false;
  read_image(mb, in, keep);
  EXPECT_FALSE(is_valid(mb(2, 1)));
  EXPECT_TRUE(is_valid(mb(3, 1)));
  EXPECT_EQ(mb(3, 1).child()[4], 4000.0f - 100.0f + 3.0f);
}

TEST_F(GDALTest, MaskedWriteWithNodataFillsInvalidPixels) {
  ImageView<PixelMask<float>> m(4, 4);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x) {
      m(x, y) = PixelMask<float>(float(x * y));
      if (x == 1) m(x, y).invalidate();
    }
  ImageFormat f;
  f.cols = 4;
  f.rows = 4;
  f.pixel_format = VW_PIXEL_GRAY;
  f.channel_type = VW_CHANNEL_FLOAT32;
  {
    DiskImageResourceGDAL out(path("n.tif"), f, {}, "GTiff");
    out.set_nodata_write(-1e30);
    write_image(out, m);
  }
  DiskImageResourceGDAL in(path("n.tif"));
  ImageView<float> raw;
  read_image(raw, in);
  EXPECT_EQ(raw(1, 2), -1e30f);
  EXPECT_EQ(raw(2, 2), 4.0f);
  ImageView<PixelMask<float>> back;
  read_image(back, in);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x) EXPECT_EQ(is_valid(back(x, y)), x != 1);
}
