// Tests of assignments of a view into memory the view itself reads (Aliasing.h,
// Rasterize.h): every such assignment must give exactly the pixels of the same assignment
// into a fresh image, at any thread count and tile size, for each view family; per-pixel
// updates at the same position must be detected as pointwise (written in place, no copy).
#include <vw/Image/Aliasing.h>
#include <vw/Image/Algorithms.h>
#include <vw/Image/Filter.h>
#include <vw/Image/ImageMath.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/ImageViewRef.h>
#include <vw/Image/BlockRasterize.h>
#include <vw/Image/Manipulation.h>
#include <vw/Image/MaskViews.h>
#include <vw/Image/PixelMask.h>
#include <vw/Image/Rasterize.h>
#include <vw/Image/Transform.h>
#include <vw/Math/Matrix.h>

#include <gtest/gtest.h>

#include "ViewTestSupport.h"

#include <cstddef>
#include <random>

using namespace vw;

namespace {

/// The random images of these tests (seed 7 unless given).
ImageView<float> noise(int32 cols, int32 rows, unsigned seed = 7) { return test::random_image(cols, rows, seed); }

/// The number of pixels of a and b (same size) that differ.
template <class P> std::size_t differing(ImageView<P> const& a, ImageView<P> const& b) {
  EXPECT_EQ(a.cols(), b.cols());
  EXPECT_EQ(a.rows(), b.rows());
  std::size_t n = 0;
  for (int32 p = 0; p < a.planes(); ++p)
    for (int32 y = 0; y < a.rows(); ++y)
      for (int32 x = 0; x < a.cols(); ++x) n += !(a(x, y, p) == b(x, y, p));
  return n;
}

struct Tiling {
  int threads;
  int32 tile_rows;
  int32 tile_cols = 0;  // 0: the hint's (full width for bands)
};
constexpr Tiling tilings[] = {{1, 0}, {2, 0}, {1, 1}, {2, 1}, {1, 5}, {2, 7}, {2, 64}, {2, 3, 5}, {1, 16, 16}};

/// For each tiling: rasterize(make(im), im) equals rasterize(make(src), fresh)
/// where src and im start as copies of `input`; and `im = make(im)` equals `fresh = make(src)`.
template <class P, class MakeT> void expect_fresh_result(ImageView<P> const& input, MakeT make) {
  for (Tiling const t : tilings) {
    SCOPED_TRACE(::testing::Message() << t.threads << " threads, tile_rows " << t.tile_rows);
    RasterizeOptions const opt{t.threads, Vector2i(t.tile_cols, t.tile_rows), nullptr};
    ImageView<P> const src = copy(input);
    auto const reference_view = make(src);
    ImageView<P> fresh(reference_view.cols(), reference_view.rows(), reference_view.planes());
    rasterize(reference_view, fresh, opt);
    ImageView<P> im = copy(input);
    if (fresh.cols() == im.cols() && fresh.rows() == im.rows()) {
      ImageView<P> const alias = im;  // a shallow copy must see the result too
      rasterize(make(im), im, opt);
      EXPECT_EQ(differing(im, fresh), 0u);
      EXPECT_EQ(alias.data(), im.data());
    }
  }
  ImageView<P> const src = copy(input);
  ImageView<P> fresh = make(src);
  ImageView<P> im = copy(input);
  P const* const before = im.data();
  im = make(im);
  EXPECT_EQ(differing(im, fresh), 0u);
  if (im.cols() == input.cols() && im.rows() == input.rows()) EXPECT_EQ(im.data(), before);
}

/// A user view that tells nothing about what it reads: pixel (x, y) is child (x + 1, y + 1),
/// clamped. It must still be assigned right.
struct ShiftedByOne : ImageViewBase<ShiftedByOne> {
  using pixel_type = float;
  using result_type = float;
  explicit ShiftedByOne(ImageView<float> c) : child(std::move(c)) {}
  ImageView<float> child;
  int32 cols() const { return child.cols(); }
  int32 rows() const { return child.rows(); }
  int32 planes() const { return child.planes(); }
  float operator()(int32 x, int32 y, int32 p = 0) const {
    return child(std::min(x + 1, cols() - 1), std::min(y + 1, rows() - 1), p);
  }
  ShiftedByOne const& prerasterize(BBox2i const&) const { return *this; }
};

} // namespace

