// Tests of vw/Camera/OrbitingPushbroomModel.h on a Mars orbiter: a circular orbit of radius
// 3600 km sampled every 4 s, with a nadir pointing that slowly rolls and yaws, sampled every
// 2 s. Round trips over the whole image, interpolation through the samples and against the
// true orbit, slerp, agreement with the linear pushbroom on a straight path, and errors.
#include <vw/Camera/LinearPushbroomModel.h>
#include <vw/Camera/OrbitingPushbroomModel.h>

#include <gtest/gtest.h>

#include "RowMapCheck.h"

#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

using namespace vw;
using namespace vw::camera;

namespace {

struct MarsOrbit {
  double r = 3.6e6;                          // m: ~210 km above Mars' 3390 km radius
  double w = std::sqrt(4.2828e13 / (r * r * r));  // rad/s, Mars' GM: a ~6600 s orbit
  double incl = 1.2;                         // rad
  Vector3 e1{1, 0, 0}, e2{0, std::cos(incl), std::sin(incl)};

  Vector3 pos(double t) const { return (e1 * std::cos(w * t) + e2 * std::sin(w * t)) * r; }
  Vector3 vel(double t) const { return (e1 * -std::sin(w * t) + e2 * std::cos(w * t)) * (r * w); }
  // Camera +Z to nadir, +Y along the velocity, +X = Y x Z; then a roll about Y and a yaw
  // about Z that change slowly with time.
  Quat pose(double t) const {
    Vector3 const z = normalize(-pos(t)), y = normalize(vel(t)), x = cross_prod(y, z);
    Quat const nadir(Matrix3x3(x(0), y(0), z(0), x(1), y(1), z(1), x(2), y(2), z(2)));
    return nadir * Quat::from_axis_angle(Vector3(0, 1, 0), 0.05 + 2e-3 * t) *
           Quat::from_axis_angle(Vector3(0, 0, 1), 0.01 - 1e-3 * t);
  }
};

LinescanSensor orbiter_sensor() {
  LinescanSensor s;
  s.lines = 4000;
  s.samples = 2000;
  s.line_period = 5e-3;  // 20 s of image from t = 0
  s.focal_length = 5000;
  s.principal_sample = 1002.5;
  return s;
}

constexpr double kPosT0 = -60, kPosDt = 4, kPoseT0 = -50, kPoseDt = 2;

// The orbiter's camera; `epoch` is added to every time given to the model (the orbit itself
// is the same), e.g. 6.5e8 for seconds since J2000 as SPICE counts them.
OrbitingPushbroomModel orbiter(LinescanSensor s = orbiter_sensor(), bool exact_velocities = false,
                               double epoch = 0) {
  MarsOrbit const o;
  std::vector<Vector3> pos, vel;
  std::vector<Quat> poses;
  for (int k = 0; k < 36; ++k) {
    pos.push_back(o.pos(kPosT0 + kPosDt * k));
    vel.push_back(o.vel(kPosT0 + kPosDt * k));
  }
  for (int k = 0; k < 61; ++k) poses.push_back(o.pose(kPoseT0 + kPoseDt * k));
  if (!exact_velocities) vel.clear();
  s.first_line_time += epoch;
  return OrbitingPushbroomModel(s, epoch + kPosT0, kPosDt, pos, epoch + kPoseT0, kPoseDt, poses, vel);
}

double rotation_difference(Quat const& a, Quat const& b) {
  Vector3 axis;
  double angle;
  (a.conj() * b).axis_angle(axis, angle);
  return angle;
}

} // namespace

TEST(OrbitingPushbroomModel, RoundTripOverTheWholeImage) {
  LinescanSensor ahead = orbiter_sensor();
  ahead.along_track_offset = 400;  // a second line looking ~4.6 degrees forward
  for (LinescanSensor const& s : {orbiter_sensor(), ahead}) {
    OrbitingPushbroomModel const cam = orbiter(s);
    EXPECT_EQ(cam.type(), "OrbitingPushbroom");
    double worst = 0;
    for (int j = 0; j <= 24; ++j)
      for (int i = 0; i <= 16; ++i) {
        Vector2 const pix(1999.0 * i / 16, 3999.0 * j / 24);
        for (double range : {150e3, 210e3, 400e3}) {
          Vector3 const p = cam.camera_center(pix) + cam.pixel_to_vector(pix) * range;
          worst = std::max(worst, norm_2(cam.point_to_pixel(p) - pix));
        }
      }
    EXPECT_LT(worst, 1e-6) << "along-track offset " << s.along_track_offset;
    std::printf("round trip, along-track offset %g: worst %.3g px\n", s.along_track_offset, worst);
  }
}

