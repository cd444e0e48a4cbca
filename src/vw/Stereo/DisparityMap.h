// Working with disparity maps (guide §12.1, table 12.1). A disparity map is an
// ImageView<PixelMask<Vector2f>>: left(x, y) matches right(x + dx, y + dy), invalid where the
// correlation failed. Every function takes any view of PixelMask<Vector<T, 2>> pixels (a
// DiskImageView of a -D.tif too) and, except get_disparity_range, returns a lazy view, so
//
//   ImageView<PixelMask<Vector2f>> d = disparity_clean_up(disparity_mask(raw, lmask, rmask), 3, 3, 1.0, 0.5);
//
// is computed tile by tile in parallel, each tile reading only the input it needs.
//
//   get_disparity_range(d)                     BBox2 of the valid (dx, dy): min and max corners
//   missing_pixel_image(d)                     RGB8: valid (200, 200, 200), invalid (255, 0, 0)
//   disparity_mask(d, lmask, rmask)            invalid where lmask is 0, or where (x, y) + d
//                                              (rounded) is outside rmask or rmask is 0 there
//   disparity_range_mask(d, min, max)          invalid where dx or dy leaves [min, max]
//   remove_outliers(d, h, v, pix_thr, rej_thr) invalid unless at least the share rej_thr of the
//                                              (2h+1) x (2v+1) window is valid and within pix_thr
//                                              of the pixel in both components (outside: invalid)
//   disparity_clean_up(d, h, v, pix, rej)      remove_outliers, then remove_outliers(1, 1, 1.0, 0.75)
//   clean_up(d, h, v[, pix = 1, rej = 0.75])   the guide's name for the same
//   std_dev_image(image, w, h[, edge])         local standard deviation of an image (contrast)
//   transform_disparities(d, T)                d' = T.reverse((x, y) + d) - (x, y)
//
// Bad arguments are an ArgumentErr naming the function.
#ifndef VW_STEREO_DISPARITYMAP_H
#define VW_STEREO_DISPARITYMAP_H

#include <vw/Core/Exception.h>
#include <vw/Core/ScratchArena.h>
#include <vw/Core/ThreadPool.h>
#include <vw/Image/BufferView.h>
#include <vw/Image/Algorithms.h>
#include <vw/Image/EdgeExtension.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/ImageViewBase.h>
#include <vw/Image/PerPixelAccessorViews.h>
#include <vw/Image/PerPixelViews.h>
#include <vw/Image/PixelTypes.h>
#include <vw/Math/BBox.h>
#include <vw/Math/Vector.h>

#include <cmath>
#include <concepts>
#include <type_traits>
#include <utility>
#include <vector>

