// ipfind and ipmatch run as programs: --help as the guide's tables, the files they write read
// back and checked against known transforms, 16-bit, float and alpha inputs, failures with
// one line and no output file, and the graf1 -> graf3 pair with its true homography next to
// OpenCV's SIFT.
#include <vw/FileIO.h>
#include <vw/Image/Algorithms.h>
#include <vw/Image/Manipulation.h>
#include <vw/Image/PixelMask.h>
#include <vw/Image/Transform.h>
#include <vw/InterestPoint/InterestData.h>
#include <vw/Math/Geometry.h>

#include <gtest/gtest.h>

#include "ToolTestSupport.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

#if VW_HAVE_OPENCV
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>
#endif

using namespace vw;
namespace fs = std::filesystem;

namespace {

using vw::test::slurp;
using vw::test::ToolRun;

std::string const data_dir = VW_TEST_DATA_DIR;

class IpToolsTest : public vw::test::ToolTest {
protected:
  ToolRun ipfind(std::string const& args) const { return run(IPFIND, args); }
  ToolRun ipmatch(std::string const& args) const { return run(IPMATCH, args); }

  /// A 320x320 gray crop of a real photograph, starting at (x0, y0).
  ImageView<PixelGray<float>> photo(int32 x0, int32 y0) const {
    ImageView<PixelGray<float>> full;
    read_image(full, data_dir + "/opencv/building.jpg");
    return crop(full, x0, y0, 320, 320);
  }
  bool have_data() const { return fs::exists(data_dir + "/opencv/building.jpg"); }
};

#define REQUIRE_DATA()                                                   \
  if (!have_data()) GTEST_SKIP() << "no test images in " << data_dir << " (scripts/setup.sh fetches them)"

int count_lines(std::string const& s) { return int(std::count(s.begin(), s.end(), '\n')); }

TEST_F(IpToolsTest, IpfindHelpIsTheGuidesTable) {
  ToolRun r = ipfind("--help");
  ASSERT_EQ(r.status, 0) << r.err;
  for (char const* option : {"--num-threads arg (=0)", "-t [ --tile-size ] arg (=2048)", "-l [ --lowe ]",
                             "-d [ --debug-image ]", "--interest-operator arg (=LoG)", "--log-threshold arg (=0.03)",
                             "--harris-threshold arg (=1e-5)", "--max-points arg (=0)", "--single-scale",
                             "--descriptor-generator arg (=patch)", "-q [ --quiet ]", "-v [ --verbose ]"})
    EXPECT_NE(r.out.find(option), std::string::npos) << option << " missing from\n" << r.out;
}

TEST_F(IpToolsTest, IpmatchHelpIsTheGuidesTable) {
  ToolRun r = ipmatch("--help");
  ASSERT_EQ(r.status, 0) << r.err;
  for (char const* option : {"-t [ --matcher-threshold ] arg (=0.8)", "--non-kdtree",
                             "-r [ --ransac-constraint ] arg (=similarity)", "-i [ --inlier-threshold ] arg (=10)",
                             "-d [ --debug-image ]"})
    EXPECT_NE(r.out.find(option), std::string::npos) << option << " missing from\n" << r.out;
}

TEST_F(IpToolsTest, IpfindWritesTheFilesBesideTheImage) {
  REQUIRE_DATA();
  write_image(path("a.png"), channel_cast_rescale<uint8>(photo(100, 80)));
  ToolRun r = ipfind("-l -d a.png");
  ASSERT_EQ(r.status, 0) << r.err;
  std::vector<ip::InterestPoint> points = ip::read_binary_ip_file(path("a.vwip"));
  ASSERT_GT(points.size(), 20u);
  for (ip::InterestPoint const& p : points) {
    EXPECT_GE(p.x, 0);
    EXPECT_LT(p.x, 320);
    EXPECT_EQ(p.size(), 1681u) << "the guide's patch descriptor: 41 x 41";
  }
  for (std::size_t i = 1; i < points.size(); ++i) EXPECT_GE(points[i - 1].interest, points[i].interest);
  std::string const key = slurp(dir / "a.key");
  EXPECT_EQ(key.substr(0, key.find('\n')), std::to_string(points.size()) + " 1681");
  ImageView<PixelRGB<uint8>> drawing;
  read_image(drawing, path("a_debug.png"));
  EXPECT_EQ(drawing.cols(), 320);
}

TEST_F(IpToolsTest, MaxPointsKeepsTheMostInteresting) {
  REQUIRE_DATA();
  write_image(path("a.png"), channel_cast_rescale<uint8>(photo(100, 80)));
  ASSERT_EQ(ipfind("a.png").status, 0);
  std::vector<ip::InterestPoint> all = ip::read_binary_ip_file(path("a.vwip"));
  ASSERT_GT(all.size(), 10u);
  ToolRun r = ipfind("--max-points 10 a.png");
  ASSERT_EQ(r.status, 0) << r.err;
  std::vector<ip::InterestPoint> best = ip::read_binary_ip_file(path("a.vwip"));
  ASSERT_EQ(best.size(), 10u);
  for (std::size_t i = 0; i < 10; ++i) EXPECT_FLOAT_EQ(best[i].interest, all[i].interest);
}

TEST_F(IpToolsTest, SixteenBitAndFloatImagesDetectAsEightBit) {
  REQUIRE_DATA();
  ImageView<PixelGray<float>> img = photo(100, 80);
  write_image(path("u8.png"), channel_cast_rescale<uint8>(img));
  ImageView<PixelGray<uint8>> u8;
  read_image(u8, path("u8.png"));
  // The same values, in a 16-bit file using only its low 12 bits and in a float file of 0..255.
  ImageView<PixelGray<uint16>> u16(320, 320);
  ImageView<PixelGray<float>> f32(320, 320);
  for (int32 y = 0; y < 320; ++y)
    for (int32 x = 0; x < 320; ++x) u16(x, y) = uint16(u8(x, y).v() * 16), f32(x, y) = float(u8(x, y).v());
  write_image(path("u16.tif"), u16);
  write_image(path("f32.tif"), f32);
  ToolRun r = ipfind("u8.png u16.tif f32.tif");
  ASSERT_EQ(r.status, 0) << r.err;
  std::vector<ip::InterestPoint> a = ip::read_binary_ip_file(path("u8.vwip")),
                                 b = ip::read_binary_ip_file(path("u16.vwip")),
                                 c = ip::read_binary_ip_file(path("f32.vwip"));
  ASSERT_GT(a.size(), 10u);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.size(), c.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    // The same points; positions differ only by the float rounding of the normalization.
    EXPECT_NEAR(a[i].x, b[i].x, 1e-2);
    EXPECT_NEAR(a[i].y, c[i].y, 1e-2);
  }
}

