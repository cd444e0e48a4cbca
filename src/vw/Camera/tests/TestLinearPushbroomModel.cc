// Tests of vw/Camera/LinearPushbroomModel.h: hand-derived pixels, the affine along-track
// coordinate of Gupta & Hartley's model, round trips over the whole image, agreement of the
// closed form with the base class's time solve, and the errors.
#include <vw/Camera/LinearPushbroomModel.h>

#include <gtest/gtest.h>

#include "RowMapCheck.h"

#include <cmath>
#include <string>

using namespace vw;
using namespace vw::camera;

namespace {

LinescanSensor sensor() {
  LinescanSensor s;
  s.lines = 2000;
  s.samples = 1000;
  s.line_period = 0.01;
  s.focal_length = 1000;  // pixels (pixel_pitch 1)
  s.principal_sample = 500;
  return s;
}

// Looking straight down: pi about world X (camera X -> X, Y -> -Y, Z -> -Z).
Quat down() { return Quat(Matrix3x3(1, 0, 0, 0, -1, 0, 0, 0, -1)); }

} // namespace

TEST(LinearPushbroomModel, HandDerivedPixels) {
  // Flying along camera +Y (world -y) at 100 m/s, 1000 m up. The plane normal is world
  // (0, -1, 0), so P = (50, -30, 0) is in the plane when -(-30 - (-100 t)) = 0: t = 0.3 s,
  // line 30. Then C = (0, -30, 1000), P - C = (50, 0, -1000) = camera (50, 0, 1000), and
  // u = 500 + 1000 * 50 / 1000 = 550.
  LinearPushbroomModel cam(sensor(), Vector3(0, 0, 1000), Vector3(0, -100, 0), down());
  EXPECT_EQ(cam.type(), "LinearPushbroom");
  Vector2 pix = cam.point_to_pixel(Vector3(50, -30, 0));
  EXPECT_NEAR(pix(0), 550, 1e-12);
  EXPECT_NEAR(pix(1), 30, 1e-12);
  EXPECT_NEAR(norm_2(cam.camera_center(pix) - Vector3(0, -30, 1000)), 0, 1e-12);
  EXPECT_NEAR(norm_2(cam.pixel_to_vector(pix) - normalize(Vector3(50, 0, -1000))), 0, 1e-15);

  // A velocity with components in the sensor plane changes the centre, not the line:
  // V = (20, -100, 5) still gives t = 0.3, C = (6, -30, 1001.5), P - C = (44, 0, -1001.5),
  // u = 500 + 1000 * 44 / 1001.5.
  LinearPushbroomModel oblique(sensor(), Vector3(0, 0, 1000), Vector3(20, -100, 5), down());
  pix = oblique.point_to_pixel(Vector3(50, -30, 0));
  EXPECT_NEAR(pix(0), 500 + 44000.0 / 1001.5, 1e-10);
  EXPECT_NEAR(pix(1), 30, 1e-12);

  // The same sensor in metres: f = 0.5 m, 0.5 mm pixels.
  LinescanSensor metric = sensor();
  metric.focal_length = 0.5;
  metric.pixel_pitch = 5e-4;
  LinearPushbroomModel m(metric, Vector3(0, 0, 1000), Vector3(0, -100, 0), down());
  EXPECT_NEAR(norm_2(m.point_to_pixel(Vector3(50, -30, 0)) - Vector2(550, 30)), 0, 1e-10);

  // A forward-looking sensor line, 100 px ahead of the axis (camera direction (x, 100, 1000)):
  // the plane normal is camera (0, 1000, -100), world (0, -1000, 100) up to scale, and
  // P - C(t) = (50, -30 + 100 t, -1000) is in it when -1000 (-30 + 100 t) - 100000 = 0:
  // t = -0.7 s, line -70, before the point is overhead. Then C = (0, 70, 1000), P - C =
  // (50, -100, -1000) = camera (50, 100, 1000), u = 550.
  LinescanSensor ahead = sensor();
  ahead.along_track_offset = 100;
  LinearPushbroomModel fwd(ahead, Vector3(0, 0, 1000), Vector3(0, -100, 0), down());
  pix = fwd.point_to_pixel(Vector3(50, -30, 0));
  EXPECT_NEAR(pix(0), 550, 1e-10);
  EXPECT_NEAR(pix(1), -70, 1e-10);
  EXPECT_NEAR(norm_2(fwd.pixel_to_vector(Vector2(550, -70)) - normalize(Vector3(50, -100, -1000))), 0, 1e-15);
}

namespace {
// An oblique, rotated camera with a forward-looking line and a velocity off the normal,
// its times counted from J2000 (at 6.5e8 s a double resolves 1.2e-7 s: the model works in
// time since the first line, so the round trips stay exact).
LinearPushbroomModel general_camera() {
  LinescanSensor s = sensor();
  s.first_line_time = 6.5e8;
  s.along_track_offset = -40;
  s.principal_sample = 487.25;
  Quat const pose = down() * Quat::from_axis_angle(Vector3(0.3, -0.2, 1), 0.4);
  return LinearPushbroomModel(s, Vector3(100, -20, 5000), Vector3(30, -250, 12), pose);
}
} // namespace

