// Tests of <vw/Image/ImageView.h>, <vw/Image/PerPixelViews.h> and <vw/Image/Rasterize.h>.
#include <vw/Image/ImageView.h>
#include <vw/Image/PerPixelViews.h>
#include <vw/Image/Rasterize.h>

#include <gtest/gtest.h>

#include "ViewTestSupport.h"

#include <algorithm>
#include <memory>
#include <numeric>

namespace {
using namespace vw;
using test::ramp;


TEST(ImageView, SizeZeroInitAndIndexing) {
  ImageView<float> empty;
  EXPECT_EQ(empty.cols(), 0);
  EXPECT_EQ(empty.rows(), 0);
  ImageView<int> im(320, 240);
  EXPECT_EQ(im.cols(), 320);
  EXPECT_EQ(im.rows(), 240);
  EXPECT_EQ(im.planes(), 1);
  EXPECT_TRUE(std::all_of(im.begin(), im.end(), [](int v) { return v == 0; }));
  im(3, 4) = 7;
  EXPECT_EQ(im.data()[4 * 320 + 3], 7);
  ImageView<float> planes = ramp(4, 3, 2);
  EXPECT_EQ(planes(1, 2, 1), 12 + 2 * 4 + 1);
  EXPECT_EQ(planes.end() - planes.begin(), 24);
}

TEST(ImageView, CopiesAreShallowSetSizeIsDestructive) {
  ImageView<float> a = ramp(4, 4);
  ImageView<float> b = a;
  b(0, 0) = 42;
  EXPECT_EQ(a(0, 0), 42);
  EXPECT_FALSE(a.unique());
  float* before = a.data();
  a.set_size(4, 4);
  EXPECT_EQ(a.data(), before) << "same size must not reallocate";
  a.set_size(8, 2);
  EXPECT_NE(a.data(), before);
  EXPECT_EQ(a(7, 1), 0);
  EXPECT_EQ(b(0, 0), 42) << "the other view keeps the old pixels";
  EXPECT_THROW(a.set_size(-1, 2), ArgumentErr);
  EXPECT_THROW(a.set_size(1 << 30, 1 << 30, 1 << 10), ArgumentErr);
}

TEST(ImageView, SetSizeZeroFreesTheMemory) {
  ImageView<float> im(64, 64);
  std::weak_ptr<void> pixels = im.buffer();
  ASSERT_FALSE(pixels.expired());
  im.set_size(0, 0);
  EXPECT_TRUE(pixels.expired()) << "the pixels of the old size are released";
  EXPECT_EQ(im.buffer(), nullptr) << "and none are allocated";
  EXPECT_EQ(im.cols(), 0);
  EXPECT_EQ(im.begin(), im.end());
  // Memory shared with another view stays with that view.
  ImageView<float> a(8, 8), b = a;
  a(1, 1) = 3;
  a.set_size(0, 5);
  EXPECT_EQ(a.buffer(), nullptr);
  EXPECT_EQ(a.rows(), 5);
  EXPECT_EQ(b(1, 1), 3);
  // And the image grows again from nothing.
  im.set_size(2, 2);
  EXPECT_NE(im.data(), nullptr);
  EXPECT_EQ(im(1, 1), 0.0f);
}

TEST(ImageView, AssignmentFromAViewRasterizesAndReusesMemory) {
  ImageView<float> a = ramp(300, 200);
  ImageView<double> out;
  out = per_pixel_filter(a, [](float v) { return 2.0 * v + 1; });
  ASSERT_EQ(out.cols(), 300);
  ASSERT_EQ(out.rows(), 200);
  EXPECT_DOUBLE_EQ(out(5, 7), 2.0 * (7 * 300 + 5) + 1);
  double* memory = out.data();
  out = binary_per_pixel_filter(a, a, [](float x, float y) { return double(x) * y; });
  EXPECT_EQ(out.data(), memory);
  EXPECT_DOUBLE_EQ(out(299, 199), double(59999) * 59999);
}

TEST(ImageView, StridedViewWritesThroughAndRejectsWrongSizes) {
  ImageView<float> big(10, 10);
  ImageView<float> small = ramp(3, 2);
  StridedView<float> window(big.buffer(), &big(4, 5), 3, 2, 1, 1, big.rstride(), big.pstride());
  window = small;
  EXPECT_EQ(big(4, 5), 0);
  EXPECT_EQ(big(6, 6), 5);
  EXPECT_EQ(big(3, 5), 0);
  EXPECT_THROW(window = ramp(2, 2), ArgumentErr);
  StridedView<float> whole = big;
  EXPECT_EQ(whole(6, 6), 5);
}

TEST(ImageView, BinaryViewsCheckSizes) {
  EXPECT_THROW(binary_per_pixel_filter(ramp(3, 3), ramp(3, 4), std::plus<>()), ArgumentErr);
}

TEST(Rasterize, RegionIntoDestination) {
  ImageView<float> a = ramp(8, 8);
  ImageView<float> dest(3, 2);
  rasterize(a, dest, BBox2i(2, 5, 3, 2));
  EXPECT_EQ(dest(0, 0), 5 * 8 + 2);
  EXPECT_EQ(dest(2, 1), 6 * 8 + 4);
  EXPECT_THROW(rasterize(a, dest, BBox2i(0, 0, 3, 3)), ArgumentErr);
}

TEST(Rasterize, TiledParallelEqualsSerialForAnyTilingAndThreads) {
  ImageView<float> a = ramp(257, 131, 2);
  auto view = per_pixel_filter(a, [](float v) { return v * 0.5f - 3; });
  ImageView<float> reference(257, 131, 2);
  rasterize(view, reference, {1, Vector2i(view.cols(), view.rows())});  // one tile, serially
  for (int threads : {1, 2, 3}) {
    // Bands of any height, squares, odd blocks and the view's own hint (bands).
    for (Vector2i const tile : {Vector2i(0, 1), Vector2i(0, 7), Vector2i(0, 64), Vector2i(0, 1000), Vector2i(5, 3),
                                Vector2i(64, 64), Vector2i(256, 256), Vector2i(300, 2), Vector2i(0, 0)}) {
      ImageView<float> out(257, 131, 2);
      rasterize(view, out, {threads, tile, nullptr});
      EXPECT_TRUE(std::equal(out.begin(), out.end(), reference.begin()))
          << threads << " threads, tiles " << tile;
    }
  }
}

TEST(Rasterize, ReportsProgress) {
  struct Counting : ProgressCallback {
    mutable double last = -1;
    void report_progress(double f) const override { last = f; }
  } progress;
  ImageView<float> a = ramp(64, 64), out(64, 64);
  rasterize(a, out, {2, Vector2i(0, 4), &progress});
  EXPECT_DOUBLE_EQ(progress.last, 1.0);
}

} // namespace
