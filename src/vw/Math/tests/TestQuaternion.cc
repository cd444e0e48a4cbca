// Tests of vw/Math/Quaternion.h: products, rotation matrices both ways, axis-angle, slerp.
#include <vw/Math/Quaternion.h>

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using namespace vw;

namespace {
constexpr double pi = std::numbers::pi;

void expect_near(Vector3 const& a, Vector3 const& b, double tol = 1e-12) {
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(a(i), b(i), tol) << "component " << i;
}
} // namespace

TEST(Quaternion, IdentityAndHamiltonProduct) {
  Quat id;
  EXPECT_EQ(id, Quat(1, 0, 0, 0));
  Quat i(0, 1, 0, 0), j(0, 0, 1, 0), k(0, 0, 0, 1);
  EXPECT_EQ(i * j, k);  // ij = k, jk = i, ki = j, ijk = -1
  EXPECT_EQ(j * k, i);
  EXPECT_EQ(k * i, j);
  EXPECT_EQ(i * j * k, Quat(-1, 0, 0, 0));
  EXPECT_EQ(j * i, -k);
}

TEST(Quaternion, AxisAngleRotatesRightHanded) {
  Quat q = Quat::from_axis_angle(Vector3(0, 0, 2), pi / 2);  // axis need not be unit
  expect_near(q.rotate(Vector3(1, 0, 0)), Vector3(0, 1, 0));
  expect_near(q.rotation_matrix() * Vector3(0, 1, 0), Vector3(-1, 0, 0));
  Vector3 axis;
  double angle;
  q.axis_angle(axis, angle);
  EXPECT_NEAR(angle, pi / 2, 1e-12);
  expect_near(axis, Vector3(0, 0, 1));
  EXPECT_THROW(Quat::from_axis_angle(Vector3(0, 0, 0), 1.0), ArgumentErr);
}

TEST(Quaternion, CompositionMatchesMatrixProduct) {
  Quat a = Quat::from_axis_angle(Vector3(1, 2, 3), 0.7);
  Quat b = Quat::from_axis_angle(Vector3(-2, 0.5, 1), 2.1);
  Vector3 v(0.3, -1.2, 4.0);
  expect_near((a * b).rotate(v), a.rotate(b.rotate(v)));
  expect_near((a * b).rotation_matrix() * v, a.rotation_matrix() * (b.rotation_matrix() * v));
  expect_near(a.inverse().rotate(a.rotate(v)), v);
}

TEST(Quaternion, MatrixRoundTripEveryBranch) {
  // Angles near pi exercise the branches that do not divide by w.
  for (double angle : {0.0, 0.3, 1.5, 3.0, pi - 1e-9, pi})
    for (Vector3 axis : {Vector3(1, 0, 0), Vector3(0, 1, 0), Vector3(0, 0, 1), Vector3(1, -2, 0.5)}) {
      Quat q = Quat::from_axis_angle(axis, angle);
      Quat back(q.rotation_matrix());
      EXPECT_NEAR(std::abs(dot_prod(q, back)), 1.0, 1e-12) << angle;
      EXPECT_GE(back.w(), 0.0);
    }
}

TEST(Quaternion, SlerpConstantSpeedShortArc) {
  Quat a = Quat::from_axis_angle(Vector3(0, 0, 1), 0.2);
  Quat b = Quat::from_axis_angle(Vector3(0, 0, 1), 1.4);
  Vector3 axis;
  double angle;
  slerp(0.25, a, b).axis_angle(axis, angle);
  EXPECT_NEAR(angle, 0.5, 1e-12);
  // -b is the same rotation; slerp must still take the short way.
  slerp(0.25, a, -b).axis_angle(axis, angle);
  EXPECT_NEAR(angle, 0.5, 1e-12);
  EXPECT_NEAR(std::abs(dot_prod(slerp(0.0, a, b), a)), 1.0, 1e-14);
  EXPECT_NEAR(std::abs(dot_prod(slerp(1.0, a, b), b)), 1.0, 1e-14);
  // Nearly equal rotations take the linear branch and stay unit.
  Quat c = Quat::from_axis_angle(Vector3(0, 0, 1), 0.2 + 1e-9);
  EXPECT_NEAR(slerp(0.5, a, c).norm(), 1.0, 1e-14);
}

TEST(Quaternion, ZeroQuaternionIsAnError) {
  EXPECT_THROW(Quat(0, 0, 0, 0).normalized(), MathErr);
  EXPECT_THROW(Quat(0, 0, 0, 0).inverse(), MathErr);
}
