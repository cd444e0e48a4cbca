// Tests of vw/Camera/Exif.h and ExifData.h: blocks built here with known values (both byte
// orders, JPEG and TIFF), the fallbacks, malformed and hostile blocks, and real camera JPEGs
// against exiftool.
#include <vw/Camera/Exif.h>
#include <vw/Core/Exception.h>

#include "CameraTestSupport.h"
#include "ExifTestBlocks.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <unistd.h>

using namespace vw;
using namespace vw::camera;
using namespace vw::camera::test;

namespace {

std::string temp_name(std::string const& stem) {
  return (std::filesystem::temp_directory_path() / ("vw_exif_" + std::to_string(::getpid()) + "_" + stem)).string();
}

/// Writes bytes to a temporary file named after the test and loads it.
struct TempFile {
  std::string name;
  TempFile(std::string const& stem, std::vector<uint8_t> const& bytes) : name(temp_name(stem)) { write_file(name, bytes); }
  ~TempFile() { std::remove(name.c_str()); }
};

// IFD0 (Make, Model, DateTime, -> Exif, next -> IFD1), Exif (exposure, -> Interop), Interop, IFD1.
std::vector<uint8_t> camera_block(bool big) {
  TiffBlock b(big);
  TiffIfd ifd0{{b.ascii(0x010F, "TestCam"), b.ascii(0x0110, "Model 7  "), b.ascii(0x0132, "2020:01:02 03:04:05"),
                b.pointer(0x8769, 1)},
               3};
  TiffIfd exif{{b.rational(0x829A, 1, 250), b.rational(0x829D, 28, 10), b.short_(0x8827, 400),
                b.ascii(0x9003, "2019:12:31 23:59:58"), b.rational(0x9201, 7965784, 1000000, true),
                b.rational(0x9202, 297, 100), b.rational(0x920A, 50, 1), b.pointer(0xA005, 2)}};
  TiffIfd interop{{b.ascii(0x0001, "R98")}};
  TiffIfd ifd1{{b.long_(0x0201, 1234), b.short_(0x0103, 6)}};
  return b.build({ifd0, exif, interop, ifd1});
}

} // namespace

TEST(Exif, KnownValuesBothByteOrdersJpegAndTiff) {
  for (bool big : {false, true})
    for (bool jpeg : {true, false}) {
      std::vector<uint8_t> const block = camera_block(big);
      TempFile f(jpeg ? "known.jpg" : "known.tif", jpeg ? jpeg_with_exif(block) : block);
      ExifView v;
      ASSERT_TRUE(v.load_exif(f.name)) << f.name;
      SCOPED_TRACE(std::string(big ? "MM " : "II ") + (jpeg ? "jpeg" : "tiff"));
      EXPECT_EQ(v.data().big_endian(), big);
      EXPECT_TRUE(v.data().warnings().empty()) << v.data().warnings().front();
      EXPECT_DOUBLE_EQ(v.get_f_number(), 2.8);
      EXPECT_DOUBLE_EQ(v.get_exposure_time(), 1.0 / 250);
      EXPECT_DOUBLE_EQ(v.get_iso(), 400);
      EXPECT_DOUBLE_EQ(v.get_focal_length(), 50);
      EXPECT_DOUBLE_EQ(v.get_aperture_value(), 2.97);            // the tag, not 2 log2(2.8)
      EXPECT_DOUBLE_EQ(v.get_time_value(), 7.965784);            // the tag
      EXPECT_DOUBLE_EQ(v.get_film_speed_value(), std::log2(400 / 3.125));  // 7
      EXPECT_DOUBLE_EQ(v.get_film_speed_value(), 7);
      EXPECT_DOUBLE_EQ(v.get_exposure_value(), 2.97 + 7.965784);
      EXPECT_DOUBLE_EQ(v.get_brightness_value(), 2.97 + 7.965784 - 7);
      EXPECT_EQ(v.get_make(), "TestCam");
      EXPECT_EQ(v.get_model(), "Model 7");
      EXPECT_EQ(v.get_date_time(), "2019:12:31 23:59:58");  // DateTimeOriginal before DateTime
      // Generic queries, per IFD.
      ExifData const& d = v.data();
      ASSERT_NE(d.find(ExifIfd::Interop, 0x0001), nullptr);
      EXPECT_EQ(d.find(ExifIfd::Interop, 0x0001)->text(), "R98");
      ASSERT_NE(d.find(ExifIfd::Thumbnail, 0x0201), nullptr);
      EXPECT_EQ(d.find(ExifIfd::Thumbnail, 0x0201)->number(), 1234);
      EXPECT_EQ(d.find(0x0201), nullptr);  // the thumbnail's tags are not the image's
      auto const r = d.find(ExifIfd::Exif, 0x829D)->rational();
      EXPECT_EQ(r, std::make_pair(int64(28), int64(10)));
      EXPECT_EQ(d.find(ExifIfd::Exif, 0x9201)->type(), ExifType::SRational);
      EXPECT_THROW(d.find(0x010F)->number(), ArgumentErr);
      EXPECT_THROW(d.find(0x8827)->number(1), ArgumentErr);
      EXPECT_EQ(d.entries().size(), 4u + 8u + 1u + 2u - 2u);  // the two pointers are not entries
    }
}

