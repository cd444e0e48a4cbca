// Transforming (warping) images (section 4.4): transform() with any functor of
// TransformFunctors.h or your own, and the usual shortcuts.
//
//   ImageView<float> a = translate(image, 10.5, -3);                 // zero edge, bilinear
//   ImageView<float> b = transform(image, HomographyTransform(H), ConstantEdgeExtension(),
//                                  BicubicInterpolation());
//   ImageView<float> c = resample(image, 0.5);                       // half size, anti-aliased
//   ImageView<float> d = rotate(image, M_PI / 6);                    // about the image centre
//   ImageView<float> e = resize(image, 640, 480);
//   BBox2i box = compute_transformed_bbox(image, TranslateTransform(100, 0));
//   ImageView<float> f = crop(translate(image, 100, 0), box);        // all the shifted pixels
//
// Conventions. Pixel centres are at integer coordinates, (0, 0) being the centre of the
// top-left pixel (as OpenCV). The output plane of a transform is the input's pixel space:
// transform(...) has the input's size, and crop() shows any part of it, negative
// coordinates included (figure 4.1).
//   - Default edge extension: ZeroEdgeExtension for transform(), translate() and rotate()
//     (what the spec gives translate, and transform(im, TranslateTransform) must equal it);
//     ConstantEdgeExtension for resample() and resize(), whose output covers the same
//     picture and should not darken at its borders. Default interpolation: bilinear.
//   - resample(im, f) scales about the centre of pixel (0, 0) (ResampleTransform: output
//     pixel x reads input x / f) into round(cols * f) x round(rows * f) pixels; resize(im,
//     cols, rows) aligns the pixel areas instead (input x = (x + 0.5) * in / out - 0.5, as
//     OpenCV's resize).
//   - Shrinking (a factor below 1 in resample or resize) first low-passes the input along
//     that axis with a tent kernel whose half-width is 1 / factor input pixels (a separable
//     triangle filter, normalized), so the result does not alias: a checkerboard at Nyquist
//     halved becomes its mean. Enlarging does not filter.
//   - rotate(im, angle[, center]): forward p -> R (p - c) + c with R = [cos -sin; sin cos]:
//     a positive angle turns +x towards +y, clockwise on screen (OpenCV's
//     getRotationMatrix2D turns counter-clockwise for positive angles). The default centre
//     is the image's, ((cols - 1) / 2, (rows - 1) / 2).
//   - compute_transformed_bbox returns the pixel box (BBox2i, max excluded, ready for
//     crop) from floor(min) to floor(max) + 1 of the forward images of the input's pixel
//     centres (every pixel; the _fast version only the perimeter ones).
#ifndef VW_IMAGE_TRANSFORM_H
#define VW_IMAGE_TRANSFORM_H

#include <vw/Image/BufferView.h>
#include <vw/Image/EdgeExtension.h>
#include <vw/Image/Interpolation.h>
#include <vw/Image/TransformFunctors.h>
#include <vw/Image/TransformView.h>

#include <cmath>
#include <vector>

