// Tests of <vw/Image/ViewTraits.h>: the traits each memory view declares (checked at compile
// time), that each library view's prerasterize_type is what its prerasterize() returns, and
// that views with raw rows but no strides (BufferView) take the lazy manipulation paths.
#include <vw/Image/BlockRasterize.h>
#include <vw/Image/BufferView.h>
#include <vw/Image/EdgeExtension.h>
#include <vw/Image/Filter.h>
#include <vw/Image/ImageMath.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/ImageViewRef.h>
#include <vw/Image/Interpolation.h>
#include <vw/Image/Manipulation.h>
#include <vw/Image/MaskViews.h>
#include <vw/Image/PixelTypes.h>
#include <vw/Image/Transform.h>
#include <vw/Image/ViewTraits.h>

#include <gtest/gtest.h>

#include <numeric>
#include <type_traits>

#include "ViewTestSupport.h"

namespace {
using namespace vw;

// ---- The memory traits of each memory view -------------------------------------------------

static_assert(HasRawRows_v<ImageView<float>> && HasStrides_v<ImageView<float>>);
static_assert(HasRawRows_v<ImageView<PixelRGB<uint8>> const&> && HasStrides_v<ImageView<PixelRGB<uint8>> const&>);
static_assert(!HasRawRows_v<StridedView<float>> && HasStrides_v<StridedView<float>>);
static_assert(!HasRawRows_v<StridedView<float const>> && HasStrides_v<StridedView<float const>>);
static_assert(HasRawRows_v<BufferView<float>> && !HasStrides_v<BufferView<float>>);
// Lazy views are neither, whatever they wrap.
static_assert(!HasRawRows_v<ImageViewRef<float>> && !HasStrides_v<ImageViewRef<float>>);
static_assert(!HasStrides_v<TransposeView<ImageView<float>>> && !HasRawRows_v<CropView<BufferView<float>>>);
static_assert(!HasStrides_v<BlockRasterizeView<ImageView<float>>>);
static_assert(!HasStrides_v<decltype(std::declval<ImageView<float>>() + 1.0f)>);

// The row trait: memory rows with unit stride copy whole, others do not.
static_assert(IsUnitStrideRow_v<ContiguousRow<float>> && IsUnitStrideRow_v<OffsetRow<float>>);
static_assert(!IsUnitStrideRow_v<StridedRow<float>> && !IsUnitStrideRow_v<ProceduralRow<ImageView<float>>>);

// Direct rasterization: the views that write a memory destination themselves.
static_assert(PrefersDirectRasterize<ImageViewRef<float>>::value);
static_assert(PrefersDirectRasterize<BlockRasterizeView<ImageView<float>>>::value);
static_assert(!PrefersDirectRasterize<ImageView<float>>::value && !PrefersDirectRasterize<BufferView<float>>::value);

// Real coordinates.
static_assert(HasRealCoordinates<ImageViewRef<float>>);
static_assert(HasRealCoordinates<InterpolationView<ImageView<float>, BilinearInterpolation, ConstantEdgeExtension>>);
static_assert(!HasRealCoordinates<ImageView<float>> && !HasRealCoordinates<BufferView<float>>);

// source_bbox: every view that reads other positions than the pixel it computes.
using Im = ImageView<float>;
static_assert(HasSourceBBox<TransposeView<Im>> && HasSourceBBox<CropView<Im>> && HasSourceBBox<SubsampleView<Im>>);
static_assert(HasSourceBBox<EdgeExtensionView<Im, ZeroEdgeExtension>>);
static_assert(HasSourceBBox<SeparableFilterView<Im, ConstantEdgeExtension>>);
static_assert(HasSourceBBox<FilterView2D<Im, ReflectEdgeExtension>>);
static_assert(HasSourceBBox<ConvolutionView<Im, ConstantEdgeExtension>>);
static_assert(HasSourceBBox<FFTConvolutionView<Im, PeriodicEdgeExtension>>);
static_assert(HasSourceBBox<EdgeMaskView<Im>>);
static_assert(HasSourceBBox<TransformView<Im, AffineTransform, BicubicInterpolation, ZeroEdgeExtension>>);
static_assert(HasSourceBBox<detail::AntiAliasView<Im, ConstantEdgeExtension>>);
// Per-pixel views read the pixel they compute: no source_bbox.
static_assert(!HasSourceBBox<decltype(std::declval<Im>() * 2.0f)>);

// prerasterize_type, where declared, is what prerasterize() returns.
template <class V> constexpr bool declares_its_prerasterize_type = std::is_same_v<typename V::prerasterize_type, prerasterize_t<V>>;
static_assert(declares_its_prerasterize_type<Im>);
static_assert(declares_its_prerasterize_type<StridedView<float>>);
static_assert(declares_its_prerasterize_type<BufferView<float>>);
static_assert(declares_its_prerasterize_type<ImageViewRef<float>>);
static_assert(declares_its_prerasterize_type<Rotate90CWView<decltype(std::declval<Im>() * 2.0f)>>);
static_assert(declares_its_prerasterize_type<CropView<BufferView<float>>>);
static_assert(declares_its_prerasterize_type<decltype(std::declval<Im>() * 2.0f + std::declval<Im>())>);
static_assert(declares_its_prerasterize_type<EdgeExtensionView<Im, ZeroEdgeExtension>>);
static_assert(declares_its_prerasterize_type<SeparableFilterView<Im, ConstantEdgeExtension>>);
static_assert(declares_its_prerasterize_type<FilterView2D<Im, ConstantEdgeExtension>>);
static_assert(declares_its_prerasterize_type<ConvolutionView<Im, ConstantEdgeExtension>>);
static_assert(declares_its_prerasterize_type<FFTConvolutionView<Im, ConstantEdgeExtension>>);
static_assert(declares_its_prerasterize_type<EdgeMaskView<Im>>);
static_assert(declares_its_prerasterize_type<TransformView<Im, AffineTransform, BilinearInterpolation, ZeroEdgeExtension>>);
static_assert(declares_its_prerasterize_type<InterpolationView<Im, BicubicInterpolation, ConstantEdgeExtension>>);

ImageView<float> ramp(int32 cols, int32 rows) {
  ImageView<float> im(cols, rows);
  std::iota(im.begin(), im.end(), 0.0f);
  return im;
}

template <class A, class B> void expect_same(A const& a, B const& b) {
  ASSERT_EQ(a.cols(), b.cols());
  ASSERT_EQ(a.rows(), b.rows());
  ImageView<float> x = a, y = b;
  for (int32 j = 0; j < x.rows(); ++j)
    for (int32 i = 0; i < x.cols(); ++i) ASSERT_EQ(x(i, j), y(i, j)) << "at " << i << "," << j;
}

// ---- A BufferView has rows, not strides: the lazy paths --------------------------------------

TEST(ViewTraits, ManipulationsOfABufferView) {
  ImageView<float> const im = ramp(5, 3);
  BufferView<float> const whole = make_buffer_view(im, bounding_box(im));
  auto t = transpose(whole);
  static_assert(std::is_same_v<decltype(t), TransposeView<BufferView<float>>>);
  ASSERT_EQ(t.cols(), 3);
  ASSERT_EQ(t.rows(), 5);
  EXPECT_EQ(t(2, 4), im(4, 2));
  EXPECT_EQ(t(1, 0), 5.0f);
  expect_same(transpose(whole), transpose(im));
  expect_same(flip_vertical(whole), flip_vertical(im));
  expect_same(flip_horizontal(whole), flip_horizontal(im));
  expect_same(rotate_180(whole), rotate_180(im));
  expect_same(rotate_90_cw(whole), rotate_90_cw(im));
  expect_same(rotate_90_ccw(whole), rotate_90_ccw(im));
  expect_same(subsample(whole, 2), subsample(im, 2));
  ImageView<float> const rotated = rotate_90_cw(whole);  // rasterized through the lazy view
  EXPECT_EQ(rotated(0, 0), 10.0f);                        // the bottom-left pixel of im
  EXPECT_EQ(rotated(2, 4), 4.0f);                         // its top-right

  // A region held at (1, 1): a crop inside it reads only what it holds, in image coordinates.
  BufferView<float> const part = make_buffer_view(im * 2.0f, BBox2i(1, 1, 3, 2));
  auto c = crop(part, 2, 1, 2, 2);
  static_assert(std::is_same_v<decltype(c), CropView<BufferView<float>>>);
  EXPECT_EQ(c(0, 0), 2.0f * im(2, 1));
  EXPECT_EQ(c(1, 1), 2.0f * im(3, 2));
  ImageView<float> const cropped = crop(part, BBox2i(1, 1, 3, 2));
  expect_same(cropped, crop(im * 2.0f, 1, 1, 3, 2));
  expect_same(transpose(cropped), transpose(crop(part, BBox2i(1, 1, 3, 2))));
}

TEST(ViewTraits, TransformOfABufferView) {
  ImageView<float> const im = test::random_image(9, 7, 5);
  BufferView<float> const whole = make_buffer_view(im, bounding_box(im));
  // TransformView reads memory with strides directly, and prerasterizes any other child.
  expect_same(translate(whole, 1.25, -0.5), translate(im, 1.25, -0.5));
  expect_same(rotate(whole, 0.3, ConstantEdgeExtension()), rotate(im, 0.3, ConstantEdgeExtension()));
}

TEST(ViewTraits, FiltersReadRawRowsInPlace) {
  // A filter of a BufferView of its own pixel type reads the buffer's rows in place (no
  // copy), and gives the pixels the filter of the image gives.
  ImageView<float> const im = test::random_image(17, 11, 2);
  BufferView<float> const whole = make_buffer_view(im, bounding_box(im));
  expect_same(gaussian_filter(whole, 1.5), gaussian_filter(im, 1.5));
  expect_same(laplacian_filter(whole, ReflectEdgeExtension()), laplacian_filter(im, ReflectEdgeExtension()));
  ImageView<float> const f = crop(gaussian_filter(whole, 1.0), 3, 2, 6, 5);
  expect_same(f, crop(gaussian_filter(im, 1.0), 3, 2, 6, 5));
}

} // namespace