TEST_F(IpToolsTest, NoPointsOnTransparentPixels) {
  REQUIRE_DATA();
  ImageView<PixelGray<float>> img = photo(100, 80);
  ImageView<PixelGrayA<uint8>> with_alpha(320, 320);
  for (int32 y = 0; y < 320; ++y)
    for (int32 x = 0; x < 320; ++x)
      with_alpha(x, y) = PixelGrayA<uint8>(uint8(std::clamp(img(x, y).v(), 0.0f, 1.0f) * 255), x < 160 ? 255 : 0);
  write_image(path("half.png"), with_alpha);
  ToolRun r = ipfind("half.png");
  ASSERT_EQ(r.status, 0) << r.err;
  std::vector<ip::InterestPoint> points = ip::read_binary_ip_file(path("half.vwip"));
  ASSERT_GT(points.size(), 5u);
  for (ip::InterestPoint const& p : points) EXPECT_LT(p.x + 2 * p.scale, 160.0f) << p;
}

TEST_F(IpToolsTest, BadInputFailsWithOneLineAndNoFile) {
  std::ofstream(path("broken.png")) << "\x89PNG\r\n\x1a\n not really";
  ToolRun r = ipfind("broken.png");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(count_lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("broken.png"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(path("broken.vwip")));

  r = ipfind("missing.png");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("missing.png"), std::string::npos) << r.err;

  r = ipfind("--interest-operator Moravec a.png");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("Moravec"), std::string::npos) << r.err;

  r = ipmatch("only_one.png");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(count_lines(r.err), 1) << r.err;

  r = ipmatch("-r projective a.png b.png");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("projective"), std::string::npos) << r.err;
}

// The second image is the first moved by (-25, -17): the match file must say so.
TEST_F(IpToolsTest, IpmatchRecoversAKnownShift) {
  REQUIRE_DATA();
  write_image(path("left.png"), channel_cast_rescale<uint8>(photo(100, 80)));
  write_image(path("right.png"), channel_cast_rescale<uint8>(photo(125, 97)));
  ToolRun r = ipmatch("-d -i 2 left.png right.png");  // no .vwip yet: ipmatch makes them
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(path("left.vwip")));
  EXPECT_TRUE(fs::exists(path("right.vwip")));
  EXPECT_TRUE(fs::exists(path("left__right.png")));
  std::vector<ip::InterestPoint> m1, m2;
  ip::read_binary_match_file(path("left__right.match"), m1, m2);
  ASSERT_GE(m1.size(), 10u);
  ASSERT_EQ(m1.size(), m2.size());
  int good = 0;
  for (std::size_t k = 0; k < m1.size(); ++k)
    good += std::hypot(m1[k].x - 25 - m2[k].x, m1[k].y - 17 - m2[k].y) < 2.0;
  EXPECT_EQ(good, int(m1.size())) << "every match RANSAC keeps is within its 2 px of the shift";

  // The brute-force matcher finds the same matches as the KD-tree.
  r = ipmatch("--non-kdtree -r none left.png right.png");
  ASSERT_EQ(r.status, 0) << r.err;
  std::vector<ip::InterestPoint> b1, b2;
  ip::read_binary_match_file(path("left__right.match"), b1, b2);
  r = ipmatch("-r none left.png right.png");
  ASSERT_EQ(r.status, 0) << r.err;
  std::vector<ip::InterestPoint> k1, k2;
  ip::read_binary_match_file(path("left__right.match"), k1, k2);
  ASSERT_EQ(b1.size(), k1.size());
  for (std::size_t k = 0; k < b1.size(); ++k) EXPECT_EQ(b2[k].x, k2[k].x);
}