TEST(OrbitingPushbroomModel, LargeTimesKeepFullPrecision) {
  // At 6.5e8 s a double resolves 1.2e-7 s, 2.4e-5 of a line: the model works in time since
  // the first line, so the round trip and the trajectory are as precise as near t = 0.
  OrbitingPushbroomModel const near0 = orbiter(), far = orbiter(orbiter_sensor(), false, 6.5e8);
  double worst = 0, worst_centre = 0, worst_dir = 0;
  for (int j = 0; j <= 12; ++j)
    for (int i = 0; i <= 8; ++i) {
      Vector2 const pix(1999.0 * i / 8, 3999.0 * j / 12 + 0.37);
      Vector3 const p = far.camera_center(pix) + far.pixel_to_vector(pix) * 2.1e5;
      worst = std::max(worst, norm_2(far.point_to_pixel(p) - pix));
      worst_centre = std::max(worst_centre, norm_2(far.camera_center(pix) - near0.camera_center(pix)));
      worst_dir = std::max(worst_dir, norm_2(far.pixel_to_vector(pix) - near0.pixel_to_vector(pix)));
    }
  EXPECT_LT(worst, 1e-6);
  EXPECT_LT(worst_centre, 1e-6);  // m: 1.2e-7 s of a 3.4 km/s orbit would be 4e-4 m
  EXPECT_LT(worst_dir, 1e-12);
}

TEST(OrbitingPushbroomModel, InterpolationPassesThroughTheSamples) {
  OrbitingPushbroomModel const cam = orbiter();
  MarsOrbit const o;
  for (int k = 0; k < 36; ++k) {
    double const t = kPosT0 + kPosDt * k;
    EXPECT_LT(norm_2(cam.camera_center_at_time(t) - cam.positions()[k]), 1e-8) << k;
    EXPECT_LT(norm_2(cam.positions()[k] - o.pos(t)), 1e-9);
  }
  for (int k = 0; k < 61; ++k) {
    double const t = kPoseT0 + kPoseDt * k;
    EXPECT_LT(rotation_difference(cam.camera_pose_at_time(t), o.pose(t)), 1e-14) << k;
  }
  // The estimated velocities are close to the orbit's (central differences: r w^3 dt^2 / 6).
  for (int k = 1; k < 35; ++k)
    EXPECT_LT(norm_2(cam.velocities()[k] - o.vel(kPosT0 + kPosDt * k)), 1e-2) << k;
}

TEST(OrbitingPushbroomModel, InterpolationAccuracyOnTheOrbit) {
  // Between samples, against the true circular motion: millimetres with estimated velocities
  // (the Hermite curve's error from O(dt^2) tangents, ~ r (w dt)^3 / 60), micrometres with the
  // true ones (O(dt^4)); the slerp pose within ~1e-6 rad of the true one.
  OrbitingPushbroomModel const est = orbiter(), exact = orbiter(orbiter_sensor(), true);
  MarsOrbit const o;
  double worst_est = 0, worst_exact = 0, worst_pose = 0;
  for (double t = -50; t <= 70; t += 0.37) {
    worst_est = std::max(worst_est, norm_2(est.camera_center_at_time(t) - o.pos(t)));
    worst_exact = std::max(worst_exact, norm_2(exact.camera_center_at_time(t) - o.pos(t)));
    worst_pose = std::max(worst_pose, rotation_difference(est.camera_pose_at_time(t), o.pose(t)));
  }
  double const wdt = o.w * kPosDt;
  EXPECT_LT(worst_est, o.r * wdt * wdt * wdt / 30);
  EXPECT_GT(worst_est, o.r * wdt * wdt * wdt / 300);  // the error model is the right one
  EXPECT_LT(worst_exact, 1e-5);
  EXPECT_LT(worst_pose, 1e-5);
  std::printf("orbit interpolation error: %.3g m (estimated velocities), %.3g m (exact), "
              "pose %.3g rad\n", worst_est, worst_exact, worst_pose);
}

