// Quaternions for 3-D rotations: Hamilton convention, stored (w, x, y, z) with w the scalar.
//
//   Quat q = Quat::from_axis_angle(Vector3(0, 0, 1), M_PI / 2);  // 90 degrees about +z
//   Vector3 r = q.rotate(Vector3(1, 0, 0));                     // (0, 1, 0)
//   Matrix3x3 R = q.rotation_matrix();                          // R * v == q.rotate(v)
//   Quat mid = slerp(0.5, a, b);                                // shortest-arc interpolation
//
// A unit quaternion q rotates v as q * (0, v) * conj(q); composition is multiplication:
// (a * b).rotate(v) == a.rotate(b.rotate(v)).
#ifndef VW_MATH_QUATERNION_H
#define VW_MATH_QUATERNION_H

#include <vw/Core/Exception.h>
#include <vw/Math/Matrix.h>
#include <vw/Math/Vector.h>

#include <cmath>
#include <ostream>

namespace vw {
namespace math {

template <class T> class Quaternion {
  static_assert(std::is_floating_point_v<T>, "Quaternion needs a floating-point type");
  T m_w = 1, m_x = 0, m_y = 0, m_z = 0;

public:
  /// The identity rotation.
  constexpr Quaternion() = default;
  constexpr Quaternion(T w, T x, T y, T z) : m_w(w), m_x(x), m_y(y), m_z(z) {}

  /// The unit quaternion of a rotation matrix (orthonormal, determinant +1). Uses the
  /// largest of the four diagonal combinations, so it is accurate for every rotation.
  explicit Quaternion(Matrix<T, 3, 3> const& r) {
    T const tr = r(0, 0) + r(1, 1) + r(2, 2);
    if (tr > r(0, 0) && tr > r(1, 1) && tr > r(2, 2)) {
      T s = std::sqrt(1 + tr) * 2;  // 4w
      *this = Quaternion(s / 4, (r(2, 1) - r(1, 2)) / s, (r(0, 2) - r(2, 0)) / s, (r(1, 0) - r(0, 1)) / s);
    } else if (r(0, 0) >= r(1, 1) && r(0, 0) >= r(2, 2)) {
      T s = std::sqrt(1 + r(0, 0) - r(1, 1) - r(2, 2)) * 2;  // 4x
      *this = Quaternion((r(2, 1) - r(1, 2)) / s, s / 4, (r(0, 1) + r(1, 0)) / s, (r(0, 2) + r(2, 0)) / s);
    } else if (r(1, 1) >= r(2, 2)) {
      T s = std::sqrt(1 + r(1, 1) - r(0, 0) - r(2, 2)) * 2;  // 4y
      *this = Quaternion((r(0, 2) - r(2, 0)) / s, (r(0, 1) + r(1, 0)) / s, s / 4, (r(1, 2) + r(2, 1)) / s);
    } else {
      T s = std::sqrt(1 + r(2, 2) - r(0, 0) - r(1, 1)) * 2;  // 4z
      *this = Quaternion((r(1, 0) - r(0, 1)) / s, (r(0, 2) + r(2, 0)) / s, (r(1, 2) + r(2, 1)) / s, s / 4);
    }
    if (m_w < 0) *this = -*this;  // canonical sign: w >= 0
  }

  /// Rotation by `angle` radians (right-handed) about `axis`; ArgumentErr for a zero axis.
  static Quaternion from_axis_angle(Vector<T, 3> const& axis, T angle) {
    T n = norm_2(axis);
    if (!(n > 0)) vw_throw(ArgumentErr() << "Quaternion::from_axis_angle: the axis is zero");
    T s = std::sin(angle / 2) / n;
    return Quaternion(std::cos(angle / 2), axis(0) * s, axis(1) * s, axis(2) * s);
  }

  constexpr T w() const { return m_w; }
  constexpr T x() const { return m_x; }
  constexpr T y() const { return m_y; }
  constexpr T z() const { return m_z; }
  /// Components in storage order w, x, y, z.
  constexpr T operator[](int i) const { return i == 0 ? m_w : i == 1 ? m_x : i == 2 ? m_y : m_z; }

  constexpr T norm_sqr() const { return m_w * m_w + m_x * m_x + m_y * m_y + m_z * m_z; }
  T norm() const { return std::sqrt(norm_sqr()); }
  constexpr Quaternion conj() const { return Quaternion(m_w, -m_x, -m_y, -m_z); }
  constexpr Quaternion operator-() const { return Quaternion(-m_w, -m_x, -m_y, -m_z); }
  /// MathErr for the zero quaternion.
  Quaternion normalized() const {
    T n = norm();
    if (!(n > 0)) vw_throw(MathErr() << "Quaternion: cannot normalize the zero quaternion");
    return Quaternion(m_w / n, m_x / n, m_y / n, m_z / n);
  }
  Quaternion inverse() const {
    T n2 = norm_sqr();
    if (!(n2 > 0)) vw_throw(MathErr() << "Quaternion: the zero quaternion has no inverse");
    Quaternion c = conj();
    return Quaternion(c.m_w / n2, c.m_x / n2, c.m_y / n2, c.m_z / n2);
  }

  /// Hamilton product.
  constexpr Quaternion operator*(Quaternion const& b) const {
    return Quaternion(m_w * b.m_w - m_x * b.m_x - m_y * b.m_y - m_z * b.m_z,
                      m_w * b.m_x + m_x * b.m_w + m_y * b.m_z - m_z * b.m_y,
                      m_w * b.m_y - m_x * b.m_z + m_y * b.m_w + m_z * b.m_x,
                      m_w * b.m_z + m_x * b.m_y - m_y * b.m_x + m_z * b.m_w);
  }
  constexpr Quaternion operator+(Quaternion const& b) const {
    return Quaternion(m_w + b.m_w, m_x + b.m_x, m_y + b.m_y, m_z + b.m_z);
  }
  constexpr Quaternion operator*(T s) const { return Quaternion(m_w * s, m_x * s, m_y * s, m_z * s); }
  constexpr bool operator==(Quaternion const&) const = default;

  /// The rotation matrix of the normalized quaternion.
  Matrix<T, 3, 3> rotation_matrix() const {
    Quaternion q = normalized();
    T w = q.m_w, x = q.m_x, y = q.m_y, z = q.m_z;
    return Matrix<T, 3, 3>(1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y),
                           2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
                           2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y));
  }

