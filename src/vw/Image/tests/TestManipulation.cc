// Tests of <vw/Image/Manipulation.h> and <vw/Image/ManipulationViews.h>: table 3.4 over
// memory (strided views) and over other views (lazy views), with known answers.
#include <vw/Image/ImageView.h>
#include <vw/Image/Manipulation.h>
#include <vw/Image/PerPixelViews.h>
#include <vw/Image/PixelTypes.h>
#include <vw/Image/Rasterize.h>
#include <vw/Image/Transform.h>

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <mutex>
#include <numeric>
#include <random>
#include <string>
#include <type_traits>
#include <vector>

namespace {
using namespace vw;

// 3x2 ramp:  0 1 2
//            3 4 5
ImageView<float> ramp(int32 cols = 3, int32 rows = 2, int32 planes = 1) {
  ImageView<float> im(cols, rows, planes);
  std::iota(im.begin(), im.end(), 0.0f);
  return im;
}

/// A non-memory view of the same pixels: the lazy code paths.
auto lazy(ImageView<float> const& im) {
  return per_pixel_filter(im, [](float v) { return v; });
}

template <class V> std::vector<std::vector<float>> pixels(V const& v, int32 p = 0) {
  std::vector<std::vector<float>> out(std::size_t(v.rows()));
  for (int32 y = 0; y < v.rows(); ++y)
    for (int32 x = 0; x < v.cols(); ++x) {
      EXPECT_EQ(float(v(x, y, p)), float(v.row(y, p)[x])) << "row() disagrees at " << x << "," << y;
      out[std::size_t(y)].push_back(float(v(x, y, p)));
    }
  return out;
}
using Rows = std::vector<std::vector<float>>;

/// Image views of the same size and pixels.
template <class A, class B> void expect_same(A const& a, B const& b) {
  ASSERT_EQ(a.cols(), b.cols());
  ASSERT_EQ(a.rows(), b.rows());
  ASSERT_EQ(a.planes(), b.planes());
  for (int32 p = 0; p < a.planes(); ++p)
    for (int32 y = 0; y < a.rows(); ++y)
      for (int32 x = 0; x < a.cols(); ++x)
        ASSERT_EQ(a(x, y, p), b(x, y, p)) << "at " << x << "," << y << "," << p;
}

/// A procedural W x H view with no memory: pixel x + 10000 y, counting every read, and
/// recording the regions it is asked to prerasterize.
struct Probe {
  std::atomic<long> reads{0};
  std::mutex mutex;
  std::vector<BBox2i> asked;
};
class ProbeView : public ImageViewBase<ProbeView> {
public:
  using pixel_type = float;
  using result_type = float;
  using prerasterize_type = ProbeView;
  ProbeView(int32 cols, int32 rows, Probe* probe) : m_cols(cols), m_rows(rows), m_probe(probe) {}
  int32 cols() const { return m_cols; }
  int32 rows() const { return m_rows; }
  int32 planes() const { return 1; }
  float operator()(int32 x, int32 y, int32 = 0) const {
    m_probe->reads.fetch_add(1, std::memory_order_relaxed);
    return float(x) + 10000.0f * float(y);
  }
  ProbeView prerasterize(BBox2i const& bbox) const {
    std::lock_guard<std::mutex> lock(m_probe->mutex);
    m_probe->asked.push_back(bbox);
    return *this;
  }

private:
  int32 m_cols, m_rows;
  Probe* m_probe;
};

/// A writable view that is not a memory view (so the lazy views wrap it): it forwards to an
/// ImageView through operator() only.
template <class P> class WritableProcedural : public ImageViewBase<WritableProcedural<P>> {
public:
  using pixel_type = P;
  using result_type = P&;
  using prerasterize_type = WritableProcedural;
  explicit WritableProcedural(ImageView<P> im) : m_im(std::move(im)) {}
  int32 cols() const { return m_im.cols(); }
  int32 rows() const { return m_im.rows(); }
  int32 planes() const { return m_im.planes(); }
  P& operator()(int32 x, int32 y, int32 p = 0) const { return m_im(x, y, p); }
  WritableProcedural const& prerasterize(BBox2i const&) const { return *this; }

private:
  ImageView<P> m_im;
};

// ---- Known answers, over memory and lazily ------------------------------------------------

TEST(Manipulation, RotationsFlipsTransposeKnownAnswers) {
  ImageView<float> im = ramp();
  auto check = [&](auto make, int32 cols, int32 rows, Rows const& want) {
    auto m = make(im);
    static_assert(std::is_same_v<decltype(m), StridedView<float>>);
    EXPECT_EQ(m.cols(), cols);
    EXPECT_EQ(m.rows(), rows);
    EXPECT_EQ(pixels(m), want);
    auto l = make(lazy(im));
    static_assert(!HasStrides_v<decltype(l)>);
    EXPECT_EQ(l.cols(), cols);
    EXPECT_EQ(l.rows(), rows);
    EXPECT_EQ(pixels(l), want);
    ImageView<float> rasterized = l;
    EXPECT_EQ(pixels(rasterized), want);
  };
  check([](auto const& v) { return rotate_180(v); }, 3, 2, Rows{{5, 4, 3}, {2, 1, 0}});
  check([](auto const& v) { return rotate_90_cw(v); }, 2, 3, Rows{{3, 0}, {4, 1}, {5, 2}});
  check([](auto const& v) { return rotate_90_ccw(v); }, 2, 3, Rows{{2, 5}, {1, 4}, {0, 3}});
  check([](auto const& v) { return flip_vertical(v); }, 3, 2, Rows{{3, 4, 5}, {0, 1, 2}});
  check([](auto const& v) { return flip_horizontal(v); }, 3, 2, Rows{{2, 1, 0}, {5, 4, 3}});
  check([](auto const& v) { return transpose(v); }, 2, 3, Rows{{0, 3}, {1, 4}, {2, 5}});
}

TEST(Manipulation, CompositionsOfRotations) {
  ImageView<float> im = ramp(4, 3);
  expect_same(rotate_90_cw(rotate_90_cw(im)), rotate_180(im));
  expect_same(rotate_90_ccw(rotate_90_cw(im)), im);
  expect_same(transpose(transpose(im)), im);
  expect_same(flip_vertical(flip_horizontal(im)), rotate_180(im));
  expect_same(flip_horizontal(transpose(im)), rotate_90_cw(im));
  auto l = lazy(im);
  expect_same(rotate_90_cw(rotate_90_cw(l)), rotate_180(im));
  expect_same(rotate_90_ccw(rotate_90_cw(l)), im);
  expect_same(flip_vertical(flip_horizontal(l)), rotate_180(im));
}

TEST(Manipulation, PlanesAreKeptByGeometricViews) {
  ImageView<float> im = ramp(3, 2, 2);
  for (int32 p = 0; p < 2; ++p) {
    EXPECT_EQ(transpose(im)(1, 2, p), im(2, 1, p));
    EXPECT_EQ(rotate_90_cw(im)(0, 0, p), im(0, 1, p));
    EXPECT_EQ(transpose(lazy(im))(1, 2, p), im(2, 1, p));
    EXPECT_EQ(crop(im, 1, 0, 2, 2)(0, 1, p), im(1, 1, p));
  }
  EXPECT_EQ(transpose(im).planes(), 2);
  EXPECT_EQ(crop(lazy(im), 0, 0, 1, 1).planes(), 2);
}

TEST(Manipulation, CropKnownAnswersAndBounds) {
  ImageView<float> im = ramp(4, 3);  // 0 1 2 3 / 4 5 6 7 / 8 9 10 11
  Rows const want{{5, 6}, {9, 10}};
  EXPECT_EQ(pixels(crop(im, 1, 1, 2, 2)), want);
  EXPECT_EQ(pixels(crop(im, BBox2i(1, 1, 2, 2))), want);
  EXPECT_EQ(pixels(crop(lazy(im), 1, 1, 2, 2)), want);
  EXPECT_EQ(pixels(crop(lazy(im), BBox2i(1, 1, 2, 2))), want);
  EXPECT_EQ(crop(im, 1, 1, 2, 2).data(), &im(1, 1)) << "a crop of memory is the same memory";
  EXPECT_EQ(crop(im, 4, 3, 0, 0).cols(), 0);

  EXPECT_THROW(crop(im, 3, 0, 2, 1), ArgumentErr);
  EXPECT_THROW(crop(im, -1, 0, 1, 1), ArgumentErr);
  EXPECT_THROW(crop(im, 0, 0, 4, 4), ArgumentErr);
  EXPECT_THROW(crop(im, 0, 0, -1, 1), ArgumentErr);
  try {
    crop(im, 2, 1, 5, 6);
    ADD_FAILURE() << "no throw";
  } catch (ArgumentErr const& e) {
    std::string const what = e.what();
    EXPECT_NE(what.find("5x6 at (2,1)"), std::string::npos) << what;
    EXPECT_NE(what.find("4x3"), std::string::npos) << what;
  }
  // Lazily, a crop may extend past the child: what is read there is the child's business.
  Probe probe;
  auto outside = crop(ProbeView(4, 3, &probe), -2, -1, 8, 5);
  EXPECT_EQ(outside(0, 0), -2.0f - 10000.0f);
  EXPECT_EQ(outside(7, 4), 5.0f + 30000.0f);
}

TEST(Manipulation, CropTakesBoxesOfAnyElementType) {
  ImageView<float> im = ramp(6, 5);  // v = 6 y + x
  Rows const want{{7, 8, 9}, {13, 14, 15}};  // the pixels of BBox2i(1, 1, 3, 2)
  // A real box rounds outward: floor of min, ceil of max (the window's excluded end).
  EXPECT_EQ(pixels(crop(im, BBox2f(1.0f, 1.0f, 3.0f, 2.0f))), want);
  EXPECT_EQ(pixels(crop(im, BBox2(Vector2(1.5, 1.2), Vector2(3.1, 2.9)))), want);
  EXPECT_EQ(pixels(crop(lazy(im), BBox2(Vector2(1.5, 1.2), Vector2(3.1, 2.9)))), want);
  EXPECT_EQ(pixels(crop(im, BBox<int64, 2>(1, 1, 3, 2))), want);
  // An integer box converted to real crops the same pixels.
  BBox2f const converted = BBox2i(1, 1, 3, 2);
  EXPECT_EQ(pixels(crop(im, converted)), want);
  // A real side of zero length shows its one pixel; an empty box nothing.
  EXPECT_EQ(pixels(crop(im, BBox2(2.5, 3.0, 0.0, 0.0))), (Rows{{20}}));
  EXPECT_EQ(crop(im, BBox2()).cols(), 0);
  // A lazy crop may reach outside; in memory it must lie inside.
  auto outside = crop(lazy(im), BBox2(-1.5, -0.5, 2.0, 1.0));  // x [-2, 1), y [-1, 1)
  EXPECT_EQ(outside.cols(), 3);
  EXPECT_EQ(outside.rows(), 2);
  EXPECT_THROW(crop(im, BBox2(-1.5, -0.5, 2.0, 1.0)), ArgumentErr);
  EXPECT_THROW(crop(lazy(im), BBox2(0, 0, 1e12, 1)), ArgumentErr);
}

TEST(Manipulation, GuideCropOfTransformedBBox) {
  // Section 4.4.3: the box compute_transformed_bbox gives, held as a BBox2f, crops all the
  // transformed pixels.
  ImageView<float> input = ramp(7, 5);
  TranslateTransform const shift(2.5, -1.0);
  BBox2f result_bbox = compute_transformed_bbox(input, shift);
  ImageView<float> result_image = crop(transform(input, shift), result_bbox);
  BBox2i const pixel_box = compute_transformed_bbox(input, shift);
  EXPECT_EQ(result_image.cols(), pixel_box.width());
  EXPECT_EQ(result_image.rows(), pixel_box.height());
  ImageView<float> direct = crop(transform(input, shift), pixel_box);
  for (int32 y = 0; y < direct.rows(); ++y)
    for (int32 x = 0; x < direct.cols(); ++x) EXPECT_EQ(result_image(x, y), direct(x, y));
  // Every input pixel lands inside: the first column of the crop holds input column 0's
  // half-shifted values, the crop starts where input (0, 0) goes.
  EXPECT_EQ(pixel_box.min(), Vector2i(2, -1));
}

TEST(Manipulation, CropViewFromABBoxAsInChapter14) {
  // The CorrelatorView's prerasterize: CropView<ImageView<P>>(image, BBox2i(...)) shifts
  // coordinates so that the pixels of a tile computed at offset k land at bbox's positions.
  ImageView<float> disparity_map = ramp(8, 6);
  BBox2i const bbox(3, 2, 4, 3);
  int32 const k = 1;
  CropView<ImageView<float>> view(disparity_map, BBox2i(k - bbox.min().x(), k - bbox.min().y(), bbox.width(),
                                                        bbox.height()));
  EXPECT_EQ(view.cols(), 4);
  EXPECT_EQ(view.rows(), 3);
  // Read inside bbox's coordinates: (3, 2) is the map's (k, k).
  EXPECT_EQ(view(3, 2), disparity_map(1, 1));
  EXPECT_EQ(view(6, 4), disparity_map(4, 3));
  EXPECT_EQ(view.row(3)[5], disparity_map(3, 2));
  // And it is what crop() over a lazy view builds.
  CropView<ImageView<float>> same(disparity_map, BBox2i(1, 1, 2, 2));
  EXPECT_EQ(pixels(same), (Rows{{9, 10}, {17, 18}}));
  EXPECT_EQ(CropView<ImageView<float>>(disparity_map, BBox2i()).cols(), 0);
}

TEST(Manipulation, SubsampleKnownAnswers) {
  ImageView<float> im = ramp(5, 4);  // v = 5 y + x
  auto s = subsample(im, 2);
  EXPECT_EQ(s.cols(), 3);
  EXPECT_EQ(s.rows(), 2);
  EXPECT_EQ(pixels(s), (Rows{{0, 2, 4}, {10, 12, 14}}));
  auto s23 = subsample(im, 2, 3);
  EXPECT_EQ(pixels(s23), (Rows{{0, 2, 4}, {15, 17, 19}}));
  EXPECT_EQ(pixels(subsample(lazy(im), 2, 3)), (Rows{{0, 2, 4}, {15, 17, 19}}));
  EXPECT_EQ(pixels(subsample(lazy(im), 2)), pixels(s));
  EXPECT_EQ(pixels(subsample(im, 1)), pixels(im));
  EXPECT_THROW(subsample(im, 0), ArgumentErr);
  EXPECT_THROW(subsample(lazy(im), 1, 0), ArgumentErr);
}

TEST(Manipulation, SelectColAndRow) {
  ImageView<float> im = ramp();
  EXPECT_EQ(pixels(select_col(im, 1)), (Rows{{1}, {4}}));
  EXPECT_EQ(pixels(select_row(im, 1)), (Rows{{3, 4, 5}}));
  EXPECT_EQ(pixels(select_col(lazy(im), 2)), (Rows{{2}, {5}}));
  EXPECT_EQ(pixels(select_row(lazy(im), 0)), (Rows{{0, 1, 2}}));
  EXPECT_THROW(select_col(im, 3), ArgumentErr);
  EXPECT_THROW(select_row(im, -1), ArgumentErr);
  select_col(im, 0)(0, 1) = 30;
  select_row(im, 0)(2, 0) = 20;
  EXPECT_EQ(pixels(im), (Rows{{0, 1, 20}, {30, 4, 5}}));
}

TEST(Manipulation, SelectPlane) {
  ImageView<float> im = ramp(3, 2, 3);  // plane p holds 6 p + ramp
  auto p2 = select_plane(im, 2);
  EXPECT_EQ(p2.planes(), 1);
  EXPECT_EQ(pixels(p2), (Rows{{12, 13, 14}, {15, 16, 17}}));
  EXPECT_EQ(pixels(select_plane(lazy(im), 1)), (Rows{{6, 7, 8}, {9, 10, 11}}));
  EXPECT_THROW(select_plane(im, 3), ArgumentErr);
  EXPECT_THROW(select_plane(lazy(im), -1), ArgumentErr);
  select_plane(im, 1) = ramp();
  EXPECT_EQ(pixels(im, 1), pixels(ramp()));
  EXPECT_EQ(pixels(im, 2), pixels(p2));
}

TEST(Manipulation, SelectChannel) {
  ImageView<PixelRGBA<float>> rgba(3, 2);
  for (int32 y = 0; y < 2; ++y)
    for (int32 x = 0; x < 3; ++x) rgba(x, y) = PixelRGBA<float>(x, y, x + y, 0.5f);
  auto g = select_channel(rgba, 1);
  static_assert(std::is_same_v<decltype(g), StridedView<float>>);
  EXPECT_EQ(pixels(g), (Rows{{0, 0, 0}, {1, 1, 1}}));
  EXPECT_EQ(pixels(select_channel(rgba, 2)), (Rows{{0, 1, 2}, {1, 2, 3}}));
  EXPECT_EQ(g.cstride(), 4);
  EXPECT_THROW(select_channel(rgba, 4), ArgumentErr);

  // fill(select_channel(rgba, 3), 1.0) by assignment of a constant image.
  ImageView<float> ones(3, 2);
  std::fill(ones.begin(), ones.end(), 1.0f);
  select_channel(rgba, 3) = ones;
  for (auto const& px : rgba) {
    EXPECT_EQ(px.a(), 1.0f);
    EXPECT_EQ(px.r() + px.g(), px.b());
  }
  EXPECT_THROW(select_channel(rgba, 3) = ramp(2, 3), ArgumentErr);

  auto lazy_rgba = per_pixel_filter(rgba, [](PixelRGBA<float> const& p) { return p; });
  auto lg = select_channel(lazy_rgba, 2);
  static_assert(std::is_same_v<decltype(lg)::pixel_type, float>);
  EXPECT_EQ(pixels(lg), (Rows{{0, 1, 2}, {1, 2, 3}}));
  EXPECT_THROW(select_channel(lazy_rgba, 7), ArgumentErr);

  // A scalar pixel's channel 0 is itself.
  ImageView<float> im = ramp();
  EXPECT_EQ(pixels(select_channel(im, 0)), pixels(im));
  ImageView<PixelRGB<uint8>> rgb8(2, 1);
  rgb8(1, 0) = PixelRGB<uint8>(7, 8, 9);
  auto b8 = select_channel(rgb8, 2);
  static_assert(std::is_same_v<decltype(b8), StridedView<uint8>>);
  EXPECT_EQ(b8(1, 0), 9);
}

TEST(Manipulation, ChannelsToPlanes) {
  ImageView<PixelRGB<float>> rgb(2, 2);
  for (int32 y = 0; y < 2; ++y)
    for (int32 x = 0; x < 2; ++x) rgb(x, y) = PixelRGB<float>(x, y, 10 + x + 2 * y);
  auto planes = channels_to_planes(rgb);
  static_assert(std::is_same_v<decltype(planes), StridedView<float>>);
  EXPECT_EQ(planes.planes(), 3);
  EXPECT_EQ(pixels(planes, 0), (Rows{{0, 1}, {0, 1}}));
  EXPECT_EQ(pixels(planes, 1), (Rows{{0, 0}, {1, 1}}));
  EXPECT_EQ(pixels(planes, 2), (Rows{{10, 11}, {12, 13}}));
  auto l = channels_to_planes(per_pixel_filter(rgb, [](PixelRGB<float> p) { return p; }));
  expect_same(l, planes);
  planes(1, 1, 2) = 99;
  EXPECT_EQ(rgb(1, 1).b(), 99);
  // Back again: planes_to_channels of channels_to_planes is the identity.
  ImageView<PixelRGB<float>> back = planes_to_channels<PixelRGB<float>>(planes);
  expect_same(back, rgb);

  ImageView<PixelRGB<float>> two_planes(2, 2, 2);
  EXPECT_THROW(channels_to_planes(two_planes), ArgumentErr);
  two_planes(1, 0, 1) = PixelRGB<float>(4, 5, 6);
  auto lazy2 = channels_to_planes(per_pixel_filter(two_planes, [](PixelRGB<float> p) { return p; }));
  EXPECT_EQ(lazy2.planes(), 6);
  EXPECT_EQ(lazy2(1, 0, 4), 5);
}

// ---- Writable views -------------------------------------------------------------------------

TEST(Manipulation, WritingThroughMemoryViews) {
  // The inset idiom.
  ImageView<float> big(4, 4);
  ImageView<float> small = ramp(2, 2);  // 0 1 / 2 3
  crop(big, 1, 1, 2, 2) = small;
  EXPECT_EQ(pixels(big), (Rows{{0, 0, 0, 0}, {0, 0, 1, 0}, {0, 2, 3, 0}, {0, 0, 0, 0}}));
  EXPECT_THROW(crop(big, 1, 1, 3, 2) = small, ArgumentErr);
  EXPECT_THROW(transpose(big) = small, ArgumentErr);

  ImageView<float> im = ramp();
  transpose(im)(0, 2) = 42;  // im(2, 0)
  flip_vertical(im)(0, 0) = 43;  // im(0, 1)
  rotate_180(im)(0, 0) = 44;  // im(2, 1)
  EXPECT_EQ(pixels(im), (Rows{{0, 1, 42}, {43, 4, 44}}));

  // Assigning through a rotation rotates the other way.
  ImageView<float> out(2, 3);
  rotate_90_ccw(out) = ramp();
  expect_same(out, rotate_90_cw(ramp()));
  flip_horizontal(out) = rotate_90_cw(ramp());
  expect_same(out, flip_horizontal(rotate_90_cw(ramp())));
  subsample(big, 2) = ImageView<float>(2, 2);
  EXPECT_EQ(big(2, 2), 0);
  EXPECT_EQ(big(1, 2), 2);
}

TEST(Manipulation, WritingThroughLazyViewsOfAWritableChild) {
  ImageView<float> mem(4, 4);
  WritableProcedural<float> w(mem);
  static_assert(WritableView<decltype(crop(w, 0, 0, 1, 1))>);
  crop(w, 1, 1, 2, 2) = ramp(2, 2);
  EXPECT_EQ(pixels(mem), (Rows{{0, 0, 0, 0}, {0, 0, 1, 0}, {0, 2, 3, 0}, {0, 0, 0, 0}}));
  EXPECT_THROW(crop(w, 0, 0, 3, 3) = ramp(2, 2), ArgumentErr);
  transpose(w)(3, 0) = 7;
  EXPECT_EQ(mem(0, 3), 7);
  ImageView<float> r = ramp(4, 4);
  rotate_90_cw(w) = r;
  expect_same(rotate_90_cw(mem), r);
  auto same_type = flip_vertical(w);
  same_type = flip_vertical(WritableProcedural<float>(r));  // writes pixels, like StridedView
  expect_same(mem, r);

  ImageView<PixelRGBA<float>> rgba(2, 2);
  WritableProcedural<PixelRGBA<float>> wr(rgba);
  ImageView<float> ones(2, 2);
  std::fill(ones.begin(), ones.end(), 1.0f);
  select_channel(wr, 3) = ones;
  EXPECT_EQ(rgba(1, 1).a(), 1.0f);
  channels_to_planes(wr)(0, 1, 0) = 5;
  EXPECT_EQ(rgba(0, 1).r(), 5.0f);

  // Views of read-only children are read-only.
  static_assert(!WritableView<decltype(crop(lazy(mem), 0, 0, 1, 1))>);
  static_assert(!std::is_assignable_v<decltype(crop(lazy(mem), 0, 0, 1, 1)) const&, ImageView<float>>);
  static_assert(!std::is_assignable_v<decltype(transpose(lazy(mem))) const&, ImageView<float>>);
  static_assert(!WritableView<decltype(weighted_rgb_to_gray(ImageView<PixelRGB<float>>()))>);
}

// ---- Laziness and self-assignment ------------------------------------------------------------

TEST(Manipulation, ViewsAreLazyAndShareThePixels) {
  ImageView<float> im = ramp();
  auto flipped = flip_vertical(im);
  auto lazily = flip_vertical(lazy(im));
  auto gray = pixel_cast<double>(im);
  im(0, 0) = 42;
  EXPECT_EQ(flipped(0, 1), 42) << "a view reads the pixels when asked, not when made";
  EXPECT_EQ(lazily(0, 1), 42);
  EXPECT_EQ(gray(0, 0), 42.0);
  EXPECT_EQ(flipped.data(), &im(0, 1)) << "no pixel was copied";

  // A view keeps its pixels alive after the image goes.
  StridedView<float> survivor = crop(ramp(), 1, 0, 2, 2);
  EXPECT_EQ(pixels(survivor), (Rows{{1, 2}, {4, 5}}));
}

TEST(Manipulation, SelfAssignmentIsRight) {
  // im = flip_vertical(im) reads rows that are written: the rasterizer sees it (Aliasing.h)
  // and goes through a temporary, so the result is that of a fresh image.
  ImageView<float> im = ramp(1, 4);  // 0 1 2 3 top to bottom
  im = flip_vertical(im);
  EXPECT_EQ(pixels(im), (Rows{{3}, {2}, {1}, {0}}));
  ImageView<float> sq0 = ramp(3, 3);
  sq0 = transpose(sq0);
  EXPECT_EQ(pixels(sq0), (Rows{{0, 3, 6}, {1, 4, 7}, {2, 5, 8}}));

  // Through a temporary it is right (copy() of Algorithms.h does the same).
  im = ramp(1, 4);
  ImageView<float> tmp = flip_vertical(im);
  im = tmp;
  EXPECT_EQ(pixels(im), (Rows{{3}, {2}, {1}, {0}}));
  ImageView<float> sq = ramp(3, 3);
  ImageView<float> t = transpose(sq);
  sq = t;
  EXPECT_EQ(pixels(sq), (Rows{{0, 3, 6}, {1, 4, 7}, {2, 5, 8}}));
}

// ---- What lazy views ask of their child -------------------------------------------------------

TEST(Manipulation, SourceBBoxOfEachLazyView) {
  Probe probe;
  ProbeView child(10, 6, &probe);
  BBox2i const out(1, 2, 3, 2);  // x 1..3, y 2..3
  EXPECT_EQ(crop(child, 4, 1, 5, 5).source_bbox(out), BBox2i(5, 3, 3, 2));
  EXPECT_EQ(crop(child, -4, -1, 5, 5).source_bbox(out), BBox2i(-3, 1, 3, 2));
  EXPECT_EQ(transpose(child).source_bbox(out), BBox2i(2, 1, 2, 3));
  EXPECT_EQ(flip_horizontal(child).source_bbox(out), BBox2i(6, 2, 3, 2));  // x 6..8
  EXPECT_EQ(flip_vertical(child).source_bbox(out), BBox2i(1, 2, 3, 2));    // y 6-4..6-3
  EXPECT_EQ(flip_vertical(child).source_bbox(BBox2i(0, 0, 10, 1)), BBox2i(0, 5, 10, 1));
  EXPECT_EQ(rotate_180(child).source_bbox(BBox2i(0, 0, 2, 1)), BBox2i(8, 5, 2, 1));
  // cw: out(x, y) = in(y, H-1-x); out x 1..3 -> in y 2..4, out y 2..3 -> in x 2..3.
  EXPECT_EQ(rotate_90_cw(child).source_bbox(out), BBox2i(2, 2, 2, 3));
  // ccw: out(x, y) = in(W-1-y, x); out y 2..3 -> in x 6..7, out x 1..3 -> in y 1..3.
  EXPECT_EQ(rotate_90_ccw(child).source_bbox(out), BBox2i(6, 1, 2, 3));
  // subsample: from the first to the last sample, inclusive.
  EXPECT_EQ(subsample(child, 2, 3).source_bbox(out), BBox2i(2, 6, 5, 4));
  EXPECT_EQ(select_plane(child, 0).source_bbox(out), out);
  EXPECT_EQ(select_channel(child, 0).source_bbox(out), out);
  EXPECT_EQ(channels_to_planes(child).source_bbox(out), out);
  EXPECT_TRUE(transpose(child).source_bbox(BBox2i()).empty());

  // Every lazy view's source_bbox is exactly the set of child pixels its region reads.
  auto check_exact = [&](auto const& view, BBox2i const& region) {
    BBox2i touched;
    for (int32 y = region.min().y(); y < region.max().y(); ++y)
      for (int32 x = region.min().x(); x < region.max().x(); ++x) {
        int32 const v = int32(view(x, y));  // x + 10000 y of the child pixel read
        touched.grow(Vector<int32, 2>(v % 10000, v / 10000));
      }
    BBox2i const said = view.source_bbox(region);
    EXPECT_TRUE(said.contains(touched)) << said << " misses " << touched;
    if (!std::is_same_v<std::remove_cvref_t<decltype(view)>, SubsampleView<ProbeView>>) {
      EXPECT_EQ(said, touched);
    }
  };
  for (BBox2i const& r : {BBox2i(0, 0, 1, 1), BBox2i(1, 2, 3, 2), BBox2i(0, 0, 6, 6)}) {
    check_exact(transpose(child), r);
    check_exact(rotate_90_cw(child), r);
    check_exact(rotate_90_ccw(child), r);
    check_exact(rotate_180(child), r);
    check_exact(flip_vertical(child), r);
    check_exact(flip_horizontal(child), r);
    check_exact(crop(child, 2, 0, 7, 6), r);
    check_exact(subsample(child, 2, 1), BBox2i(r.min().x(), r.min().y(), std::min(r.width(), 5), r.height()));
  }
}

TEST(Manipulation, LazyCropOfAHugeViewRasterizesOnlyTheCrop) {
  Probe probe;
  ProbeView huge(4096, 4096, &probe);
  ImageView<float> out = crop(huge, 1000, 2000, 30, 20);
  EXPECT_EQ(probe.reads.load(), 30 * 20);
  EXPECT_EQ(out(0, 0), 1000.0f + 10000.0f * 2000.0f);
  EXPECT_EQ(out(29, 19), 1029.0f + 10000.0f * 2019.0f);
  for (BBox2i const& asked : probe.asked)
    EXPECT_TRUE(BBox2i(1000, 2000, 30, 20).contains(asked)) << asked;

  probe.reads = 0;
  probe.asked.clear();
  out = crop(transpose(huge), 100, 200, 16, 8);  // reads x 200..207, y 100..115 of huge
  EXPECT_EQ(probe.reads.load(), 16 * 8);
  EXPECT_EQ(out(3, 5), float(205) + 10000.0f * 103.0f);
  for (BBox2i const& asked : probe.asked)
    EXPECT_TRUE(BBox2i(200, 100, 8, 16).contains(asked)) << asked;

  probe.reads = 0;
  out = crop(subsample(rotate_90_cw(huge), 4), 10, 10, 5, 5);
  EXPECT_EQ(probe.reads.load(), 25);
  out = crop(select_channel(flip_vertical(huge), 0), 7, 7, 3, 3);
  EXPECT_EQ(probe.reads.load(), 25 + 9);
}

TEST(Manipulation, LazyViewsMatchTheirMemoryCounterparts) {
  ImageView<float> im = ramp(7, 5);
  auto l = lazy(im);
  expect_same(crop(l, 2, 1, 4, 3), crop(im, 2, 1, 4, 3));
  expect_same(subsample(l, 3, 2), subsample(im, 3, 2));
  expect_same(rotate_90_cw(crop(l, 1, 1, 5, 3)), rotate_90_cw(crop(im, 1, 1, 5, 3)));
  expect_same(transpose(subsample(flip_vertical(l), 2)), transpose(subsample(flip_vertical(im), 2)));
  ImageView<float> rasterized = l;
  expect_same(rotate_90_ccw(l), rotate_90_ccw(rasterized));
}

TEST(Manipulation, TiledRasterizationEqualsWhole) {
  ImageView<float> im = ramp(37, 23);
  auto l = lazy(im);
  auto check = [](auto const& view) {
    using P = view_pixel_t<decltype(view)>;
    ImageView<P> whole(view.cols(), view.rows(), view.planes());
    rasterize(view, whole, {1, Vector2i(view.cols(), view.rows())});  // one tile, serially
    for (int32 tile_rows : {1, 3, 7, 64})
      for (int threads : {1, 2, 4}) {
        ImageView<P> tiled(view.cols(), view.rows(), view.planes());
        RasterizeOptions options;
        options.tile_size = Vector2i(0, tile_rows);
        options.num_threads = threads;
        rasterize(view, tiled, options);
        expect_same(tiled, whole);
      }
  };
  check(transpose(l));
  check(rotate_90_cw(l));
  check(rotate_90_ccw(l));
  check(rotate_180(l));
  check(flip_vertical(l));
  check(flip_horizontal(l));
  check(crop(l, 3, 2, 30, 17));
  check(subsample(l, 3, 2));
  check(rotate_90_cw(subsample(crop(l, 1, 1, 33, 20), 2)));
  check(rotate_90_cw(im));
  check(subsample(transpose(im), 2, 3));
  ImageView<PixelRGB<float>> rgb(19, 11);
  for (int32 y = 0; y < rgb.rows(); ++y)
    for (int32 x = 0; x < rgb.cols(); ++x) rgb(x, y) = PixelRGB<float>(x, y, x * y);
  auto lrgb = per_pixel_filter(rgb, [](PixelRGB<float> p) { return p; });
  check(select_channel(transpose(lrgb), 2));
  check(channels_to_planes(flip_vertical(lrgb)));
  check(weighted_rgb_to_gray(rotate_180(lrgb)));
  check(planes_to_channels<PixelRGB<float>>(channels_to_planes(rgb)));
}

// ---- Casts and conversions -----------------------------------------------------------------

TEST(Manipulation, PixelAndChannelCasts) {
  ImageView<PixelRGB<uint8>> rgb(2, 1);
  rgb(0, 0) = PixelRGB<uint8>(255, 0, 0);
  rgb(1, 0) = PixelRGB<uint8>(10, 20, 30);

  auto f = channel_cast<float>(rgb);
  static_assert(std::is_same_v<decltype(f)::pixel_type, PixelRGB<float>>);
  EXPECT_EQ(f(0, 0), PixelRGB<float>(255, 0, 0));
  auto fr = channel_cast_rescale<float>(rgb);
  EXPECT_FLOAT_EQ(fr(0, 0).r(), 1.0f);
  EXPECT_FLOAT_EQ(fr(1, 0).b(), 30.0f / 255.0f);
  auto u16 = channel_cast_rescale<uint16>(rgb);
  EXPECT_EQ(u16(1, 0).g(), 20 * 257);

  auto gray = pixel_cast<PixelGray<uint8>>(rgb);
  static_assert(std::is_same_v<decltype(gray)::pixel_type, PixelGray<uint8>>);
  EXPECT_EQ(gray(0, 0).v(), 76);
  auto rgba = pixel_cast<PixelRGBA<float>>(rgb);
  EXPECT_EQ(rgba(1, 0), PixelRGBA<float>(10, 20, 30, 1.0f)) << "not rescaled: alpha is float's max";
  auto rgbaf = pixel_cast_rescale<PixelRGBA<float>>(rgb);
  EXPECT_FLOAT_EQ(rgbaf(0, 0).r(), 1.0f);
  EXPECT_FLOAT_EQ(rgbaf(0, 0).a(), 1.0f);
  auto gray_rescaled = pixel_cast_rescale<PixelGray<float>>(rgb);
  EXPECT_NEAR(gray_rescaled(0, 0).v(), 0.299f, 1e-6f);

  // Assigning converts too: color space conversion by assignment.
  ImageView<PixelRGB<float>> frgb = channel_cast<float>(rgb);
  ImageView<PixelGray<float>> fg = frgb;
  EXPECT_NEAR(fg(1, 0).v(), 0.299f * 10 + 0.587f * 20 + 0.114f * 30, 1e-4f);

  // The pixel forms are untouched by the image overloads.
  EXPECT_EQ(pixel_cast<PixelGray<uint8>>(PixelRGB<uint8>(0, 255, 0)).v(), 150);
  EXPECT_FLOAT_EQ(pixel_cast_rescale<PixelGray<float>>(PixelGray<uint8>(255)).v(), 1.0f);
}

TEST(Manipulation, PlanesToChannels) {
  ImageView<float> planes = ramp(2, 2, 3);  // plane p: 4 p + ramp
  auto rgb = planes_to_channels<PixelRGB<float>>(planes);
  static_assert(!WritableView<decltype(rgb)>);
  EXPECT_EQ(rgb.planes(), 1);
  EXPECT_EQ(rgb(1, 0), PixelRGB<float>(1, 5, 9));
  EXPECT_EQ(rgb.row(1)[1], PixelRGB<float>(3, 7, 11));
  auto lazily = planes_to_channels<PixelRGB<double>>(lazy(planes));
  EXPECT_EQ(lazily(0, 1), PixelRGB<double>(2, 6, 10));
  EXPECT_THROW(planes_to_channels<PixelRGBA<float>>(planes), ArgumentErr);
  ImageView<float> one = ramp();
  EXPECT_EQ(planes_to_channels<PixelGray<float>>(one)(2, 1).v(), 5.0f);
}

TEST(Manipulation, WeightedRgbToGrayKnownAnswers) {
  ImageView<PixelRGB<uint8>> rgb(5, 1);
  rgb(0, 0) = PixelRGB<uint8>(255, 0, 0);
  rgb(1, 0) = PixelRGB<uint8>(0, 255, 0);
  rgb(2, 0) = PixelRGB<uint8>(0, 0, 255);
  rgb(3, 0) = PixelRGB<uint8>(255, 255, 255);
  rgb(4, 0) = PixelRGB<uint8>(100, 200, 7);
  auto g = weighted_rgb_to_gray(rgb);
  static_assert(std::is_same_v<decltype(g)::pixel_type, PixelGray<uint8>>);
  // 0.299 * 255 = 76.245, 0.587 * 255 = 149.685, 0.114 * 255 = 29.07,
  // 29.9 + 117.4 + 0.798 = 148.098.
  EXPECT_EQ(g(0, 0).v(), 76);
  EXPECT_EQ(g(1, 0).v(), 150);
  EXPECT_EQ(g(2, 0).v(), 29);
  EXPECT_EQ(g(3, 0).v(), 255);
  EXPECT_EQ(g(4, 0).v(), 148);
  auto half = weighted_rgb_to_gray(rgb, 0.5, 0.5, 0.0);
  EXPECT_EQ(half(4, 0).v(), 150);
  EXPECT_EQ(half(3, 0).v(), 255);
  auto sat = weighted_rgb_to_gray(rgb, 1.0, 1.0, 1.0);
  EXPECT_EQ(sat(4, 0).v(), 255) << "saturates";
  auto neg = weighted_rgb_to_gray(rgb, -1.0, 0.0, 0.0);
  EXPECT_EQ(neg(0, 0).v(), 0) << "saturates at 0";

  ImageView<PixelRGB<float>> f(1, 1);
  f(0, 0) = PixelRGB<float>(1.0f, 0.5f, 0.25f);
  EXPECT_FLOAT_EQ(weighted_rgb_to_gray(f)(0, 0).v(), 0.299f + 0.2935f + 0.0285f);
  EXPECT_FLOAT_EQ(weighted_rgb_to_gray(f, 0.2, 0.4, 0.4)(0, 0).v(), 0.2f + 0.2f + 0.1f);

  ImageView<PixelRGBA<uint16>> rgba(1, 1);
  rgba(0, 0) = PixelRGBA<uint16>(65535, 65535, 0, 1234);
  auto ga = weighted_rgb_to_gray(rgba);
  static_assert(std::is_same_v<decltype(ga)::pixel_type, PixelGrayA<uint16>>);
  // Fixed point as OpenCV: (65535 * (9798 + 19235) + 2^14) >> 15 = 58065.
  EXPECT_EQ(ga(0, 0).v(), 58065);
  EXPECT_EQ(ga(0, 0).a(), 1234);
  ImageView<PixelRGB<double>> d(1, 1);
  d(0, 0) = PixelRGB<double>(10, 20, 30);
  EXPECT_DOUBLE_EQ(weighted_rgb_to_gray(d)(0, 0).v(), 0.299 * 10 + 0.587 * 20 + 0.114 * 30);
  ImageView<PixelRGB<int32>> i32(1, 1);
  i32(0, 0) = PixelRGB<int32>(100, 200, 7);
  EXPECT_EQ(weighted_rgb_to_gray(i32)(0, 0).v(), 148);
}

TEST(Manipulation, WeightedRgbToGrayUint8IsOpenCVsFixedPoint) {
  // OpenCV 4's RGB2GRAY for 8 bits: (9798 R + 19235 G + 3735 B + 2^14) >> 15. It is within
  // one of the rounded real-valued sum, and the given default weights give the same bytes.
  ImageView<PixelRGB<uint8>> rgb(256, 64);
  std::mt19937 rng(7);
  for (auto& p : rgb) p = PixelRGB<uint8>(uint8(rng()), uint8(rng()), uint8(rng()));
  rgb(0, 0) = PixelRGB<uint8>(0, 0, 0);
  rgb(1, 0) = PixelRGB<uint8>(255, 255, 255);
  ImageView<PixelGray<uint8>> g = weighted_rgb_to_gray(rgb);
  ImageView<PixelGray<uint8>> given = weighted_rgb_to_gray(rgb, 0.299, 0.587, 0.114);
  expect_same(g, given);
  for (int32 y = 0; y < rgb.rows(); ++y)
    for (int32 x = 0; x < rgb.cols(); ++x) {
      PixelRGB<uint8> const p = rgb(x, y);
      unsigned const fixed = (9798u * p.r() + 19235u * p.g() + 3735u * p.b() + 16384u) >> 15;
      ASSERT_EQ(g(x, y).v(), fixed);
      double const real = 0.299 * p.r() + 0.587 * p.g() + 0.114 * p.b();
      ASSERT_LE(std::abs(double(g(x, y).v()) - std::round(real)), 1.0);
    }
  EXPECT_EQ(g(0, 0).v(), 0);
  EXPECT_EQ(g(1, 0).v(), 255);

  double const defaults[3] = {0.299, 0.587, 0.114};
  EXPECT_EQ(detail::gray_weights_15(defaults), (std::array<int32, 3>{9798, 19235, 3735}));
  double const thirds[3] = {1.0 / 3, 1.0 / 3, 1.0 / 3};
  auto const t = detail::gray_weights_15(thirds);
  EXPECT_EQ(t[0] + t[1] + t[2], 32768) << "white stays white";
  double const doubled[3] = {0.5, 1.0, 0.5};
  EXPECT_EQ(detail::gray_weights_15(doubled), (std::array<int32, 3>{16384, 32768, 16384}));
}

} // namespace
