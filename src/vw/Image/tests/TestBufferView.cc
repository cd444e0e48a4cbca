// Tests of <vw/Image/BufferView.h>.
#include <vw/Image/BufferView.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/PerPixelViews.h>
#include <vw/Image/Rasterize.h>

#include <gtest/gtest.h>

#include "ViewTestSupport.h"

#include <numeric>

namespace {
using namespace vw;
using test::ramp;


static_assert(ImageViewConcept<BufferView<float>>);
static_assert(WritableView<BufferView<float>>);

TEST(BufferView, IndexesInTheOriginalCoordinates) {
  ImageView<float> buf = ramp(4, 3, 2);
  BufferView<float> b(buf, 10, 20, 100, 50);
  EXPECT_EQ(b.cols(), 100);
  EXPECT_EQ(b.rows(), 50);
  EXPECT_EQ(b.planes(), 2);
  EXPECT_EQ(b.bbox(), BBox2i(10, 20, 4, 3));
  for (int32 p = 0; p < 2; ++p)
    for (int32 y = 20; y < 23; ++y) {
      auto r = b.row(y, p);
      for (int32 x = 10; x < 14; ++x) {
        EXPECT_EQ(b(x, y, p), buf(x - 10, y - 20, p));
        EXPECT_EQ(&r[x], &buf(x - 10, y - 20, p));
      }
    }
  BufferView<float> c(buf, BBox2i(5, 6, 4, 3));
  EXPECT_EQ(c.cols(), 9);
  EXPECT_EQ(c.rows(), 9);
  EXPECT_EQ(c(5, 6), buf(0, 0));
}

TEST(BufferView, RasterizeAndMakeBufferView) {
  ImageView<float> a = ramp(40, 30);
  auto v = per_pixel_filter(a, [](float x) { return 2 * x + 1; });
  BBox2i const box(7, 5, 13, 11);
  BufferView<float> b = make_buffer_view(v, box);
  EXPECT_EQ(b.bbox(), box);
  EXPECT_EQ(b.cols(), 40);
  for (int32 y = 5; y < 16; ++y)
    for (int32 x = 7; x < 20; ++x) EXPECT_EQ(b(x, y), v(x, y));
  // As a prerasterized source: rasterize the sub-box.
  BBox2i const sub(9, 6, 4, 4);
  ImageView<double> out(4, 4);
  rasterize(b.prerasterize(sub), out, sub);
  for (int32 y = 0; y < 4; ++y)
    for (int32 x = 0; x < 4; ++x) EXPECT_EQ(out(x, y), v(9 + x, 6 + y));
  // As a destination in the original coordinates.
  ImageView<float> target(13, 11);
  BufferView<float> dst(target, box);
  rasterize(a, dst.buffer(), box);
  EXPECT_EQ(dst(7, 5), a(7, 5));
  EXPECT_EQ(dst(19, 15), a(19, 15));
}

TEST(BufferView, ScratchBuffersAreReusedOnlyWhenFree) {
  ImageView<float> a = ramp(16, 16);
  float const* first = nullptr;
  {
    BufferView<float> b = make_buffer_view(a, BBox2i(0, 0, 8, 8));
    first = b.buffer().data();
    BufferView<float> c = make_buffer_view(a, BBox2i(8, 8, 8, 8));
    EXPECT_NE(c.buffer().data(), first) << "b still holds its buffer";
    EXPECT_EQ(b(3, 3), a(3, 3));
    EXPECT_EQ(c(9, 9), a(9, 9));
  }
  BufferView<float> d = make_buffer_view(a, BBox2i(4, 4, 8, 8));
  EXPECT_EQ(d(11, 11), a(11, 11));
}
} // namespace