// ---- Detection ---------------------------------------------------------------------------

TEST(Aliasing, MemoryLayoutsOfMemoryViews) {
  ImageView<float> a(8, 6), b(8, 6);
  MemoryLayout const la = a.memory_layout();
  EXPECT_EQ(la.end() - la.begin(), 8u * 6u * sizeof(float));
  EXPECT_EQ(memory_reads(la, la), MemoryReads::pointwise);
  EXPECT_EQ(memory_reads(b.memory_layout(), la), MemoryReads::none);
  // A crop at an offset overlaps but is not the same pixels; a full crop is.
  EXPECT_EQ(view_reads_memory(crop(a, 1, 0, 7, 6), la), MemoryReads::overlapping);
  EXPECT_EQ(view_reads_memory(crop(a, 0, 0, 8, 6), la), MemoryReads::pointwise);
  EXPECT_EQ(view_reads_memory(flip_vertical(a), la), MemoryReads::overlapping);
  EXPECT_EQ(view_reads_memory(crop(a, 0, 3, 8, 3), crop(a, 0, 0, 8, 3).memory_layout()), MemoryReads::none);
  // A channel of an RGB image is not the same pixels as the image, though it starts there.
  ImageView<PixelRGB<float>> rgb(4, 4);
  EXPECT_EQ(view_reads_memory(select_channel(rgb, 0), rgb.memory_layout()), MemoryReads::overlapping);
  // Empty views read nothing.
  EXPECT_EQ(view_reads_memory(ImageView<float>(), la), MemoryReads::none);
}

TEST(Aliasing, PerPixelUpdatesArePointwiseAndNeighbourhoodsAreNot) {
  ImageView<float> background = noise(16, 9, 1), source = noise(16, 9, 2), b = noise(16, 9, 3);
  MemoryLayout const dest = background.memory_layout();
  EXPECT_EQ(view_reads_memory(background + 0.1f * (source - background), dest), MemoryReads::pointwise);
  EXPECT_EQ(view_reads_memory(background * 2 + b, dest), MemoryReads::pointwise);
  EXPECT_EQ(view_reads_memory(source * 2 + b, dest), MemoryReads::none);
  EXPECT_FALSE(detail::must_rasterize_through_temporary(background * 2 + b, background));
  EXPECT_EQ(view_reads_memory(gaussian_filter(background, 3) + b, dest), MemoryReads::overlapping);
  EXPECT_EQ(view_reads_memory(gaussian_filter(source, 3) + background, dest), MemoryReads::pointwise);
  EXPECT_EQ(view_reads_memory(transform(background, TranslateTransform(1, 0)), dest), MemoryReads::overlapping);
  EXPECT_EQ(view_reads_memory(transform(source, TranslateTransform(1, 0)), dest), MemoryReads::none);
  EXPECT_EQ(view_reads_memory(ImageViewRef<float>(background * 2), dest), MemoryReads::pointwise);
  // A view that tells nothing: possibly anything.
  EXPECT_EQ(view_reads_memory(ShiftedByOne(source), dest), MemoryReads::overlapping);
  // A destination that tells nothing: anything that reads memory goes through a temporary.
  EXPECT_TRUE(detail::must_rasterize_through_temporary(source, FlipVerticalView<ImageView<float>>(background)));
}

TEST(Aliasing, PerPixelUpdatesStayInPlace) {
  ImageView<float> background = noise(33, 17, 1), source = noise(33, 17, 2);
  ImageView<float> expected(33, 17);
  for (int32 y = 0; y < 17; ++y)
    for (int32 x = 0; x < 33; ++x) expected(x, y) = background(x, y) + 0.1f * (source(x, y) - background(x, y));
  float const* const before = background.data();
  background += 0.1f * (source - background);
  EXPECT_EQ(background.data(), before);
  EXPECT_EQ(differing(background, expected), 0u);
  ImageView<float> const b = noise(33, 17, 3);
  expect_fresh_result(noise(33, 17, 4), [&](ImageView<float> const& a) { return a * 2 + b; });
  expect_fresh_result(noise(33, 17, 4), [&](ImageView<float> const& a) { return (a - b) * a; });
}

