// Tests of vw/Camera/CAHVEpipolar.h: a toed-in, slightly rolled stereo pair rectified so
// that random 3-D points land on the same row in both images with a disparity of constant
// sign; an already rectified pair comes back unchanged; degenerate pairs throw.
#include <vw/Camera/CAHVEpipolar.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace vw;
using namespace vw::camera;

namespace {

CAHVModel make_camera(Vector3 const& C, Quat const& q, double hs, double hc, double vc) {
  return CAHVModel(1.0, Vector2(1 / hs, 1 / (hs * 1.002)), hc, vc, C, q.rotate(Vector3(0, 0, 1)),
                   q.rotate(Vector3(1, 0, 0)), q.rotate(Vector3(0, 1, 0)));
}

void expect_near(Vector3 const& a, Vector3 const& b, double tol) {
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(a[i], b[i], tol) << "component " << i << " of " << a << " vs " << b;
}

} // namespace

TEST(CAHVEpipolar, RandomPointsShareRowsAndDisparitySign) {
  // A pair looking roughly along +z from a world pose, 30 cm apart, each toed in by 2
  // degrees, with small extra rolls and pitches and different focal lengths.
  Quat const rig = Quat::from_axis_angle(Vector3(0.1, 1, 0.2), 0.4);
  Quat const q0 = rig * Quat::from_axis_angle(Vector3(0.05, 1, 0.03), 0.035);
  Quat const q1 = rig * Quat::from_axis_angle(Vector3(-0.04, -1, 0.02), 0.035);
  Vector3 const C0(1, 2, 3), C1 = C0 + rig.rotate(Vector3(0.3, 0.004, -0.006));
  CAHVModel const src0 = make_camera(C0, q0, 1000, 511.5, 505), src1 = make_camera(C1, q1, 990, 520, 515);
  CAHVModel dst0, dst1;
  epipolar(src0, src1, dst0, dst1);

  EXPECT_EQ(dst0.C, src0.C);
  EXPECT_EQ(dst1.C, src1.C);
  EXPECT_EQ(dst0.A, dst1.A);
  EXPECT_EQ(dst0.H, dst1.H);
  EXPECT_EQ(dst0.V, dst1.V);
  EXPECT_NEAR(std::abs(dot_prod(dst0.hprime(), normalize(C1 - C0))), 1.0, 1e-14);  // H' along the baseline
  EXPECT_NEAR(dot_prod(dst0.A, C1 - C0), 0.0, 1e-14);
  // Not mirrored, about the sources' scale, and looking about where they look.
  EXPECT_GT(dot_prod(dst0.hprime(), src0.hprime()), 0.99);
  EXPECT_GT(dot_prod(dst0.vprime(), src0.vprime()), 0.99);
  EXPECT_NEAR(dst0.hs(), 995, 1e-9);
  for (CAHVModel const* s : {&src0, &src1}) {
    CAHVModel const& d = s == &src0 ? dst0 : dst1;
    Vector2 const centre = d.point_to_pixel(s->C + s->A * 10.0);
    EXPECT_LT(norm_2(centre - Vector2(s->hc(), s->vc())), 60) << centre;
  }

  std::mt19937 rng(11);
  std::uniform_real_distribution<double> side(-0.4, 0.4), depth(1.5, 80);
  int positive = 0, negative = 0;
  double worst_row = 0;
  for (int i = 0; i < 2000; ++i) {
    double const z = depth(rng);
    Vector3 const P = C0 + rig.rotate(Vector3(side(rng) * z, side(rng) * z, z));
    Vector2 const p0 = dst0.point_to_pixel(P), p1 = dst1.point_to_pixel(P);
    worst_row = std::max(worst_row, std::abs(p0[1] - p1[1]));
    (p0[0] - p1[0] > 0 ? positive : negative) += 1;
    // The rectified pair sees the same rays as the sources (same centres).
    EXPECT_NEAR(norm_2(dst0.pixel_to_vector(p0) - src0.pixel_to_vector(src0.point_to_pixel(P))), 0, 1e-12);
  }
  EXPECT_LT(worst_row, 1e-9);
  EXPECT_TRUE(positive == 0 || negative == 0) << positive << " positive, " << negative << " negative";
  // Before rectification the rows differ by pixels.
  Vector3 const P = C0 + rig.rotate(Vector3(2, 1.5, 6));
  EXPECT_GT(std::abs(src0.point_to_pixel(P)[1] - src1.point_to_pixel(P)[1]), 1.0);
}

TEST(CAHVEpipolar, RectifiedPairIsUnchangedAndDegeneratePairsThrow) {
  Quat const q = Quat::from_axis_angle(Vector3(1, 2, 3), 0.9);
  CAHVModel const s0 = make_camera(Vector3(0, 0, 0), q, 800, 400, 300);
  CAHVModel const s1 = make_camera(q.rotate(Vector3(-0.5, 0, 0)), q, 800, 400, 300);  // right to left
  CAHVModel d0, d1;
  epipolar(s0, s1, d0, d1);
  for (CAHVModel const* d : {&d0, &d1}) {
    expect_near(d->A, s0.A, 1e-14);
    expect_near(d->H, s0.H, 1e-9);
    expect_near(d->V, s0.V, 1e-9);
  }
  EXPECT_THROW(epipolar(s0, s0, d0, d1), ArgumentErr);
  CAHVModel const ahead = make_camera(q.rotate(Vector3(0, 0, 2)), q, 800, 400, 300);
  EXPECT_THROW(epipolar(s0, ahead, d0, d1), ArgumentErr);
}
