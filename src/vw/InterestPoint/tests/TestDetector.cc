#include <vw/FileIO/DiskImageView.h>
#include <vw/FileIO/ReadWrite.h>
#include <vw/Image/ImageMath.h>
#include <vw/Image/Manipulation.h>
#include <vw/InterestPoint/Detector.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <vector>

using namespace vw;
using namespace vw::ip;

namespace {

struct Blob {
  double x, y, sigma, amplitude;  // amplitude < 0: a dark blob
};

ImageView<float> render(int32 cols, int32 rows, std::vector<Blob> const& blobs, float background = 0.5f) {
  ImageView<float> im(cols, rows);
  for (int32 y = 0; y < rows; ++y)
    for (int32 x = 0; x < cols; ++x) {
      double v = background;
      for (Blob const& b : blobs) {
        double const dx = x - b.x, dy = y - b.y, r2 = dx * dx + dy * dy;
        if (r2 < 100 * b.sigma * b.sigma) v += b.amplitude * std::exp(-r2 / (2 * b.sigma * b.sigma));
      }
      im(x, y) = float(v);
    }
  return im;
}

/// The detected point nearest to (x, y).
InterestPoint const& nearest(std::vector<InterestPoint> const& points, double x, double y) {
  std::size_t best = 0;
  double d2 = 1e300;
  for (std::size_t i = 0; i < points.size(); ++i) {
    double const d = std::hypot(points[i].x - x, points[i].y - y);
    if (d < d2) d2 = d, best = i;
  }
  return points.at(best);
}

/// A detector of one's own on top of another (§11 allows subclassing): it forwards, and
/// forbids running on two tiles at once, which makes interest_points go serially.
class SerialDetector : public InterestPointDetector<float> {
public:
  explicit SerialDetector(InterestPointDetector<float>* inner) : m_inner(inner) {}
  std::vector<InterestPoint> process_image(ImageView<float> const& image) override {
    ++calls;
    return m_inner->process_image(image);
  }
  int tile_margin() const override { return m_inner->tile_margin(); }
  bool concurrent() const override { return false; }
  int calls = 0;

private:
  InterestPointDetector<float>* m_inner;
};

} // namespace

// §11.3's listing, as written.
TEST(Detector, GuideListing) {
  ImageView<float> src = render(96, 96, {{40.3, 50.6, 3.0, 0.4}});
  LoGInterest<float> log;
  InterestThreshold<float> thresholder(0.0001);
  ScaledInterestPointDetector<float> detector(&log, &thresholder);
  std::vector<InterestPoint> points = interest_points(src, &detector);
  ASSERT_FALSE(points.empty());
  EXPECT_NEAR(points[0].x, 40.3, 0.1);
  EXPECT_NEAR(points[0].y, 50.6, 0.1);
}

// Gaussian blobs of known sigma at sub-pixel positions, bright and dark, in the first and
// the second octave: LoG finds each within 0.05 pixel and 5 % of its sigma (measured: 0.035
// pixel and 2 %), with the polarity of its sign (bright blobs are LoG minima).
TEST(Detector, LoGFindsBlobsAtTheirPositionAndScale) {
  std::vector<Blob> const blobs{{60.3, 70.7, 2.0, 0.4},   {180.6, 60.2, 3.5, 0.5},   {70.25, 190.4, 2.5, -0.4},
                                {180.4, 180.8, 5.0, -0.4}, {300.7, 90.45, 7.0, 0.4},  {310.2, 230.6, 4.2, -0.3}};
  ImageView<float> src = render(400, 300, blobs);
  LoGInterest<float> log;
  // The LoG of a blob of amplitude a peaks at about a / 2; its rim (the opposite-sign ring)
  // reaches 0.14 of that, and most rim peaks fall to the edge test, not all.
  InterestThreshold<float> thresholder(0.05f);
  ScaledInterestPointDetector<float> detector(&log, &thresholder, 5, 3);
  std::vector<InterestPoint> points = interest_points(src, &detector);
  for (Blob const& b : blobs) {
    InterestPoint const& p = nearest(points, b.x, b.y);
    EXPECT_NEAR(p.x, b.x, 0.05) << "blob at " << b.x << ", " << b.y << " sigma " << b.sigma << ": " << p;
    EXPECT_NEAR(p.y, b.y, 0.05) << "blob at " << b.x << ", " << b.y << " sigma " << b.sigma << ": " << p;
    EXPECT_NEAR(p.scale / b.sigma, 1.0, 0.05) << "blob sigma " << b.sigma << ": " << p;
    EXPECT_EQ(p.polarity, b.amplitude > 0) << p;
    EXPECT_EQ(p.interest < 0, b.amplitude > 0) << p;
  }
  // Nothing but the blobs (and, for a blob, its point at each of its orientations: a round
  // blob has gradients in every direction).
  for (InterestPoint const& p : points) {
    double best = 1e9;
    for (Blob const& b : blobs) best = std::min(best, std::hypot(p.x - b.x, p.y - b.y));
    EXPECT_LT(best, 0.2) << "a point away from every blob: " << p;
  }
}