TEST(OrbitingPushbroomModel, VelocityIsTheDerivativeAndContinuous) {
  OrbitingPushbroomModel const cam = orbiter();
  for (double t : {-3.3, 0.0, 1.0, 7.9, 12.0, 19.5}) {
    double const h = 1e-3;
    Vector3 const numeric = (cam.camera_center_at_time(t + h) - cam.camera_center_at_time(t - h)) / (2 * h);
    EXPECT_LT(norm_2(cam.camera_velocity_at_time(t) - numeric), 1e-4) << t;
  }
  // C1 at a sample: the same velocity from both sides (4 s is a sample time).
  EXPECT_LT(norm_2(cam.camera_velocity_at_time(4 - 1e-9) - cam.camera_velocity_at_time(4 + 1e-9)), 1e-6);
}

TEST(OrbitingPushbroomModel, OrientationIsSlerp) {
  // Two poses 40 degrees apart (far from slerp's linear fallback): the model's pose at 30%
  // of the interval is slerp(0.3, q0, q1). With q1 given with its sign flipped, the shorter
  // arc is still taken.
  Quat const q0 = Quat::from_axis_angle(Vector3(0.2, 1, -0.4), 0.3);
  Quat const q1 = q0 * Quat::from_axis_angle(Vector3(1, -0.5, 0.25), 40 * M_PI / 180);
  LinescanSensor s = orbiter_sensor();
  s.first_line_time = 6;
  s.lines = 1000;  // 6 to 11 s
  std::vector<Vector3> const pos = {Vector3(0, 0, 1000), Vector3(0, 100, 1000)};
  OrbitingPushbroomModel const cam(s, 0, 20, pos, 5, 10, {q0, -q1});
  Quat const want = slerp(0.3, q0, q1), got = cam.camera_pose_at_time(8);
  EXPECT_LT(rotation_difference(got, want), 1e-14);
  Quat const g = dot_prod(got, want) < 0 ? -got : got;
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(g[i], want[i], 1e-14);
  // Halfway, the rotation is 20 degrees from each sample.
  EXPECT_NEAR(rotation_difference(q0, cam.camera_pose_at_time(10)), 20 * M_PI / 180, 1e-14);
}

TEST(OrbitingPushbroomModel, QuadraticMotionIsReproducedExactly) {
  Vector3 const a(1000, -200, 3e5), b(-50, 3400, 7), c(0.6, -1.5, 0.25);
  auto p = [&](double t) { return a + b * t + c * (t * t); };
  std::vector<Vector3> pos;
  for (int k = 0; k < 9; ++k) pos.push_back(p(-4 + 3.0 * k));  // -4 to 20 s, the image's span
  OrbitingPushbroomModel const cam(orbiter_sensor(), -4, 3, pos, -4, 30, {Quat(), Quat()});
  for (double t : {-5.0, -3.1, 0.0, 2.2, 7.77, 11.0, 19.9, 21.5}) {  // extrapolation exact too
    EXPECT_LT(norm_2(cam.camera_center_at_time(t) - p(t)), 1e-8) << t;
    EXPECT_LT(norm_2(cam.camera_velocity_at_time(t) - (b + c * (2 * t))), 1e-9) << t;
  }
}

TEST(OrbitingPushbroomModel, StraightPathAgreesWithTheLinearPushbroom) {
  LinescanSensor const s = orbiter_sensor();
  Vector3 const c0(2e5, -3e5, 3.6e6), v(120, 3400, -15);
  Quat const pose = Quat::from_axis_angle(Vector3(0.1, 0.9, 0.2), 2.9);
  LinearPushbroomModel const lin(s, c0, v, pose);
  std::vector<Vector3> pos;
  for (int k = 0; k < 21; ++k) pos.push_back(c0 + v * (-30 + 5.0 * k));
  OrbitingPushbroomModel const orb(s, -30, 5, pos, -30, 10, std::vector<Quat>(8, pose));
  double worst_pix = 0, worst_dir = 0, worst_centre = 0;
  for (int j = 0; j <= 12; ++j)
    for (int i = 0; i <= 12; ++i) {
      Vector2 const pix(1999.0 * i / 12, 3999.0 * j / 12);
      Vector3 const p = lin.camera_center(pix) + lin.pixel_to_vector(pix) * 2.5e5;
      worst_pix = std::max(worst_pix, norm_2(orb.point_to_pixel(p) - lin.point_to_pixel(p)));
      worst_dir = std::max(worst_dir, norm_2(orb.pixel_to_vector(pix) - lin.pixel_to_vector(pix)));
      worst_centre = std::max(worst_centre, norm_2(orb.camera_center(pix) - lin.camera_center(pix)));
    }
  EXPECT_LT(worst_pix, 1e-6);
  EXPECT_LT(worst_dir, 1e-14);
  EXPECT_LT(worst_centre, 1e-8);
}

