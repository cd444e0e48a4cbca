// The simple image algorithms of table 3.5 (section 3.3.2), and the reductions they rest on.
//
//   copy(im)                        deep copy into a new ImageView of the same pixel type
//   fill(im, value)                 sets every pixel of a writable view, in place
//   clamp(im[, low][, high])        lazy: each channel clamped to [low, high]
//   normalize(im[, low][, high])    each channel mapped linearly so the image spans [low, high]
//   threshold(im[, t][, low][, high]) lazy: each channel becomes high if > t, else low
//   grassfire(im)                   Manhattan distance of each pixel to the nearest zero pixel
//   blob_index(im)                  labels the 4- (or 8-) connected regions of valid pixels
//   bounding_box(im)                (0, 0, cols, rows), from ImageViewBase.h
//   nonzero_data_bounding_box(im)   the smallest box holding every non-zero pixel
//   image_blocks(im, w, h)          the image tiled by w x h boxes, in raster order
//   min_max_channel_values(im, lo, hi), sum_of_pixel_values(im), mean_pixel_value(im)
//   min_max_pixel_values(im, lo, hi)  the same per channel: lo and hi are pixels
//
// Defaults of the optional range arguments: low is 0 and high is ChannelRange<channel>::max()
// (1 for floating point, the numeric maximum for integers). With one optional value it is
// high (clamp(im, 0.5) clamps to [0, 0.5]); threshold's first optional value is t (default 0).
//
// Masked images (PixelMask): the per-channel functions act on the child's channels and keep
// each pixel's validity; the reductions (min/max, sum, mean) read only the valid pixels. A
// pixel is "zero" for grassfire and nonzero_data_bounding_box when it is invalid or when all
// the channels of its (unmasked) value are zero.
//
// Self-assignment is safe: im = normalize(im) runs in place (each output pixel reads only
// the same input pixel), im = flip_vertical(im) goes through a temporary (Aliasing.h).
#ifndef VW_IMAGE_ALGORITHMS_H
#define VW_IMAGE_ALGORITHMS_H

#include <vw/Core/Exception.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/ImageViewBase.h>
#include <vw/Image/PerPixelViews.h>
#include <vw/Image/PixelTypes.h>
#include <vw/Image/Rasterize.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstddef>
#include <limits>
#include <numeric>
#include <type_traits>
#include <utility>
#include <vector>

namespace vw {

namespace detail {

/// Calls f(i) for every channel index of the unmasked pixel type P.
template <class P, class F> constexpr void for_each_channel(F&& f) {
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    (f(I), ...);
  }(std::make_index_sequence<PixelNumChannels_v<UnmaskedPixelType_t<P>>>{});
}

/// True for a valid pixel whose unmasked value has a non-zero channel.
template <class P> constexpr bool is_nonzero_pixel(P const& p) {
  if (!is_valid(p)) return false;
  auto const& v = unmask(p);
  using U = std::remove_cvref_t<decltype(v)>;
  using Ch = PixelChannelType_t<U>;
  bool nonzero = false;
  for_each_channel<U>([&](std::size_t i) {
    nonzero = nonzero || compound_select_channel<Ch const&>(v, i) != Ch(0);
  });
  return nonzero;
}

/// The channel type of a view's pixels.
template <class V> using view_channel_t = PixelChannelType_t<view_pixel_t<V>>;

/// What sums of channels accumulate in: double, int64, uint64, complex<double>.
template <class T> struct AccumulatorChannel {
  using type = std::conditional_t<std::is_floating_point_v<T>, double,
                                  std::conditional_t<std::is_signed_v<T>, int64, uint64>>;
};
template <class T> struct AccumulatorChannel<std::complex<T>> { using type = std::complex<double>; };
template <> struct AccumulatorChannel<bool> { using type = uint64; };

/// A channel value converted to channel type Ch, rounded to nearest for integer channels.
/// Integer channels saturate at their numeric limits (so no out-of-range conversion).
template <class Ch> constexpr Ch round_channel(double v) {
  if constexpr (std::is_integral_v<Ch>) {
    double const r = std::floor(v + 0.5);
    if (!(r > double(std::numeric_limits<Ch>::lowest()))) return std::numeric_limits<Ch>::lowest();
    if (!(r < double(std::numeric_limits<Ch>::max()))) return std::numeric_limits<Ch>::max();
    return static_cast<Ch>(r);
  } else {
    return static_cast<Ch>(v);
  }
}

/// The channel range over the valid pixels; false when there is none.
template <class V, class Ch>
bool valid_channel_range(V const& view, Ch& lo, Ch& hi) {
  using U = UnmaskedPixelType_t<view_pixel_t<V>>;
  bool any = false;
  for_each_pixel(view, [&](auto const& px, int32, int32, int32) {
    if (!is_valid(px)) return;
    auto const& v = unmask(px);
    for_each_channel<U>([&](std::size_t i) {
      Ch const c = compound_select_channel<Ch const&>(v, i);
      if (!any) {
        lo = hi = c;
        any = true;
      } else {
        if (c < lo) lo = c;
        if (hi < c) hi = c;
      }
    });
  });
  return any;
}

/// Visits every pixel of a view (through prerasterize and rows) as f(pixel, x, y, p).
template <class V, class F> void for_each_pixel(V const& view, F&& f) {
  int32 const cols = view.cols(), rows = view.rows(), planes = view.planes();
  if (cols == 0 || rows == 0 || planes == 0) return;
  auto const src = view.prerasterize(BBox2i(0, 0, cols, rows));
  for (int32 p = 0; p < planes; ++p)
    for (int32 y = 0; y < rows; ++y) {
      auto const r = src.row(y, p);
      for (int32 x = 0; x < cols; ++x) f(r[x], x, y, p);
    }
}

} // namespace detail

