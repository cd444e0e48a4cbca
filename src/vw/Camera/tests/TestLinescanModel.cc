// Tests of vw/Camera/LinescanModel.h: sensor validation, the line <-> time mapping, and the
// robust time solve of point_to_pixel on a scanner whose pointing swings back and forth, so
// that one ground point is seen several times (the case the bracket scan exists for).
#include <vw/Camera/LinescanModel.h>

#include <gtest/gtest.h>

#include "CameraTestSupport.h"
#include "RowMapCheck.h"

#include <cmath>
#include <string>
#include <vector>

using namespace vw;
using namespace vw::camera;

namespace {

LinescanSensor wobble_sensor() {
  LinescanSensor s;
  s.lines = 1000;
  s.samples = 800;
  s.line_period = 1e-3;  // the image spans t in [0, 0.999] s
  s.focal_length = 1000;
  s.principal_sample = 400;
  return s;
}

// Flies along world +y at 100 m/s, 1000 m above the plane z = 0, looking down (pi about
// world X: camera X -> world X, Y -> -Y, Z -> -Z) while pitching about the sensor line by
// theta(t) = 0.2 sin(2 pi t). A positive pitch turns the view (x, 0, f) to (x, -f sin, f cos)
// in the camera, i.e. (x, f sin, -f cos) in the world: towards +y. The ground line seen at
// time t is y(t) = 100 t + 1000 tan(theta(t)), which goes back and forth.
class WobblingScanner : public LinescanModel {
public:
  WobblingScanner() : LinescanModel(wobble_sensor()) {}
  std::string type() const override { return "Wobbling"; }
  Vector3 camera_center_at_time(double t) const override { return Vector3(0, 100 * t, 1000); }
  Quat camera_pose_at_time(double t) const override {
    Quat const down = Quat::from_axis_angle(Vector3(1, 0, 0), M_PI);
    return down * Quat::from_axis_angle(Vector3(1, 0, 0), theta(t));
  }
  static double theta(double t) { return 0.2 * std::sin(2 * M_PI * t); }
  static double ground_y(double t) { return 100 * t + 1000 * std::tan(theta(t)); }
};

// Every t in [t_lo, t_hi] with ground_y(t) = y, by dense sampling and bisection.
std::vector<double> sightings(double y, double t_lo, double t_hi) {
  std::vector<double> roots;
  int const n = 20000;
  double a = t_lo, fa = WobblingScanner::ground_y(a) - y;
  for (int k = 1; k <= n; ++k) {
    double b = t_lo + (t_hi - t_lo) * k / n, fb = WobblingScanner::ground_y(b) - y;
    if (fa == 0) roots.push_back(a);
    else if ((fa < 0) != (fb < 0) && fb != 0) {
      double lo = a, hi = b, flo = fa;
      for (int i = 0; i < 100; ++i) {
        double m = 0.5 * (lo + hi), fm = WobblingScanner::ground_y(m) - y;
        if ((fm < 0) == (flo < 0)) lo = m, flo = fm;
        else hi = m;
      }
      roots.push_back(0.5 * (lo + hi));
    }
    a = b, fa = fb;
  }
  return roots;
}

// Distance from p to the ray of pixel pix.
double ray_distance(LinescanModel const& cam, Vector2 const& pix, Vector3 const& p) {
  Vector3 const d = cam.pixel_to_vector(pix), c = cam.camera_center(pix);
  return norm_2(cross_prod(p - c, d));
}

} // namespace

TEST(LinescanModel, SensorValidation) {
  LinescanSensor good = wobble_sensor();
  auto bad = [&](auto change) {
    LinescanSensor s = good;
    change(s);
    return s;
  };
  EXPECT_NO_THROW(WobblingScanner());
  struct Probe : LinescanModel {
    using LinescanModel::LinescanModel;
    std::string type() const override { return "Probe"; }
    Vector3 camera_center_at_time(double) const override { return Vector3(); }
    Quat camera_pose_at_time(double) const override { return Quat(); }
  };
  EXPECT_THROW(Probe(bad([](LinescanSensor& s) { s.lines = 0; })), ArgumentErr);
  EXPECT_THROW(Probe(bad([](LinescanSensor& s) { s.samples = -3; })), ArgumentErr);
  EXPECT_THROW(Probe(bad([](LinescanSensor& s) { s.line_period = 0; })), ArgumentErr);
  EXPECT_THROW(Probe(bad([](LinescanSensor& s) { s.line_period = NAN; })), ArgumentErr);
  EXPECT_THROW(Probe(bad([](LinescanSensor& s) { s.focal_length = -1; })), ArgumentErr);
  EXPECT_THROW(Probe(bad([](LinescanSensor& s) { s.pixel_pitch = INFINITY; })), ArgumentErr);
  EXPECT_THROW(Probe(bad([](LinescanSensor& s) { s.principal_sample = NAN; })), ArgumentErr);
  try {
    Probe p(bad([](LinescanSensor& s) { s.focal_length = 0; }));
    FAIL() << "a zero focal length should throw";
  } catch (ArgumentErr const& e) {
    EXPECT_NE(std::string(e.what()).find("focal_length"), std::string::npos) << e.what();
  }
}