// ---- Filters ----------------------------------------------------------------------------

TEST(Aliasing, Filters) {
  ImageView<float> const in = noise(41, 37);
  expect_fresh_result(in, [](auto const& a) { return gaussian_filter(a, 2.0); });
  expect_fresh_result(in, [](auto const& a) { return gaussian_filter(a, 1.0, 3.0, ReflectEdgeExtension()); });
  expect_fresh_result(in, [](auto const& a) { return derivative_filter(a, 1, 0); });
  expect_fresh_result(in, [](auto const& a) { return derivative_filter(a, 0, 2); });
  expect_fresh_result(in, [](auto const& a) { return laplacian_filter(a); });
  ImageView<float> kernel(3, 5);
  for (int32 i = 0; i < 15; ++i) kernel(i % 3, i / 3) = float(i + 1) / 15.f;
  expect_fresh_result(in, [&](auto const& a) { return convolution_filter(a, kernel); });
  std::vector<float> const kx{0.25f, 0.5f, 0.25f}, ky{1.f, -2.f, 3.f, 0.5f};
  expect_fresh_result(in, [&](auto const& a) { return separable_convolution_filter(a, kx, ky); });
  // A mix of a filter and the image itself (the filter forces the copy).
  expect_fresh_result(in, [](auto const& a) { return a - gaussian_filter(a, 1.5); });
  ImageView<PixelRGB<float>> rgb(23, 19);
  for (int32 y = 0; y < 19; ++y)
    for (int32 x = 0; x < 23; ++x) rgb(x, y) = PixelRGB<float>(in(x, y), in(x + 1, y), in(x, y + 1));
  expect_fresh_result(rgb, [](auto const& a) { return gaussian_filter(a, 1.0); });
}

TEST(Aliasing, FftConvolution) {
  ImageView<float> const in = noise(96, 80);
  ImageView<float> kernel(31, 31);
  for (int32 y = 0; y < 31; ++y)
    for (int32 x = 0; x < 31; ++x) kernel(x, y) = float(1 + (x * 7 + y * 3) % 11) / 4000.f;
  ImageView<float> probe = copy(in);
  ASSERT_TRUE(convolution_filter(probe, kernel).uses_fft());
  expect_fresh_result(in, [&](auto const& a) { return convolution_filter(a, kernel); });
  expect_fresh_result(in, [&](auto const& a) { return fft_convolution_filter(a, kernel); });
}

// The numbers of the issue: a 2048x2048 noise image filtered in place.
TEST(Aliasing, LargeGaussianAndTranslateInPlace) {
  ImageView<float> const in = noise(2048, 2048, 11);
  ImageView<float> const src = copy(in);
  ImageView<float> const fresh = gaussian_filter(src, 3);
  ImageView<float> image = copy(in);
  image = gaussian_filter(image, 3);
  EXPECT_EQ(differing(image, fresh), 0u);
  ImageView<float> const moved = transform(src, TranslateTransform(3.5, 2.25));
  ImageView<float> t = copy(in);
  t = transform(t, TranslateTransform(3.5, 2.25));
  EXPECT_EQ(differing(t, moved), 0u);
}

// ---- Transforms -------------------------------------------------------------------------