// ---- copy and fill ------------------------------------------------------------------------

/// A deep copy of any view in a new ImageView of its pixel type (rasterized in parallel).
template <ImageViewConcept V> ImageView<view_pixel_t<V>> copy(V const& view) {
  ImageView<view_pixel_t<V>> result(view.cols(), view.rows(), view.planes());
  rasterize(view, result);
  return result;
}

/// Sets every pixel of a writable view (ImageView, StridedView, a crop or channel of one) to
/// value, converted to the view's pixel type. Takes temporaries:
/// `fill(select_channel(rgba, 3), 1.0)`.
template <class V, class T>
  requires WritableView<V>
void fill(V&& view, T const& value) {
  using P = view_pixel_t<V>;
  P const v = detail::convert_pixel_for_assignment<P>(value);
  int32 const cols = view.cols(), rows = view.rows(), planes = view.planes();
  for (int32 p = 0; p < planes; ++p)
    for (int32 y = 0; y < rows; ++y) {
      auto const r = view.row(y, p);
      for (int32 x = 0; x < cols; ++x) r[x] = v;
    }
}

// ---- clamp --------------------------------------------------------------------------------

/// Clamps each channel (of the child, for masks) to [low, high]; validity is kept.
template <class ChannelT> struct ChannelClampFunctor {
  ChannelT low, high;
  template <class P> constexpr P operator()(P const& p) const {
    return apply_per_pixel_channel(
        [this](auto const& c) -> PixelChannelType_t<P> {
          using C = PixelChannelType_t<P>;
          if (c < low) return static_cast<C>(low);
          if (high < c) return static_cast<C>(high);
          return c;
        },
        p);
  }
};

/// Lazy view: each channel clamped to [low, high].
template <ImageViewConcept V, class LowT, class HighT>
  requires Scalar<LowT> && Scalar<HighT>
auto clamp(V const& view, LowT low, HighT high) {
  using Ch = detail::view_channel_t<V>;
  return UnaryPerPixelView<V, ChannelClampFunctor<Ch>>(
      view, ChannelClampFunctor<Ch>{static_cast<Ch>(low), static_cast<Ch>(high)});
}
/// Lazy view: each channel clamped to [0, high].
template <ImageViewConcept V, class HighT>
  requires Scalar<HighT>
auto clamp(V const& view, HighT high) {
  return clamp(view, detail::view_channel_t<V>(0), high);
}
/// Lazy view: each channel clamped to [0, ChannelRange max].
template <ImageViewConcept V> auto clamp(V const& view) {
  using Ch = detail::view_channel_t<V>;
  return clamp(view, ChannelRange<Ch>::min(), ChannelRange<Ch>::max());
}

// ---- threshold ----------------------------------------------------------------------------

