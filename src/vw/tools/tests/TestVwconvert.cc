// vwconvert run as a program: --help, conversions checked pixel by pixel by reading the
// output back, the options reaching the drivers, and bad invocations failing with exit
// status and one line on stderr, leaving no output file.
#include <vw/FileIO.h>

#include <gtest/gtest.h>

#include "ToolTestSupport.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>

using namespace vw;
namespace fs = std::filesystem;

namespace {

using vw::test::ToolRun;

class VwconvertTest : public vw::test::ToolTest {
protected:
  ToolRun vwconvert(std::string const& args) const { return run(VWCONVERT, args); }
};

ImageView<PixelRGB<uint8>> pattern(int32 cols, int32 rows) {
  ImageView<PixelRGB<uint8>> img(cols, rows);
  for (int32 y = 0; y < rows; ++y)
    for (int32 x = 0; x < cols; ++x) img(x, y) = PixelRGB<uint8>(uint8(x * 5), uint8(y * 9), uint8(128 + (x - y) / 4));
  return img;
}

void expect_one_error_line(ToolRun const& r, std::string const& part) {
  EXPECT_EQ(r.err.rfind("vwconvert: error: ", 0), 0u) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find(part), std::string::npos) << r.err;
}

TEST_F(VwconvertTest, HelpListsTheOptionsInATable) {
  ToolRun const r = vwconvert("--help");
  EXPECT_EQ(r.status, 0);
  for (char const* opt : {"--channel-type", "--jpeg-quality", "--tiled", "--compression", "-q [ --quiet ]",
                          "-v [ --verbose ]", "--help", "Usage: vwconvert"})
    EXPECT_NE(r.out.find(opt), std::string::npos) << opt << " missing from:\n" << r.out;
}

TEST_F(VwconvertTest, PngToPngIsExact) {
  write_image(path("in.png"), pattern(40, 30));
  ToolRun const r = vwconvert(path("in.png") + " " + path("out.png"));
  ASSERT_EQ(r.status, 0) << r.err;
  ImageView<PixelRGB<uint8>> out;
  read_image(out, path("out.png"));
  auto const ref = pattern(40, 30);
  for (int32 y = 0; y < 30; ++y)
    for (int32 x = 0; x < 40; ++x) ASSERT_EQ(out(x, y), ref(x, y));
}

TEST_F(VwconvertTest, ChannelTypeRescalesTheValues) {
  write_image(path("in.png"), pattern(8, 8));
  ASSERT_EQ(vwconvert("--channel-type uint16 " + path("in.png") + " " + path("out16.png")).status, 0);
  auto res = DiskImageResource::open(path("out16.png"));
  EXPECT_EQ(res->channel_type(), VW_CHANNEL_UINT16);
  ImageView<PixelRGB<uint16>> out;
  read_image(out, *res);
  EXPECT_EQ(out(3, 4).g(), uint16(pattern(8, 8)(3, 4).g() * 257));
}

TEST_F(VwconvertTest, JpegQualityReachesTheEncoder) {
  write_image(path("in.png"), pattern(64, 64));
  ASSERT_EQ(vwconvert("--jpeg-quality 10 " + path("in.png") + " " + path("q10.jpg")).status, 0);
  ASSERT_EQ(vwconvert("--jpeg-quality 100 " + path("in.png") + " " + path("q100.jpg")).status, 0);
  EXPECT_LT(fs::file_size(path("q10.jpg")), fs::file_size(path("q100.jpg")));
  ImageView<PixelRGB<uint8>> out;
  read_image(out, path("q100.jpg"));
  EXPECT_NEAR(out(20, 20).r(), pattern(64, 64)(20, 20).r(), 4);
  ToolRun const bad = vwconvert("--jpeg-quality 0 " + path("in.png") + " " + path("q0.jpg"));
  EXPECT_NE(bad.status, 0);
  expect_one_error_line(bad, "quality");
  EXPECT_FALSE(fs::exists(path("q0.jpg")));
}

TEST_F(VwconvertTest, LargeImagesShowAProgressBarUnlessQuiet) {
  write_image(path("big.png"), ImageView<PixelGray<uint8>>(4096, 4096));
  ToolRun const loud = vwconvert(path("big.png") + " " + path("big2.png"));
  ASSERT_EQ(loud.status, 0) << loud.err;
  EXPECT_NE(loud.err.find("Converting"), std::string::npos) << loud.err;
  ToolRun const quiet = vwconvert("--quiet " + path("big.png") + " " + path("big3.png"));
  ASSERT_EQ(quiet.status, 0);
  EXPECT_EQ(quiet.err, "");
  EXPECT_TRUE(fs::exists(path("big3.png")));
}

TEST_F(VwconvertTest, BadInvocationsFailWithOneLineAndNoOutput) {
  write_image(path("in.png"), pattern(4, 4));
  std::FILE* f = std::fopen(path("text.txt").c_str(), "w");
  std::fputs("not an image", f);
  std::fclose(f);
  struct Case {
    std::string args, message;
    int status;
  };
  Case const cases[] = {
      {path("missing.png") + " " + path("o1.png"), "missing.png", 1},
      {path("text.txt") + " " + path("o2.png"), "unsupported file type", 1},
      {path("in.png") + " " + path("o3.unknownext"), "unsupported file type", 1},
      {path("in.png"), "need a source and a destination", 2},
      {"--no-such-option " + path("in.png") + " " + path("o4.png"), "no-such-option", 2},
      {"--channel-type uint7 " + path("in.png") + " " + path("o5.png"), "uint7", 2},
      {"-q -v " + path("in.png") + " " + path("o6.png"), "--quiet and --verbose", 2},
      {path("in.png") + " " + path("no/such/dir/o7.png"), "o7.png", 1},
  };
  for (Case const& c : cases) {
    ToolRun const r = vwconvert(c.args);
    EXPECT_EQ(r.status, c.status) << c.args << ": " << r.err;
    expect_one_error_line(r, c.message);
  }
  for (int i = 1; i <= 7; ++i) EXPECT_FALSE(fs::exists(path("o" + std::to_string(i) + ".png")));
}

} // namespace