TEST(Aliasing, Transforms) {
  ImageView<float> const in = noise(40, 40);
  expect_fresh_result(in, [](auto const& a) { return transform(a, TranslateTransform(3.5, 2.25)); });
  expect_fresh_result(in, [](auto const& a) { return translate(a, -2.0, 1.0); });
  expect_fresh_result(in, [](auto const& a) { return rotate(a, 0.3); });
  expect_fresh_result(in, [](auto const& a) {
    return transform(a, AffineTransform(Matrix2x2(0.9, 0.2, -0.1, 1.1), Vector2(1.5, -2)));
  });
  expect_fresh_result(in, [](auto const& a) {
    return transform(a, HomographyTransform(Matrix3x3(1.0, 0.05, 2, -0.03, 0.95, 1, 0.001, 0.0005, 1)));
  });
  // Resampling changes the size; cropped back to it, it reads the image elsewhere.
  expect_fresh_result(in, [](auto const& a) { return crop(resample(a, 2.0), 3, 5, 40, 40); });
  expect_fresh_result(in, [](auto const& a) { return crop(resample(a, 0.5), 0, 0, 20, 20); });
  expect_fresh_result(in, [](auto const& a) { return resize(crop(a, 0, 0, 20, 20), 40, 40); });
  expect_fresh_result(in, [](auto const& a) { return resize(a, 40, 40); });
}

// ---- Manipulation: transposes, rotations, flips, crops -------------------------------------

TEST(Aliasing, Manipulation) {
  ImageView<float> const in = noise(24, 24);
  int32 const w = 20, h = 21;
  expect_fresh_result(in, [](auto const& a) { return transpose(a); });
  expect_fresh_result(in, [](auto const& a) { return rotate_90_cw(a); });
  expect_fresh_result(in, [](auto const& a) { return rotate_90_ccw(a); });
  expect_fresh_result(in, [](auto const& a) { return rotate_180(a); });
  expect_fresh_result(in, [](auto const& a) { return flip_vertical(a); });
  expect_fresh_result(in, [](auto const& a) { return flip_horizontal(a); });
  expect_fresh_result(in, [](auto const& a) { return transpose(a) + a; });
  expect_fresh_result(in, [](auto const& a) { return crop(edge_extend(a, ZeroEdgeExtension()), -2, 1, 24, 24); });
  // The shifted expression, into a crop of the image (a StridedView destination).
  ImageView<float> const src = copy(in);
  ImageView<float> fresh(w, h);
  fresh = crop(src, 2, 1, w, h) * 0.5f + crop(src, 0, 0, w, h);
  ImageView<float> im = copy(in);
  crop(im, 0, 0, w, h) = crop(im, 2, 1, w, h) * 0.5f + crop(im, 0, 0, w, h);
  EXPECT_EQ(differing(ImageView<float>(crop(im, 0, 0, w, h)), fresh), 0u);
  for (Tiling const t : tilings) {
    ImageView<float> im2 = copy(in);
    rasterize(crop(im2, 2, 1, w, h) * 0.5f + crop(im2, 0, 0, w, h), crop(im2, 0, 0, w, h),
                       {t.threads, Vector2i(t.tile_cols, t.tile_rows), nullptr});
    EXPECT_EQ(differing(ImageView<float>(crop(im2, 0, 0, w, h)), fresh), 0u);
    EXPECT_EQ(differing(ImageView<float>(crop(im2, w, 0, 24 - w, 24)), ImageView<float>(crop(in, w, 0, 24 - w, 24))), 0u);
  }
  // A filter of one half into the overlapping other half.
  ImageView<float> reference = gaussian_filter(crop(src, 0, 0, 20, 20), 1.0);
  im = copy(in);
  crop(im, 3, 2, 20, 20) = gaussian_filter(crop(im, 0, 0, 20, 20), 1.0);
  EXPECT_EQ(differing(ImageView<float>(crop(im, 3, 2, 20, 20)), reference), 0u);
  // A non-square transpose reallocates; it must still be right.
  ImageView<float> const wide = noise(13, 7);
  expect_fresh_result(wide, [](auto const& a) { return transpose(a); });
  expect_fresh_result(wide, [](auto const& a) { return rotate_90_cw(a); });
}

TEST(Aliasing, BlockRasterizeAndRefs) {
  ImageView<float> const in = noise(50, 30);
  for (Tiling const t : tilings) {
    ImageView<float> const src = copy(in);
    ImageView<float> fresh(50, 30);
    rasterize(flip_horizontal(src), fresh, {t.threads, Vector2i(16, 8), nullptr});
    ImageView<float> im = copy(in);
    rasterize(flip_horizontal(im), im, {t.threads, Vector2i(16, 8), nullptr});
    EXPECT_EQ(differing(im, fresh), 0u);
  }
  expect_fresh_result(in, [](auto const& a) { return ImageViewRef<float>(gaussian_filter(a, 1.0)); });
  expect_fresh_result(in, [](auto const& a) { return block_cache(flip_vertical(a), Vector2i(16, 16)); });
  expect_fresh_result(in, [](auto const& a) { return ShiftedByOne(a); });
}