  /// Rotates v by the normalized quaternion.
  Vector<T, 3> rotate(Vector<T, 3> const& v) const {
    Quaternion q = normalized();
    Vector<T, 3> u(q.m_x, q.m_y, q.m_z);
    // v' = v + 2w (u x v) + 2 u x (u x v): the expanded form of q v q*.
    Vector<T, 3> t = cross_prod(u, v) * T(2);
    return v + t * q.m_w + cross_prod(u, t);
  }

  /// The unit axis and the angle in [0, pi] of the rotation; the axis is +x for the identity.
  void axis_angle(Vector<T, 3>& axis, T& angle) const {
    Quaternion q = normalized();
    if (q.m_w < 0) q = -q;
    T s = std::sqrt(q.m_x * q.m_x + q.m_y * q.m_y + q.m_z * q.m_z);
    angle = 2 * std::atan2(s, q.m_w);
    axis = s > 0 ? Vector<T, 3>(q.m_x / s, q.m_y / s, q.m_z / s) : Vector<T, 3>(1, 0, 0);
  }
};

template <class T> constexpr Quaternion<T> operator*(T s, Quaternion<T> const& q) { return q * s; }

template <class T> constexpr T dot_prod(Quaternion<T> const& a, Quaternion<T> const& b) {
  return a.w() * b.w() + a.x() * b.x() + a.y() * b.y() + a.z() * b.z();
}

/// Spherical linear interpolation from a (t = 0) to b (t = 1) along the shorter arc, at
/// constant angular speed; both are normalized first. Nearly equal rotations fall back to
/// normalized linear interpolation, where slerp's formula loses precision.
template <class T> Quaternion<T> slerp(T t, Quaternion<T> const& a, Quaternion<T> const& b) {
  Quaternion<T> qa = a.normalized(), qb = b.normalized();
  T c = dot_prod(qa, qb);
  if (c < 0) {  // q and -q are the same rotation: take the short way round
    qb = -qb;
    c = -c;
  }
  if (c > T(0.9995)) return (qa * (1 - t) + qb * t).normalized();
  T theta = std::acos(c);
  T s = std::sin(theta);
  return qa * (std::sin((1 - t) * theta) / s) + qb * (std::sin(t * theta) / s);
}

template <class T> std::ostream& operator<<(std::ostream& os, Quaternion<T> const& q) {
  return os << "Quaternion(" << q.w() << ", " << q.x() << ", " << q.y() << ", " << q.z() << ")";
}

} // namespace math

template <class T> using Quaternion = math::Quaternion<T>;
using Quat = math::Quaternion<double>;
using Quatf = math::Quaternion<float>;
using math::slerp;

} // namespace vw

#endif // VW_MATH_QUATERNION_H