TEST(Exif, FallsBackBetweenRedundantTags) {
  TiffBlock b(false);
  // FNumber 0/0 (unknown), ApertureValue 3 -> N = 2^1.5; no ExposureTime, Tv = 8 -> 1/256 s;
  // ISO 65535 ("or more") with ISOSpeed 102400; no FocalLength, no Make.
  TiffIfd ifd0{{b.pointer(0x8769, 1)}};
  TiffIfd exif{{b.rational(0x829D, 0, 0), b.short_(0x8827, 65535), b.long_(0x8833, 102400),
                b.rational(0x9201, 8, 1, true), b.rational(0x9202, 3, 1), b.ascii(0x9004, "2001:02:03 04:05:06"),
                TiffEntry{0x920A, 5, 0, {}}}};  // a FocalLength of no components
  TempFile f("fallback.jpg", jpeg_with_exif(b.build({ifd0, exif})));
  ExifView v(f.name);
  ASSERT_TRUE(v.has_exif());
  EXPECT_DOUBLE_EQ(v.get_f_number(), std::pow(2.0, 1.5));
  EXPECT_DOUBLE_EQ(v.get_exposure_time(), 1.0 / 256);
  EXPECT_DOUBLE_EQ(v.get_iso(), 102400);
  EXPECT_DOUBLE_EQ(v.get_aperture_value(), 3);
  EXPECT_DOUBLE_EQ(v.get_time_value(), 8);
  EXPECT_EQ(v.get_date_time(), "2001:02:03 04:05:06");
  try {
    v.get_focal_length();
    FAIL() << "no focal length";
  } catch (NotFoundErr const& e) {
    EXPECT_NE(std::string(e.what()).find("FocalLength"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(f.name), std::string::npos) << e.what();
  }
  EXPECT_THROW(v.get_make(), NotFoundErr);

  // The other direction: only FNumber and ExposureTime, ISO in RecommendedExposureIndex,
  // everything in IFD0 (as some TIFF writers do).
  TiffIfd only0{{b.rational(0x829A, 1, 8), b.rational(0x829D, 4, 1), b.long_(0x8832, 640)}};
  TempFile g("fallback0.tif", b.build({only0}));
  ExifView w;
  EXPECT_FALSE(w.load_exif(g.name));  // no Exif IFD...
  EXPECT_DOUBLE_EQ(w.get_aperture_value(), 4);  // ...but IFD0's tags are there
  EXPECT_DOUBLE_EQ(w.get_time_value(), 3);
  EXPECT_DOUBLE_EQ(w.get_iso(), 640);
  EXPECT_DOUBLE_EQ(w.get_brightness_value(), 4 + 3 - std::log2(640 / 3.125));
  EXPECT_THROW(w.get_date_time(), NotFoundErr);

  TiffIfd none{{b.pointer(0x8769, 1)}}, empty{{}};
  TempFile h("none.jpg", jpeg_with_exif(b.build({none, empty})));
  ExifView u(h.name);
  EXPECT_TRUE(u.has_exif());
  EXPECT_THROW(u.get_f_number(), NotFoundErr);
  EXPECT_THROW(u.get_exposure_time(), NotFoundErr);
  EXPECT_THROW(u.get_iso(), NotFoundErr);
  EXPECT_THROW(u.get_brightness_value(), NotFoundErr);
}

TEST(Exif, FilesWithoutExif) {
  TempFile plain("plain.jpg", jpeg_with_exif({}, false));
  ExifView v;
  EXPECT_FALSE(v.load_exif(plain.name));
  EXPECT_TRUE(v.data().empty());
  TempFile png("image.png", {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n', 0, 0, 0, 0});
  EXPECT_FALSE(v.load_exif(png.name));
  TempFile empty("empty.jpg", {});
  EXPECT_FALSE(v.load_exif(empty.name));
  EXPECT_THROW(v.load_exif(temp_name("does_not_exist.jpg")), IOErr);
  // An APP1 that is XMP, not EXIF, is passed over.
  std::vector<uint8_t> xmp = {0xFF, 0xD8, 0xFF, 0xE1, 0x00, 0x0A, 'h', 't', 't', 'p', ':', '/', '/', 'n',
                              0xFF, 0xDA, 0x00, 0x02, 0xFF, 0xD9};
  TempFile x("xmp.jpg", xmp);
  EXPECT_FALSE(v.load_exif(x.name));
}

TEST(Exif, MalformedBlocksAreErrorsNamingTheFile) {
  TiffBlock b(true);
  auto expect_ioerr = [](std::vector<uint8_t> const& bytes, std::string const& stem, char const* reason) {
    TempFile f(stem, bytes);
    ExifView v;
    try {
      v.load_exif(f.name);
      ADD_FAILURE() << stem << ": no error";
    } catch (IOErr const& e) {
      std::string const what = e.what();
      EXPECT_NE(what.find(f.name), std::string::npos) << what;
      EXPECT_NE(what.find(reason), std::string::npos) << what;
    }
    EXPECT_TRUE(v.data().empty());
  };
  std::vector<uint8_t> good = camera_block(true);
  std::vector<uint8_t> bad = good;
  bad[0] = 'X';
  expect_ioerr(jpeg_with_exif(bad), "bom.jpg", "byte-order");
  bad = good;
  bad[3] = 41;
  expect_ioerr(jpeg_with_exif(bad), "magic.jpg", "magic");
  expect_ioerr(jpeg_with_exif(b.build({TiffIfd{}}, 5000)), "ifd0.jpg", "IFD0 offset 5000");
  expect_ioerr(jpeg_with_exif({'M', 'M', 0}), "short.jpg", "too short");
  // IFD0 claims 999 entries in a tiny block; 65535 entries: above the cap.
  bad = b.build({TiffIfd{{b.short_(0x0100, 1)}}});
  bad[8] = 0x03, bad[9] = 0xE7;
  expect_ioerr(jpeg_with_exif(bad), "count.jpg", "do not fit");
  bad[8] = 0xFF, bad[9] = 0xFF;
  expect_ioerr(jpeg_with_exif(bad), "cap.jpg", "65535 entries");
  // JPEG structure: a segment running past the end, a length below 2, garbage for a marker.
  std::vector<uint8_t> j = jpeg_with_exif(good);
  j.resize(40);
  expect_ioerr(j, "trunc.jpg", "past the end");
  expect_ioerr({0xFF, 0xD8, 0xFF, 0xE1, 0x00, 0x01}, "len.jpg", "segment length of 1");
  expect_ioerr({0xFF, 0xD8, 0x12, 0x34}, "nomarker.jpg", "no marker");
}

TEST(Exif, BadEntriesAndSubIfdsAreSkipped) {
  for (bool big : {false, true}) {
    TiffBlock b(big);
    TiffEntry past_end = b.ascii(0x010F, "a make that is long enough to be out of line");
    past_end.raw_offset = 100000;  // value outside the block
    TiffEntry wrap = b.rational(0x829A, 1, 100);
    wrap.raw_offset = 0xFFFFFFF8;  // offset + 8 wraps around in 32 bits
    TiffEntry huge = {0x9286, 12, 0xFFFFFFFF, {}, -1, 16};  // 2^32 doubles: size wraps in 32 bits
    TiffEntry huge2 = {0x9287, 4, 0x40000001, {}, -1, 16};  // 4 * count == 4 in 32 bits
    TiffEntry badtype = {0x9288, 99, 1, {1, 2, 3, 4}};
    TiffEntry badptr = b.pointer(0x8825, 0);
    badptr.raw_offset = 0x7FFFFFFF;  // GPS IFD far outside
    TiffIfd ifd0{{past_end, b.ascii(0x0110, "M"), b.pointer(0x8769, 1), badptr}, 0};  // IFD1 = IFD0: a loop
    TiffIfd exif{{wrap, huge, huge2, badtype, b.rational(0x829D, 8, 1), b.pointer(0xA005, 0)}};  // Interop -> IFD0
    TempFile f("skip.jpg", jpeg_with_exif(b.build({ifd0, exif})));
    ExifView v;
    ASSERT_TRUE(v.load_exif(f.name));
    EXPECT_EQ(v.get_model(), "M");
    EXPECT_DOUBLE_EQ(v.get_f_number(), 8);
    EXPECT_THROW(v.get_make(), NotFoundErr);
    EXPECT_THROW(v.get_exposure_time(), NotFoundErr);
    std::string all;
    for (auto const& w : v.data().warnings()) all += w + "\n";
    for (char const* expect : {"IFD0 tag 0x010F skipped", "Exif tag 0x829A skipped", "Exif tag 0x9286 skipped",
                               "Exif tag 0x9287 skipped", "unknown type 99", "GPS skipped",
                               "IFD1 skipped: at offset 8 was already read", "Interop skipped: at offset 8"})
      EXPECT_NE(all.find(expect), std::string::npos) << expect << " not in\n" << all;
    EXPECT_EQ(v.data().warnings().size(), 8u) << all;
    EXPECT_EQ(v.data().find(ExifIfd::Thumbnail, 0x0110), nullptr);
  }
  // The Exif IFD pointing to itself through Interop, and a chain IFD0 -> IFD1 -> IFD0.
  TiffBlock b(false);
  TiffIfd ifd0{{b.pointer(0x8769, 1)}, 2};
  TiffIfd exif{{b.short_(0x8827, 100), b.pointer(0xA005, 1)}};
  TiffIfd ifd1{{b.short_(0x0103, 6)}, 0};
  TempFile f("loop.tif", b.build({ifd0, exif, ifd1}));
  ExifView v;
  ASSERT_TRUE(v.load_exif(f.name));
  EXPECT_EQ(v.get_iso(), 100);
  EXPECT_NE(v.data().find(ExifIfd::Thumbnail, 0x0103), nullptr);
  ASSERT_EQ(v.data().warnings().size(), 1u);
  EXPECT_NE(v.data().warnings()[0].find("Interop skipped"), std::string::npos) << v.data().warnings()[0];
}

// Every prefix of a valid file, and many random corruptions of it, load or fail with an IOErr:
// never a crash or another exception (ASan checks every read).
TEST(Exif, TruncatedAndCorruptedFilesNeverCrash) {
  for (bool big : {false, true}) {
    std::vector<uint8_t> const jpeg = jpeg_with_exif(camera_block(big));
    std::vector<uint8_t> const tiff = camera_block(big);
    int ok = 0, errors = 0;
    for (auto const* file : {&jpeg, &tiff})
      for (std::size_t n = 0; n <= file->size(); ++n) {
        TempFile f(file == &jpeg ? "prefix.jpg" : "prefix.tif",
                   std::vector<uint8_t>(file->begin(), file->begin() + std::ptrdiff_t(n)));
        ExifView v;
        try {
          v.load_exif(f.name);
          ++ok;
        } catch (IOErr const&) {
          ++errors;
        }
      }
    EXPECT_GT(ok, 0);
    EXPECT_GT(errors, 0);
    std::mt19937 rng(big ? 11 : 12);
    for (int trial = 0; trial < 250; ++trial) {
      std::vector<uint8_t> bytes = trial % 2 ? jpeg : tiff;
      std::size_t const lo = trial % 2 ? 30 : 0;  // in the JPEG, corrupt the EXIF block
      for (int k = 0; k < 1 + trial % 6; ++k)
        bytes[lo + rng() % (bytes.size() - lo)] = uint8_t(trial % 3 ? rng() : 0xFF);
      TempFile f(trial % 2 ? "mut.jpg" : "mut.tif", bytes);
      ExifView v;
      try {
        if (v.load_exif(f.name))
          for (auto const& [key, value] : v.data().entries()) {
            if (value.type() == ExifType::Ascii) (void)value.text();
            else if (value.count() > 0) (void)value.number(value.count() - 1);
          }
        (void)v.get_f_number();
      } catch (IOErr const&) {
      } catch (NotFoundErr const&) {
      }
    }
  }
}

// ------------------------------------------------------------------ real camera JPEGs

namespace {

struct Known {
  char const* file;
  char const* make;
  char const* model;
  double f_number, exposure_time, iso, focal_length;
  char const* date;
};

// What `exiftool -n -j -EXIF:FNumber -EXIF:ExposureTime -EXIF:ISO -EXIF:FocalLength
// -EXIF:Make -EXIF:Model -EXIF:DateTimeOriginal <file>` (ExifTool 12.57) reports for the
// opencv-doc sample images.
constexpr Known kKnown[] = {
    {"board.jpg", "OLYMPUS OPTICAL CO.,LTD", "C2000Z", 6.3, 0.01, 100, 13.9, "2002:09:13 18:59:18"},
    {"leuvenA.jpg", "Apple", "iPhone 6", 2.2, 0.0005558643691, 32, 4.15, "2019:04:14 13:46:10"},
    {"leuvenB.jpg", "Apple", "iPhone 6", 2.2, 0.0005558643691, 32, 4.15, "2019:04:14 13:45:56"},
    {"licenseplate_motion.jpg", "FUJIFILM", "FinePix S7000", 3.1, 0.01666666667, 200, 46.8, "2003:12:20 16:10:54"},
    {"ela_original.jpg", "motorola", "XT1635-02", 2, 0.06666666667, 1000, 4.68, "2018:06:06 22:20:11"},
    {"text_defocus.jpg", "Canon", "Canon PowerShot SX210 IS", 5, 0.0125, 320, 21.556, "2012:08:18 04:29:32"},
    {"text_motion.jpg", "Canon", "Canon PowerShot SX210 IS", 5.6, 0.05, 80, 43.883, "2012:08:17 23:45:43"},
};

/// exiftool's JSON for some files (one run: exiftool starts slowly), per SourceFile as key ->
/// raw value text (numbers unquoted, strings without their quotes); empty when exiftool is
/// not installed.
std::map<std::string, std::map<std::string, std::string>> exiftool_json(std::vector<std::string> const& files) {
  std::map<std::string, std::map<std::string, std::string>> out;
  std::string cmd = "exiftool -n -j -EXIF:FNumber -EXIF:ExposureTime -EXIF:ISO -EXIF:FocalLength "
                    "-EXIF:ApertureValue -EXIF:ShutterSpeedValue -EXIF:Make -EXIF:Model -EXIF:DateTimeOriginal";
  for (auto const& f : files) cmd += " '" + f + "'";
  cmd += " 2>/dev/null";
  std::FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return out;
  std::string text;
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) text.append(buf, n);
  ::pclose(p);
  // Objects of lines of the form   "Key": value,   each starting with "SourceFile".
  std::map<std::string, std::string>* current = nullptr;
  std::size_t pos = 0;
  while ((pos = text.find('"', pos)) != std::string::npos) {
    std::size_t const kend = text.find('"', pos + 1);
    if (kend == std::string::npos || kend + 2 >= text.size() || text[kend + 1] != ':') break;
    std::string const key = text.substr(pos + 1, kend - pos - 1);
    std::size_t v = kend + 2;
    while (v < text.size() && text[v] == ' ') ++v;
    std::string value;
    if (v < text.size() && text[v] == '"') {
      std::size_t const vend = text.find('"', v + 1);
      value = text.substr(v + 1, vend - v - 1);
      pos = vend + 1;
    } else {
      std::size_t const vend = text.find_first_of(",\n}", v);
      value = text.substr(v, vend - v);
      pos = vend;
    }
    if (key == "SourceFile") current = &out[value];
    else if (current) (*current)[key] = value;
  }
  return out;
}

} // namespace

TEST(Exif, RealCameraJpegsMatchExiftoolsValues) {
  if (!std::filesystem::exists(data_file("board.jpg"))) GTEST_SKIP() << "no " << data_file("board.jpg");
  for (Known const& k : kKnown) {
    SCOPED_TRACE(k.file);
    ExifView v;
    ASSERT_TRUE(v.load_exif(data_file(k.file)));
    EXPECT_TRUE(v.data().warnings().empty()) << v.data().warnings().front();
    EXPECT_EQ(v.get_make(), k.make);
    EXPECT_EQ(v.get_model(), k.model);
    EXPECT_EQ(v.get_date_time(), k.date);
    EXPECT_NEAR(v.get_f_number(), k.f_number, 1e-12);
    EXPECT_NEAR(v.get_exposure_time(), k.exposure_time, 1e-9 * k.exposure_time);
    EXPECT_EQ(v.get_iso(), k.iso);
    EXPECT_NEAR(v.get_focal_length(), k.focal_length, 1e-12);
    // Bv = Av + Tv - Sv, Av and Tv from the tags when the camera wrote them.
    double const av = v.data().find(0x9202) ? v.data().find(0x9202)->number() : 2 * std::log2(k.f_number);
    double const tv = v.data().find(0x9201) ? v.data().find(0x9201)->number() : -std::log2(k.exposure_time);
    EXPECT_NEAR(v.get_brightness_value(), av + tv - std::log2(k.iso / 3.125), 1e-12);
  }
  // An iPhone 6 frame: Av 2.275, Tv 10.81, Sv 3.356 -> Bv 9.73 (the camera metered 9.996).
  ExifView leuven(data_file("leuvenA.jpg"));
  EXPECT_NEAR(leuven.get_brightness_value(), 9.73, 0.01);
  // aloeL.jpg has an EXIF segment but no exposure tags.
  ExifView aloe;
  EXPECT_TRUE(aloe.load_exif(data_file("aloeL.jpg")));
  EXPECT_THROW(aloe.get_f_number(), NotFoundErr);
  // Not every opencv-doc JPEG has EXIF.
  EXPECT_FALSE(aloe.load_exif(data_file("fruits.jpg")));
}

TEST(Exif, RealCameraJpegsAgreeWithExiftoolRunNow) {
  if (!std::filesystem::exists(data_file("board.jpg"))) GTEST_SKIP() << "no " << data_file("board.jpg");
  std::vector<std::string> files;
  for (Known const& k : kKnown) files.push_back(data_file(k.file));
  auto const all = exiftool_json(files);
  if (all.empty()) GTEST_SKIP() << "exiftool is not installed";
  for (Known const& k : kKnown) {
    SCOPED_TRACE(k.file);
    ASSERT_EQ(all.count(data_file(k.file)), 1u);
    auto const& j = all.at(data_file(k.file));
    ExifView v(data_file(k.file));
    auto num = [&](char const* key) { return std::stod(j.at(key)); };
    EXPECT_EQ(v.get_make(), j.at("Make"));
    EXPECT_EQ(v.get_model(), j.at("Model"));
    EXPECT_EQ(v.get_date_time(), j.at("DateTimeOriginal"));
    // exiftool prints 10 significant digits.
    EXPECT_NEAR(v.get_f_number(), num("FNumber"), 1e-9 * num("FNumber"));
    EXPECT_NEAR(v.get_exposure_time(), num("ExposureTime"), 1e-9 * num("ExposureTime"));
    EXPECT_EQ(v.get_iso(), num("ISO"));
    EXPECT_NEAR(v.get_focal_length(), num("FocalLength"), 1e-9 * num("FocalLength"));
    // exiftool reports ApertureValue as an f-number and ShutterSpeedValue as seconds.
    if (j.count("ApertureValue")) {
      EXPECT_NEAR(std::pow(2.0, v.get_aperture_value() / 2), num("ApertureValue"), 1e-9 * num("ApertureValue"));
    }
    if (j.count("ShutterSpeedValue")) {
      EXPECT_NEAR(std::pow(2.0, -v.get_time_value()), num("ShutterSpeedValue"), 1e-9 * num("ShutterSpeedValue"));
    }
  }
}

// Real TIFF files (scikit-image test data) of both byte orders: no Exif IFD, so load_exif
// says false, but the IFD0 tags are read as `exiftool -n -j -ImageWidth -ImageHeight
// -BitsPerSample` reports them (200 x 200, 16 bits; 10 x 10, 64 64 64 and Software
// "tifffile.py").
TEST(Exif, RealTiffFilesBothByteOrders) {
  std::string const dir = std::string(VW_TEST_DATA_DIR) + "/skimage/";
  if (!std::filesystem::exists(dir + "chessboard_GRAY_U16.tif")) GTEST_SKIP() << "no " << dir;
  for (char const* name : {"chessboard_GRAY_U16.tif", "chessboard_GRAY_U16B.tif"}) {
    ExifData d;
    EXPECT_FALSE(read_exif_file(dir + name, d)) << name;
    EXPECT_EQ(d.big_endian(), std::string(name).find("U16B") != std::string::npos) << name;
    ASSERT_NE(d.find(ExifIfd::Primary, 0x0100), nullptr) << name;
    EXPECT_EQ(d.find(ExifIfd::Primary, 0x0100)->number(), 200);
    EXPECT_EQ(d.find(ExifIfd::Primary, 0x0101)->number(), 200);
    EXPECT_EQ(d.find(ExifIfd::Primary, 0x0102)->number(), 16);
    EXPECT_TRUE(d.warnings().empty()) << d.warnings().front();
  }
  ExifData d;
  EXPECT_FALSE(read_exif_file(dir + "multipage_rgb.tif", d));
  ExifValue const* bits = d.find(0x0102);
  ASSERT_NE(bits, nullptr);
  ASSERT_EQ(bits->count(), 3u);
  EXPECT_EQ(bits->number(2), 64);
  EXPECT_EQ(d.find(0x0131)->text(), "tifffile.py");
}

// The in-memory entry point the fuzz target uses: the same tags as from a file, and errors
// naming what the caller called the buffer.
TEST(Exif, ParseFromMemory) {
  for (bool big : {false, true}) {
    std::vector<uint8_t> const block = camera_block(big);
    ExifData d;
    d.parse(block.data(), block.size(), "buffer");
    EXPECT_TRUE(d.has_exif_ifd());
    EXPECT_DOUBLE_EQ(d.find(0x829D)->number(), 2.8);
    EXPECT_EQ(d.find(ExifIfd::Primary, 0x010F)->text(), "TestCam");
    try {
      d.parse(block.data(), 7, "my buffer");
      ADD_FAILURE() << "7 bytes parsed";
    } catch (IOErr const& e) {
      EXPECT_NE(std::string(e.what()).find("\"my buffer\""), std::string::npos) << e.what();
    }
    EXPECT_TRUE(d.empty());
  }
}

// The bytes of a file in memory read exactly as the file: same tags, same answers, and for
// every prefix of the file (truncations) the same result or the same error, naming the name.
TEST(Exif, BytesInMemoryReadAsTheFile) {
  for (bool big : {false, true})
    for (bool jpeg : {true, false}) {
      std::vector<uint8_t> const whole = jpeg ? jpeg_with_exif(camera_block(big)) : camera_block(big);
      for (std::size_t n = 0; n <= whole.size(); n += (n < 64 ? 1 : 7)) {
        std::vector<uint8_t> const bytes(whole.begin(), whole.begin() + std::ptrdiff_t(n));
        TempFile f(jpeg ? "mem.jpg" : "mem.tif", bytes);
        ExifView from_file, from_memory;
        std::string file_error, memory_error;
        bool file_has = false, memory_has = false;
        try {
          file_has = from_file.load_exif(f.name);
        } catch (IOErr const& e) {
          file_error = e.what();
        }
        try {
          memory_has = from_memory.load_exif(bytes.data(), bytes.size(), "in memory");
        } catch (IOErr const& e) {
          memory_error = e.what();
        }
        SCOPED_TRACE(std::to_string(n) + " bytes");
        EXPECT_EQ(memory_has, file_has);
        EXPECT_EQ(file_error.empty(), memory_error.empty()) << file_error << " | " << memory_error;
        if (!file_error.empty()) {
          // The same reason, with the name in place of the file's.
          std::string expected = file_error;
          expected.replace(expected.find(f.name), f.name.size(), "in memory");
          EXPECT_EQ(memory_error, expected);
        }
        EXPECT_EQ(from_memory.data().entries().size(), from_file.data().entries().size());
        if (n == whole.size()) {
          ASSERT_TRUE(memory_has);
          EXPECT_DOUBLE_EQ(from_memory.get_f_number(), 2.8);
          EXPECT_DOUBLE_EQ(from_memory.get_iso(), 400);
          EXPECT_EQ(from_memory.filename(), "in memory");
        }
      }
    }
}