namespace vw {
namespace stereo {

/// A view of disparities: PixelMask<Vector<T, 2>> pixels.
template <class V>
concept DisparityView = ImageViewConcept<V> && IsMasked_v<view_pixel_t<V>> &&
                        PixelNumChannels_v<UnmaskedPixelType_t<view_pixel_t<V>>> == 2 &&
                        IsCompound_v<UnmaskedPixelType_t<view_pixel_t<V>>>;

namespace detail {
/// The argument checks, each an ArgumentErr naming `what` (DisparityMap.cc).
void check_same_size(char const* what, int32 cols, int32 rows, int32 mask_cols, int32 mask_rows);
void check_range(char const* what, Vector2f const& min, Vector2f const& max);
void check_outlier_args(int32 half_h, int32 half_v, double pix_thr, double rej_thr);
void check_kernel(char const* what, int32 kern_w, int32 kern_h);

/// The pixel of missing_pixel_image.
PixelRGB<uint8> missing_pixel_color(bool valid);

/// Keeps a valid disparity when at least rej_thr of its window agrees with it.
struct RemoveOutliersFunc {
  int32 half_h, half_v;
  double pix_thr, rej_thr;
  BBox2i work_area() const { return BBox2i(-half_h, -half_v, 2 * half_h + 1, 2 * half_v + 1); }
  template <class AccT> auto operator()(AccT acc) const {
    auto center = *acc;
    if (!is_valid(center)) return center;
    auto const c = center.child();
    int32 agree = 0;
    for (int32 dy = -half_v; dy <= half_v; ++dy) {
      AccT a = acc;
      a.advance(-half_h, dy);
      for (int32 dx = -half_h; dx <= half_h; ++dx, a.next_col()) {
        auto const n = *a;
        agree += is_valid(n) && std::abs(double(n.child()[0]) - double(c[0])) <= pix_thr &&
                 std::abs(double(n.child()[1]) - double(c[1])) <= pix_thr;
      }
    }
    double const size = double(2 * half_h + 1) * double(2 * half_v + 1);
    if (double(agree) / size < rej_thr) center.invalidate();
    return center;
  }
};

/// std_dev_image's view: the window sums of v and v^2 are separable, so each pixel costs
/// kern_w + kern_h reads of column sums instead of kern_w x kern_h. Every sum is taken in a
/// fixed order (down a column, then across the column sums) whatever the tile, so pixels do
/// not depend on the tiling, and operator() gives the rasterized value. Sums are in double:
/// exact for 8- and 16-bit images; the variance (s2 - s1^2 / n) / (n - 1) is clamped at 0.
template <class ViewT> class StdDevView : public ImageViewBase<StdDevView<ViewT>> {
  using Ch = PixelChannelType_t<view_pixel_t<ViewT>>;

public:
  using pixel_type = float;
  using result_type = float;
  using prerasterize_type = BufferView<float>;

  StdDevView(ViewT extended, int32 kern_w, int32 kern_h) : m_v(std::move(extended)), m_w(kern_w), m_h(kern_h) {}

  int32 cols() const { return m_v.cols(); }
  int32 rows() const { return m_v.rows(); }
  int32 planes() const { return m_v.planes(); }

  float operator()(int32 x, int32 y, int32 p = 0) const {
    double s1 = 0, s2 = 0;
    for (int32 i = 0; i < m_w; ++i) {
      double c1 = 0, c2 = 0;
      for (int32 j = 0; j < m_h; ++j) {
        double const v = value(m_v(x - m_w / 2 + i, y - m_h / 2 + j, p));
        c1 += v;
        c2 += v * v;
      }
      s1 += c1;
      s2 += c2;
    }
    return finish(s1, s2);
  }

  /// The input pixels `out` reads: out grown by the window.
  BBox2i source_bbox(BBox2i const& out) const {
    if (out.empty()) return BBox2i();
    return BBox2i(out.min().x() - m_w / 2, out.min().y() - m_h / 2, out.width() + m_w - 1, out.height() + m_h - 1);
  }

  prerasterize_type prerasterize(BBox2i const& bbox) const {
    ImageView<float> out = vw::detail::scratch_image<float>(bbox.width(), bbox.height(), planes());
    if (!bbox.empty()) {
      BBox2i const need = source_bbox(bbox);
      auto const src = make_buffer_view(m_v, need);
      int32 const n = need.width();
      ScratchArray<double> c1{std::size_t(n)}, c2{std::size_t(n)};
      for (int32 p = 0; p < planes(); ++p)
        for (int32 j = 0; j < bbox.height(); ++j) {
          int32 const y = bbox.min().y() + j;
          for (int32 k = 0; k < n; ++k) c1[k] = c2[k] = 0;
          for (int32 r = 0; r < m_h; ++r) {
            auto const row = src.row(y - m_h / 2 + r, p);
            for (int32 k = 0; k < n; ++k) {
              double const v = value(row[need.min().x() + k]);
              c1[k] += v;
              c2[k] += v * v;
            }
          }
          float* const o = &out(0, j, p);
          for (int32 i = 0; i < bbox.width(); ++i) {
            double s1 = 0, s2 = 0;
            for (int32 k = i; k < i + m_w; ++k) {
              s1 += c1[k];
              s2 += c2[k];
            }
            o[i] = finish(s1, s2);
          }
        }
    }
    return prerasterize_type(std::move(out), bbox.min().x(), bbox.min().y(), cols(), rows());
  }

  MemoryReads reads_memory(MemoryLayout const& dest) const { return reads_elsewhere(view_reads_memory(m_v, dest)); }

private:
  template <class P> static double value(P const& px) { return double(compound_select_channel<Ch>(px, 0)); }
  float finish(double s1, double s2) const {
    double const n = double(m_w) * double(m_h);
    if (n < 2) return 0.0f;
    double const var = (s2 - s1 * s1 / n) / (n - 1);
    return var > 0 ? float(std::sqrt(var)) : 0.0f;
  }

  ViewT m_v;
  int32 m_w, m_h;
};
}  // namespace detail

/// The bounding box of the valid disparities: min() is the smallest (dx, dy), max() the
/// largest, component by component. An empty BBox2() when no pixel is valid. Read in bands
/// of rows in parallel, so a map on disk is never held whole.
template <DisparityView V> BBox2 get_disparity_range(V const& disparity) {
  constexpr int32 band = 128;
  int32 const cols = disparity.cols(), rows = disparity.rows();
  std::vector<BBox2> ranges(std::size_t(rows > 0 ? (rows + band - 1) / band : 0));
  parallel_for(ranges.size(), [&](std::size_t k) {
    BBox2i const b(0, int32(k) * band, cols, std::min(band, rows - int32(k) * band));
    auto const src = disparity.prerasterize(b);
    BBox2 r;
    for (int32 y = b.min().y(); y < b.max().y(); ++y) {
      auto const row = src.row(y, 0);
      for (int32 x = 0; x < cols; ++x) {
        auto const p = row[x];
        if (is_valid(p)) r.grow(Vector2(double(p.child()[0]), double(p.child()[1])));
      }
    }
    ranges[k] = r;
  });
  BBox2 range;
  for (BBox2 const& r : ranges)
    if (!r.empty()) range.grow(r);
  return range;
}

/// Where the disparity map has values: valid pixels (200, 200, 200), invalid (255, 0, 0).
template <DisparityView V> auto missing_pixel_image(V const& disparity) {
  return per_pixel_filter(disparity, [](view_pixel_t<V> const& p) { return detail::missing_pixel_color(is_valid(p)); });
}

/// A disparity map invalid where the left mask is 0 at (x, y), or where the match (x, y) + d,
/// rounded to the nearest pixel, is outside the right mask or has 0 there. The masks are
/// single-channel (uint8: non-zero valid); lmask has the disparity's size, rmask the right
/// image's. Lazy; the right mask is read where the disparities point.
template <class DispT, class LMaskT, class RMaskT>
class DisparityMaskView : public ImageViewBase<DisparityMaskView<DispT, LMaskT, RMaskT>> {
public:
  using pixel_type = view_pixel_t<DispT>;
  using result_type = pixel_type;
  using prerasterize_type = DisparityMaskView<prerasterize_t<DispT>, prerasterize_t<LMaskT>, RMaskT>;