namespace vw {

namespace detail {

/// The normalized tent weights, taps -r .. r, that low-pass before shrinking by `factor`
/// (just {1} when factor >= 1).
inline std::vector<float> antialias_kernel(double factor) {
  if (!(factor < 1)) return {1.0f};
  double const k = 1.0 / factor;  // half-width in input pixels
  int32 const r = int32(std::ceil(k)) - 1;
  std::vector<double> w(2 * r + 1);
  double sum = 0;
  for (int32 t = -r; t <= r; ++t) sum += w[t + r] = 1.0 - std::abs(t) / k;
  std::vector<float> out(w.size());
  for (std::size_t i = 0; i < w.size(); ++i) out[i] = float(w[i] / sum);
  return out;
}

/// The input low-passed (separably, tent kernels from antialias_kernel) for shrinking by
/// xfactor, yfactor, edge-extended by EdgeT while filtering. Same size as the input.
template <class ViewT, EdgeExtensionMode EdgeT> class AntiAliasView : public ImageViewBase<AntiAliasView<ViewT, EdgeT>> {
public:
  using pixel_type = typename ViewT::pixel_type;
  using result_type = pixel_type;
  using prerasterize_type = BufferView<pixel_type>;

  AntiAliasView(ViewT child, double xfactor, double yfactor)
      : m_child(std::move(child)), m_kx(antialias_kernel(xfactor)), m_ky(antialias_kernel(yfactor)) {}

  int32 cols() const { return m_child.cols(); }
  int32 rows() const { return m_child.rows(); }
  int32 planes() const { return m_child.planes(); }
  pixel_type operator()(int32 x, int32 y, int32 p = 0) const { return prerasterize(BBox2i(x, y, 1, 1))(x, y, p); }
  bool filters() const { return m_kx.size() > 1 || m_ky.size() > 1; }
  /// Reads its child at other positions than the pixel it computes (Aliasing.h).
  MemoryReads reads_memory(MemoryLayout const& dest) const { return reads_elsewhere(view_reads_memory(m_child, dest)); }

  /// The child region output region `out` reads (ViewTraits.h): out widened by the tent
  /// kernels' radii, mapped by the edge extension.
  BBox2i source_bbox(BBox2i const& out) const {
    if (out.empty()) return BBox2i();
    return EdgeExtensionView<ViewT, EdgeT>(m_child).source_bbox(widened(out));
  }

  prerasterize_type prerasterize(BBox2i const& bbox) const {
    using P = pixel_type;
    using F = InterpolationFloat_t<PixelChannelType_t<P>>;
    using FP = PixelChannelCast_t<P, F>;
    int32 const rx = int32(m_kx.size() / 2), ry = int32(m_ky.size() / 2);
    int32 const w = bbox.width(), h = bbox.height();
    BufferView<P> src = EdgeExtensionView<ViewT, EdgeT>(m_child).prerasterize(widened(bbox));
    if (rx == 0 && ry == 0) return src;
    ImageView<FP> tmp(w, h + 2 * ry, planes());
    ImageView<P> out = scratch_image<P>(w, h, planes());
    for (int32 p = 0; p < planes(); ++p) {
      for (int32 j = 0; j < h + 2 * ry; ++j) {
        P const* in = &src.buffer()(0, j, p);
        FP* t = &tmp(0, j, p);
        for (int32 i = 0; i < w; ++i) {
          FP s{};
          for (int32 k = 0; k <= 2 * rx; ++k) s = FP(s + FP(pixel_channel_cast<F>(in[i + k])) * m_kx[k]);
          t[i] = s;
        }
      }
      for (int32 j = 0; j < h; ++j) {
        P* o = &out(0, j, p);
        for (int32 i = 0; i < w; ++i) {
          FP s{};
          for (int32 k = 0; k <= 2 * ry; ++k) s = FP(s + tmp(i, j + k, p) * m_ky[k]);
          o[i] = round_pixel<P>(s);
        }
      }
    }
    return prerasterize_type(std::move(out), bbox.min().x(), bbox.min().y(), cols(), rows());
  }

private:
  BBox2i widened(BBox2i const& bbox) const {
    int32 const rx = int32(m_kx.size() / 2), ry = int32(m_ky.size() / 2);
    return BBox2i(bbox.min().x() - rx, bbox.min().y() - ry, bbox.width() + 2 * rx, bbox.height() + 2 * ry);
  }

  ViewT m_child;
  std::vector<float> m_kx, m_ky;
};

inline int32 scaled_size(int32 n, double factor) {
  double const s = std::round(double(n) * factor);
  if (!(s >= 0 && s < 2147483647.0)) vw_throw(ArgumentErr() << "resample: output size " << s << " out of range");
  return int32(s);
}

} // namespace detail

// ---- translate ----

/// image shifted by (dx, dy): out(x, y) = image(x - dx, y - dy), interpolated.
template <ImageViewConcept V, EdgeExtensionMode E, InterpolationMode I>
auto translate(V const& image, double dx, double dy, E edge, I interp) {
  return transform(image, TranslateTransform(dx, dy), edge, interp);
}
template <ImageViewConcept V, EdgeExtensionMode E> auto translate(V const& image, double dx, double dy, E edge) {
  return translate(image, dx, dy, edge, BilinearInterpolation());
}
template <ImageViewConcept V> auto translate(V const& image, double dx, double dy) {
  return translate(image, dx, dy, ZeroEdgeExtension(), BilinearInterpolation());
}

// ---- resample ----

/// image scaled by xfactor, yfactor about pixel (0, 0)'s centre, into round(cols * xfactor)
/// x round(rows * yfactor) pixels; low-passed first along the axes it shrinks.
template <ImageViewConcept V, EdgeExtensionMode E, InterpolationMode I>
TransformView<detail::AntiAliasView<V, E>, ResampleTransform, I, E>
resample(V const& image, double xfactor, double yfactor, E, I) {
  ResampleTransform const f(xfactor, yfactor);  // validates the factors
  return TransformView<detail::AntiAliasView<V, E>, ResampleTransform, I, E>(
      detail::AntiAliasView<V, E>(image, xfactor, yfactor), f, detail::scaled_size(image.cols(), xfactor),
      detail::scaled_size(image.rows(), yfactor));
}
template <ImageViewConcept V, EdgeExtensionMode E>
auto resample(V const& image, double xfactor, double yfactor, E edge) {
  return resample(image, xfactor, yfactor, edge, BilinearInterpolation());
}
template <ImageViewConcept V> auto resample(V const& image, double xfactor, double yfactor) {
  return resample(image, xfactor, yfactor, ConstantEdgeExtension(), BilinearInterpolation());
}
template <ImageViewConcept V> auto resample(V const& image, double factor) {
  return resample(image, factor, factor);
}

// ---- resize ----

/// image resampled to cols x rows, pixel areas aligned (corners to corners), low-passed
/// first along the axes it shrinks; constant edge extension.
template <ImageViewConcept V, InterpolationMode I>
TransformView<detail::AntiAliasView<V, ConstantEdgeExtension>, AffineTransform, I, ConstantEdgeExtension>
resize(V const& image, int32 cols, int32 rows, I) {
  if (cols <= 0 || rows <= 0 || image.cols() <= 0 || image.rows() <= 0)
    vw_throw(ArgumentErr() << "resize: sizes must be positive, not " << image.cols() << "x" << image.rows()
                           << " to " << cols << "x" << rows);
  double const fx = double(cols) / image.cols(), fy = double(rows) / image.rows();
  AffineTransform const f(Matrix2x2(fx, 0, 0, fy), Vector2(0.5 * fx - 0.5, 0.5 * fy - 0.5));
  using A = detail::AntiAliasView<V, ConstantEdgeExtension>;
  return TransformView<A, AffineTransform, I, ConstantEdgeExtension>(A(image, fx, fy), f, cols, rows);
}
template <ImageViewConcept V> auto resize(V const& image, int32 cols, int32 rows) {
  return resize(image, cols, rows, BilinearInterpolation());
}

// ---- rotate ----

/// image rotated by `angle` radians about `center` (+x towards +y), same size.
template <ImageViewConcept V, EdgeExtensionMode E, InterpolationMode I>
auto rotate(V const& image, double angle, Vector2 const& center, E edge, I interp) {
  double const c = std::cos(angle), s = std::sin(angle);
  Matrix2x2 const R(c, -s, s, c);
  Vector2 const b(center[0] - (c * center[0] - s * center[1]), center[1] - (s * center[0] + c * center[1]));
  return transform(image, AffineTransform(R, b), edge, interp);
}
template <ImageViewConcept V, EdgeExtensionMode E, InterpolationMode I>
auto rotate(V const& image, double angle, E edge, I interp) {
  return rotate(image, angle, Vector2((image.cols() - 1) / 2.0, (image.rows() - 1) / 2.0), edge, interp);
}
template <ImageViewConcept V, EdgeExtensionMode E>
auto rotate(V const& image, double angle, Vector2 const& center, E edge) {
  return rotate(image, angle, center, edge, BilinearInterpolation());
}
template <ImageViewConcept V, EdgeExtensionMode E> auto rotate(V const& image, double angle, E edge) {
  return rotate(image, angle, edge, BilinearInterpolation());
}
template <ImageViewConcept V> auto rotate(V const& image, double angle, Vector2 const& center) {
  return rotate(image, angle, center, ZeroEdgeExtension(), BilinearInterpolation());
}
template <ImageViewConcept V> auto rotate(V const& image, double angle) {
  return rotate(image, angle, ZeroEdgeExtension(), BilinearInterpolation());
}

// ---- bounding boxes ----

namespace detail {
inline BBox2i pixel_box_of(BBox2 const& b) {
  if (b.empty()) return BBox2i();
  auto cl = [](double v) { return int32(std::clamp(std::floor(v), -2e9, 2e9)); };
  return BBox2i(Vector2i(cl(b.min()[0]), cl(b.min()[1])), Vector2i(cl(b.max()[0]) + 1, cl(b.max()[1]) + 1));
}
} // namespace detail

/// The pixel box containing the forward images of all of image's pixel centres.
template <ImageViewConcept V, class T> BBox2i compute_transformed_bbox(V const& image, T const& func) {
  BBox2 b;
  for (int32 y = 0; y < image.rows(); ++y)
    for (int32 x = 0; x < image.cols(); ++x) {
      Vector2 const q = func.forward(Vector2(x, y));
      if (std::isfinite(q[0]) && std::isfinite(q[1])) b.grow(q);
    }
  return detail::pixel_box_of(b);
}

/// The same from the perimeter pixels only (equal when the perimeter maps to the
/// perimeter of the result, as for affine maps and homographies that keep the image in
/// front).
template <ImageViewConcept V, class T> BBox2i compute_transformed_bbox_fast(V const& image, T const& func) {
  BBox2 b;
  int32 const c = image.cols(), r = image.rows();
  if (c == 0 || r == 0) return BBox2i();
  auto add = [&](int32 x, int32 y) {
    Vector2 const q = func.forward(Vector2(x, y));
    if (std::isfinite(q[0]) && std::isfinite(q[1])) b.grow(q);
  };
  for (int32 x = 0; x < c; ++x) { add(x, 0); add(x, r - 1); }
  for (int32 y = 0; y < r; ++y) { add(0, y); add(c - 1, y); }
  return detail::pixel_box_of(b);
}

} // namespace vw

#endif // VW_IMAGE_TRANSFORM_H
