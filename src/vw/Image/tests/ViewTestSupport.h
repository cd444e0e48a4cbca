// Helpers the Image tests share: ramp and random images, exact comparison, block sizes, and the checks of a view's source_bbox
// (ViewTraits.h) that every neighbourhood view's tests run.
#ifndef VW_IMAGE_TESTS_VIEWTESTSUPPORT_H
#define VW_IMAGE_TESTS_VIEWTESTSUPPORT_H

#include <vw/Image/ImageView.h>
#include <vw/Image/ImageViewBase.h>
#include <vw/Image/Rasterize.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <mutex>
#include <numeric>
#include <random>
#include <vector>

namespace vw::test {

/// cols x rows (x planes) of uniform [0, 1) floats, the same for the same seed.
inline ImageView<float> random_image(int32 cols, int32 rows, unsigned seed = 1, int32 planes = 1) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  ImageView<float> im(cols, rows, planes);
  for (float& v : im) v = u(rng);
  return im;
}

/// cols x rows x planes of 0, 1, 2, ... in memory order: every pixel different.
inline ImageView<float> ramp(int32 cols, int32 rows, int32 planes = 1) {
  ImageView<float> im(cols, rows, planes);
  std::iota(im.begin(), im.end(), 0.0f);
  return im;
}

/// The same size and exactly the same pixels (NaN equals nothing).
template <class A, class B> bool same(A const& a, B const& b) {
  if (a.cols() != b.cols() || a.rows() != b.rows() || a.planes() != b.planes()) return false;
  for (int32 p = 0; p < a.planes(); ++p)
    for (int32 y = 0; y < a.rows(); ++y)
      for (int32 x = 0; x < a.cols(); ++x)
        if (!(a(x, y, p) == b(x, y, p))) return false;
  return true;
}

/// Tile and block sizes the engine tests try: single pixels, odd shapes, one thin band,
/// squares, and one larger than the images.
inline std::vector<Vector2i> block_sizes() {
  return {Vector2i(1, 1), Vector2i(7, 5), Vector2i(16, 16), Vector2i(64, 3), Vector2i(256, 256),
          Vector2i(1000, 1000)};
}

/// A view of an image in memory that records the box of every pixel read through it, and
/// whose prerasterize is itself (so a parent reads pixel by pixel and every read is seen).
class RecordingView : public ImageViewBase<RecordingView> {
public:
  struct Log {
    std::mutex mutex;
    BBox2i touched;
  };
  using pixel_type = float;
  using result_type = float;
  using prerasterize_type = RecordingView;
  RecordingView(ImageView<float> im, Log* log) : m_im(std::move(im)), m_log(log) {}
  int32 cols() const { return m_im.cols(); }
  int32 rows() const { return m_im.rows(); }
  int32 planes() const { return m_im.planes(); }
  float operator()(int32 x, int32 y, int32 p = 0) const {
    {
      std::lock_guard<std::mutex> lock(m_log->mutex);
      m_log->touched.grow(Vector<int32, 2>(x, y));
    }
    return m_im(x, y, p);
  }
  RecordingView const& prerasterize(BBox2i const&) const { return *this; }

private:
  ImageView<float> m_im;
  Log* m_log;
};

/// The box of child pixels that reading make(child)'s pixels of `out` one by one (through
/// operator(), the views' reference path) touches.
template <class MakeT> BBox2i touched_by_pixels(ImageView<float> const& child, MakeT make, BBox2i const& out) {
  RecordingView::Log log;
  auto const view = make(RecordingView(child, &log));
  for (int32 y = out.min().y(); y < out.max().y(); ++y)
    for (int32 x = out.min().x(); x < out.max().x(); ++x) (void)view(x, y, 0);
  return log.touched;
}

/// `child` with every pixel outside `keep` set to NaN: a view that reads one of them gives
/// a NaN (even through a zero weight), so a result equal to the unrestricted one proves
/// the view read nothing outside keep.
inline ImageView<float> restricted_to(ImageView<float> const& child, BBox2i const& keep) {
  ImageView<float> out(child.cols(), child.rows(), child.planes());
  for (int32 p = 0; p < child.planes(); ++p)
    for (int32 y = 0; y < child.rows(); ++y)
      for (int32 x = 0; x < child.cols(); ++x)
        out(x, y, p) = keep.contains(Vector<int32, 2>(x, y)) ? child(x, y, p)
                                                             : std::numeric_limits<float>::quiet_NaN();
  return out;
}

/// The checks of view.source_bbox(out) for make(child) (a neighbourhood view of child):
/// - rasterizing out with the child restricted to source_bbox(out) gives the same pixels,
///   through both prerasterize and the per-pixel operator();
/// - source_bbox(out) contains every child pixel operator() reads for out, and equals that
///   box when `tight` (kernels without zero taps, exact reverse maps).
template <class MakeT>
void expect_source_bbox_right(ImageView<float> const& child, MakeT make, BBox2i const& out, bool tight = true) {
  SCOPED_TRACE(::testing::Message() << "output region " << out);
  auto const view = make(child);
  BBox2i const said = view.source_bbox(out);
  BBox2i const touched = touched_by_pixels(child, make, out);
  if (touched.empty()) {
    EXPECT_TRUE(said.empty() || !tight) << said;
  } else {
    EXPECT_TRUE(said.contains(touched)) << said << " misses " << touched;
    if (tight) EXPECT_EQ(said, touched);
  }
  using P = view_pixel_t<decltype(view)>;
  ImageView<P> want(out.width(), out.height(), view.planes()), got(out.width(), out.height(), view.planes());
  rasterize(view.prerasterize(out), want, out);
  auto const restricted = make(restricted_to(child, said));
  rasterize(restricted.prerasterize(out), got, out);
  for (int32 y = 0; y < out.height(); ++y)
    for (int32 x = 0; x < out.width(); ++x) {
      ASSERT_EQ(got(x, y), want(x, y)) << "prerasterized pixel " << x + out.min().x() << "," << y + out.min().y();
      ASSERT_EQ(restricted(x + out.min().x(), y + out.min().y()), view(x + out.min().x(), y + out.min().y()))
          << "pixel " << x + out.min().x() << "," << y + out.min().y();
    }
}

/// The output regions the source_bbox checks run over for a cols x rows view: inside, at
/// each border and corner, past the borders, one pixel, and the whole view.
inline std::vector<BBox2i> source_bbox_regions(int32 cols, int32 rows) {
  return {BBox2i(cols / 3, rows / 3, cols / 3, rows / 3),
          BBox2i(0, 0, 3, 2),
          BBox2i(cols - 3, rows - 2, 3, 2),
          BBox2i(0, rows / 2, cols, 1),
          BBox2i(cols / 2, 0, 1, rows),
          BBox2i(cols - 1, 0, 1, 1),
          BBox2i(-4, -3, 6, 5),
          BBox2i(cols - 2, rows - 2, 6, 5),
          BBox2i(0, 0, cols, rows)};
}

} // namespace vw::test

#endif // VW_IMAGE_TESTS_VIEWTESTSUPPORT_H