// Harris on a square: the corners and nothing else; the Simple detector works at scale 1.
// With central differences, the gradients of a step corner cover the 2x2 pixels around it
// but only the inner one sees both directions, so the measure peaks on the corner's inner
// pixel, half a pixel inside the outline on each axis.
TEST(Detector, HarrisFindsTheCornersOfASquare) {
  ImageView<float> src(80, 70);
  for (int32 y = 20; y < 50; ++y)
    for (int32 x = 25; x < 60; ++x) src(x, y) = 1;
  HarrisInterest<float> harris;
  InterestThreshold<float> thresholder(0.01f);
  SimpleInterestPointDetector<float> detector(&harris, &thresholder);
  std::vector<InterestPoint> points = interest_points(src, &detector);
  // The square's corner pixels.
  double const cx[2] = {25, 59}, cy[2] = {20, 49};
  for (double x : cx)
    for (double y : cy) {
      InterestPoint const& p = nearest(points, x, y);
      EXPECT_LT(std::hypot(p.x - x, p.y - y), 0.1) << "corner " << x << ", " << y << ": " << p;
      EXPECT_FLOAT_EQ(p.scale, 1);
    }
  for (InterestPoint const& p : points) {
    double best = 1e9;
    for (double x : cx)
      for (double y : cy) best = std::min(best, std::hypot(p.x - x, p.y - y));
    EXPECT_LT(best, 0.1) << "a point away from the corners: " << p;
  }
  EXPECT_GE(points.size(), 4u);
}

// Tiles (with the detector's margin) find the same points as the whole image, and the
// parallel run the same as the serial one.
TEST(Detector, TiledEqualsUntiledAndParallelEqualsSerial) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ux(10, 690), uy(10, 510), us(1.5, 6), ua(0.15, 0.5);
  std::vector<Blob> blobs;
  for (int i = 0; i < 90; ++i) blobs.push_back({ux(rng), uy(rng), us(rng), (i % 2 ? 1 : -1) * ua(rng)});
  ImageView<float> src = render(700, 520, blobs);
  LoGInterest<float> log;
  InterestThreshold<float> thresholder(0.01f);
  ScaledInterestPointDetector<float> detector(&log, &thresholder, 4, 3);
  EXPECT_GT(detector.tile_margin(), 50);

  std::vector<InterestPoint> whole = interest_points(src, &detector);
  ProgressCallback parallel_progress, serial_progress;
  std::vector<InterestPoint> tiled = interest_points(src, &detector, 200, parallel_progress);
  SerialDetector serial(&detector);
  std::vector<InterestPoint> serial_tiled = interest_points(src, &serial, 200, serial_progress);
  EXPECT_EQ(serial.calls, 9);  // 3 x 3 tiles of 256
  EXPECT_DOUBLE_EQ(parallel_progress.progress(), 1.0);  // told of every tile, both ways
  EXPECT_NEAR(serial_progress.progress(), 1.0, 1e-12);
  ASSERT_GT(whole.size(), 80u);
  ASSERT_EQ(tiled.size(), whole.size());
  ASSERT_EQ(serial_tiled.size(), whole.size());
  for (std::size_t i = 0; i < whole.size(); ++i) {
    EXPECT_NEAR(tiled[i].x, whole[i].x, 1e-3) << i;
    EXPECT_NEAR(tiled[i].y, whole[i].y, 1e-3) << i;
    EXPECT_NEAR(tiled[i].scale, whole[i].scale, 1e-4) << i;
    EXPECT_NEAR(tiled[i].interest, whole[i].interest, 1e-5) << i;
    EXPECT_NEAR(tiled[i].orientation, whole[i].orientation, 1e-4) << i;
    EXPECT_EQ(serial_tiled[i].x, tiled[i].x) << i;
    EXPECT_EQ(serial_tiled[i].y, tiled[i].y) << i;
    EXPECT_EQ(serial_tiled[i].orientation, tiled[i].orientation) << i;
  }
  // The strongest come first.
  for (std::size_t i = 1; i < whole.size(); ++i) EXPECT_GE(std::abs(whole[i - 1].interest), std::abs(whole[i].interest));
}