  DisparityMaskView(DispT d, LMaskT lmask, RMaskT rmask)
      : m_d(std::move(d)), m_l(std::move(lmask)), m_r(std::move(rmask)) {
    detail::check_same_size("disparity_mask", m_d.cols(), m_d.rows(), m_l.cols(), m_l.rows());
  }

  int32 cols() const { return m_d.cols(); }
  int32 rows() const { return m_d.rows(); }
  int32 planes() const { return 1; }
  pixel_type operator()(int32 x, int32 y, int32 = 0) const { return masked(m_d(x, y), m_l(x, y), x, y); }

  prerasterize_type prerasterize(BBox2i const& bbox) const {
    return prerasterize_type(m_d.prerasterize(bbox), m_l.prerasterize(bbox), m_r);
  }
  /// The disparity and left mask pixel for pixel, the right mask anywhere.
  MemoryReads reads_memory(MemoryLayout const& dest) const {
    return view_reads_memory(m_d, dest) | view_reads_memory(m_l, dest) | reads_elsewhere(view_reads_memory(m_r, dest));
  }

private:
  template <class MaskPx> pixel_type masked(pixel_type p, MaskPx const& l, int32 x, int32 y) const {
    if (!is_valid(p)) return p;
    using LCh = PixelChannelType_t<MaskPx>;
    if (compound_select_channel<LCh>(l, 0) == LCh(0)) {
      p.invalidate();
      return p;
    }
    double const rx = std::round(double(x) + double(p.child()[0])), ry = std::round(double(y) + double(p.child()[1]));
    if (!(rx >= 0 && ry >= 0 && rx < double(m_r.cols()) && ry < double(m_r.rows()))) {
      p.invalidate();
      return p;
    }
    auto const r = m_r(int32(rx), int32(ry));
    using RCh = PixelChannelType_t<std::remove_cvref_t<decltype(r)>>;
    if (compound_select_channel<RCh>(r, 0) == RCh(0)) p.invalidate();
    return p;
  }

