// MemorySource: the PNG, JPEG, TIFF, OpenEXR and PDS drivers read a file's bytes from memory
// as they read the file: the same format and pixels, and for bad bytes the same exception
// type and message (with the source's name where the file's would be). Inputs: files written
// here, their truncations and corruptions, the fuzz corpus seeds, and blender-data's EXRs.
#include <vw/FileIO.h>
#include <vw/FileIO/MemorySource.h>
#include <vw/Core/Exception.h>

#include <gtest/gtest.h>

#include "ScratchDirTest.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <thread>
#include <typeinfo>
#include <vector>

using namespace vw;
namespace fs = std::filesystem;

namespace {

class MemorySourceTest : public ScratchDirTest {
protected:
  MemorySourceTest() : ScratchDirTest("memsrc") {}
};

std::vector<unsigned char> file_bytes(std::string const& file) {
  std::ifstream in(file, std::ios::binary);
  return std::vector<unsigned char>((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}
void put_bytes(std::string const& file, std::vector<unsigned char> const& bytes) {
  std::ofstream out(file, std::ios::binary);
  out.write(reinterpret_cast<char const*>(bytes.data()), std::streamsize(bytes.size()));
}

// What opening and reading all of a resource gave: its format and pixels, or the exception.
struct Outcome {
  ImageFormat format;
  std::vector<unsigned char> pixels;
  std::string error_type, error;
};

template <class Open> Outcome outcome(Open&& open) {
  Outcome o;
  try {
    auto res = open();
    o.format = res->format();
    std::size_t const bytes = std::size_t(o.format.cols) * std::size_t(o.format.rows) * std::size_t(o.format.planes) *
                              channel_size(o.format.channel_type) * std::size_t(num_channels(o.format.pixel_format));
    if (bytes > (std::size_t(64) << 20)) return o;  // a lying header: opening is the test
    o.pixels.resize(bytes);
    res->read(ImageBuffer::contiguous(o.pixels.data(), o.format), BBox2i(0, 0, o.format.cols, o.format.rows));
  } catch (Exception const& e) {
    o.error_type = typeid(e).name();
    o.error = e.what();
  }
  return o;
}

// The bytes read from the file `file` and from memory named `name` agree.
void expect_same(std::string const& file, std::string const& name) {
  std::vector<unsigned char> const bytes = file_bytes(file);
  Outcome const a = outcome([&] { return DiskImageResource::open(file); });
  Outcome const b = outcome([&] { return DiskImageResource::open(MemorySource(bytes, name)); });
  SCOPED_TRACE(file);
  EXPECT_EQ(b.error_type, a.error_type) << a.error << " | " << b.error;
  std::string expected = a.error;
  for (std::size_t at; (at = expected.find(file)) != std::string::npos;) expected.replace(at, file.size(), name);
  EXPECT_EQ(b.error, expected);
  EXPECT_EQ(b.format.cols, a.format.cols);
  EXPECT_EQ(b.format.rows, a.format.rows);
  EXPECT_EQ(b.format.planes, a.format.planes);
  EXPECT_EQ(b.format.pixel_format, a.format.pixel_format);
  EXPECT_EQ(b.format.channel_type, a.format.channel_type);
  EXPECT_TRUE(b.pixels == a.pixels);
}

} // namespace

TEST_F(MemorySourceTest, WrittenFilesTheirTruncationsAndCorruptionsReadAsFromDisk) {
  ImageView<PixelRGBA<uint16>> img(37, 29);
  std::mt19937 rng(5);
  for (int32 y = 0; y < img.rows(); ++y)
    for (int32 x = 0; x < img.cols(); ++x)
      img(x, y) = PixelRGBA<uint16>(uint16(rng()), uint16(x * 1000), uint16(y * 2000), uint16(rng()));
  ImageView<PixelRGB<uint8>> rgb(37, 29);
  for (int32 y = 0; y < rgb.rows(); ++y)
    for (int32 x = 0; x < rgb.cols(); ++x) rgb(x, y) = PixelRGB<uint8>(uint8(x * 7), uint8(y * 5), uint8(rng()));
  write_image(path("a.png"), img);
  write_image(path("a.tif"), img);
  write_image(path("a.jpg"), rgb);
  write_image(path("a.exr"), img);
  write_image(path("a.img"), img);
  {  // tiled, and PIZ: the other paths of the OpenEXR reader
    ImageWriteOptions o;
    o.tiled = true;
    o.block_size = Vector2i(16, 8);
    o.compression = "piz";
    write_image(path("t.exr"), img, o);
  }
  for (std::string ext : {".png", ".tif", ".jpg", ".exr", ".img", "t.exr"}) {
    std::string const file = path(ext == "t.exr" ? ext : "a" + ext);
    if (ext == "t.exr") ext = ".exr";
    std::vector<unsigned char> const whole = file_bytes(file);
    expect_same(file, "bytes" + ext);
    {  // the pixels are the image's
      auto res = DiskImageResource::open(MemorySource(whole, "bytes" + ext));
      EXPECT_EQ(res->filename(), "bytes" + ext);
      EXPECT_EQ(res->cols(), 37);
    }
    for (std::size_t n : {std::size_t(0), std::size_t(4), std::size_t(20), whole.size() / 3, whole.size() / 2,
                          whole.size() - 5}) {
      put_bytes(path("cut" + ext), std::vector<unsigned char>(whole.begin(), whole.begin() + std::ptrdiff_t(n)));
      expect_same(path("cut" + ext), "cut bytes" + ext);
    }
    for (unsigned seed = 0; seed < 6; ++seed) {
      std::vector<unsigned char> bad = whole;
      std::mt19937 r(seed);
      for (int i = 0; i < 8; ++i) bad[std::size_t(r() % bad.size())] = uint8(r());
      put_bytes(path("bad" + ext), bad);
      expect_same(path("bad" + ext), "bad bytes" + ext);
    }
  }
  ImageView<PixelRGBA<uint16>> back;
  read_image(back, *DiskImageResource::open(MemorySource(file_bytes(path("a.png")), "m.png")));
  EXPECT_EQ(back(36, 28), img(36, 28));
}

TEST_F(MemorySourceTest, FuzzCorpusSeedsReadAsFromDisk) {
  fs::path const corpus = fs::path(VW_TEST_SOURCE_DIR) / ".." / ".." / ".." / ".." / "fuzz" / "corpus";
  if (!fs::is_directory(corpus)) GTEST_SKIP() << "no " << corpus;
  int files = 0, unlabelled = 0;
  for (auto [sub, ext] : {std::pair{"png", ".png"}, std::pair{"jpeg", ".jpg"}, std::pair{"tiff", ".tif"},
                          std::pair{"openexr", ".exr"}, std::pair{"pds", ".img"}})
    for (auto const& e : fs::directory_iterator(corpus / sub)) {
      std::string const copy = path(e.path().stem().string() + ext);
      fs::copy_file(e.path(), copy, fs::copy_options::overwrite_existing);
      ++files;
      if (std::string(ext) == ".img" && !DiskImageResourcePDS::has_label(copy)) {
        // A file without a PDS label may go to GDAL; from memory it is PDS's IOErr.
        ++unlabelled;
        EXPECT_THROW(DiskImageResource::open(MemorySource(file_bytes(copy), "seed.img")), IOErr) << copy;
        continue;
      }
      expect_same(copy, "seed" + std::string(ext));
    }
  EXPECT_GT(files, 30);
  EXPECT_EQ(unlabelled, 1);  // the HDF4 seed
}

// blender-data's EXRs (real files from other software): the same pixels from memory.
TEST_F(MemorySourceTest, RealOpenEXRFilesReadAsFromDisk) {
  fs::path const data = fs::path(VW_TEST_DATA_DIR) / "blender";
  if (!fs::is_directory(data)) GTEST_SKIP() << "no " << data << " (scripts/setup.sh fetches blender-data)";
  std::vector<fs::path> all;
  for (auto const& e : fs::recursive_directory_iterator(data))
    if (e.path().extension() == ".exr") all.push_back(e.path());
  std::sort(all.begin(), all.end());
  ASSERT_GE(all.size(), 4u);
  for (std::size_t i = 0; i < all.size(); i += all.size() / 4) {  // four, across both folders
    expect_same(all[i].string(), all[i].filename().string());
    std::vector<unsigned char> const whole = file_bytes(all[i].string());
    put_bytes(path("cut.exr"), std::vector<unsigned char>(whole.begin(), whole.begin() + std::ptrdiff_t(whole.size() * 2 / 3)));
    expect_same(path("cut.exr"), "cut.exr");
    // The cut is found by Imf's reads through the memory stream, not by the header walk.
    Outcome const cut = outcome([&] { return DiskImageResource::open(MemorySource(file_bytes(path("cut.exr")), "cut.exr")); });
    EXPECT_GT(cut.format.cols, 0) << cut.error;
    EXPECT_NE(cut.error.find("\"cut.exr\""), std::string::npos) << cut.error;
  }
}

TEST_F(MemorySourceTest, PDSLabelsInMemoryReachOnlyTheirOwnBytes) {
  ImageView<int16> g(6, 3);
  for (int32 y = 0; y < 3; ++y)
    for (int32 x = 0; x < 6; ++x) g(x, y) = int16(x * 100 - y * 1000);
  write_image(path("g.img"), g);
  std::vector<unsigned char> bytes = file_bytes(path("g.img"));
  ImageView<int16> back;
  read_image(back, *DiskImageResource::open(MemorySource(bytes, "g.img")));
  ASSERT_EQ(back.cols(), 6);
  EXPECT_EQ(back(5, 2), 500 - 2000);
  // A detached label (a .lbl naming another file) cannot be read from memory.
  std::string const label = "PDS_VERSION_ID = PDS3\r\nRECORD_BYTES = 12\r\n^IMAGE = (\"DATA.IMG\", 1)\r\n"
                            "OBJECT = IMAGE\r\nLINES = 3\r\nLINE_SAMPLES = 6\r\nSAMPLE_TYPE = LSB_INTEGER\r\n"
                            "SAMPLE_BITS = 16\r\nEND_OBJECT = IMAGE\r\nEND\r\n";
  try {
    DiskImageResource::open(MemorySource(std::vector<unsigned char>(label.begin(), label.end()), "mem.lbl"));
    ADD_FAILURE() << "no error";
  } catch (IOErr const& e) {
    EXPECT_NE(std::string(e.what()).find("\"mem.lbl\""), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("cannot reach"), std::string::npos) << e.what();
  }
  // The same label naming itself reads the pixels after it: ^IMAGE = ("MEM.LBL", 2 <BYTES>)
  // is a byte offset past the label, so the pixels are appended at a known place.
  std::string self = label;
  self.replace(self.find("(\"DATA.IMG\", 1)"), std::string("(\"DATA.IMG\", 1)").size(), "(\"MEM.LBL\", 257 <BYTES>)");
  self.resize(256, ' ');
  std::vector<unsigned char> with_pixels(self.begin(), self.end());
  for (int32 y = 0; y < 3; ++y)
    for (int32 x = 0; x < 6; ++x) {
      uint16 const v = uint16(g(x, y));
      with_pixels.push_back(uint8(v & 0xff));
      with_pixels.push_back(uint8(v >> 8));
    }
  ImageView<int16> self_back;
  read_image(self_back, *DiskImageResource::open(MemorySource(with_pixels, "mem.lbl")));
  ASSERT_EQ(self_back.rows(), 3);
  EXPECT_EQ(self_back(1, 1), g(1, 1));
  EXPECT_EQ(self_back(5, 2), g(5, 2));
  // Bytes with no label: the file's message (no folder, so no .lbl beside them).
  try {
    DiskImageResource::open(MemorySource(std::vector<unsigned char>(64, 7), "nolabel.img"));
    ADD_FAILURE() << "no error";
  } catch (IOErr const& e) {
    EXPECT_NE(std::string(e.what()).find("\"nolabel.img\": no PDS label"), std::string::npos) << e.what();
  }
}

TEST_F(MemorySourceTest, BorrowedBytesAndUnsupportedTypes) {
  ImageView<uint8> g(5, 4);
  for (int32 y = 0; y < 4; ++y)
    for (int32 x = 0; x < 5; ++x) g(x, y) = uint8(x + 10 * y);
  write_image(path("g.png"), g);
  std::vector<unsigned char> const bytes = file_bytes(path("g.png"));
  ImageView<uint8> back;
  read_image(back, *DiskImageResource::open(MemorySource(bytes.data(), bytes.size(), "borrowed.png")));
  EXPECT_EQ(back(4, 3), 34);
  try {
    DiskImageResource::open(MemorySource(bytes, "x.bmp"));  // a GDAL format
    ADD_FAILURE() << "no error";
  } catch (IOErr const& e) {
    EXPECT_NE(std::string(e.what()).find("cannot be read from memory"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("x.bmp"), std::string::npos) << e.what();
  }
  // Garbage and emptiness are IOErr naming the source, as for files.
  for (std::string name : {"e.png", "e.jpg", "e.tif", "e.exr", "e.img", "e.lbl"}) {
    EXPECT_THROW(DiskImageResource::open(MemorySource(std::vector<unsigned char>{}, name)), IOErr) << name;
    try {
      DiskImageResource::open(MemorySource(std::vector<unsigned char>(100, 0x42), name));
      ADD_FAILURE() << name;
    } catch (IOErr const& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  }
}

// Concurrent reads of one resource over memory (OpenEXR borrows a stream per read, PDS
// copies from the shared bytes) give the pixels of one whole read.
TEST_F(MemorySourceTest, ConcurrentReadsFromMemory) {
  ImageView<float> img(64, 96);
  for (int32 y = 0; y < img.rows(); ++y)
    for (int32 x = 0; x < img.cols(); ++x) img(x, y) = float(x + 1000 * y);
  write_image(path("c.exr"), img);
  write_image(path("c.img"), img);
  for (std::string name : {"c.exr", "c.img"}) {
    auto res = DiskImageResource::open(MemorySource(file_bytes(path(name)), name));
    std::vector<std::vector<float>> parts(8, std::vector<float>(64 * 12));
    std::vector<std::thread> threads;
    for (int i = 0; i < 8; ++i)
      threads.emplace_back([&, i] {
        ImageFormat f = res->format();
        f.rows = 12;
        res->read(ImageBuffer::contiguous(parts[std::size_t(i)].data(), f), BBox2i(0, 12 * i, 64, 12));
      });
    for (auto& t : threads) t.join();
    for (int i = 0; i < 8; ++i)
      for (int32 y = 0; y < 12; ++y)
        for (int32 x = 0; x < 64; x += 9) EXPECT_EQ(parts[std::size_t(i)][std::size_t(y * 64 + x)], img(x, 12 * i + y)) << name;
  }
}