/// Each channel becomes high if it is greater than thresh, else low; validity is kept. The
/// threshold is held in the channel type for floating-point channels (threshold(im, 0.1) on
/// a float image compares with 0.1f) and in double for integer ones (127.5 on uint8 works).
template <class ChannelT> struct ChannelThresholdFunctor {
  using thresh_type = std::conditional_t<std::is_floating_point_v<ChannelT>, ChannelT, double>;
  thresh_type thresh;
  ChannelT low, high;
  template <class P> constexpr P operator()(P const& p) const {
    return apply_per_pixel_channel(
        [this](auto const& c) -> PixelChannelType_t<P> {
          return thresh < static_cast<thresh_type>(c) ? high : low;
        },
        p);
  }
};

/// Lazy view: each channel high where it exceeds thresh, low elsewhere.
template <ImageViewConcept V, class ThreshT, class LowT, class HighT>
  requires Scalar<ThreshT> && Scalar<LowT> && Scalar<HighT>
auto threshold(V const& view, ThreshT thresh, LowT low, HighT high) {
  using Ch = detail::view_channel_t<V>;
  using F = ChannelThresholdFunctor<Ch>;
  return UnaryPerPixelView<V, F>(
      view, F{static_cast<typename F::thresh_type>(thresh), static_cast<Ch>(low),
              static_cast<Ch>(high)});
}
/// Lazy view: 0 or high.
template <ImageViewConcept V, class ThreshT, class HighT>
  requires Scalar<ThreshT> && Scalar<HighT>
auto threshold(V const& view, ThreshT thresh, HighT high) {
  return threshold(view, thresh, detail::view_channel_t<V>(0), high);
}
/// Lazy view: 0 or ChannelRange max (`image = threshold(image, 0.5)` makes black and white).
template <ImageViewConcept V, class ThreshT>
  requires Scalar<ThreshT>
auto threshold(V const& view, ThreshT thresh) {
  return threshold(view, thresh, detail::view_channel_t<V>(0),
                   ChannelRange<detail::view_channel_t<V>>::max());
}
/// Lazy view: threshold 0, values 0 or ChannelRange max.
template <ImageViewConcept V> auto threshold(V const& view) {
  return threshold(view, detail::view_channel_t<V>(0));
}

// ---- reductions ---------------------------------------------------------------------------

/// The smallest and largest channel values over every channel of every valid pixel (for
/// masks: the child's channels of the valid pixels). ArgumentErr if there is no such pixel.
template <ImageViewConcept V, class MinT, class MaxT>
void min_max_channel_values(V const& view, MinT& min, MaxT& max) {
  using Ch = PixelChannelType_t<UnmaskedPixelType_t<view_pixel_t<V>>>;
  Ch lo{}, hi{};
  bool const any = detail::valid_channel_range(view, lo, hi);
  if (!any)
    vw_throw(ArgumentErr() << "min_max_channel_values: the image has no valid pixels");
  min = static_cast<MinT>(lo);
  max = static_cast<MaxT>(hi);
}

/// The component-wise smallest and largest pixel over the valid pixels (for masks: of the
/// children of the valid pixels): channel i of min is the least channel i. min and max are
/// the unmasked pixel type or anything it converts to (a PixelMask of it: valid).
/// ArgumentErr if there is no valid pixel.
template <ImageViewConcept V, class MinT, class MaxT>
void min_max_pixel_values(V const& view, MinT& min, MaxT& max) {
  using U = UnmaskedPixelType_t<view_pixel_t<V>>;
  using Ch = PixelChannelType_t<U>;
  U lo{}, hi{};
  bool any = false;
  detail::for_each_pixel(view, [&](auto const& px, int32, int32, int32) {
    if (!is_valid(px)) return;
    U const& v = detail::unmask(px);
    if (!any) {
      lo = hi = v;
      any = true;
      return;
    }
    detail::for_each_channel<U>([&](std::size_t i) {
      Ch const c = compound_select_channel<Ch const&>(v, i);
      Ch& l = compound_select_channel<Ch&>(lo, i);
      Ch& h = compound_select_channel<Ch&>(hi, i);
      if (c < l) l = c;
      if (h < c) h = c;
    });
  });
  if (!any) vw_throw(ArgumentErr() << "min_max_pixel_values: the image has no valid pixels");
  min = static_cast<MinT>(lo);
  max = static_cast<MaxT>(hi);
}

