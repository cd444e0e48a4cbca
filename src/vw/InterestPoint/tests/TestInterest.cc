#include <vw/Image/ImageMath.h>
#include <vw/InterestPoint/Interest.h>

#include <gtest/gtest.h>

#include <cmath>

using namespace vw;
using namespace vw::ip;

namespace {

ImageView<float> square(int32 size, int32 lo, int32 hi) {
  ImageView<float> im(size, size);
  for (int32 y = lo; y < hi; ++y)
    for (int32 x = lo; x < hi; ++x) im(x, y) = 1;
  return im;
}

/// A measure of one's own, as §11.2 describes: the gradient magnitude, maxima only.
class GradientInterest : public InterestBase<float> {
public:
  GradientInterest() { type = IP_MAX; }
  int compute_interest(ImageInterestData<float> const& data, float scale = 1) const override {
    data.interest = data.magnitude * scale;  // a new image: the magnitude stays as it is
    return 0;
  }
};

} // namespace

TEST(Interest, MeasuresDeclareTheirPeaks) {
  EXPECT_EQ(HarrisInterest<float>().type, IP_MAX);
  EXPECT_EQ(LoGInterest<double>().type, IP_MINMAX);
  EXPECT_EQ(GradientInterest().type, IP_MAX);
  EXPECT_THROW(HarrisInterest<float>(-1, 0), ArgumentErr);
}

TEST(Interest, SubclassFillsTheInterestImage) {
  ImageView<float> im = square(9, 3, 6);
  ImageInterestData<float> data(im);
  InterestBase<float> const& measure = GradientInterest();
  EXPECT_EQ(measure.compute_interest(data, 2), 0);
  EXPECT_FLOAT_EQ(data.interest(2, 4), 2 * 0.5f);  // central difference across the step
  EXPECT_FLOAT_EQ(data.interest(4, 4), 0);
  EXPECT_FLOAT_EQ(data.magnitude(2, 4), 0.5f);     // the input is left alone
}

// Harris's measure (Noble's det / trace by default) is high at a square's corners, zero
// along its straight edges and on flat ground.
TEST(Interest, HarrisPeaksAtCornersNotEdges) {
  ImageView<float> h = harris_interest(square(40, 10, 30));
  float const corner = h(10, 10);
  EXPECT_GT(corner, 0.03f);
  EXPECT_NEAR(h(20, 10), 0, 1e-6);   // the middle of the top edge
  EXPECT_NEAR(h(20, 20), 0, 1e-6);   // inside
  EXPECT_NEAR(h(3, 3), 0, 1e-6);     // outside
  EXPECT_FLOAT_EQ(h(29, 29), corner); // the four corners alike
  EXPECT_FLOAT_EQ(h(29, 10), corner);
  // The classic measure det - k trace^2 is negative on edges.
  ImageView<float> classic = harris_interest(square(40, 10, 30), 0.04);
  EXPECT_LT(classic(20, 10), 0);
  EXPECT_GT(classic(10, 10), 0);
}

// The LoG of a Gaussian blob at its centre, with second differences, times scale^2:
// 4 * scale^2 * (exp(-1 / (2 s^2)) - 1).
TEST(Interest, LoGOfAGaussianBlob) {
  double const s = 3;
  ImageView<double> blob(31, 31);
  for (int32 y = 0; y < 31; ++y)
    for (int32 x = 0; x < 31; ++x) blob(x, y) = std::exp(-((x - 15) * (x - 15) + (y - 15) * (y - 15)) / (2 * s * s));
  ImageView<double> lap = log_interest(blob, s);
  EXPECT_NEAR(lap(15, 15), 4 * s * s * (std::exp(-1 / (2 * s * s)) - 1), 1e-12);
  ImageView<double> dark = log_interest(1.0 - blob, s);  // a dark blob: the opposite sign
  EXPECT_NEAR(dark(15, 15), -lap(15, 15), 1e-12);
  // The class computes the same image on ImageInterestData.
  ImageInterestData<double> data(blob);
  LoGInterest<double>().compute_interest(data, s);
  EXPECT_DOUBLE_EQ(data.interest(15, 15), lap(15, 15));
  EXPECT_DOUBLE_EQ(data.interest(10, 12), lap(10, 12));
}
