#include <vw/InterestPoint/ImageInterestData.h>
#include <vw/InterestPoint/ImageOctave.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <type_traits>

using namespace vw;
using namespace vw::ip;

namespace {

/// The variance along x of an image's values around column cx (the blur of a delta or blob).
double variance_x(ImageView<double> const& im, double cx) {
  double sum = 0, m2 = 0;
  for (int32 y = 0; y < im.rows(); ++y)
    for (int32 x = 0; x < im.cols(); ++x) {
      sum += im(x, y);
      m2 += im(x, y) * (x - cx) * (x - cx);
    }
  return m2 / sum;
}

ImageView<double> gaussian_blob(int32 size, double cx, double cy, double sigma) {
  ImageView<double> im(size, size);
  for (int32 y = 0; y < size; ++y)
    for (int32 x = 0; x < size; ++x)
      im(x, y) = std::exp(-((x - cx) * (x - cx) + (y - cy) * (y - cy)) / (2 * sigma * sigma));
  return im;
}

} // namespace

// §11.1's listing, compiled as written: the octave's type comes from the source's.
TEST(ImageOctave, GuideListing) {
  ImageView<double> source(64, 48);
  int scales_per_octave = 5;
  ImageOctave octave(source, scales_per_octave);
  // Process first octave...
  static_assert(std::is_same_v<decltype(octave), ImageOctave<double>>);
  EXPECT_EQ(octave.scales.size(), 7u);
  EXPECT_EQ(octave.cols(), 64);
  EXPECT_FLOAT_EQ(octave.base_scale, 1);
  // Then build the second octave
  octave.build_next();
  EXPECT_EQ(octave.scales.size(), 7u);
  EXPECT_EQ(octave.cols(), 32);
  EXPECT_EQ(octave.rows(), 24);
  EXPECT_FLOAT_EQ(octave.base_scale, 2);
}

TEST(ImageOctave, SigmasSpanAFactorOfTwo) {
  ImageView<float> source(8, 8);
  ImageOctave octave(source, 4);
  EXPECT_NEAR(octave.plane_sigma(1), 1.6, 1e-5);
  EXPECT_NEAR(octave.plane_sigma(5), 3.2, 1e-5);
  EXPECT_NEAR(octave.plane_sigma(3) / octave.plane_sigma(2), std::exp2(0.25), 1e-5);
  EXPECT_NEAR(octave.scale_to_plane_index(octave.plane_index_to_scale(2.3f)), 2.3, 1e-4);
  octave.build_next();
  EXPECT_NEAR(octave.plane_index_to_scale(1), 3.2, 1e-5);
}

// The blur of each plane, measured on a delta: its variance is the plane's sigma squared
// less the 0.5 pixel camera blur the octave assumes the source already has.
TEST(ImageOctave, PlanesBlurADeltaToTheirSigma) {
  ImageView<double> delta(81, 81);
  delta(40, 40) = 1;
  for (int scales : {1, 3, 5}) {
    ImageOctave octave(delta, scales);
    for (int k = 0; k < octave.num_planes(); ++k) {
      double const measured = std::sqrt(variance_x(octave.scales[std::size_t(k)], 40) + 0.25);
      EXPECT_NEAR(measured / octave.plane_sigma(float(k)), 1.0, 0.02) << scales << " scales, plane " << k;
    }
  }
}

// In the second octave (pixels of 2 source pixels), a blob of sigma 3 blurred by plane k has
// the variance 9 + (2 sigma_k)^2 - 0.25 in source pixels.
TEST(ImageOctave, SecondOctaveKeepsTheSigmasInSourcePixels) {
  ImageView<double> blob = gaussian_blob(161, 80, 80, 3.0);
  ImageOctave octave(blob, 3);
  octave.build_next();
  for (int k = 0; k < octave.num_planes(); ++k) {
    double const measured = 4 * variance_x(octave.scales[std::size_t(k)], 40);
    double const s = octave.plane_index_to_scale(float(k));
    EXPECT_NEAR(measured / (9 + s * s - 0.25), 1.0, 0.03) << "plane " << k;
  }
}

TEST(ImageOctave, BadInput) {
  EXPECT_THROW(ImageOctave(ImageView<float>(), 5), ArgumentErr);
  EXPECT_THROW(ImageOctave(ImageView<float>(8, 8), 0), ArgumentErr);
  EXPECT_THROW(ImageOctave(ImageView<float>(8, 8, 3), 2), ArgumentErr);
}

TEST(ImageOctaveHistory, FindsThePlaneNearestAScale) {
  ImageOctaveHistory<ImageView<float>> history;
  EXPECT_THROW(history.image_at_scale(2), LogicErr);
  for (int o = 0; o < 3; ++o) {
    std::vector<ImageView<float>> planes;
    for (int k = 0; k < 7; ++k) planes.emplace_back(10 * o + k + 1, 1);  // the width tags the plane
    history.add_octave(planes, 5);
  }
  EXPECT_EQ(history.octaves().size(), 3u);
  EXPECT_EQ(history.scales(), 5);
  OctaveSigmas const sig{5};
  EXPECT_EQ(history.image_at_scale(float(sig.sigma(1))).cols(), 2);      // octave 0, plane 1
  EXPECT_EQ(history.image_at_scale(float(sig.sigma(3.2))).cols(), 4);    // octave 0, plane 3
  EXPECT_EQ(history.image_at_scale(3.2f).cols(), 12);                    // octave 1, plane 1
  EXPECT_EQ(history.image_at_scale(float(2 * sig.sigma(4))).cols(), 15); // octave 1, plane 4
  EXPECT_EQ(history.image_at_scale(0.1f).cols(), 1);                     // below: octave 0, plane 0
  EXPECT_EQ(history.image_at_scale(1000.f).cols(), 27);                  // above: the last plane
  EXPECT_THROW(history.add_octave(std::vector<ImageView<float>>(3), 5), ArgumentErr);
}

TEST(ImageInterestData, GradientsOfARamp) {
  ImageView<float> ramp(6, 5);
  for (int32 y = 0; y < 5; ++y)
    for (int32 x = 0; x < 6; ++x) ramp(x, y) = float(0.5 * x - 2.0 * y);
  ImageInterestData<float> data(ramp);
  EXPECT_FLOAT_EQ(data.grad_x(2, 2), 0.5f);
  EXPECT_FLOAT_EQ(data.grad_y(2, 2), -2.0f);
  EXPECT_NEAR(data.magnitude(2, 2), std::hypot(0.5, 2.0), 1e-6);
  EXPECT_NEAR(data.orientation(2, 2), std::atan2(-2.0, 0.5), 1e-5);
}

TEST(ImageInterestData, FastAtan2IsWithin1e5OfAtan2) {
  double worst = 0;
  for (int i = -1800; i <= 1800; ++i) {
    double const a = i * 3.14159265358979 / 1800;
    for (double r : {1e-3, 1.0, 250.0}) {
      double const x = r * std::cos(a), y = r * std::sin(a);
      worst = std::max(worst, std::abs(double(ip::detail::fast_atan2(float(y), float(x))) - std::atan2(float(y), float(x))));
    }
  }
  EXPECT_LT(worst, 1.2e-5);
  EXPECT_EQ(ip::detail::fast_atan2(0.0, 0.0), 0.0);
  EXPECT_NEAR(ip::detail::fast_atan2(0.0, -1.0), std::atan2(0.0, -1.0), 1e-12);
  EXPECT_NEAR(ip::detail::fast_atan2(-1.0, 0.0), -std::numbers::pi / 2, 1e-12);
}