// A pair that cannot be fitted gets one line; the other pair is still written; exit 1.
TEST_F(IpToolsTest, AFailedPairDoesNotStopTheOthers) {
  REQUIRE_DATA();
  write_image(path("left.png"), channel_cast_rescale<uint8>(photo(100, 80)));
  write_image(path("right.png"), channel_cast_rescale<uint8>(photo(125, 97)));
  ImageView<PixelGray<uint8>> flat(200, 200);
  fill(flat, PixelGray<uint8>(90));
  write_image(path("flat.png"), flat);
  ToolRun r = ipmatch("-q left.png right.png flat.png");  // -q: errors only on stderr
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(fs::exists(path("left__right.match")));
  EXPECT_FALSE(fs::exists(path("left__flat.match")));
  EXPECT_FALSE(fs::exists(path("right__flat.match")));
  EXPECT_EQ(count_lines(r.err), 2) << r.err;
  EXPECT_NE(r.err.find("flat.png"), std::string::npos) << r.err;
}

#if VW_HAVE_OPENCV

Matrix<double> true_graf_homography() {
  cv::FileStorage fs(data_dir + "/opencv/H1to3p.xml", cv::FileStorage::READ);
  cv::Mat H;
  fs.getFirstTopLevelNode() >> H;
  Matrix<double> M(3, 3);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) M(i, j) = H.at<double>(i, j);
  return M;
}

/// The mean distance between H and the true homography's images of every 4th pixel of graf1.
double mean_error(Matrix<double> const& H, Matrix<double> const& truth, int32 cols, int32 rows) {
  double sum = 0;
  int n = 0;
  for (int32 y = 0; y < rows; y += 4)
    for (int32 x = 0; x < cols; x += 4) {
      Vector3 const p(x, y, 1), a = H * p, b = truth * p;
      sum += std::hypot(a[0] / a[2] - b[0] / b[2], a[1] / a[2] - b[1] / b[2]);
      ++n;
    }
  return sum / n;
}

// The real pair: ipfind + ipmatch with the fast detector and descriptor against
// OpenCV's SIFT + ratio test 0.8 + findHomography, both with a 3 px RANSAC threshold.
TEST_F(IpToolsTest, GrafPairAgainstOpenCvSift) {
  std::string const g1 = data_dir + "/opencv/graf1.png", g3 = data_dir + "/opencv/graf3.png";
  if (!fs::exists(g1)) GTEST_SKIP() << "no graf images in " << data_dir;
  fs::copy_file(g1, path("graf1.png"));
  fs::copy_file(g3, path("graf3.png"));
  Matrix<double> const truth = true_graf_homography();

  ToolRun r = ipfind("--interest-operator FastDoG --descriptor-generator gradient graf1.png graf3.png");
  ASSERT_EQ(r.status, 0) << r.err;
  r = ipmatch("-r homography -i 3 graf1.png graf3.png");
  ASSERT_EQ(r.status, 0) << r.err;
  std::vector<ip::InterestPoint> m1, m2;
  ip::read_binary_match_file(path("graf1__graf3.match"), m1, m2);
  std::vector<Vector3> p1 = ip::iplist_to_vectorlist(m1), p2 = ip::iplist_to_vectorlist(m2);
  double const ours = mean_error(math::HomographyFittingFunctor()(p1, p2), truth, 800, 640);

  cv::Mat a = cv::imread(g1, cv::IMREAD_GRAYSCALE), b = cv::imread(g3, cv::IMREAD_GRAYSCALE);
  auto sift = cv::SIFT::create();
  std::vector<cv::KeyPoint> k1, k2;
  cv::Mat d1, d2;
  sift->detectAndCompute(a, cv::noArray(), k1, d1);
  sift->detectAndCompute(b, cv::noArray(), k2, d2);
  std::vector<std::vector<cv::DMatch>> knn;
  cv::BFMatcher(cv::NORM_L2).knnMatch(d1, d2, knn, 2);
  std::vector<cv::Point2f> q1, q2;
  for (auto const& m : knn)
    if (m.size() == 2 && m[0].distance < 0.8f * m[1].distance)
      q1.push_back(k1[std::size_t(m[0].queryIdx)].pt), q2.push_back(k2[std::size_t(m[0].trainIdx)].pt);
  cv::Mat inlier_mask;
  cv::Mat Hcv = cv::findHomography(q1, q2, cv::RANSAC, 3, inlier_mask);
  Matrix<double> Hsift(3, 3);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) Hsift(i, j) = Hcv.at<double>(i, j);
  double const theirs = mean_error(Hsift, truth, 800, 640);
  int const sift_inliers = cv::countNonZero(inlier_mask);

  std::cout << "graf1 -> graf3: ours " << m1.size() << " inliers, mean error " << ours << " px; OpenCV SIFT "
            << sift_inliers << " inliers, mean error " << theirs << " px\n";
  EXPECT_GE(int(m1.size()), sift_inliers);
  EXPECT_LT(ours, theirs);
}

#endif

} // namespace