TEST(LinescanModel, LineTimeMappingAndPerLineCentre) {
  LinescanSensor s = wobble_sensor();
  s.first_line_time = 12.5;
  s.line_period = 0.004;
  struct Moving : LinescanModel {
    using LinescanModel::LinescanModel;
    std::string type() const override { return "Moving"; }
    Vector3 camera_center_at_time(double t) const override { return Vector3(t, 2 * t, 0); }
    Quat camera_pose_at_time(double t) const override {
      return Quat::from_axis_angle(Vector3(0, 0, 1), t);
    }
  } cam(s);
  EXPECT_DOUBLE_EQ(cam.line_to_time(0), 12.5);
  EXPECT_DOUBLE_EQ(cam.line_to_time(250), 13.5);
  EXPECT_DOUBLE_EQ(cam.time_to_line(13.5), 250);
  EXPECT_NEAR(cam.time_to_line(cam.line_to_time(-7.25)), -7.25, 1e-10);  // t rounds to ~1e-15 s
  // The centre and pose follow the row, not the column.
  EXPECT_EQ(cam.camera_center(Vector2(3, 250)), Vector3(13.5, 27, 0));
  EXPECT_EQ(cam.camera_center(Vector2(700, 250)), Vector3(13.5, 27, 0));
  Quat const q = cam.camera_pose(Vector2(10, 250));
  EXPECT_NEAR(q.rotate(Vector3(1, 0, 0))(0), std::cos(13.5), 1e-15);
  // The default search margin is half the lines; it can be changed, not made negative.
  EXPECT_DOUBLE_EQ(cam.search_margin_lines(), 500);
  cam.set_search_margin_lines(3);
  EXPECT_DOUBLE_EQ(cam.search_margin_lines(), 3);
  EXPECT_THROW(cam.set_search_margin_lines(-1), ArgumentErr);
  EXPECT_THROW(cam.set_search_margin_lines(NAN), ArgumentErr);
}

TEST(LinescanModel, PixelToVectorIsThePosedPerspectiveRay) {
  WobblingScanner cam;
  // Line 250 is read at t = 0.25 with theta = 0.2: column u looks along camera
  // (u - 400, 0, 1000), pitched by theta towards +y and flipped to look down.
  double const th = WobblingScanner::theta(0.25);
  Vector3 const d = cam.pixel_to_vector(Vector2(650, 250));
  Vector3 const expect = normalize(Vector3(250, 1000 * std::sin(th), -1000 * std::cos(th)));
  EXPECT_NEAR(norm_2(d - expect), 0, 1e-15);
  EXPECT_THROW(cam.pixel_to_vector(Vector2(NAN, 3)), PixelToRayErr);
}

TEST(LinescanModel, RoundTripOverTheWholeImage) {
  WobblingScanner cam;
  // Every pixel's ray meets the ground; the ground point must come back to a pixel whose
  // ray passes through it (it may be another sighting of the same point: see below).
  double worst_ray = 0, worst_pix = 0;
  int same = 0, total = 0;
  for (int j = 0; j <= 20; ++j)
    for (int i = 0; i <= 16; ++i) {
      Vector2 const pix(799.0 * i / 16, 999.0 * j / 20);
      Vector3 const d = cam.pixel_to_vector(pix), c = cam.camera_center(pix);
      Vector3 const p = c + d * (-c(2) / d(2));
      Vector2 const back = cam.point_to_pixel(p);
      worst_ray = std::max(worst_ray, ray_distance(cam, back, p));
      ++total;
      if (std::abs(back(1) - pix(1)) < 1e-3) {
        ++same;
        worst_pix = std::max(worst_pix, norm_2(back - pix));
      }
    }
  EXPECT_LT(worst_ray, 1e-6);
  EXPECT_LT(worst_pix, 1e-6);
  EXPECT_GT(same, total / 3);  // points seen once come back to their own pixel
}