/// The number of valid pixels (all of them for an unmasked view), over all planes.
template <ImageViewConcept V> std::size_t count_valid_pixels(V const& view) {
  std::size_t n = 0;
  detail::for_each_pixel(view, [&](auto const& px, int32, int32, int32) { n += is_valid(px); });
  return n;
}

/// The sum of the valid pixels, channel by channel, as the unmasked pixel type with channels
/// of double (floating point), int64 (signed), uint64 (unsigned) or complex<double>.
template <ImageViewConcept V> auto sum_of_pixel_values(V const& view) {
  using U = UnmaskedPixelType_t<view_pixel_t<V>>;
  using Ch = PixelChannelType_t<U>;
  using Acc = typename detail::AccumulatorChannel<Ch>::type;
  using R = PixelChannelCast_t<U, Acc>;
  R sum{};
  detail::for_each_pixel(view, [&](auto const& px, int32, int32, int32) {
    if (!is_valid(px)) return;
    auto const& v = detail::unmask(px);
    detail::for_each_channel<U>([&](std::size_t i) {
      compound_select_channel<Acc&>(sum, i) += static_cast<Acc>(compound_select_channel<Ch const&>(v, i));
    });
  });
  return sum;
}

/// The mean of the valid pixels, as the unmasked pixel type with double (or complex<double>)
/// channels. ArgumentErr if there is no valid pixel.
template <ImageViewConcept V> auto mean_pixel_value(V const& view) {
  using U = UnmaskedPixelType_t<view_pixel_t<V>>;
  using Ch = PixelChannelType_t<U>;
  using D = std::conditional_t<std::is_same_v<typename detail::AccumulatorChannel<Ch>::type,
                                              std::complex<double>>,
                               std::complex<double>, double>;
  using Acc = typename detail::AccumulatorChannel<Ch>::type;
  using R = PixelChannelCast_t<U, D>;
  std::size_t const n = count_valid_pixels(view);
  if (n == 0) vw_throw(ArgumentErr() << "mean_pixel_value: the image has no valid pixels");
  auto const sum = sum_of_pixel_values(view);
  R mean{};
  detail::for_each_channel<U>([&](std::size_t i) {
    compound_select_channel<D&>(mean, i) =
        static_cast<D>(compound_select_channel<Acc const&>(sum, i)) / static_cast<double>(n);
  });
  return mean;
}

// ---- normalize ----------------------------------------------------------------------------

/// Maps each channel linearly from [old_low, old_high] to [new_low, new_high] (computed in
/// double; integer channels round to nearest). When old_low == old_high every channel
/// becomes new_low. Values outside the old range map outside the new one (no clamping).
template <class ChannelT> struct ChannelNormalizeFunctor {
  double old_low, scale, new_low;
  ChannelNormalizeFunctor(double old_lo, double old_hi, double new_lo, double new_hi)
      : old_low(old_lo), scale(old_hi == old_lo ? 0.0 : (new_hi - new_lo) / (old_hi - old_lo)),
        new_low(new_lo) {}
  template <class P> P operator()(P const& p) const {
    return apply_per_pixel_channel(
        [this](auto const& c) -> PixelChannelType_t<P> {
          return detail::round_channel<PixelChannelType_t<P>>((double(c) - old_low) * scale +
                                                              new_low);
        },
        p);
  }
};

/// Lazy view: each channel mapped from [old_low, old_high] to [new_low, new_high].
template <ImageViewConcept V, class A, class B, class C, class D>
  requires Scalar<A> && Scalar<B> && Scalar<C> && Scalar<D>
auto normalize(V const& view, A old_low, B old_high, C new_low, D new_high) {
  using F = ChannelNormalizeFunctor<detail::view_channel_t<V>>;
  return UnaryPerPixelView<V, F>(
      view, F(double(old_low), double(old_high), double(new_low), double(new_high)));
}

/// Scales and shifts the image so that its channel values span [low, high]. The minimum and
/// maximum are taken over all channels of all valid pixels together (so the channels of a
/// color image keep their relative balance), computed eagerly here by one pass over view;
/// the mapping itself is a lazy view. An image of one value maps to low; an image without
/// valid pixels is returned unchanged (identity mapping).
template <ImageViewConcept V, class LowT, class HighT>
  requires Scalar<LowT> && Scalar<HighT>