TEST(LinearPushbroomModel, RoundTripOverTheWholeImage) {
  LinearPushbroomModel const cam = general_camera();
  double worst = 0;
  for (int j = 0; j <= 24; ++j)
    for (int i = 0; i <= 24; ++i) {
      Vector2 const pix(999.0 * i / 24, 1999.0 * j / 24);
      for (double range : {1.0, 3000.0, 1e5}) {
        Vector3 const p = cam.camera_center(pix) + cam.pixel_to_vector(pix) * range;
        worst = std::max(worst, norm_2(cam.point_to_pixel(p) - pix));
      }
    }
  EXPECT_LT(worst, 1e-6);
}

TEST(LinearPushbroomModel, ClosedFormIsAffineAlongTrackAndMatchesTheTimeSolve) {
  // Gupta & Hartley: v is an affine function of the world point (orthographic), u is not.
  LinearPushbroomModel const cam = general_camera();
  Vector3 const a(300, -900, 40), b(-150, -2500, -60);
  Vector2 const pa = cam.point_to_pixel(a), pb = cam.point_to_pixel(b);
  Vector2 const pm = cam.point_to_pixel((a + b) * 0.5);
  EXPECT_NEAR(pm(1), 0.5 * (pa(1) + pb(1)), 1e-9);
  EXPECT_GT(std::abs(pm(0) - 0.5 * (pa(0) + pb(0))), 1e-3);
  // In their model u is a ratio of two affine functions of the point (the camera matrix's
  // rows), so along any line P(s) = a + s (b - a), u(s) is a Moebius map of s and keeps the
  // cross-ratio of four points.
  auto cross_ratio = [](double x1, double x2, double x3, double x4) {
    return ((x3 - x1) * (x4 - x2)) / ((x3 - x2) * (x4 - x1));
  };
  double const s[4] = {0, 0.7, 1.3, 2.2};
  double u[4];
  for (int i = 0; i < 4; ++i) u[i] = cam.point_to_pixel(a + (b - a) * s[i])(0);
  EXPECT_NEAR(cross_ratio(u[0], u[1], u[2], u[3]), cross_ratio(s[0], s[1], s[2], s[3]), 1e-9);

  // The closed form agrees with the base class's time solve.
  for (int j = 0; j <= 8; ++j)
    for (int i = 0; i <= 8; ++i) {
      Vector2 const pix(999.0 * i / 8, 1999.0 * j / 8);
      Vector3 const p = cam.camera_center(pix) + cam.pixel_to_vector(pix) * 4500.0;
      Vector2 const closed = cam.point_to_pixel(p);
      Vector2 const solved = cam.LinescanModel::point_to_pixel(p);
      EXPECT_LT(norm_2(closed - solved), 1e-7) << pix;
    }
}

TEST(LinearPushbroomModel, Errors) {
  LinearPushbroomModel const cam(sensor(), Vector3(0, 0, 1000), Vector3(0, -100, 0), down());
  EXPECT_EQ(cam.camera_pose(Vector2(3, 700)), down());
  try {
    cam.point_to_pixel(Vector3(50, -30, 2000));  // above the camera
    FAIL() << "a point behind the sensor should throw";
  } catch (PointToPixelErr const& e) {
    EXPECT_NE(std::string(e.what()).find("behind"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("LinearPushbroom"), std::string::npos) << e.what();
  }
  EXPECT_THROW(cam.point_to_pixel(Vector3(0, 0, 1000)), PointToPixelErr);  // the centre itself
  EXPECT_THROW(cam.point_to_pixel(Vector3(INFINITY, 0, 0)), PointToPixelErr);
  EXPECT_THROW(cam.pixel_to_vector(Vector2(1, NAN)), PixelToRayErr);

  EXPECT_THROW(LinearPushbroomModel(sensor(), Vector3(), Vector3(), down()), ArgumentErr);
  // Along the sensor line (world x for this pose): the plane slides within itself.
  try {
    LinearPushbroomModel(sensor(), Vector3(), Vector3(100, 0, 0), down());
    FAIL() << "a velocity in the sensor plane should throw";
  } catch (ArgumentErr const& e) {
    EXPECT_NE(std::string(e.what()).find("sensor's plane"), std::string::npos) << e.what();
  }
  EXPECT_THROW(LinearPushbroomModel(sensor(), Vector3(), Vector3(0, 0, -50), down()), ArgumentErr);
  EXPECT_THROW(LinearPushbroomModel(sensor(), Vector3(), Vector3(0, 1, 0), Quat(0, 0, 0, 0)), ArgumentErr);
  EXPECT_THROW(LinearPushbroomModel(sensor(), Vector3(NAN, 0, 0), Vector3(0, 1, 0), down()), ArgumentErr);
  LinescanSensor bad = sensor();
  bad.line_period = -0.01;
  EXPECT_THROW(LinearPushbroomModel(bad, Vector3(), Vector3(0, 1, 0), down()), ArgumentErr);
}

TEST(LinearPushbroomModel, RowMapsMatchTheSinglePointFunctions) {
  using namespace vw::camera::test;
  LinearPushbroomModel const cam = general_camera();
  // All around the camera at line 500: half behind the sensor.
  Vector2 const mid(480, 500);
  std::vector<Vector3> points = sphere_points(cam.camera_center(mid), 3000, 500);
  points.push_back(Vector3(NAN, 0, 0));
  points.push_back(Vector3(0, -INFINITY, 0));
  std::vector<Vector2> pixels = pixel_grid(-100, 1100, -100, 2100, 13, 23);
  pixels.push_back(Vector2(1, NAN));
  RowMapCounts const n = check_row_maps(cam, points, pixels);
  EXPECT_GT(n.points_imaged, 150);
  EXPECT_GT(n.points_refused, 150);
  EXPECT_EQ(n.pixels_without, 1);
}
