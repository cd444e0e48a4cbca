// Transform functors (table 4.8): each maps output pixel positions to input ones
// (reverse(), what transform() needs) and, when it can, input to output (forward(), what
// compute_transformed_bbox needs). Pixel centres are at integer coordinates, (0, 0) being the
// centre of the top-left pixel, as in OpenCV.
//
//   struct Shear : TransformBase<Shear> {                 // a transform of your own
//     Vector2 reverse(Vector2 const& p) const { return Vector2(p[0] - 0.3 * p[1], p[1]); }
//   };                                                    // forward() throws NoImplErr
//   ImageView<float> out = transform(image, Shear());
//
//   TranslateTransform(dx, dy)          out(x, y) = in(x - dx, y - dy)
//   AffineTransform(A, b)               forward p -> A p + b
//   HomographyTransform(H)              forward p -> H p (homogeneous); reverse through H^-1
//   ResampleTransform(xf, yf)           forward p -> (xf p.x, yf p.y): about pixel (0, 0)'s centre
//   PointLookupTransform(table)         reverse p -> table(p) (an image of Vector2)
//   PointOffsetTransform(offsets)       reverse p -> p + offsets(p)
//   RadialTransformAdaptor(f, image)    f works in polar coordinates (r, theta) about the
//                                       image centre, r = 1 at the distance to the left edge
//
// Besides forward and reverse, a functor may provide reverse_row (the reverse of a run of
// pixels of one row: the affine ones compute it without per-pixel divisions or calls) and
// reverse_bbox (the region of input positions a box of output pixels reads: exact from the
// corners for the affine ones, sampled otherwise). TransformBase gives defaults for both.
#ifndef VW_IMAGE_TRANSFORMFUNCTORS_H
#define VW_IMAGE_TRANSFORMFUNCTORS_H

#include <vw/Core/Exception.h>
#include <vw/Core/ScratchArena.h>
#include <vw/Image/ImageView.h>
#include <vw/Math/BBox.h>
#include <vw/Math/Matrix.h>
#include <vw/Math/Vector.h>

#include <algorithm>
#include <cmath>
#include <vector>
#include <limits>