auto normalize(V const& view, LowT low, HighT high) {
  using Ch = PixelChannelType_t<UnmaskedPixelType_t<view_pixel_t<V>>>;
  Ch lo{}, hi{};
  if (detail::valid_channel_range(view, lo, hi))
    return normalize(view, double(lo), double(hi), low, high);
  return normalize(view, 0.0, 1.0, 0.0, 1.0);
}
/// normalize to [0, high].
template <ImageViewConcept V, class HighT>
  requires Scalar<HighT>
auto normalize(V const& view, HighT high) {
  return normalize(view, 0.0, double(high));
}
/// normalize to [0, ChannelRange max] (1 for floating point).
template <ImageViewConcept V> auto normalize(V const& view) {
  return normalize(view, 0.0, double(ChannelRange<detail::view_channel_t<V>>::max()));
}

// ---- grassfire ----------------------------------------------------------------------------

/// For every pixel, the 4-connected Manhattan distance (|dx| + |dy|) to the nearest zero
/// pixel, where every pixel outside the image counts as zero: zero pixels get 0, a non-zero
/// pixel on the image border at least 1. Each plane is processed on its own. Two raster
/// passes, linear time; the input is read once.
template <ImageViewConcept V> ImageView<int32> grassfire(V const& view) {
  int32 const cols = view.cols(), rows = view.rows(), planes = view.planes();
  ImageView<int32> result(cols, rows, planes);
  if (cols == 0 || rows == 0 || planes == 0) return result;
  auto const src = view.prerasterize(BBox2i(0, 0, cols, rows));
  for (int32 p = 0; p < planes; ++p) {
    // Forward: from the top and the left (outside counts as distance 0).
    for (int32 y = 0; y < rows; ++y) {
      auto const in = src.row(y, p);
      int32* const out = &result(0, y, p);
      int32 const* const up = y > 0 ? &result(0, y - 1, p) : nullptr;
      for (int32 x = 0; x < cols; ++x) {
        if (!detail::is_nonzero_pixel(in[x])) {
          out[x] = 0;
          continue;
        }
        int32 const from_up = up ? up[x] : 0;
        int32 const from_left = x > 0 ? out[x - 1] : 0;
        out[x] = std::min(from_up, from_left) + 1;
      }
    }
    // Backward: from the bottom and the right.
    for (int32 y = rows - 1; y >= 0; --y) {
      int32* const out = &result(0, y, p);
      int32 const* const down = y + 1 < rows ? &result(0, y + 1, p) : nullptr;
      for (int32 x = cols - 1; x >= 0; --x) {
        if (out[x] == 0) continue;
        int32 const from_down = down ? down[x] : 0;
        int32 const from_right = x + 1 < cols ? out[x + 1] : 0;
        out[x] = std::min(out[x], std::min(from_down, from_right) + 1);
      }
    }
  }
  return result;
}

// ---- blob_index ---------------------------------------------------------------------------

namespace detail {
/// Union-find over provisional labels (1-based; parent[0] unused), roots the smallest label.
struct LabelForest {
  std::vector<uint32> parent{0};
  uint32 make() {
    parent.push_back(uint32(parent.size()));
    return uint32(parent.size() - 1);
  }
  uint32 find(uint32 a) {
    uint32 root = a;
    while (parent[root] != root) root = parent[root];
    while (parent[a] != root) {
      uint32 const next = parent[a];
      parent[a] = root;
      a = next;
    }
    return root;
  }
  uint32 unite(uint32 a, uint32 b) {
    a = find(a);
    b = find(b);
    if (a == b) return a;
    if (b < a) std::swap(a, b);
    parent[b] = a;
    return a;
  }
};
} // namespace detail