// Any view works: a lazy one is rasterized (here a crop, in its own coordinates).
TEST(Detector, TakesLazyViews) {
  ImageView<float> big = render(200, 200, {{120.4, 130.3, 3.0, 0.4}});
  LoGInterest<float> log;
  InterestThreshold<float> thresholder(0.02f);
  ScaledInterestPointDetector<float> detector(&log, &thresholder, 3, 2);
  std::vector<InterestPoint> points = interest_points(crop(big * 1.0f, 100, 100, 60, 60), &detector);
  ASSERT_FALSE(points.empty());
  EXPECT_NEAR(points[0].x, 20.4, 0.1);
  EXPECT_NEAR(points[0].y, 30.3, 0.1);
}

// An image on disk, read tile by tile through a DiskImageView, gives the points of the same
// image in memory.
TEST(Detector, ReadsDiskImagesInTiles) {
  std::vector<Blob> blobs;
  for (int i = 0; i < 12; ++i) blobs.push_back({30.3 + 37 * i, 40.6 + 21 * i, 2.0 + 0.3 * i, i % 2 ? 0.4 : -0.4});
  ImageView<float> src = render(480, 300, blobs);
  std::string const file = (std::filesystem::temp_directory_path() / "vw_test_detector_disk.tif").string();
  write_image(file, src);
  DiskImageView<float> disk(file);
  LoGInterest<float> log;
  InterestThreshold<float> thresholder(0.05f);
  ScaledInterestPointDetector<float> detector(&log, &thresholder, 3, 2);
  std::vector<InterestPoint> const from_disk = interest_points(disk, &detector, 128);
  std::vector<InterestPoint> const in_memory = interest_points(src, &detector);
  std::filesystem::remove(file);
  ASSERT_GE(from_disk.size(), 12u);
  ASSERT_EQ(from_disk.size(), in_memory.size());
  for (std::size_t i = 0; i < from_disk.size(); ++i) {
    EXPECT_NEAR(from_disk[i].x, in_memory[i].x, 1e-3);
    EXPECT_NEAR(from_disk[i].y, in_memory[i].y, 1e-3);
  }
}

TEST(Detector, RecordsHistoryAndThenRunsSerially) {
  ImageView<float> src = render(128, 128, {{60.3, 64.2, 3.0, 0.4}});
  LoGInterest<float> log;
  InterestThreshold<float> thresholder(0.02f);
  ScaledInterestPointDetector<float> detector(&log, &thresholder, 3, 2);
  EXPECT_TRUE(detector.concurrent());
  ImageOctaveHistory<ImageInterestData<float>> history;
  detector.record_history(&history);
  EXPECT_FALSE(detector.concurrent());
  interest_points(src, &detector);
  ASSERT_EQ(history.octaves().size(), 2u);
  EXPECT_EQ(history.octaves()[0].size(), 5u);
  EXPECT_EQ(history.octaves()[1][0].cols(), 64);
  EXPECT_FALSE(history.octaves()[1][2].interest.cols() == 0);
  EXPECT_EQ(history.octaves()[0][3].grad_x.cols(), 128);  // kept for the descriptors
}

TEST(Detector, BadInput) {
  LoGInterest<float> log;
  InterestThreshold<float> thresholder;
  ScaledInterestPointDetector<float> detector(&log, &thresholder);
  EXPECT_THROW(interest_points(ImageView<float>(), &detector), ArgumentErr);
  EXPECT_THROW(interest_points(ImageView<float>(8, 8, 2), &detector), ArgumentErr);
  EXPECT_THROW(interest_points(ImageView<float>(8, 8), static_cast<InterestPointDetector<float>*>(nullptr)), NullPtrErr);
  EXPECT_THROW(ScaledInterestPointDetector<float>(&log, &thresholder, 0), ArgumentErr);
  EXPECT_THROW(ScaledInterestPointDetector<float>(&log, &thresholder, 5, 0), ArgumentErr);
  EXPECT_THROW(ScaledInterestPointDetector<float>(nullptr, &thresholder), NullPtrErr);
  EXPECT_THROW(SimpleInterestPointDetector<float>(&log, nullptr), NullPtrErr);
}