TEST(OrbitingPushbroomModel, PointsNotSeenThrow) {
  OrbitingPushbroomModel cam = orbiter();
  MarsOrbit const o;
  try {
    cam.point_to_pixel(o.pos(300) * 0.94);  // on the ground track, 4 minutes later
    FAIL() << "a point the image never reaches should throw";
  } catch (PointToPixelErr const& e) {
    EXPECT_NE(std::string(e.what()).find("never"), std::string::npos) << e.what();
  }
  try {
    cam.point_to_pixel(o.pos(10) * 1.05);  // 180 km above the spacecraft
    FAIL() << "a point above a nadir-looking orbiter should throw";
  } catch (PointToPixelErr const& e) {
    EXPECT_NE(std::string(e.what()).find("behind"), std::string::npos) << e.what();
  }
  // A point imaged 300 lines before the first one is found in the search margin, and not
  // without it.
  Vector2 const early(1000, -300);
  Vector3 const p = cam.camera_center(early) + cam.pixel_to_vector(early) * 2.1e5;
  EXPECT_LT(norm_2(cam.point_to_pixel(p) - early), 1e-6);
  cam.set_search_margin_lines(0);
  EXPECT_THROW(cam.point_to_pixel(p), PointToPixelErr);
}

TEST(OrbitingPushbroomModel, InvalidSamples) {
  LinescanSensor s = orbiter_sensor();
  s.lines = 200;  // 0 to 0.995 s
  std::vector<Vector3> const two = {Vector3(0, 0, 1), Vector3(0, 1, 1)};
  std::vector<Quat> const q2 = {Quat(), Quat()};
  auto message = [&](auto make) {
    try {
      make();
    } catch (ArgumentErr const& e) {
      return std::string(e.what());
    }
    return std::string("no ArgumentErr");
  };
  EXPECT_NO_THROW(OrbitingPushbroomModel(s, 0, 1, two, 0, 1, q2));
  EXPECT_NE(message([&] { OrbitingPushbroomModel(s, 0, 1, {Vector3()}, 0, 1, q2); }).find("two position"),
            std::string::npos);
  EXPECT_NE(message([&] { OrbitingPushbroomModel(s, 0, 1, two, 0, 1, {Quat()}); }).find("two pose"),
            std::string::npos);
  EXPECT_NE(message([&] { OrbitingPushbroomModel(s, 0, 0, two, 0, 1, q2); }).find("dt"), std::string::npos);
  EXPECT_THROW(OrbitingPushbroomModel(s, 0, 1, two, 0, -2, q2), ArgumentErr);
  EXPECT_THROW(OrbitingPushbroomModel(s, NAN, 1, two, 0, 1, q2), ArgumentErr);
  EXPECT_THROW(OrbitingPushbroomModel(s, 0, INFINITY, two, 0, 1, q2), ArgumentErr);
  EXPECT_NE(message([&] { OrbitingPushbroomModel(s, 0, 1, two, 0, 1, q2, {Vector3()}); }).find("1 velocities"),
            std::string::npos);
  EXPECT_NE(message([&] { OrbitingPushbroomModel(s, 0, 1, {Vector3(), Vector3(NAN, 0, 0)}, 0, 1, q2); })
                .find("position sample 1"),
            std::string::npos);
  EXPECT_NE(message([&] { OrbitingPushbroomModel(s, 0, 1, two, 0, 1, {Quat(), Quat(0, 0, 0, 0)}); })
                .find("pose sample 1"),
            std::string::npos);
  EXPECT_THROW(OrbitingPushbroomModel(s, 0, 1, two, 0, 1, q2, {Vector3(), Vector3(0, NAN, 0)}), ArgumentErr);
  // Series that miss the image (t0 in the wrong epoch, dt in the wrong unit).
  EXPECT_NE(message([&] { OrbitingPushbroomModel(s, 0.5, 1, two, 0, 1, q2); }).find("does not cover"),
            std::string::npos);
  EXPECT_NE(message([&] { OrbitingPushbroomModel(s, 0, 1, two, 0, 1e-3, q2); }).find("pose samples span"),
            std::string::npos);
  LinescanSensor bad = s;
  bad.samples = 0;
  EXPECT_THROW(OrbitingPushbroomModel(bad, 0, 1, two, 0, 1, q2), ArgumentErr);
}

