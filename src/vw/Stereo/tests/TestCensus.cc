#include <vw/Stereo/Census.h>

#include <vw/Core/Exception.h>

#include <gtest/gtest.h>

using namespace vw;
using namespace vw::stereo;

namespace {
ImageView<float> ramp3x3() {
  ImageView<float> im(3, 3);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 3; ++x) im(x, y) = float(3 * y + x);  // 0..8, centre 4
  return im;
}
}  // namespace

TEST(Census, CentreCodeHasOneBitPerDarkerNeighbourInRowOrder) {
  ImageView<uint64> const codes = census_transform(ramp3x3(), Vector2i(3, 3));
  // Neighbours of the centre in row order: 0 1 2 3 | 5 6 7 8; the first four are darker.
  EXPECT_EQ(codes(1, 1), 0b11110000u);
}

TEST(Census, EdgesReadTheNearestPixel) {
  ImageView<uint64> const codes = census_transform(ramp3x3(), Vector2i(3, 3));
  // Corner (0, 0) holds 0: every neighbour (0, 0, 1, 0, 1, 3, 3, 4 after clamping) is not darker.
  EXPECT_EQ(codes(0, 0), 0u);
  // Corner (2, 2) holds 8: its neighbours 4 5 5 7 8 7 8 are darker except the clamped 8s.
  EXPECT_EQ(codes(2, 2), 0b11110100u);
}

TEST(Census, TernaryCodeSeparatesSimilarFromBrighterAndDarker) {
  ImageView<float> im(3, 1);
  im(0, 0) = 10.0f;
  im(1, 0) = 10.5f;
  im(2, 0) = 20.0f;
  ImageView<uint64> const codes = ternary_census_transform(im, Vector2i(3, 1), 1.0f);
  // Centre 10.5: the left neighbour is within 1 (00), the right one brighter (01).
  EXPECT_EQ(codes(1, 0), 0b0001u);
  // Centre 20: the left neighbour darker (10), the right one the clamped centre itself (00).
  EXPECT_EQ(codes(2, 0), 0b1000u);
  EXPECT_EQ(census_distance(0b0001u, 0b1000u), 2);
}

TEST(Census, DistanceIsTheHammingDistance) {
  EXPECT_EQ(census_distance(0, 0), 0);
  EXPECT_EQ(census_distance(0xFFu, 0x0Fu), 4);
  EXPECT_EQ(census_distance(~uint64(0), 0), 64);
}

TEST(Census, BadWindowsAreArgumentErrors) {
  ImageView<float> const im = ramp3x3();
  EXPECT_THROW(census_transform(im, Vector2i(4, 3)), ArgumentErr);
  EXPECT_THROW(census_transform(im, Vector2i(0, 3)), ArgumentErr);
  EXPECT_THROW(census_transform(im, Vector2i(9, 9)), ArgumentErr);   // 80 neighbours
  EXPECT_NO_THROW(census_transform(im, Vector2i(9, 7)));            // 62
  EXPECT_THROW(ternary_census_transform(im, Vector2i(7, 5), 1.0f), ArgumentErr);  // 34
  EXPECT_THROW(ternary_census_transform(im, Vector2i(5, 5), -1.0f), ArgumentErr);
}
