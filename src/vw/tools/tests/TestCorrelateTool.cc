// correlate run as a program: --help as the guide's table, the disparity file read back and
// checked against known shifts (block matching and SGM, with the match-file pre-alignment),
// and bad input failing with one line and no output file.
#include <vw/FileIO/DiskImageView.h>
#include <vw/FileIO/ReadWrite.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/PixelMask.h>
#include <vw/Image/PixelTypes.h>
#include <vw/InterestPoint/InterestData.h>

#include <gtest/gtest.h>

#include "ToolTestSupport.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

using namespace vw;
namespace fs = std::filesystem;

namespace {

using vw::test::ToolRun;
using Disparity = PixelMask<Vector2f>;

/// A smooth random texture (sums of blurred noise), 8-bit, `size` pixels a side, seen through
/// a window shifted by (dx, dy): pixel (x, y) shows the texture at (x − dx, y − dy), so the
/// left image's (x, y) is this one's (x + dx, y + dy).
ImageView<PixelGray<uint8>> texture(int cols, int rows, int dx, int dy) {
  int const pad = 32;
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> noise(0, 1);
  ImageView<float> base(cols + 2 * pad, rows + 2 * pad);
  for (int y = 0; y < base.rows(); ++y)
    for (int x = 0; x < base.cols(); ++x) base(x, y) = noise(rng);
  ImageView<PixelGray<uint8>> out(cols, rows);
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < cols; ++x) {
      float sum = 0;  // a 3x3 box blur keeps the texture fine but not aliased
      for (int j = -1; j <= 1; ++j)
        for (int i = -1; i <= 1; ++i) sum += base(x - dx + pad + i, y - dy + pad + j);
      out(x, y) = PixelGray<uint8>(uint8(std::lround(sum / 9 * 255)));
    }
  return out;
}

class CorrelateToolTest : public vw::test::ToolTest {
protected:
  ToolRun correlate(std::string const& args) const { return run(CORRELATE, args); }

  void write_pair(int dx, int dy, int cols = 96, int rows = 80) const {
    write_image(path("left.png"), texture(cols, rows, 0, 0));
    write_image(path("right.png"), texture(cols, rows, dx, dy));
  }

  /// The share of the interior pixels (a margin away from the borders) whose disparity is
  /// valid and equals (dx, dy) within tolerance.
  double share_matching(std::string const& file, float dx, float dy, float tolerance, int margin = 12) const {
    ImageView<Disparity> d;
    read_image(d, path(file));
    long good = 0, all = 0;
    for (int y = margin; y < d.rows() - margin; ++y)
      for (int x = margin; x < d.cols() - margin; ++x) {
        ++all;
        Disparity const p = d(x, y);
        if (p.valid() && std::abs(p.child().x() - dx) <= tolerance && std::abs(p.child().y() - dy) <= tolerance) ++good;
      }
    return double(good) / double(all);
  }

  bool no_outputs() const {
    return !fs::exists(dir / "disparity-D.tif") && !fs::exists(dir / "disparity-x_disparity.png") &&
           !fs::exists(dir / "disparity-y_disparity.png");
  }
};

int count_lines(std::string const& s) { return int(std::count(s.begin(), s.end(), '\n')); }

TEST_F(CorrelateToolTest, HelpIsTheGuidesTable) {
  ToolRun const r = correlate("--help");
  EXPECT_EQ(r.status, 0);
  for (char const* option : {"--left arg", "--right arg", "--slog arg (=1)", "--log arg (=0)", "--xoffset arg (=0)",
                             "--yoffset arg (=0)", "--xrange arg (=5)", "--yrange arg (=5)", "--xkernel arg (=5)",
                             "--ykernel arg (=5)", "--lrthresh arg (=1)", "--csthresh arg (=1)",
                             "--cost-blur arg (=1)", "--correlator-type arg (=0)", "--hsubpix", "--vsubpix",
                             "--affine-subpix", "--reference", "--pyramid", "--bitimage", "--nonbitimage",
                             "-o [ --output-prefix ] arg (=disparity)", "--stereo-algorithm arg (=block)",
                             "--subpixel-mode", "--threads", "--max-memory-mb", "-q [ --quiet ]", "-v [ --verbose ]"})
    EXPECT_NE(r.out.find(option), std::string::npos) << option;
}

TEST_F(CorrelateToolTest, BlockMatchingFindsAKnownShift) {
  write_pair(3, -1);
  ToolRun const r = correlate("-q --left left.png --right right.png --xrange 6 --yrange 3 --xkernel 9 --ykernel 9");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;  // -q: no progress bar
  EXPECT_GT(share_matching("disparity-D.tif", 3, -1, 0), 0.95);
  auto res = DiskImageResource::open(path("disparity-D.tif"));
  EXPECT_EQ(res->channel_type(), VW_CHANNEL_FLOAT32);
  EXPECT_EQ(num_channels(res->pixel_format()) * res->planes(), 3);
  EXPECT_TRUE(fs::exists(dir / "disparity-x_disparity.png"));
  EXPECT_TRUE(fs::exists(dir / "disparity-y_disparity.png"));
}

TEST_F(CorrelateToolTest, EveryBlockCorrelatorFindsTheSameShift) {
  write_pair(-2, 1);
  for (char const* choice : {"--reference", "--pyramid", "--bitimage", "--nonbitimage", "--log 1.5 --correlator-type 1",
                             "--slog 0 --correlator-type 2", "--correlator-type 3"}) {
    ToolRun const r = correlate(std::string("-q left.png right.png --xrange 4 --yrange 2 --xkernel 9 --ykernel 9 ") + choice);
    ASSERT_EQ(r.status, 0) << choice << ": " << r.err;
    EXPECT_GT(share_matching("disparity-D.tif", -2, 1, 0), 0.95) << choice;
  }
}

