// Real files made by other software (the PNG and JPEG images of Debian's opencv-doc and
// scikit-image data packages) read by our native PNG and JPEG drivers and by our GDAL driver,
// compared pixel for pixel with what GDAL's own C API reads from them.
//
// GDAL reports some PNG features in its own terms, which the reference below turns into what
// libpng's expansions give: palettes (a color table) become RGB or RGBA, 1/2/4-bit gray
// (NBITS metadata, values 0..2^n-1) is scaled to 0..255, and tRNS transparency (a nodata
// value) becomes an alpha channel, 0 where the pixel equals it.
#include <vw/FileIO.h>
#include <vw/Core/Exception.h>

#include "ChannelValue.h"

#include <gtest/gtest.h>
#include <gdal.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iterator>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

using namespace vw;
namespace fs = std::filesystem;

namespace {

// A decoded image, channel-interleaved (doubles hold every channel type's values exactly,
// but 64-bit integers).
struct Pixels {
  int cols = 0, rows = 0, channels = 0;
  std::vector<double> v;
  double at(int x, int y, int c) const { return v[(std::size_t(y) * cols + x) * channels + c]; }
};

// The PNG and JPEG files of the real-image folders, sorted.
std::vector<std::string> real_files(std::vector<std::string> const& extensions) {
  std::vector<std::string> files;
  for (char const* sub : {"opencv", "skimage"}) {
    fs::path const dir = fs::path(VW_TEST_DATA_DIR) / sub;
    if (!fs::is_directory(dir)) continue;
    for (auto const& entry : fs::directory_iterator(dir)) {
      std::string ext = entry.path().extension().string();
      std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
      if (entry.is_regular_file() && std::find(extensions.begin(), extensions.end(), ext) != extensions.end())
        files.push_back(entry.path().string());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

bool have_test_data() {
  return fs::is_directory(fs::path(VW_TEST_DATA_DIR) / "opencv") ||
         fs::is_directory(fs::path(VW_TEST_DATA_DIR) / "skimage");
}

// What GDAL's C API reads from file, in libpng's expanded terms; nullopt if GDAL cannot.
std::optional<Pixels> gdal_reference(std::string const& file) {
  CPLPushErrorHandler(CPLQuietErrorHandler);
  GDALDatasetH ds = GDALOpenEx(file.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY, nullptr, nullptr, nullptr);
  struct Pop { GDALDatasetH ds; ~Pop() { if (ds) GDALClose(ds); CPLPopErrorHandler(); } } pop{ds};
  if (!ds) return std::nullopt;
  Pixels p;
  p.cols = GDALGetRasterXSize(ds);
  p.rows = GDALGetRasterYSize(ds);
  int const bands = GDALGetRasterCount(ds);
  std::size_t const n = std::size_t(p.cols) * std::size_t(p.rows);
  std::vector<std::vector<double>> band(std::size_t(bands), std::vector<double>(n, 0.0));
  for (int b = 0; b < bands; ++b)
    if (GDALRasterIO(GDALGetRasterBand(ds, b + 1), GF_Read, 0, 0, p.cols, p.rows, band[b].data(), p.cols,
                     p.rows, GDT_Float64, 0, 0) != CE_None)
      return std::nullopt;
  GDALRasterBandH b1 = GDALGetRasterBand(ds, 1);
  GDALColorTableH ct = GDALGetRasterColorTable(b1);
  if (bands == 1 && ct && GDALGetRasterColorInterpretation(b1) == GCI_PaletteIndex) {
    bool opaque = true;
    for (int i = 0; i < GDALGetColorEntryCount(ct); ++i) opaque = opaque && GDALGetColorEntry(ct, i)->c4 == 255;
    p.channels = opaque ? 3 : 4;
    p.v.resize(n * std::size_t(p.channels));
    for (std::size_t i = 0; i < n; ++i) {
      GDALColorEntry const* e = GDALGetColorEntry(ct, int(band[0][i]));
      short const c[4] = {e->c1, e->c2, e->c3, e->c4};
      for (int k = 0; k < p.channels; ++k) p.v[i * p.channels + k] = c[k];
    }
    return p;
  }
  char const* nbits = GDALGetMetadataItem(b1, "NBITS", "IMAGE_STRUCTURE");
  int const bits = nbits ? std::atoi(nbits) : 0;
  int has_nodata = 0;
  double const nodata = GDALGetRasterNoDataValue(b1, &has_nodata);
  char const* rgb_nodata = GDALGetMetadataItem(ds, "NODATA_VALUES", nullptr);
  bool const tRNS = std::string(GDALGetDriverShortName(GDALGetDatasetDriver(ds))) == "PNG" &&
                    (bands == 1 || bands == 3) && (has_nodata || rgb_nodata);
  std::vector<double> key(std::size_t(bands), nodata);
  if (rgb_nodata && bands == 3) {
    std::istringstream in(rgb_nodata);
    in >> key[0] >> key[1] >> key[2];
  }
  p.channels = bands + (tRNS ? 1 : 0);
  p.v.resize(n * std::size_t(p.channels));
  double const opaque = GDALGetRasterDataType(b1) == GDT_UInt16 ? 65535 : 255;
  for (std::size_t i = 0; i < n; ++i) {
    bool transparent = tRNS;
    for (int b = 0; b < bands; ++b) {
      double v = band[b][i];
      transparent = transparent && v == key[b];
      if (bits > 0 && bits < 8) v = v * 255 / ((1 << bits) - 1);
      p.v[i * p.channels + b] = v;
    }
    if (tRNS) p.v[i * p.channels + bands] = transparent ? 0 : opaque;
  }
  return p;
}

// Channel value i of raw data of type t.
double value_at(std::vector<unsigned char> const& raw, ChannelTypeEnum t, std::size_t i) {
  return channel_value(raw.data() + i * channel_size(t), t);
}

// The whole of resource in its own format.
Pixels read_resource(DiskImageResource const& res) {
  Pixels p;
  p.cols = res.cols();
  p.rows = res.rows();
  p.channels = num_channels(res.pixel_format()) * res.planes();
  // Read without rescaling: into the file's type, then widen.
  std::vector<unsigned char> raw(std::size_t(p.cols) * p.rows * p.channels * channel_size(res.channel_type()));
  res.read(ImageBuffer::contiguous(raw.data(), res.format()), BBox2i(0, 0, p.cols, p.rows));
  p.v.resize(std::size_t(p.cols) * p.rows * p.channels);
  for (std::size_t i = 0; i < p.v.size(); ++i) p.v[i] = value_at(raw, res.channel_type(), i);
  return p;
}

// The largest channel difference and the number of differing channel values.
struct Difference {
  double max = 0;
  std::size_t count = 0;
};
Difference compare(Pixels const& a, Pixels const& b, int channels) {
  Difference d;
  for (int y = 0; y < a.rows; ++y)
    for (int x = 0; x < a.cols; ++x)
      for (int c = 0; c < channels; ++c) {
        double const diff = std::abs(a.at(x, y, c) - b.at(x, y, c));
        d.max = std::max(d.max, diff);
        d.count += diff != 0;
      }
  return d;
}

// Every file: our native driver against GDAL's reading; returns the largest difference.
double compare_native_with_gdal(std::vector<std::string> const& files, std::size_t* compared) {
  double worst = 0;
  *compared = 0;
  for (auto const& file : files) {
    auto ref = gdal_reference(file);
    if (!ref) {
      std::printf("  skipped (GDAL cannot read it): %s\n", file.c_str());
      // Nor can we (skimage's truncated.jpg): no file is read as padded pixels.
      EXPECT_THROW(read_resource(*DiskImageResource::open(file)), IOErr) << file;
      continue;
    }
    std::unique_ptr<DiskImageResource> res;
    try {
      res = DiskImageResource::open(file);
    } catch (IOErr const& e) {
      ADD_FAILURE() << "our driver cannot read " << file << ", GDAL can: " << e.what();
      continue;
    }
    Pixels const ours = read_resource(*res);
    EXPECT_EQ(ours.cols, ref->cols) << file;
    EXPECT_EQ(ours.rows, ref->rows) << file;
    EXPECT_EQ(ours.channels, ref->channels) << file;
    if (ours.cols != ref->cols || ours.rows != ref->rows || ours.channels != ref->channels) continue;
    Difference const d = compare(ours, *ref, ours.channels);
    if (d.max) std::printf("  %s: max difference %g in %zu values\n", file.c_str(), d.max, d.count);
    worst = std::max(worst, d.max);
    ++*compared;
  }
  return worst;
}

// Every file: our GDAL driver against our native driver.
void compare_gdal_driver_with_native(std::vector<std::string> const& files, std::size_t* compared) {
  *compared = 0;
  for (auto const& file : files) {
    if (!gdal_reference(file)) continue;
    std::unique_ptr<DiskImageResource> native;
    try {
      native = DiskImageResource::open(file);
    } catch (IOErr const&) {
      continue;  // reported by the native comparison
    }
    DiskImageResourceGDAL gd(file);
    Pixels const a = read_resource(*native), g = read_resource(gd);
    ASSERT_EQ(g.cols, a.cols) << file;
    ASSERT_EQ(g.rows, a.rows) << file;
    // GDAL keeps 1/2/4-bit values unscaled and tRNS as a nodata value rather than alpha:
    // scale those, and compare the color channels.
    int bits = 0;
    {
      CPLPushErrorHandler(CPLQuietErrorHandler);
      GDALDatasetH ds = GDALOpen(file.c_str(), GA_ReadOnly);
      if (char const* nb = GDALGetMetadataItem(GDALGetRasterBand(ds, 1), "NBITS", "IMAGE_STRUCTURE"))
        if (GDALGetRasterColorInterpretation(GDALGetRasterBand(ds, 1)) != GCI_PaletteIndex) bits = std::atoi(nb);
      GDALClose(ds);
      CPLPopErrorHandler();
    }
    Pixels gs = g;
    if (bits > 0 && bits < 8)
      for (auto& v : gs.v) v = v * 255 / ((1 << bits) - 1);
    bool const same_layout = g.channels == a.channels && gd.channel_type() == native->channel_type();
    bool const alpha_from_nodata = g.channels + 1 == a.channels && pixel_format_has_alpha(native->pixel_format());
    ASSERT_TRUE(same_layout || alpha_from_nodata) << file << ": GDAL driver gives "
        << pixel_format_name(gd.pixel_format()) << " " << channel_type_name(gd.channel_type()) << ", native "
        << pixel_format_name(native->pixel_format()) << " " << channel_type_name(native->channel_type());
    Difference const d = compare(a, gs, g.channels);
    EXPECT_EQ(d.max, 0) << file << ": " << d.count << " values differ";
    ++*compared;
  }
}

// Every real file of the extensions `exts` (at least 20), read by our driver and by GDAL's:
// the same pixels, in all but two files at most (those GDAL cannot read).
void expect_native_matches_gdal(char const* what, std::vector<std::string> const& exts) {
  GDALAllRegister();
  auto const files = real_files(exts);
  ASSERT_GE(files.size(), 20u);
  std::size_t compared = 0;
  double const worst = compare_native_with_gdal(files, &compared);
  std::printf("%s: %zu of %zu files compared with GDAL, largest difference %g\n", what, compared, files.size(), worst);
  EXPECT_EQ(worst, 0);
  EXPECT_GE(compared, files.size() - 2);
}

} // namespace

TEST(RealFiles, PNGMatchesGDALExactly) {
  if (!have_test_data()) GTEST_SKIP() << "no real images in " << VW_TEST_DATA_DIR << " (run the setup script)";
  expect_native_matches_gdal("PNG", {".png"});
}

// GDAL's JPEG driver decodes with the same system libjpeg-turbo (libjpeg.so.62) as ours,
// with the same defaults (integer slow DCT, fancy upsampling), so the pixels are identical.
TEST(RealFiles, JPEGMatchesGDALExactly) {
  if (!have_test_data()) GTEST_SKIP() << "no real images in " << VW_TEST_DATA_DIR << " (run the setup script)";
  expect_native_matches_gdal("JPEG", {".jpg", ".jpeg"});
}

TEST(RealFiles, GDALDriverMatchesNativeDrivers) {
  if (!have_test_data()) GTEST_SKIP() << "no real images in " << VW_TEST_DATA_DIR << " (run the setup script)";
  GDALAllRegister();
  auto const files = real_files({".png", ".jpg", ".jpeg"});
  std::size_t compared = 0;
  compare_gdal_driver_with_native(files, &compared);
  std::printf("GDAL driver vs native: %zu of %zu files\n", compared, files.size());
  EXPECT_GE(compared, files.size() - 4);
}

// TIFF files made by other software: skimage's *.tif, and gdal_translate's tiled, deflated
// conversions of the 8- and 16-bit PNGs (palettes and 1/2/4-bit files left out: how those
// come out of a TIFF is the TIFF driver's own business), read by the native TIFF driver and
// compared with GDAL's reading.
TEST(RealFiles, TIFFMatchesGDALExactly) {
  if (!have_test_data()) GTEST_SKIP() << "no real images in " << VW_TEST_DATA_DIR << " (run the setup script)";
  if (!DiskImageResource::has_file_type(".tif")) GTEST_SKIP() << "no native TIFF driver registered";
  if (std::system("command -v gdal_translate >/dev/null 2>&1") != 0) GTEST_SKIP() << "gdal_translate is not installed";
  GDALAllRegister();
  std::vector<std::string> files = real_files({".tif", ".tiff"});
  fs::path const dir = fs::temp_directory_path() / ("vw_realtiff_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  for (auto const& png : real_files({".png"})) {
    CPLPushErrorHandler(CPLQuietErrorHandler);
    GDALDatasetH ds = GDALOpen(png.c_str(), GA_ReadOnly);
    bool plain = ds && !GDALGetRasterColorTable(GDALGetRasterBand(ds, 1)) &&
                 !GDALGetMetadataItem(GDALGetRasterBand(ds, 1), "NBITS", "IMAGE_STRUCTURE");
    int has_nodata = 0;
    if (ds) GDALGetRasterNoDataValue(GDALGetRasterBand(ds, 1), &has_nodata);
    plain = plain && !has_nodata;
    if (ds) GDALClose(ds);
    CPLPopErrorHandler();
    if (!plain) continue;
    std::string const out = (dir / (fs::path(png).stem().string() + ".tif")).string();
    std::string const log = (dir / "gdal_translate.log").string();
    if (std::system(("gdal_translate -q -co TILED=YES -co COMPRESS=DEFLATE \"" + png + "\" \"" + out + "\" >\"" +
                     log + "\" 2>&1").c_str()) != 0) {
      std::ifstream in(log);
      std::string const message((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      FAIL() << "gdal_translate failed on " << png << ": " << message;
    }
    files.push_back(out);
  }
  std::size_t compared = 0;
  double const worst = compare_native_with_gdal(files, &compared);
  std::printf("TIFF: %zu of %zu files compared with GDAL, largest difference %g\n", compared, files.size(), worst);
  fs::remove_all(dir);
  EXPECT_EQ(worst, 0);
  EXPECT_GE(compared, files.size() - 2);
}

// Formats only GDAL reads here (skimage's FITS and GIF files), read by our GDAL driver and
// compared with libvips' reading (cfitsio, its own GIF decoder): the FITS values raw, the
// GIF's first frame as the RGBA PNG vips makes of it (colors compared where not transparent).
TEST(RealFiles, GDALOnlyFormatsMatchVips) {
  fs::path const skimage = fs::path(VW_TEST_DATA_DIR) / "skimage";
  if (!fs::is_directory(skimage)) GTEST_SKIP() << "no real images in " << skimage << " (run the setup script)";
  if (std::system("command -v vips >/dev/null 2>&1") != 0) GTEST_SKIP() << "vips is not installed";
  fs::path const dir = fs::temp_directory_path() / ("vw_realvips_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::size_t compared = 0;

  std::string const fits = (skimage / "simple.fits").string();
  if (fs::exists(fits)) {
    std::string const raw = (dir / "simple.raw").string();
    ASSERT_EQ(std::system(("vips rawsave \"" + fits + "\" \"" + raw + "\" >/dev/null 2>&1").c_str()), 0);
    DiskImageResourceGDAL res(fits);
    EXPECT_EQ(res.gdal_driver_name(), "FITS");
    ASSERT_EQ(res.channel_type(), VW_CHANNEL_INT16);
    ImageView<int16> img;
    read_image(img, res);
    std::vector<int16> peer(std::size_t(img.cols()) * img.rows());
    ASSERT_EQ(fs::file_size(raw), peer.size() * sizeof(int16));
    std::ifstream(raw, std::ios::binary).read(reinterpret_cast<char*>(peer.data()), std::streamsize(fs::file_size(raw)));
    std::size_t differ = 0;
    for (int y = 0; y < img.rows(); ++y)
      for (int x = 0; x < img.cols(); ++x) differ += img(x, y) != peer[std::size_t(y) * img.cols() + x];
    EXPECT_EQ(differ, 0u) << fits;
    ++compared;
  }

  for (auto const& entry : fs::directory_iterator(skimage)) {
    if (entry.path().extension() != ".gif") continue;
    std::string const gif = entry.path().string();
    std::string const png = (dir / (entry.path().stem().string() + ".png")).string();
    ASSERT_EQ(std::system(("vips copy \"" + gif + "\" \"" + png + "\" >/dev/null 2>&1").c_str()), 0);
    ImageView<PixelRGBA<uint8>> ours, peer;
    read_image(ours, *DiskImageResource::open(gif));  // .gif is GDAL's
    read_image(peer, png);
    ASSERT_EQ(ours.cols(), peer.cols()) << gif;
    ASSERT_EQ(ours.rows(), peer.rows()) << gif;
    std::size_t differ = 0;
    for (int y = 0; y < ours.rows(); ++y)
      for (int x = 0; x < ours.cols(); ++x) {
        PixelRGBA<uint8> const a = ours(x, y), b = peer(x, y);
        differ += a.a() != b.a() || (b.a() != 0 && (a.r() != b.r() || a.g() != b.g() || a.b() != b.b()));
      }
    EXPECT_EQ(differ, 0u) << gif;
    ++compared;
  }
  fs::remove_all(dir);
  std::printf("GDAL-only formats: %zu files compared with vips\n", compared);
  EXPECT_GE(compared, 1u);
}
