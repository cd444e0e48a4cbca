#include <vw/InterestPoint/InterestData.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>
#include <vector>

using namespace vw::ip;

TEST(InterestData, ConstructorKeepsTheIntegerPixel) {
  InterestPoint p(10.75f, 3.25f, 2.0f, 0.5f, 1.0f, true, 2, 3);
  EXPECT_EQ(p.ix, 10);
  EXPECT_EQ(p.iy, 3);
  EXPECT_FLOAT_EQ(p.scale, 2.0f);
  EXPECT_FLOAT_EQ(p.interest, 0.5f);
  EXPECT_FLOAT_EQ(p.orientation, 1.0f);
  EXPECT_TRUE(p.polarity);
  EXPECT_EQ(p.octave, 2u);
  EXPECT_EQ(p.scale_lvl, 3u);
  EXPECT_EQ(p.size(), 0u);
}

TEST(InterestData, SortingPutsTheMostInterestingFirst) {
  std::vector<InterestPoint> points{{0, 0, 1, 0.1f}, {1, 1, 1, 0.9f}, {2, 2, 1, 0.5f}};
  std::sort(points.begin(), points.end());
  EXPECT_FLOAT_EQ(points[0].interest, 0.9f);
  EXPECT_FLOAT_EQ(points[1].interest, 0.5f);
  EXPECT_FLOAT_EQ(points[2].interest, 0.1f);
}

TEST(InterestData, Prints) {
  std::ostringstream os;
  os << InterestPoint(1.5f, 2.5f, 3, 4, 0.5f);
  EXPECT_EQ(os.str(), "(1.5, 2.5) scale 3 orientation 0.5 interest 4");
}