// ---- Masks ---------------------------------------------------------------------------------

TEST(Aliasing, MaskedViews) {
  ImageView<float> values = noise(28, 28);
  ImageView<PixelMask<float>> in(28, 28);
  for (int32 y = 0; y < 28; ++y)
    for (int32 x = 0; x < 28; ++x) {
      bool const border = x < 3 || x > 25;
      in(x, y) = PixelMask<float>::with_validity(border ? 0.f : values(x, y), (x * 3 + y) % 7 != 0);
    }
  expect_fresh_result(in, [](auto const& a) { return edge_mask(a); });
  expect_fresh_result(in, [](auto const& a) { return copy_mask(a, transpose(a)); });
  expect_fresh_result(in, [](auto const& a) { return edge_mask(flip_horizontal(a)); });
  // Masking in place is pointwise.
  EXPECT_EQ(view_reads_memory(copy_mask(in, in), in.memory_layout()), MemoryReads::pointwise);
}

// ---- Per region: what a region reads ------------------------------------------------------

TEST(Aliasing, InterleavedWindowsOfOneImageAreDisjoint) {
  ImageView<float> a(64, 16);
  MemoryLayout const left = crop(a, 0, 0, 20, 16).memory_layout();
  // Their byte ranges interleave, row by row; their pixels do not meet.
  EXPECT_EQ(view_reads_memory(crop(a, 30, 0, 20, 16), left), MemoryReads::none);
  EXPECT_EQ(view_reads_memory(crop(a, 20, 3, 20, 13), left), MemoryReads::none);  // adjacent
  EXPECT_EQ(view_reads_memory(crop(a, 19, 3, 20, 13), left), MemoryReads::overlapping);
  EXPECT_EQ(view_reads_memory(flip_vertical(crop(a, 30, 2, 20, 10)), left), MemoryReads::none);  // rows upward
  EXPECT_EQ(view_reads_memory(flip_vertical(crop(a, 10, 2, 20, 10)), left), MemoryReads::overlapping);
  // The last column of row y and the first of row y + 1 are adjacent bytes, not the same.
  EXPECT_EQ(view_reads_memory(crop(a, 44, 0, 20, 15), crop(a, 0, 1, 20, 15).memory_layout()), MemoryReads::none);
  // A window of a memory view over a region of it.
  EXPECT_EQ(view_reads_memory(a, left, BBox2i(20, 0, 44, 16)), MemoryReads::none);
  EXPECT_EQ(view_reads_memory(a, left, BBox2i(19, 5, 2, 2)), MemoryReads::overlapping);
  EXPECT_EQ(view_reads_memory(a, a.memory_layout(), BBox2i(0, 0, 64, 16)), MemoryReads::pointwise);
}

TEST(Aliasing, FiltersAnswerForTheSourceBoxOfARegion) {
  ImageView<float> im = noise(300, 60);
  MemoryLayout const dest = crop(im, 0, 0, 100, 50).memory_layout();
  auto const g = gaussian_filter(im, 2.0);  // 17 taps: reaches 8 pixels
  EXPECT_EQ(view_reads_memory(g, dest), MemoryReads::overlapping);
  EXPECT_EQ(view_reads_memory(g, dest, BBox2i(108, 0, 100, 50)), MemoryReads::none);
  EXPECT_EQ(view_reads_memory(g, dest, BBox2i(107, 0, 100, 50)), MemoryReads::overlapping);
  EXPECT_EQ(view_reads_memory(g, dest, BBox2i(0, 58, 100, 2)), MemoryReads::none);  // rows 50.. only
  EXPECT_EQ(view_reads_memory(crop(g, 108, 0, 100, 50), dest), MemoryReads::none);
  EXPECT_EQ(view_reads_memory(crop(g, 107, 0, 100, 50), dest), MemoryReads::overlapping);
  ImageView<float> k = noise(5, 5, 3);
  EXPECT_EQ(view_reads_memory(crop(convolution_filter(im, k), 102, 0, 10, 10), dest), MemoryReads::none);
  EXPECT_EQ(view_reads_memory(crop(convolution_filter(im, k), 101, 0, 10, 10), dest), MemoryReads::overlapping);
  EXPECT_EQ(view_reads_memory(ImageViewRef<float>(crop(g, 108, 0, 100, 50)), dest), MemoryReads::none);
  EXPECT_EQ(view_reads_memory(ImageViewRef<float>(crop(g, 100, 0, 100, 50)), dest), MemoryReads::overlapping);
}

