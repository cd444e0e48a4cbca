// Tests of vw/Camera/LensDistortion.h: hand-derived values of the Tsai and Brown-Conrady
// formulas, the accuracy of the iterative inverses over a whole image, the errors where no
// inverse exists, and the parameter text.
#include <vw/Camera/LensDistortion.h>
#include <vw/Camera/PinholeModel.h>

#include <gtest/gtest.h>

#include "CameraTestSupport.h"

#include <cmath>
#include <sstream>
#include <string>

using namespace vw;
using namespace vw::camera;

namespace {
using namespace vw::camera::test;


PinholeModel camera_with(LensDistortion const& d, double pitch = 1.0) {
  return PinholeModel(Vector3(), identity(), 500, 400, 320, 240, Vector3(1, 0, 0),
                      Vector3(0, 1, 0), Vector3(0, 0, 1), d, pitch);
}

// The real calibration of opencv-doc's left camera (left_intrinsics.yml).
TsaiLensDistortion left_camera_tsai() {
  return TsaiLensDistortion(vec({-2.6637260909660682e-01, -3.8588898922304653e-02,
                                 1.7831947042852964e-03, -2.8122100441115472e-04,
                                 2.3839153080878486e-01}));
}

BrownConradyDistortion some_brown_conrady() {
  BrownConradyDistortion::Coefficients c;
  c.xp = 0.02;  // mm, with a 0.01 mm pixel pitch: 2 px
  c.yp = -0.01;
  c.k1 = -2e-3;  // per mm^2; the image is 6.4 x 4.8 mm
  c.k2 = 4e-5;
  c.k3 = -1e-7;
  c.p1 = 3e-4;
  c.p2 = -2e-6;
  c.phi = 0.7;
  return BrownConradyDistortion(c);
}

} // namespace

TEST(LensDistortion, TsaiMatchesTheHandComputedFormula) {
  // x = 0.5, y = -0.25: r^2 = 0.3125, radial = 1 + 0.1 r^2 + 0.01 r^4 = 1.0322265625,
  // x' = 0.5 * radial + 2 * 0.001 * (-0.125) + 0.002 * (0.3125 + 0.5) = 0.51748828125,
  // y' = -0.25 * radial + 0.001 * (0.3125 + 0.125) + 2 * 0.002 * (-0.125) = -0.258119140625.
  TsaiLensDistortion tsai(vec({0.1, 0.01, 0.001, 0.002}));
  EXPECT_EQ(tsai.coefficients().k3, 0);
  PinholeModel cam = camera_with(tsai);
  Vector2 const d = tsai.distorted_coordinates(cam, Vector2(320 + 500 * 0.5, 240 - 400 * 0.25));
  EXPECT_NEAR(d(0), 578.744140625, 1e-9);
  EXPECT_NEAR(d(1), 136.75234375, 1e-9);
  // k3 multiplies r^6: adding k3 = 0.5 moves x' by 0.5 * 0.5 * r^6.
  TsaiLensDistortion tsai5(vec({0.1, 0.01, 0.001, 0.002, 0.5}));
  Vector2 const d5 = tsai5.distorted_coordinates(cam, Vector2(570, 140));
  EXPECT_NEAR(d5(0) - d(0), 500 * 0.25 * std::pow(0.3125, 3), 1e-9);
  EXPECT_NEAR(d5(1) - d(1), 400 * -0.125 * std::pow(0.3125, 3), 1e-9);
  // The principal point does not move.
  EXPECT_EQ(tsai5.distorted_coordinates(cam, Vector2(320, 240)), Vector2(320, 240));
}

TEST(LensDistortion, BrownConradyMatchesTheHandComputedFormula) {
  // Pixel pitch 1, point offset (0, 0), K1 = 1e-6, P1 = 1e-6, phi = 0, at the measured pixel
  // (100, 0): r^2 = 1e4; radial dx = 100 * 1e-6 * 1e4 = 1; decentering
  // dx = P1 (2 x y cos 0 - (r^2 + 2 x^2) sin 0) = 0, dy = P1 (r^2 + 2 y^2) cos 0 = 0.01.
  BrownConradyDistortion::Coefficients k;
  k.k1 = 1e-6;
  k.p1 = 1e-6;
  BrownConradyDistortion bc(k);
  PinholeModel cam(Vector3(), identity(), 500, 500, 0, 0, Vector3(1, 0, 0), Vector3(0, 1, 0),
                   Vector3(0, 0, 1), bc);
  Vector2 u = bc.undistorted_coordinates(cam, Vector2(100, 0));
  EXPECT_NEAR(u(0), 101, 1e-12);
  EXPECT_NEAR(u(1), 0.01, 1e-12);
  // phi = 90 degrees turns the decentering: dx = -P1 (r^2 + 2 x^2) = -0.03, dy = 0.
  k.phi = M_PI / 2;
  bc = BrownConradyDistortion(k);
  u = bc.undistorted_coordinates(cam, Vector2(100, 0));
  EXPECT_NEAR(u(0), 101 - 0.03, 1e-12);
  EXPECT_NEAR(u(1), 0, 1e-12);
  // The principal point offset: with only xp = 2 (pitch 0.5, so 4 px) the correction is a
  // shift by -xp; P2 adds P2 r^2 to the decentering profile.
  BrownConradyDistortion::Coefficients s;
  s.xp = 2;
  PinholeModel cam2 = camera_with(BrownConradyDistortion(s), 0.5);
  u = cam2.lens_distortion().undistorted_coordinates(cam2, Vector2(10, 20));
  EXPECT_NEAR(u(0), 6, 1e-12);
  EXPECT_NEAR(u(1), 20, 1e-12);
  BrownConradyDistortion::Coefficients q;
  q.p2 = 1e-10;  // dy = P2 r^2 (r^2 + 2 y^2) at phi = 0; at (0, 100): 1e-10 * 1e4 * 3e4
  BrownConradyDistortion bq(q);
  u = bq.undistorted_coordinates(cam, Vector2(0, 100));
  EXPECT_NEAR(u(0), 0, 1e-12);
  EXPECT_NEAR(u(1), 100.03, 1e-12);
}