TEST(LinescanModel, PointSeenSeveralTimes) {
  WobblingScanner cam;
  double const t_lo = cam.line_to_time(-cam.search_margin_lines());
  double const t_hi = cam.line_to_time(cam.number_of_lines() - 1 + cam.search_margin_lines());
  // The image's rows span -0.5 to lines - 0.5.
  double const first = cam.line_to_time(-0.5), last = cam.line_to_time(cam.number_of_lines() - 0.5);
  for (double y : {-150.0, -100.0, 30.0, 60.0, 120.0, 200.0}) {
    std::vector<double> const roots = sightings(y, t_lo, t_hi);
    ASSERT_FALSE(roots.empty()) << y;
    Vector3 const p(40, y, 0);
    Vector2 const pix = cam.point_to_pixel(p);
    EXPECT_LT(ray_distance(cam, pix, p), 1e-6) << "y = " << y;
    double const t = cam.line_to_time(pix(1));
    std::vector<double> inside;
    for (double r : roots)
      if (r >= first && r <= last) inside.push_back(r);
    if (roots.size() % 2 == 0) {
      // The ends of the range do not bracket: the scan takes the earliest sighting within
      // the image, or the one nearest the image when none is inside.
      double const want = !inside.empty() ? inside.front() : (roots.back() < 0 ? roots.back() : roots.front());
      EXPECT_NEAR(t, want, 1e-9) << "y = " << y;
    } else {
      // Brent's root from the ends' bracket, when it is within the image; else the scan.
      ASSERT_FALSE(inside.empty());
      double nearest = 1e9;
      for (double r : inside) nearest = std::min(nearest, std::abs(r - t));
      EXPECT_LT(nearest, 1e-9) << "y = " << y;
    }
  }
  // The expected cases, from the sightings above: y = -100 is seen at t = 0.653 and 0.821
  // in the image (and twice before it), y = -150 only before the image.
  EXPECT_NEAR(cam.point_to_pixel(Vector3(0, -100, 0))(1), 652.8, 0.1);
  EXPECT_NEAR(cam.point_to_pixel(Vector3(0, -150, 0))(1), -120.2, 0.1);
}

TEST(LinescanModel, PointsNotSeenThrow) {
  WobblingScanner cam;
  try {
    cam.point_to_pixel(Vector3(0, 1e5, 0));
    FAIL() << "a point far ahead of the flight should not be seen";
  } catch (PointToPixelErr const& e) {
    std::string const what = e.what();
    EXPECT_NE(what.find("never"), std::string::npos) << what;
    EXPECT_NE(what.find("Wobbling"), std::string::npos) << what;
  }
  try {
    cam.point_to_pixel(Vector3(0, 20, 3000));  // above the scanner, crossed from behind
    FAIL() << "a point above a downward-looking scanner should not be seen";
  } catch (PointToPixelErr const& e) {
    EXPECT_NE(std::string(e.what()).find("behind"), std::string::npos) << e.what();
  }
  EXPECT_THROW(cam.point_to_pixel(Vector3(0, NAN, 0)), PointToPixelErr);
  // With no margin, a point seen only before the first line is not seen.
  EXPECT_NO_THROW(cam.point_to_pixel(Vector3(0, -150, 0)));
  cam.set_search_margin_lines(0);
  EXPECT_THROW(cam.point_to_pixel(Vector3(0, -150, 0)), PointToPixelErr);
}

TEST(LinescanModel, RowMapsMatchTheSinglePointFunctions) {
  using namespace vw::camera::test;
  WobblingScanner const cam;
  // Ground points seen once, several times (the swinging pointing), never (far along the
  // track), above the scanner (crossed from behind), and not finite.
  std::vector<Vector3> points;
  for (int j = 0; j <= 60; ++j)
    for (int i = 0; i <= 6; ++i) points.push_back(Vector3(-400 + 130.0 * i, -600 + 20.0 * j, 0));
  points.push_back(Vector3(0, 20, 3000));
  points.push_back(Vector3(0, 1e5, 0));
  points.push_back(Vector3(INFINITY, 0, 0));
  points.push_back(Vector3(0, NAN, 0));
  // Rows of pixels (one line each, as camera_transform asks), and non-finite ones.
  std::vector<Vector2> pixels = pixel_grid(-50, 850, -20, 1020, 37, 9);
  pixels.push_back(Vector2(INFINITY, 3));
  pixels.push_back(Vector2(4, NAN));
  EXPECT_NE(what_of([&] { cam.point_to_pixel(Vector3(0, 1e5, 0)); }).find("never"), std::string::npos);
  RowMapCounts const n = check_row_maps(cam, points, pixels);
  EXPECT_GT(n.points_imaged, 100);
  EXPECT_GT(n.points_refused, 100);
  EXPECT_EQ(n.pixels_with_ray, 37 * 9);
  EXPECT_EQ(n.pixels_without, 2);
}