namespace vw {

/// Base of transform functors. Derived classes define reverse() (and forward() when they
/// can); the missing ones throw NoImplErr.
template <class ImplT> struct TransformBase {
  ImplT const& impl() const { return static_cast<ImplT const&>(*this); }

  Vector2 forward(Vector2 const&) const {
    vw_throw(NoImplErr() << "forward() is not implemented for this transform");
  }
  Vector2 reverse(Vector2 const&) const {
    vw_throw(NoImplErr() << "reverse() is not implemented for this transform");
  }

  /// sx[i], sy[i] = reverse((x0 + i, y)) for i < n.
  void reverse_row(int32 x0, int32 y, int32 n, double* sx, double* sy) const {
    for (int32 i = 0; i < n; ++i) {
      Vector2 const s = impl().reverse(Vector2(double(x0 + i), double(y)));
      sx[i] = s[0];
      sy[i] = s[1];
    }
  }

  /// A box (real, max included) of the input positions the pixels of `out` map to, from the
  /// reverse of the pixels on its perimeter and on a grid inside it (non-finite ones are
  /// skipped). transform() reads any position outside it correctly, only more slowly.
  BBox2 reverse_bbox(BBox2i const& out) const {
    BBox2 b;
    if (out.empty()) return b;
    int32 const x0 = out.min().x(), y0 = out.min().y(), x1 = out.max().x() - 1, y1 = out.max().y() - 1;
    auto grow = [&b](double x, double y) {
      if (std::isfinite(x) && std::isfinite(y)) b.grow(Vector2(x, y));
    };
    auto add = [&](int32 x, int32 y) {
      Vector2 const s = impl().reverse(Vector2(double(x), double(y)));
      grow(s[0], s[1]);
    };
    // The top and bottom rows through reverse_row, which functors may compute fast.
    std::size_t const w = std::size_t(x1 - x0 + 1);
    ScratchArray<double> const sx_row(w), sy_row(w);  // Core/ScratchArena.h
    for (int32 y : {y0, y1}) {
      impl().reverse_row(x0, y, int32(w), sx_row.data(), sy_row.data());
      for (std::size_t i = 0; i < w; ++i) grow(sx_row[i], sy_row[i]);
    }
    for (int32 y = y0; y <= y1; ++y) { add(x0, y); add(x1, y); }
    int32 const sx = std::max<int32>(1, (x1 - x0) / 16), sy = std::max<int32>(1, (y1 - y0) / 16);
    for (int32 y = y0; y <= y1; y += sy)
      for (int32 x = x0; x <= x1; x += sx) add(x, y);
    return b;
  }

  /// The forward image of the real box `in` (its corners and edges sampled; NoImplErr
  /// without forward()).
  BBox2 forward_bbox(BBox2 const& in) const {
    BBox2 b;
    if (in.empty()) return b;
    for (int k = 0; k <= 16; ++k) {
      double const t = k / 16.0;
      double const x = in.min()[0] + t * in.width(), y = in.min()[1] + t * in.height();
      for (Vector2 const& p : {Vector2(x, in.min()[1]), Vector2(x, in.max()[1]),
                               Vector2(in.min()[0], y), Vector2(in.max()[0], y)}) {
        Vector2 const q = impl().forward(p);
        if (std::isfinite(q[0]) && std::isfinite(q[1])) b.grow(q);
      }
    }
    return b;
  }

protected:
  TransformBase() = default;
};

/// p -> p + (dx, dy).
class TranslateTransform : public TransformBase<TranslateTransform> {
public:
  TranslateTransform(double dx, double dy) : m_dx(dx), m_dy(dy) {}
  Vector2 forward(Vector2 const& p) const { return Vector2(p[0] + m_dx, p[1] + m_dy); }
  Vector2 reverse(Vector2 const& p) const { return Vector2(p[0] - m_dx, p[1] - m_dy); }
  void reverse_row(int32 x0, int32 y, int32 n, double* sx, double* sy) const {
    double const ry = double(y) - m_dy;
    for (int32 i = 0; i < n; ++i) {
      sx[i] = double(x0 + i) - m_dx;
      sy[i] = ry;
    }
  }
  BBox2 reverse_bbox(BBox2i const& out) const {
    if (out.empty()) return BBox2();
    return BBox2(Vector2(out.min().x() - m_dx, out.min().y() - m_dy),
                 Vector2(out.max().x() - 1 - m_dx, out.max().y() - 1 - m_dy));
  }

private:
  double m_dx, m_dy;
};

/// p -> H p in homogeneous coordinates (H(2, 2) need not be 1). reverse() uses H^-1; a
/// singular H is an ArgumentErr. Where the homogeneous w of a reverse is 0 the position is
/// infinite and the output pixel is zero.
class HomographyTransform : public TransformBase<HomographyTransform> {
public:
  explicit HomographyTransform(Matrix3x3 const& H) : m_fwd(H) {
    double const scale = std::max({std::abs(H(0, 0)), std::abs(H(0, 1)), std::abs(H(0, 2)),
                                   std::abs(H(1, 0)), std::abs(H(1, 1)), std::abs(H(1, 2)),
                                   std::abs(H(2, 0)), std::abs(H(2, 1)), std::abs(H(2, 2))});
    double const det = H(0, 0) * (H(1, 1) * H(2, 2) - H(1, 2) * H(2, 1)) -
                       H(0, 1) * (H(1, 0) * H(2, 2) - H(1, 2) * H(2, 0)) +
                       H(0, 2) * (H(1, 0) * H(2, 1) - H(1, 1) * H(2, 0));
    if (!(scale > 0) || !std::isfinite(det) || std::abs(det) <= 1e-14 * scale * scale * scale)
      vw_throw(ArgumentErr() << "HomographyTransform: the matrix is singular (det " << det << ")");
    m_rev = inverse(H);
  }
  Vector2 forward(Vector2 const& p) const { return apply(m_fwd, p[0], p[1]); }
  Vector2 reverse(Vector2 const& p) const { return reverse_at(p[0], p[1]); }
  void reverse_row(int32 x0, int32 y, int32 n, double* sx, double* sy) const {
    Matrix3x3 const& m = m_rev;
    double const Y = double(y);
    double const u0 = m(0, 1) * Y + m(0, 2), v0 = m(1, 1) * Y + m(1, 2), w0 = m(2, 1) * Y + m(2, 2);
    double const a = m(0, 0), b = m(1, 0), c = m(2, 0);
    // Where w = 0, 1 / w is infinite and so is the position (or NaN: 0 * inf), never finite.
    // No branch, so the loop vectorizes (GCC does not if-convert the division).
    for (int32 i = 0; i < n; ++i) {
      double const X = double(x0 + i);
      double const iw = 1.0 / (c * X + w0);
      sx[i] = (a * X + u0) * iw;
      sy[i] = (b * X + v0) * iw;
    }
  }
  /// Exact (the hull of the corners' images) when w has one sign over the box.
  BBox2 reverse_bbox(BBox2i const& out) const {
    if (out.empty()) return BBox2();
    double const xs[2] = {double(out.min().x()), double(out.max().x() - 1)};
    double const ys[2] = {double(out.min().y()), double(out.max().y() - 1)};
    int pos = 0, neg = 0;
    for (double x : xs)
      for (double y : ys) {
        double const w = m_rev(2, 0) * x + m_rev(2, 1) * y + m_rev(2, 2);
        pos += w > 0;
        neg += w < 0;
      }
    if (pos != 4 && neg != 4) return TransformBase::reverse_bbox(out);
    BBox2 b;
    for (double x : xs)
      for (double y : ys) b.grow(reverse_at(x, y));
    return b;
  }
  Matrix3x3 const& matrix() const { return m_fwd; }
  Matrix3x3 const& inverse_matrix() const { return m_rev; }

private:
  Vector2 reverse_at(double x, double y) const {
    double sx, sy;
    // The same arithmetic as reverse_row, so per-pixel reads equal rasterized pixels (at w = 0
    // NaN where the row gives a position that is infinite or NaN: both a zero pixel).
    Matrix3x3 const& m = m_rev;
    double const u0 = m(0, 1) * y + m(0, 2), v0 = m(1, 1) * y + m(1, 2), w0 = m(2, 1) * y + m(2, 2);
    double const w = m(2, 0) * x + w0;
    double const iw = w != 0 ? 1.0 / w : std::numeric_limits<double>::quiet_NaN();
    sx = (m(0, 0) * x + u0) * iw;
    sy = (m(1, 0) * x + v0) * iw;
    return Vector2(sx, sy);
  }
  static Vector2 apply(Matrix3x3 const& m, double x, double y) {
    double const w = m(2, 0) * x + m(2, 1) * y + m(2, 2);
    double const iw = w != 0 ? 1.0 / w : std::numeric_limits<double>::quiet_NaN();
    return Vector2((m(0, 0) * x + m(0, 1) * y + m(0, 2)) * iw, (m(1, 0) * x + m(1, 1) * y + m(1, 2)) * iw);
  }
  Matrix3x3 m_fwd, m_rev;
};

/// p -> A p + b. A singular A is an ArgumentErr.
class AffineTransform : public TransformBase<AffineTransform> {
public:
  AffineTransform(Matrix2x2 const& A, Vector2 const& b) : m_a(A), m_b(b) {
    double const det = A(0, 0) * A(1, 1) - A(0, 1) * A(1, 0);
    double const scale = std::max({std::abs(A(0, 0)), std::abs(A(0, 1)), std::abs(A(1, 0)), std::abs(A(1, 1))});
    if (!(scale > 0) || !std::isfinite(det) || std::abs(det) <= 1e-14 * scale * scale)
      vw_throw(ArgumentErr() << "AffineTransform: the matrix is singular (det " << det << ")");
    m_ia = Matrix2x2(A(1, 1) / det, -A(0, 1) / det, -A(1, 0) / det, A(0, 0) / det);
    m_ib = Vector2(-(m_ia(0, 0) * b[0] + m_ia(0, 1) * b[1]), -(m_ia(1, 0) * b[0] + m_ia(1, 1) * b[1]));
  }
  Vector2 forward(Vector2 const& p) const {
    return Vector2(m_a(0, 0) * p[0] + m_a(0, 1) * p[1] + m_b[0], m_a(1, 0) * p[0] + m_a(1, 1) * p[1] + m_b[1]);
  }
  Vector2 reverse(Vector2 const& p) const {
    double sx, sy;
    reverse_row_at(p[0], p[1], sx, sy);
    return Vector2(sx, sy);
  }
  void reverse_row(int32 x0, int32 y, int32 n, double* sx, double* sy) const {
    double const Y = double(y);
    double const u0 = m_ia(0, 1) * Y + m_ib[0], v0 = m_ia(1, 1) * Y + m_ib[1];
    double const a = m_ia(0, 0), c = m_ia(1, 0);
    for (int32 i = 0; i < n; ++i) {
      double const X = double(x0 + i);
      sx[i] = a * X + u0;
      sy[i] = c * X + v0;
    }
  }
  BBox2 reverse_bbox(BBox2i const& out) const {
    if (out.empty()) return BBox2();
    BBox2 b;
    for (double x : {double(out.min().x()), double(out.max().x() - 1)})
      for (double y : {double(out.min().y()), double(out.max().y() - 1)}) b.grow(reverse(Vector2(x, y)));
    return b;
  }
  Matrix2x2 const& matrix() const { return m_a; }
  Vector2 const& offset() const { return m_b; }

private:
  void reverse_row_at(double X, double Y, double& sx, double& sy) const {
    sx = m_ia(0, 0) * X + (m_ia(0, 1) * Y + m_ib[0]);
    sy = m_ia(1, 0) * X + (m_ia(1, 1) * Y + m_ib[1]);
  }
  Matrix2x2 m_a, m_ia;
  Vector2 m_b, m_ib;
};

/// p -> (xf p.x, yf p.y): scaling about the centre of pixel (0, 0). Factors must be > 0.
class ResampleTransform : public TransformBase<ResampleTransform> {
public:
  ResampleTransform(double xfactor, double yfactor) : m_xf(xfactor), m_yf(yfactor) {
    if (!(xfactor > 0) || !(yfactor > 0) || !std::isfinite(xfactor) || !std::isfinite(yfactor))
      vw_throw(ArgumentErr() << "ResampleTransform: factors must be positive and finite, not "
                             << xfactor << ", " << yfactor);
  }
  Vector2 forward(Vector2 const& p) const { return Vector2(p[0] * m_xf, p[1] * m_yf); }
  Vector2 reverse(Vector2 const& p) const { return Vector2(p[0] / m_xf, p[1] / m_yf); }
  void reverse_row(int32 x0, int32 y, int32 n, double* sx, double* sy) const {
    double const ry = double(y) / m_yf;
    for (int32 i = 0; i < n; ++i) {
      sx[i] = double(x0 + i) / m_xf;
      sy[i] = ry;
    }
  }
  BBox2 reverse_bbox(BBox2i const& out) const {
    if (out.empty()) return BBox2();
    return BBox2(reverse(Vector2(out.min().x(), out.min().y())),
                 reverse(Vector2(out.max().x() - 1, out.max().y() - 1)));
  }
  double xfactor() const { return m_xf; }
  double yfactor() const { return m_yf; }

private:
  double m_xf, m_yf;
};

/// reverse p -> table(round(p)): an image of source positions, one per output pixel. Outside
/// the table there is no source (the output pixel is zero). forward() is not implemented.
class PointLookupTransform : public TransformBase<PointLookupTransform> {
public:
  explicit PointLookupTransform(ImageView<Vector2> table) : m_table(std::move(table)) {}
  Vector2 reverse(Vector2 const& p) const {
    double const fx = std::floor(p[0] + 0.5), fy = std::floor(p[1] + 0.5);
    if (!(fx >= 0 && fx < m_table.cols() && fy >= 0 && fy < m_table.rows()))
      return Vector2(std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN());
    return m_table(int32(fx), int32(fy));
  }
  /// Exact: the box of the table entries under `out`.
  BBox2 reverse_bbox(BBox2i const& out) const {
    BBox2 b;
    BBox2i const in = intersection(out, BBox2i(0, 0, m_table.cols(), m_table.rows()));
    for (int32 y = in.min().y(); y < in.max().y(); ++y)
      for (int32 x = in.min().x(); x < in.max().x(); ++x) {
        Vector2 const s = m_table(x, y);
        if (std::isfinite(s[0]) && std::isfinite(s[1])) b.grow(s);
      }
    return b;
  }
  ImageView<Vector2> const& table() const { return m_table; }

private:
  ImageView<Vector2> m_table;
};

/// reverse p -> p + offsets(round(p)); outside the offset image the offset is zero.
/// forward() is not implemented.
class PointOffsetTransform : public TransformBase<PointOffsetTransform> {
public:
  explicit PointOffsetTransform(ImageView<Vector2> offsets) : m_offsets(std::move(offsets)) {}
  Vector2 reverse(Vector2 const& p) const {
    double const fx = std::floor(p[0] + 0.5), fy = std::floor(p[1] + 0.5);
    if (!(fx >= 0 && fx < m_offsets.cols() && fy >= 0 && fy < m_offsets.rows())) return p;
    Vector2 const d = m_offsets(int32(fx), int32(fy));
    return Vector2(p[0] + d[0], p[1] + d[1]);
  }
  BBox2 reverse_bbox(BBox2i const& out) const {
    BBox2 b;
    if (out.empty()) return b;
    for (int32 y = out.min().y(); y < out.max().y(); ++y)
      for (int32 x = out.min().x(); x < out.max().x(); ++x) {
        Vector2 const s = reverse(Vector2(x, y));
        if (std::isfinite(s[0]) && std::isfinite(s[1])) b.grow(s);
      }
    return b;
  }
  ImageView<Vector2> const& offsets() const { return m_offsets; }

private:
  ImageView<Vector2> m_offsets;
};

/// Adapts a functor written in polar coordinates (r, theta): the origin is the centre of
/// the image ((cols - 1) / 2, (rows - 1) / 2 in pixel coordinates), r = 1 is the distance
/// from there to the image's left edge (cols / 2 pixels: the edge is at x = -0.5), theta =
/// atan2(dy, dx) in radians (y down).
template <class RadialT> class RadialTransformAdaptor : public TransformBase<RadialTransformAdaptor<RadialT>> {
public:
  template <class ViewT>
  RadialTransformAdaptor(RadialT f, ViewT const& image)
      : RadialTransformAdaptor(std::move(f), image.cols(), image.rows()) {}
  RadialTransformAdaptor(RadialT f, int32 cols, int32 rows)
      : m_f(std::move(f)), m_cx((cols - 1) / 2.0), m_cy((rows - 1) / 2.0), m_radius(cols / 2.0) {
    if (!(cols > 0)) vw_throw(ArgumentErr() << "RadialTransformAdaptor: the image has no columns");
  }
  Vector2 forward(Vector2 const& p) const { return from_polar(m_f.forward(to_polar(p))); }
  Vector2 reverse(Vector2 const& p) const { return from_polar(m_f.reverse(to_polar(p))); }

private:
  Vector2 to_polar(Vector2 const& p) const {
    double const dx = p[0] - m_cx, dy = p[1] - m_cy;
    return Vector2(std::hypot(dx, dy) / m_radius, std::atan2(dy, dx));
  }
  Vector2 from_polar(Vector2 const& q) const {
    return Vector2(m_cx + m_radius * q[0] * std::cos(q[1]), m_cy + m_radius * q[0] * std::sin(q[1]));
  }
  RadialT m_f;
  double m_cx, m_cy, m_radius;
};

} // namespace vw

#endif // VW_IMAGE_TRANSFORMFUNCTORS_H