TEST(LensDistortion, InversesAreAccurateOverTheWholeImage) {
  NullLensDistortion null;
  TsaiLensDistortion const tsai = left_camera_tsai();
  BrownConradyDistortion const bc = some_brown_conrady();
  for (LensDistortion const* d : {static_cast<LensDistortion const*>(&null),
                                  static_cast<LensDistortion const*>(&tsai),
                                  static_cast<LensDistortion const*>(&bc)}) {
    SCOPED_TRACE(d->name());
    PinholeModel const cam = camera_with(*d, d == &bc ? 0.01 : 1.0);
    double worst_undistort = 0, worst_distort = 0, largest_shift = 0;
    for (double v = 0; v <= 479; v += 479.0 / 30)
      for (double u = 0; u <= 639; u += 639.0 / 40) {
        Vector2 const p(u, v);
        Vector2 const und = d->undistorted_coordinates(cam, p);
        worst_undistort = std::max(worst_undistort, norm_2(d->distorted_coordinates(cam, und) - p));
        Vector2 const dis = d->distorted_coordinates(cam, p);
        worst_distort = std::max(worst_distort, norm_2(d->undistorted_coordinates(cam, dis) - p));
        largest_shift = std::max(largest_shift, norm_2(und - p));
      }
    EXPECT_LT(worst_undistort, 1e-8);
    EXPECT_LT(worst_distort, 1e-8);
    if (d != &null) {
      EXPECT_GT(largest_shift, 5.0) << "the distortion should be substantial";
    }
  }
}

TEST(LensDistortion, NoInverseBeyondTheFoldIsAClearError) {
  // x' = x (1 - 0.5 r^2) peaks at r = sqrt(2/3) with r' = 0.544: a distorted radius of 0.7
  // has no undistorted preimage.
  TsaiLensDistortion strong(vec({-0.5, 0, 0, 0}));
  PinholeModel const cam = camera_with(strong);
  EXPECT_THROW(strong.undistorted_coordinates(cam, Vector2(320 + 500 * 0.7, 240)), PixelToRayErr);
  EXPECT_THROW(TsaiLensDistortion::undistort_normalized(strong.coefficients(), Vector2(0, 0.7)),
               PixelToRayErr);
  // Forward, beyond the fold (r = 1.6: r (1 - 0.5 r^2) = -0.45 would land back inside the
  // image, mirrored) is refused as well, by the model and by PinholeModel's fast path.
  EXPECT_FALSE(TsaiLensDistortion::in_domain(strong.coefficients(), 1.6 * 1.6));
  EXPECT_FALSE(TsaiLensDistortion::in_domain(strong.coefficients(), 0.9 * 0.9));  // slope < 0
  EXPECT_TRUE(TsaiLensDistortion::in_domain(strong.coefficients(), 0.8 * 0.8));
  EXPECT_THROW(strong.distorted_coordinates(cam, Vector2(320 + 500 * 1.6, 240)), PointToPixelErr);
  EXPECT_THROW(cam.point_to_pixel(Vector3(1.6, 0, 1)), PointToPixelErr);
  EXPECT_THROW(cam.point_to_pixel(Vector3(0, -0.9, 1)), PointToPixelErr);
  EXPECT_NEAR(cam.point_to_pixel(Vector3(0.5, 0, 1))(0), 320 + 500 * 0.5 * (1 - 0.125), 1e-12);
  // ...while inside the fold it inverts.
  Vector2 const n = TsaiLensDistortion::undistort_normalized(strong.coefficients(), Vector2(0.5, 0));
  EXPECT_NEAR(n(0) * (1 - 0.5 * n(0) * n(0)), 0.5, 1e-12);

  // Brown-Conrady: x_u = x (1 + K1 r^2) with K1 = -1e-6 peaks at r = 577 px (x_u = 385):
  // an ideal pixel 500 px from the centre is seen nowhere.
  BrownConradyDistortion::Coefficients k;
  k.k1 = -1e-6;
  BrownConradyDistortion bc(k);
  PinholeModel const cam2 = camera_with(bc);
  EXPECT_THROW(bc.distorted_coordinates(cam2, Vector2(320 + 500, 240)), PointToPixelErr);
  Vector2 const seen = bc.distorted_coordinates(cam2, Vector2(320 + 300, 240));
  EXPECT_NEAR(bc.undistorted_coordinates(cam2, seen)(0), 620, 1e-8);
}