/// Labels the connected regions of valid pixels (is_valid: the PixelMask validity; every
/// pixel of an unmasked view is valid) 1..N in the raster order of each region's first
/// pixel; invalid pixels get 0. connectivity is 4 (edge neighbours, the default) or 8 (edge
/// and corner neighbours); ArgumentErr otherwise. Each plane is labelled on its own, from 1.
/// The number of regions of the last plane goes to *num_blobs when given. Union-find, two
/// passes, near-linear time.
template <ImageViewConcept V>
ImageView<uint32> blob_index(V const& view, int connectivity = 4, uint32* num_blobs = nullptr) {
  if (connectivity != 4 && connectivity != 8)
    vw_throw(ArgumentErr() << "blob_index: connectivity must be 4 or 8, not " << connectivity);
  int32 const cols = view.cols(), rows = view.rows(), planes = view.planes();
  ImageView<uint32> labels(cols, rows, planes);
  if (num_blobs) *num_blobs = 0;
  if (cols == 0 || rows == 0 || planes == 0) return labels;
  auto const src = view.prerasterize(BBox2i(0, 0, cols, rows));
  bool const eight = connectivity == 8;
  for (int32 p = 0; p < planes; ++p) {
    detail::LabelForest forest;
    for (int32 y = 0; y < rows; ++y) {
      auto const in = src.row(y, p);
      uint32* const out = &labels(0, y, p);
      uint32 const* const up = y > 0 ? &labels(0, y - 1, p) : nullptr;
      for (int32 x = 0; x < cols; ++x) {
        if (!is_valid(in[x])) {
          out[x] = 0;
          continue;
        }
        uint32 label = 0;
        auto join = [&](uint32 n) {
          if (n == 0) return;
          label = label == 0 ? forest.find(n) : forest.unite(label, n);
        };
        if (x > 0) join(out[x - 1]);
        if (up) {
          join(up[x]);
          if (eight) {
            if (x > 0) join(up[x - 1]);
            if (x + 1 < cols) join(up[x + 1]);
          }
        }
        out[x] = label ? label : forest.make();
      }
    }
    // Final labels in order of first appearance: the first pixel of a region carries the
    // region's smallest provisional label, which is its root.
    std::vector<uint32> final_label(forest.parent.size(), 0);
    uint32 next = 0;
    for (int32 y = 0; y < rows; ++y) {
      uint32* const out = &labels(0, y, p);
      for (int32 x = 0; x < cols; ++x) {
        if (out[x] == 0) continue;
        uint32 const root = forest.find(out[x]);
        if (final_label[root] == 0) final_label[root] = ++next;
        out[x] = final_label[root];
      }
    }
    if (num_blobs) *num_blobs = next;
  }
  return labels;
}

// ---- boxes --------------------------------------------------------------------------------

/// The smallest box holding every non-zero pixel (valid, with a non-zero channel) of any
/// plane; an empty BBox2i() when there is none.
template <ImageViewConcept V> BBox2i nonzero_data_bounding_box(V const& view) {
  int32 x0 = view.cols(), y0 = view.rows(), x1 = -1, y1 = -1;
  detail::for_each_pixel(view, [&](auto const& px, int32 x, int32 y, int32) {
    if (!detail::is_nonzero_pixel(px)) return;
    x0 = std::min(x0, x);
    x1 = std::max(x1, x);
    y0 = std::min(y0, y);
    y1 = std::max(y1, y);
  });
  if (x1 < 0) return BBox2i();
  return BBox2i(x0, y0, x1 - x0 + 1, y1 - y0 + 1);
}

/// The image tiled by block_width x block_height boxes, row of blocks by row of blocks from
/// the top left; the blocks of the last column and row are cropped to the image. An empty
/// image gives no blocks; a non-positive block size is an ArgumentErr.
template <ImageViewConcept V>
std::vector<BBox2i> image_blocks(V const& view, int32 block_width, int32 block_height) {
  if (block_width <= 0 || block_height <= 0)
    vw_throw(ArgumentErr() << "image_blocks: block size " << block_width << "x" << block_height
                           << " is not positive");
  int32 const cols = view.cols(), rows = view.rows();
  std::vector<BBox2i> blocks;
  if (cols <= 0 || rows <= 0) return blocks;
  blocks.reserve(std::size_t((cols + block_width - 1) / block_width) *
                 std::size_t((rows + block_height - 1) / block_height));
  for (int32 y = 0; y < rows; y += std::min(block_height, rows - y))
    for (int32 x = 0; x < cols; x += std::min(block_width, cols - x))
      blocks.emplace_back(x, y, std::min(block_width, cols - x), std::min(block_height, rows - y));
  return blocks;
}

} // namespace vw

#endif // VW_IMAGE_ALGORITHMS_H