TEST_F(CorrelateToolTest, PositionalInputsAndPrefixAndParabolaSubpixel) {
  write_pair(-4, 0);
  ToolRun const r = correlate("-q left.png right.png -o out/run --xrange 6 --yrange 1 --xkernel 9 --ykernel 9 "
                              "--hsubpix --vsubpix");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_GT(share_matching("out/run-D.tif", -4, 0, 0.2f), 0.9);
}

TEST_F(CorrelateToolTest, SemiGlobalMatchingFindsAKnownShift) {
  write_pair(5, 0);
  for (char const* algorithm : {"sgm", "mgm"}) {
    ToolRun const r = correlate(std::string("-q left.png right.png --xoffset 4 --xrange 6 --yrange 0 --stereo-algorithm ") +
                                algorithm + " -o " + algorithm);
    ASSERT_EQ(r.status, 0) << algorithm << ": " << r.err;
    EXPECT_GT(share_matching(std::string(algorithm) + "-D.tif", 5, 0, 0.5f), 0.9) << algorithm;
  }
}

/// A texture whose right image is the left one shifted by a fractional dx (bilinear), for
/// the sub-pixel modes.
TEST_F(CorrelateToolTest, SubpixelModesRecoverAFractionalShift) {
  ImageView<PixelGray<uint8>> const base = texture(120, 90, 0, 0);
  ImageView<PixelGray<float>> left(120, 90), right(120, 90);
  float const dx = 2.4f;
  for (int y = 0; y < 90; ++y)
    for (int x = 0; x < 120; ++x) {
      left(x, y) = PixelGray<float>(base(x, y).v() / 255.0f);
      float const sx = std::clamp(x - dx, 0.0f, 118.999f);  // right(x) = left(x - dx)
      int const x0 = int(sx);
      float const t = sx - x0;
      right(x, y) = PixelGray<float>(((1 - t) * base(x0, y).v() + t * base(x0 + 1, y).v()) / 255.0f);
    }
  write_image(path("left.tif"), left);
  write_image(path("right.tif"), right);
  for (char const* mode : {"1", "2"}) {
    ToolRun const r = correlate(std::string("-q left.tif right.tif --xrange 4 --yrange 1 --xkernel 15 --ykernel 15 "
                                            "--subpixel-mode ") + mode);
    ASSERT_EQ(r.status, 0) << mode << ": " << r.err;
    EXPECT_GT(share_matching("disparity-D.tif", dx, 0, 0.1f, 16), 0.9) << "mode " << mode;
  }
}

TEST_F(CorrelateToolTest, MatchFilePreAlignsAndTheDisparityRefersToTheOriginalRight) {
  write_pair(9, 4);
  // A match file of exact correspondences left (x, y) <-> right (x + 9, y + 4).
  std::vector<ip::InterestPoint> l, r;
  for (int y = 10; y < 70; y += 15)
    for (int x = 10; x < 80; x += 15) {
      l.emplace_back(float(x), float(y));
      r.emplace_back(float(x + 9), float(y + 4));
    }
  ip::write_binary_match_file(path("left__right.match"), l, r);
  // The search range is around zero: only the alignment can find a (9, 4) shift.
  ToolRun const run = correlate("-q left.png right.png --xrange 2 --yrange 2 --xkernel 9 --ykernel 9");
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_TRUE(fs::exists(dir / "disparity-aligned_right.tif"));
  EXPECT_GT(share_matching("disparity-D.tif", 9, 4, 0.01f, 16), 0.9);
}

TEST_F(CorrelateToolTest, ImagesOfDifferentSizesFailWithOneLineAndNoOutput) {
  write_image(path("left.png"), texture(64, 64, 0, 0));
  write_image(path("right.png"), texture(60, 64, 0, 0));
  ToolRun const r = correlate("left.png right.png");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(count_lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("differ in size"), std::string::npos) << r.err;
  EXPECT_TRUE(no_outputs());
}

TEST_F(CorrelateToolTest, EmptySearchRangeAndBadOptionsFailWithOneLine) {
  write_pair(1, 0, 32, 32);
  for (char const* args : {"left.png right.png --xrange -1", "left.png right.png --correlator-type 9",
                           "left.png right.png --stereo-algorithm fancy", "left.png right.png --subpixel-mode 4",
                           "left.png", "left.png right.png right.png", "left.png right.png --reference --pyramid"}) {
    ToolRun const r = correlate(args);
    EXPECT_EQ(r.status, 2) << args;
    EXPECT_EQ(count_lines(r.err), 1) << args << ": " << r.err;
    EXPECT_TRUE(no_outputs()) << args;
  }
}

TEST_F(CorrelateToolTest, UnreadableFilesFailWithOneLineNamingThem) {
  write_pair(1, 0, 32, 32);
  {
    std::ofstream bad(path("broken.png"), std::ios::binary);
    bad << "\x89PNG\r\n\x1a\n truncated";
  }
  for (char const* args : {"left.png missing.png", "broken.png right.png"}) {
    ToolRun const r = correlate(args);
    EXPECT_EQ(r.status, 1) << args;
    EXPECT_EQ(count_lines(r.err), 1) << args << ": " << r.err;
    std::string const name = std::string(args).find("missing") != std::string::npos ? "missing.png" : "broken.png";
    EXPECT_NE(r.err.find(name), std::string::npos) << r.err;
    EXPECT_TRUE(no_outputs()) << args;
  }
}

}  // namespace