/// rasterize(make(im), crop(im, 0, 0, w, h)) for each tiling equals the same into a fresh
/// image, leaves the rest of im alone, and makes a temporary exactly when `temporary`.
template <class MakeT> void expect_window_result(ImageView<float> const& input, int32 w, int32 h, MakeT make, bool temporary) {
  ImageView<float> const src = copy(input);
  ImageView<float> const fresh = make(src);
  ASSERT_EQ(fresh.cols(), w);
  ASSERT_EQ(fresh.rows(), h);
  auto const rest = [&](ImageView<float> const& v) { return ImageView<float>(crop(v, w, 0, v.cols() - w, v.rows())); };
  for (Tiling const t : tilings) {
    SCOPED_TRACE(::testing::Message() << t.threads << " threads, tile " << t.tile_cols << "x" << t.tile_rows);
    ImageView<float> im = copy(input);
    std::size_t const before = detail::aliasing_temporaries.load();
    rasterize(make(im), crop(im, 0, 0, w, h), {t.threads, Vector2i(t.tile_cols, t.tile_rows), nullptr});
    EXPECT_EQ(detail::aliasing_temporaries.load() - before, temporary ? 1u : 0u);
    EXPECT_EQ(differing(ImageView<float>(crop(im, 0, 0, w, h)), fresh), 0u);
    EXPECT_EQ(differing(rest(im), rest(input)), 0u);
  }
  ImageView<float> im = copy(input);
  std::size_t const before = detail::aliasing_temporaries.load();
  crop(im, 0, 0, w, h) = make(im);
  EXPECT_EQ(detail::aliasing_temporaries.load() - before, temporary ? 1u : 0u);
  EXPECT_EQ(differing(ImageView<float>(crop(im, 0, 0, w, h)), fresh), 0u);
}

TEST(Aliasing, FilterOfADisjointWindowIsWrittenInPlace) {
  ImageView<float> const in = noise(420, 110);
  // The expression: the filter's source box is the window at 300, far from 0..99.
  expect_window_result(in, 100, 100, [](ImageView<float> const& a) { return gaussian_filter(crop(a, 300, 0, 100, 100), 2.0); }, false);
  expect_window_result(in, 100, 100, [](ImageView<float> const& a) { return gaussian_filter(crop(a, 60, 5, 100, 100), 2.0); }, true);
  // A crop of a filter of the whole image: the box reaches 8 pixels left of the crop.
  expect_window_result(in, 100, 50, [](ImageView<float> const& a) { return crop(gaussian_filter(a, 2.0), 108, 0, 100, 50); }, false);
  expect_window_result(in, 100, 50, [](ImageView<float> const& a) { return crop(gaussian_filter(a, 2.0), 107, 0, 100, 50); }, true);
  ImageView<float> const k = noise(5, 5, 4);
  expect_window_result(in, 100, 50, [&](ImageView<float> const& a) { return crop(convolution_filter(a, k), 102, 3, 100, 50); }, false);
  expect_window_result(in, 100, 50, [&](ImageView<float> const& a) { return crop(convolution_filter(a, k), 101, 3, 100, 50); }, true);
  expect_window_result(in, 100, 50, [](ImageView<float> const& a) { return crop(laplacian_filter(a), 101, 0, 100, 50); }, false);
}