TEST(OrbitingPushbroomModel, TimeSolveTakesFewEvaluations) {
  // The fast path (the ends bracket, Brent converges) on every point of the image: the
  // count of trajectory evaluations per point_to_pixel, two of them for the bracket's ends
  // and one for the final column.
  struct Counting : OrbitingPushbroomModel {
    using OrbitingPushbroomModel::OrbitingPushbroomModel;
    mutable int poses = 0;
    Quat camera_pose_at_line(double v) const override {
      ++poses;
      return OrbitingPushbroomModel::camera_pose_at_line(v);
    }
  };
  OrbitingPushbroomModel const base = orbiter();
  Counting const cam(base.sensor(), base.position_t0(), base.position_dt(), base.positions(),
                     base.pose_t0(), base.pose_dt(), base.poses());
  int worst = 0, total = 0, n = 0;
  for (int j = 0; j <= 10; ++j)
    for (int i = 0; i <= 10; ++i) {
      Vector2 const pix(1999.0 * i / 10, 3999.0 * j / 10);
      Vector3 const p = cam.camera_center(pix) + cam.pixel_to_vector(pix) * 2.1e5;
      cam.poses = 0;
      EXPECT_LT(norm_2(cam.point_to_pixel(p) - pix), 1e-6);
      worst = std::max(worst, cam.poses);
      total += cam.poses;
      ++n;
    }
  std::printf("time solve: %.1f pose evaluations per point on average, %d at worst\n",
              double(total) / n, worst);
  EXPECT_LE(worst, 16);
  EXPECT_GE(total, 3 * n);  // the counter sees the evaluations: ends and column at least
}

TEST(OrbitingPushbroomModel, RandomPointsGiveAPixelOnTheirRayOrAnError) {
  // Points anywhere around the planet, in front, behind, far along the orbit, at the
  // spacecraft, not finite: each gives a finite pixel whose ray passes through the point
  // (in front of the sensor), or PointToPixelErr; never anything else.
  OrbitingPushbroomModel const cam = orbiter();
  MarsOrbit const o;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> t(-80, 100), scale(0.9, 1.1), off(-3e5, 3e5);
  int seen = 0, not_seen = 0;
  for (int i = 0; i < 600; ++i) {
    Vector3 p = o.pos(t(rng)) * scale(rng) + Vector3(off(rng), off(rng), off(rng));
    if (i % 100 == 7) p = cam.camera_center(Vector2(3, 1000));
    if (i % 100 == 8) p(1) = NAN;
    try {
      Vector2 const pix = cam.point_to_pixel(p);
      ASSERT_TRUE(std::isfinite(pix(0)) && std::isfinite(pix(1))) << p;
      Vector3 const c = cam.camera_center(pix), d = cam.pixel_to_vector(pix);
      EXPECT_GT(dot_prod(p - c, d), 0) << p;
      EXPECT_LT(norm_2(cross_prod(p - c, d)), 1e-6 * norm_2(p - c)) << p;
      ++seen;
    } catch (PointToPixelErr const&) {
      ++not_seen;
    }
  }
  std::printf("random points: %d seen, %d not seen\n", seen, not_seen);
  EXPECT_GT(seen, 20);
  EXPECT_GT(not_seen, 20);
}

TEST(OrbitingPushbroomModel, RowMapsMatchTheSinglePointFunctions) {
  using namespace vw::camera::test;
  OrbitingPushbroomModel const cam = orbiter();
  // Ground points of the image and beyond it (not seen), and points around the orbiter.
  std::vector<Vector3> points;
  for (int j = 0; j <= 12; ++j)
    for (int i = 0; i <= 8; ++i) {
      Vector2 const p(-2000 + 750.0 * i, -3000 + 833.0 * j);
      points.push_back(cam.camera_center(p) + cam.pixel_to_vector(p) * 2.1e5);
    }
  for (Vector3 const& p : sphere_points(cam.camera_center(Vector2(1000, 2000)), 5e4, 100)) points.push_back(p);
  points.push_back(Vector3(NAN, 0, 0));
  std::vector<Vector2> pixels = pixel_grid(0, 1999, 0, 3999, 9, 17);
  pixels.push_back(Vector2(NAN, 7));
  RowMapCounts const n = check_row_maps(cam, points, pixels);
  EXPECT_GT(n.points_imaged, 50);
  EXPECT_GT(n.points_refused, 50);
  EXPECT_EQ(n.pixels_without, 1);
}