  DispT m_d;
  LMaskT m_l;
  RMaskT m_r;
};

template <DisparityView D, ImageViewConcept L, ImageViewConcept R>
DisparityMaskView<D, L, R> disparity_mask(D const& disparity, L const& left_mask, R const& right_mask) {
  return DisparityMaskView<D, L, R>(disparity, left_mask, right_mask);
}

/// Invalid where dx is outside [min.x, max.x] or dy outside [min.y, max.y] (ends included).
/// ArgumentErr if min exceeds max or either is not finite.
template <DisparityView V> auto disparity_range_mask(V const& disparity, Vector2f const& min, Vector2f const& max) {
  detail::check_range("disparity_range_mask", min, max);
  return per_pixel_filter(disparity, [min, max](view_pixel_t<V> p) {
    auto const& c = p.child();
    if (!(c[0] >= min[0] && c[0] <= max[0] && c[1] >= min[1] && c[1] <= max[1])) p.invalidate();
    return p;
  });
}

/// An erosion of disparity noise: a valid pixel stays valid when at least the share rej_thr
/// of its (2 half_h + 1) x (2 half_v + 1) window (the pixel included, pixels beyond the image
/// counting as invalid) is valid and within pix_thr of it in both dx and dy. ArgumentErr for
/// half sizes <= 0, pix_thr < 0 or rej_thr outside [0, 1].
template <DisparityView V>
auto remove_outliers(V const& disparity, int32 half_h, int32 half_v, double pix_thr, double rej_thr) {
  detail::check_outlier_args(half_h, half_v, pix_thr, rej_thr);
  return per_pixel_accessor_filter(edge_extend(disparity, ZeroEdgeExtension()),
                                   detail::RemoveOutliersFunc{half_h, half_v, pix_thr, rej_thr});
}

/// remove_outliers(d, half_h, half_v, pix_thr, rej_thr), then remove_outliers(·, 1, 1, 1.0,
/// 0.75) for the single pixels left standing.
template <DisparityView V>
auto disparity_clean_up(V const& disparity, int32 half_h, int32 half_v, double pix_thr, double rej_thr) {
  return remove_outliers(remove_outliers(disparity, half_h, half_v, pix_thr, rej_thr), 1, 1, 1.0, 0.75);
}

/// The guide's clean_up: disparity_clean_up with (Proposed) defaults pix_thr 1, rej_thr 0.75.
template <DisparityView V>
auto clean_up(V const& disparity, int32 half_h, int32 half_v, double pix_thr = 1.0, double rej_thr = 0.75) {
  return disparity_clean_up(disparity, half_h, half_v, pix_thr, rej_thr);
}

/// The local contrast of a single-channel image: the unbiased standard deviation (the square
/// root of the variance with n - 1) of the kern_w x kern_h window around each pixel (offsets
/// -kern_w/2 .. kern_w - 1 - kern_w/2), beyond the edges extended by `edge` (zeros by
/// default). Float pixels; threshold it to invalidate disparities of flat areas. ArgumentErr
/// for non-positive kernel sizes.
template <ImageViewConcept V, EdgeExtensionMode EdgeT = ZeroEdgeExtension>
auto std_dev_image(V const& image, int32 kern_w, int32 kern_h, EdgeT edge = EdgeT()) {
  static_assert(PixelNumChannels_v<view_pixel_t<V>> == 1, "std_dev_image takes single-channel images");
  detail::check_kernel("std_dev_image", kern_w, kern_h);
  using E = EdgeExtensionView<V, EdgeT>;
  return detail::StdDevView<E>(edge_extend(image, edge), kern_w, kern_h);
}

/// A transform functor: anything with Vector2 reverse(Vector2) (TransformFunctors.h).
template <class T>
concept ReverseTransform = requires(T const& t, Vector2 const& p) {
  { t.reverse(p) } -> std::convertible_to<Vector2>;
};

/// The disparity against the original right image of a map correlated against
/// transform(right, T): d' = T.reverse((x, y) + d) - (x, y). Invalid pixels stay invalid; a
/// valid one whose reverse is not finite becomes invalid.
template <DisparityView V, ReverseTransform T> auto transform_disparities(V const& disparity, T const& trans) {
  using P = view_pixel_t<V>;
  using C = PixelChannelType_t<UnmaskedPixelType_t<P>>;
  return binary_per_pixel_filter(disparity, PixelIndexView(disparity), [trans](P p, Vector2 const& xy) {
    if (!is_valid(p)) return p;
    Vector2 const r = trans.reverse(Vector2(xy[0] + double(p.child()[0]), xy[1] + double(p.child()[1])));
    p.child()[0] = C(r[0] - xy[0]);
    p.child()[1] = C(r[1] - xy[1]);
    if (!std::isfinite(r[0]) || !std::isfinite(r[1])) p.invalidate();
    return p;
  });
}

}  // namespace stereo
}  // namespace vw

#endif  // VW_STEREO_DISPARITYMAP_H
