// Tests of <vw/FileIO/DriverResource.h>: the factory functions DriverResource gives PNG, JPEG
// and TIFF (a file made by construct_create reads back through construct_open and
// construct_open_memory), and RowStreamResource's bands for PNG and JPEG (block_write_size,
// sequential_writes, the ArgumentErr of a band out of order or of the wrong size, naming the
// file, and a file written band by band reads back whole).
#include <vw/FileIO/DiskImageResourceJPEG.h>
#include <vw/FileIO/DiskImageResourcePNG.h>
#include <vw/FileIO/DiskImageResourceTIFF.h>
#include <vw/FileIO/ReadWrite.h>
#include <vw/Core/Exception.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/PixelTypes.h>

#include <gtest/gtest.h>

#include "ScratchDirTest.h"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

using namespace vw;

namespace {

template <class Driver> struct Ext;
template <> struct Ext<DiskImageResourcePNG> { static constexpr char const* value = ".png"; };
template <> struct Ext<DiskImageResourceJPEG> { static constexpr char const* value = ".jpg"; };
template <> struct Ext<DiskImageResourceTIFF> { static constexpr char const* value = ".tif"; };

// Smooth gray ramps (no wrap-around edge: at most 49 + 149 = 198): JPEG at its default
// quality keeps them within 3 levels.
ImageView<PixelGray<uint8>> ramp(int32 cols, int32 rows) {
  ImageView<PixelGray<uint8>> im(cols, rows);
  for (int32 y = 0; y < rows; ++y)
    for (int32 x = 0; x < cols; ++x) im(x, y) = PixelGray<uint8>(uint8(x + y));
  return im;
}
ImageFormat gray_format(int32 cols, int32 rows) { return ImageFormat{cols, rows, 1, VW_PIXEL_GRAY, VW_CHANNEL_UINT8}; }

void expect_near(ImageView<PixelGray<uint8>> const& a, ImageView<PixelGray<uint8>> const& b, int tolerance) {
  ASSERT_EQ(a.cols(), b.cols());
  ASSERT_EQ(a.rows(), b.rows());
  for (int32 y = 0; y < a.rows(); ++y)
    for (int32 x = 0; x < a.cols(); ++x)
      ASSERT_LE(std::abs(int(a(x, y).v()) - int(b(x, y).v())), tolerance) << x << "," << y;
}

std::vector<unsigned char> file_bytes(std::string const& file) {
  std::ifstream in(file, std::ios::binary);
  return std::vector<unsigned char>(std::istreambuf_iterator<char>(in), {});
}

template <class Driver> class DriverResourceTest : public NamedScratchDirTest<"driverresource"> {
protected:
  std::string file(std::string const& stem) const { return path(stem + Ext<Driver>::value); }
  static int tolerance() { return std::is_same_v<Driver, DiskImageResourceJPEG> ? 3 : 0; }
};
using Drivers = ::testing::Types<DiskImageResourcePNG, DiskImageResourceJPEG, DiskImageResourceTIFF>;
TYPED_TEST_SUITE(DriverResourceTest, Drivers);

template <class Driver> class RowStreamTest : public DriverResourceTest<Driver> {};
using RowStreamDrivers = ::testing::Types<DiskImageResourcePNG, DiskImageResourceJPEG>;
TYPED_TEST_SUITE(RowStreamTest, RowStreamDrivers);

} // namespace

TYPED_TEST(DriverResourceTest, FactoriesMakeTheDriver) {
  auto const im = ramp(40, 30);
  std::string const name = this->file("made");
  {
    std::unique_ptr<DiskImageResource> out = TypeParam::construct_create(name, gray_format(40, 30));
    ASSERT_NE(dynamic_cast<TypeParam*>(out.get()), nullptr);
    write_image(*out, im);
  }
  std::unique_ptr<DiskImageResource> const opened = TypeParam::construct_open(name);
  ASSERT_NE(dynamic_cast<TypeParam*>(opened.get()), nullptr);
  EXPECT_EQ(opened->filename(), name);
  ImageView<PixelGray<uint8>> back;
  read_image(back, *opened);
  expect_near(back, im, this->tolerance());

  std::unique_ptr<DiskImageResource> const in_memory =
      TypeParam::construct_open_memory(MemorySource(file_bytes(name), "bytes of made"));
  ASSERT_NE(dynamic_cast<TypeParam*>(in_memory.get()), nullptr);
  EXPECT_EQ(in_memory->filename(), "bytes of made");
  ImageView<PixelGray<uint8>> from_memory;
  read_image(from_memory, *in_memory);
  expect_near(from_memory, back, 0);  // the same bytes decode to the same pixels
}

TYPED_TEST(RowStreamTest, BandsOfStreamRows) {
  EXPECT_EQ(TypeParam::stream_rows, 64);
  TypeParam tall(this->file("tall"), gray_format(100, 200));
  EXPECT_EQ(tall.block_write_size(), Vector2i(100, 64));
  EXPECT_TRUE(tall.sequential_writes());
  TypeParam low(this->file("low"), gray_format(100, 10));
  EXPECT_EQ(low.block_write_size(), Vector2i(100, 10));  // no taller than the image
}

TYPED_TEST(RowStreamTest, BandByBandReadsBackWhole) {
  auto im = ramp(50, 150);
  std::string const name = this->file("bands");
  {
    TypeParam res(name, gray_format(50, 150));
    for (int32 y = 0; y < 150; y += 64) {
      int32 const n = std::min(64, 150 - y);
      ImageBuffer band(&im(0, y), ImageFormat{50, n, 1, VW_PIXEL_GRAY, VW_CHANNEL_UINT8}, 1, im.rstride(), 0);
      res.write(band, BBox2i(0, y, 50, n));
    }
  }
  ImageView<PixelGray<uint8>> back;
  read_image(back, name);
  expect_near(back, im, this->tolerance());
}

TYPED_TEST(RowStreamTest, BandsOutOfOrderOrOfTheWrongSizeAreArgumentErrs) {
  auto im = ramp(50, 150);
  std::string const name = this->file("bad");
  TypeParam res(name, gray_format(50, 150));
  ImageBuffer band(&im(0, 0), ImageFormat{50, 64, 1, VW_PIXEL_GRAY, VW_CHANNEL_UINT8}, 1, im.rstride(), 0);
  auto expect_argument_err = [&](BBox2i const& bbox, char const* reason) {
    try {
      res.write(band, bbox);
      ADD_FAILURE() << "no ArgumentErr for " << reason;
    } catch (ArgumentErr const& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(reason), std::string::npos) << e.what();
    }
  };
  expect_argument_err(BBox2i(0, 64, 50, 64), "next row 0, not 64");  // nothing written yet
  expect_argument_err(BBox2i(1, 0, 49, 64), "rows are written whole");
  expect_argument_err(BBox2i(0, 0, 50, 32), "source is 50x64x1 for a 50x32 region");
  res.write(band, BBox2i(0, 0, 50, 64));
  expect_argument_err(BBox2i(0, 128, 50, 64), "next row 64, not 128");  // skips a band
}