TEST(LensDistortion, ParametersTextRoundTripsExactly) {
  BrownConradyDistortion const bc = some_brown_conrady();
  std::ostringstream os;
  bc.write_parameters(os);
  EXPECT_NE(os.str().find("phi 0.69999999999999996"), std::string::npos) << os.str();
  BrownConradyDistortion back;
  std::istringstream is("# a comment\n\n" + os.str());
  back.read_parameters(is, "text");
  EXPECT_EQ(back.parameters(), bc.parameters());

  auto clone = bc.clone();
  EXPECT_EQ(clone->name(), "BrownConrady");
  EXPECT_EQ(clone->parameters(), bc.parameters());
  EXPECT_EQ(make_lens_distortion("Tsai")->parameter_names().size(), 5u);
  EXPECT_EQ(make_lens_distortion("Null")->parameters().size(), 0u);
}

TEST(LensDistortion, MalformedParametersNameTheSourceAndLine) {
  auto read = [](std::string const& text) {
    TsaiLensDistortion t;
    std::istringstream is(text);
    t.read_parameters(is, "cam.txt", 10);
    return t;
  };
  std::string const good = "k1 0.1\nk2 0.2\np1 0\np2 0\nk3 0\n";
  EXPECT_EQ(read(good).coefficients().k2, 0.2);
  std::string msg = what_of([&] { read("k1 0.1\nk2 x\n"); });
  EXPECT_NE(msg.find("cam.txt:11"), std::string::npos) << msg;
  msg = what_of([&] { read("k1 0.1\nk1 0.2\n"); });
  EXPECT_NE(msg.find("cam.txt:11: k1 given twice (first on line 10)"), std::string::npos) << msg;
  msg = what_of([&] { read("k1 0.1\nk9 0.2\n"); });
  EXPECT_NE(msg.find("cam.txt:11: \"k9\" is not a parameter"), std::string::npos) << msg;
  msg = what_of([&] { read("k1 0.1\nk2 0.2\np1 0\np2 0\n"); });
  EXPECT_NE(msg.find("k3, which is missing"), std::string::npos) << msg;
  EXPECT_THROW(read("k1 0.1 0.2\nk2 0\np1 0\np2 0\nk3 0\n"), ArgumentErr);
  EXPECT_THROW(read("k1 nan\nk2 0\np1 0\np2 0\nk3 0\n"), ArgumentErr);
  EXPECT_THROW(read("k1 1e999\nk2 0\np1 0\np2 0\nk3 0\n"), ArgumentErr);
  EXPECT_THROW(make_lens_distortion("Fisheye"), ArgumentErr);
  EXPECT_THROW(TsaiLensDistortion(vec({1, 2, 3})), ArgumentErr);
  EXPECT_THROW(BrownConradyDistortion(vec({1, 2, 3, 4, 5})), ArgumentErr);
  EXPECT_THROW(NullLensDistortion().set_parameters(vec({1})), ArgumentErr);
}

// The non-throwing forms: true and the same pixel where the throwing ones return, false
// exactly where they throw.
TEST(LensDistortion, TryFormsAgreeWithTheThrowingOnes) {
  TsaiLensDistortion const strong(vec({-0.5, 0, 0, 0}));
  BrownConradyDistortion const bc(vec({0, 0, 3e-7, 0, 0, 0, 0, 0}));
  NullLensDistortion const null;
  int refused = 0;
  for (LensDistortion const* d : std::initializer_list<LensDistortion const*>{&strong, &bc, &null}) {
    PinholeModel const cam = camera_with(*d);
    for (int j = -12; j <= 12; ++j)
      for (int i = -12; i <= 12; ++i) {
        Vector2 const p(320 + 100.0 * i, 240 + 80.0 * j);
        for (bool forward : {true, false}) {
          Vector2 expected, got;
          bool threw = false;
          try {
            expected = forward ? d->distorted_coordinates(cam, p) : d->undistorted_coordinates(cam, p);
          } catch (PointToPixelErr const&) {
            threw = true;
          } catch (PixelToRayErr const&) {
            threw = true;
          }
          bool const ok = forward ? d->try_distorted_coordinates(cam, p, got) : d->try_undistorted_coordinates(cam, p, got);
          ASSERT_EQ(ok, !threw) << d->name() << " " << p << (forward ? " distort" : " undistort");
          if (ok) EXPECT_EQ(got, expected) << d->name() << " " << p;
          refused += threw;
        }
      }
  }
  EXPECT_GT(refused, 100);  // the strong barrel beyond its fold both ways, Brown-Conrady's inverse far out
}
