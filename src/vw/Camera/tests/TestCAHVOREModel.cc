// Tests of vw/Camera/CAHVOREModel.h: hand-derived fisheye projections and pupil offsets,
// equality with CAHVOR for a fixed-pupil perspective lens, round trips over whole 1024x1024
// images for perspective, fisheye and general lenses at short and long range, the .cahvore
// file, errors, and linearize_camera.
#include <vw/Camera/CAHVOREModel.h>
#include <vw/Camera/CameraTransform.h>
#include <vw/Image/ImageView.h>

#include <gtest/gtest.h>

#include "CameraTestSupport.h"
#include "RowMapCheck.h"

#include <cmath>
#include <fstream>
#include <iostream>
#include <numbers>
#include <random>
#include <string>

using namespace vw;
using namespace vw::camera;

namespace {

constexpr double kPi = std::numbers::pi;

void expect_near(Vector3 const& a, Vector3 const& b, double tol) {
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(a[i], b[i], tol) << "component " << i << " of " << a << " vs " << b;
}

std::string temp_path(std::string const& name) { return testing::TempDir() + "/vw_cahvore_" + name; }

std::string write_text(std::string const& name, std::string const& text) {
  std::string const path = temp_path(name);
  std::ofstream(path) << text;
  return path;
}

// A camera somewhere in the world and turned, 1024x1024 with focal length `f` px, the
// principal point near the centre and the optical axis half a degree off A.
CAHVOREModel make_camera(double f, Vector3 const& R, Vector3 const& E, double L) {
  Quat const q = Quat::from_axis_angle(Vector3(-0.2, 0.9, 0.4), 1.1);
  CAHVModel const lin(1.0, Vector2(1 / f, 1 / (1.003 * f)), 512.3, 509.7, Vector3(2.5, -1, 1.2),
                      q.rotate(Vector3(0, 0, 1)), q.rotate(Vector3(1, 0, 0)), q.rotate(Vector3(0, 1, 0)));
  Vector3 const O = q.rotate(normalize(Vector3(0.006, -0.004, 1)));
  return CAHVOREModel(lin.C, lin.A, lin.H, lin.V, O, R, E, L);
}

// The MER-navcam-like CAHVOR of TestCAHVORModel (45 degree field, barrel distortion).
CAHVORModel navcam_cahvor() {
  CAHVOREModel const m = make_camera(1236, Vector3(0, -0.1, 0.02), Vector3(0, 0, 0), 1);
  return CAHVORModel(m.C, m.A, m.H, m.V, m.O, m.R);
}

// Realistic entrance-pupil terms (metres): a few millimetres of pupil travel.
Vector3 const kPupil(0.01, -0.005, 0.001);

// Perspective with a moving pupil; fisheye whose image corners are about 90 degrees off the
// axis (hs = 724 / (pi / 2)); general (L = 0.4) with a 115 degree diagonal field.
CAHVOREModel perspective_lens() { return make_camera(1236, Vector3(0, -0.1, 0.02), kPupil, 1); }
CAHVOREModel fisheye_lens() { return make_camera(461, Vector3(0, -0.02, 0.001), kPupil, 0); }
CAHVOREModel general_lens() { return make_camera(700, Vector3(0.01, -0.03, 0.002), kPupil, 0.4); }

// The largest pixel error of the round trip over a grid covering the image (corners
// included) with points at `range` along each ray.
double round_trip_error(CAHVOREModel const& cam, double range) {
  double worst = 0;
  for (int j = 0; j <= 32; ++j)
    for (int i = 0; i <= 32; ++i) {
      Vector2 const pix(1023.0 * i / 32, 1023.0 * j / 32);
      Vector3 const dir = cam.pixel_to_vector(pix);
      EXPECT_NEAR(norm_2(dir), 1, 1e-14);
      Vector3 const P = cam.camera_center(pix) + dir * range;
      worst = std::max(worst, norm_2(cam.point_to_pixel(P) - pix));
    }
  return worst;
}

// The largest incidence angle (degrees) over the image corners.
double corner_angle(CAHVOREModel const& cam) {
  double worst = 0;
  for (Vector2 const pix : {Vector2(0, 0), Vector2(1023, 0), Vector2(0, 1023), Vector2(1023, 1023)})
    worst = std::max(worst, std::acos(dot_prod(cam.pixel_to_vector(pix), cam.O)) * 180 / kPi);
  return worst;
}

} // namespace

TEST(CAHVOREModel, HandDerivedEquidistantFisheye) {
  // O = A = +z, C = 0, hs = vs = 100, (hc, vc) = (500, 500), R = E = 0, L = 0: chi = theta,
  // p' = (lambda / theta) O + l, so u = hc + hs theta (l.H' / lambda): the pixel radius is
  // hs theta.
  CAHVOREModel const cam(Vector3(0, 0, 0), Vector3(0, 0, 1), Vector3(100, 0, 500),
                         Vector3(0, 100, 500), Vector3(0, 0, 1), Vector3(0, 0, 0),
                         Vector3(0, 0, 0), CAHVOREModel::fisheye);
  EXPECT_EQ(cam.type(), "CAHVORE");
  // 45 degrees towards +x.
  Vector2 pix = cam.point_to_pixel(Vector3(1, 0, 1));
  EXPECT_NEAR(pix[0], 500 + 100 * kPi / 4, 1e-12);
  EXPECT_NEAR(pix[1], 500, 1e-12);
  // 90 degrees towards -y: radius 50 pi.
  pix = cam.point_to_pixel(Vector3(0, -3, 0));
  EXPECT_NEAR(pix[0], 500, 1e-12);
  EXPECT_NEAR(pix[1], 500 - 50 * kPi, 1e-12);
  // 120 degrees towards (1, 1) / sqrt(2): a fisheye sees behind its centre.
  Vector3 const behind(std::sin(2 * kPi / 3) / std::sqrt(2.0), std::sin(2 * kPi / 3) / std::sqrt(2.0),
                       std::cos(2 * kPi / 3));
  pix = cam.point_to_pixel(behind * 7);
  double const r = 100 * 2 * kPi / 3 / std::sqrt(2.0);
  EXPECT_NEAR(pix[0], 500 + r, 1e-11);
  EXPECT_NEAR(pix[1], 500 + r, 1e-11);
  expect_near(cam.pixel_to_vector(Vector2(500 + r, 500 + r)), behind, 1e-14);
  expect_near(cam.pixel_to_vector(Vector2(500, 500)), Vector3(0, 0, 1), 0);
  expect_near(cam.camera_center(Vector2(500 + r, 500 + r)), Vector3(0, 0, 0), 0);
  // Straight behind: no pixel.
  EXPECT_THROW(cam.point_to_pixel(Vector3(0, 0, -1)), PointToPixelErr);
}

TEST(CAHVOREModel, HandDerivedPupilOffset) {
  // The fisheye above with E = (0.01, 0.002, 0): the ray of pixel (500, 500 - 50 pi) enters
  // at 90 degrees, through C + s O with s = (pi/2 / 1 - 1) (0.01 + 0.002 pi^2 / 4).
  CAHVOREModel const cam(Vector3(0, 0, 0), Vector3(0, 0, 1), Vector3(100, 0, 500),
                         Vector3(0, 100, 500), Vector3(0, 0, 1), Vector3(0, 0, 0),
                         Vector3(0.01, 0.002, 0), CAHVOREModel::fisheye);
  double const s = (kPi / 2 - 1) * (0.01 + 0.002 * kPi * kPi / 4);
  EXPECT_NEAR(cam.pupil_offset(kPi / 2), s, 1e-16);
  EXPECT_EQ(cam.pupil_offset(0), 0);
  Vector2 const pix(500, 500 - 50 * kPi);
  expect_near(cam.camera_center(pix), Vector3(0, 0, s), 1e-16);
  expect_near(cam.pixel_to_vector(pix), Vector3(0, -1, 0), 1e-15);
  // Every point of that ray, (0, -t, s), images to the pixel, near or far; the point
  // (0, -t, 0) at the same angle from C does not (it is seen farther out).
  for (double t : {0.05, 1.0, 1000.0}) {
    Vector2 const p = cam.point_to_pixel(Vector3(0, -t, s));
    EXPECT_NEAR(p[0], pix[0], 1e-9);
    EXPECT_NEAR(p[1], pix[1], 1e-9) << "t = " << t;
  }
  EXPECT_GT(norm_2(cam.point_to_pixel(Vector3(0, -0.05, 0)) - pix), 0.1);
  // The centre pixel looks along the axis from C itself.
  expect_near(cam.camera_center(Vector2(500, 500)), Vector3(0, 0, 0), 0);
  // Small angles: s ~ theta^2 / 6 e0 without cancellation.
  EXPECT_NEAR(cam.pupil_offset(1e-5), 1e-10 / 6 * 0.01, 1e-20);
}

TEST(CAHVOREModel, FixedPupilPerspectiveIsCAHVOR) {
  CAHVORModel const cahvor = navcam_cahvor();
  CAHVOREModel const cahvore(cahvor);
  EXPECT_EQ(cahvore.L, 1);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> off(-1.2, 1.2), range(0.3, 50);
  Vector3 const fwd = normalize(cahvor.A);
  Vector3 const side = normalize(cross_prod(fwd, Vector3(0, 0, 1))), up = cross_prod(fwd, side);
  for (int k = 0; k < 300; ++k) {
    Vector3 const P = cahvor.C + (fwd + side * off(rng) * 0.5 + up * off(rng) * 0.5) * range(rng);
    Vector2 const a = cahvor.point_to_pixel(P), b = cahvore.point_to_pixel(P);
    EXPECT_NEAR(a[0], b[0], 1e-9);
    EXPECT_NEAR(a[1], b[1], 1e-9);
  }
  for (int v = 0; v <= 1023; v += 93)
    for (int u = 0; u <= 1023; u += 93) {
      Vector2 const pix(u, v);
      expect_near(cahvore.pixel_to_vector(pix), cahvor.pixel_to_vector(pix), 1e-12);
      expect_near(cahvore.camera_center(pix), cahvor.C, 0);
    }
  // Behind the camera, as for CAHVOR.
  EXPECT_THROW(cahvore.point_to_pixel(cahvor.C - cahvor.A), PointToPixelErr);
}

TEST(CAHVOREModel, RoundTripPerspective) {
  CAHVOREModel const cam = perspective_lens();
  EXPECT_GT(corner_angle(cam), 25);
  for (double range : {0.5, 100.0}) {
    double const e = round_trip_error(cam, range);
    std::cout << cam.type() << " L = " << cam.L << ", range " << range << " m: round trip max error "
              << e << " px\n";
    EXPECT_LT(e, 1e-6) << range;
  }
}

TEST(CAHVOREModel, RoundTripFisheye) {
  CAHVOREModel const cam = fisheye_lens();
  EXPECT_GT(corner_angle(cam), 85);
  for (double range : {0.5, 100.0}) {
    double const e = round_trip_error(cam, range);
    std::cout << cam.type() << " L = " << cam.L << ", range " << range << " m: round trip max error "
              << e << " px\n";
    EXPECT_LT(e, 1e-6) << range;
  }
  // The moving pupil matters: the corner rays enter millimetres ahead of the centre's.
  EXPECT_GT(norm_2(cam.camera_center(Vector2(0, 0)) - cam.camera_center(Vector2(512, 510))), 1e-3);
}

TEST(CAHVOREModel, RoundTripGeneral) {
  CAHVOREModel const cam = general_lens();
  EXPECT_GT(corner_angle(cam), 55);
  for (double range : {0.5, 100.0}) {
    double const e = round_trip_error(cam, range);
    std::cout << cam.type() << " L = " << cam.L << ", range " << range << " m: round trip max error "
              << e << " px\n";
    EXPECT_LT(e, 1e-6) << range;
  }
}

TEST(CAHVOREModel, FieldLimits) {
  // L = 2: chi = tan(2 theta) / 2, so nothing 45 degrees or more off the axis is imaged.
  CAHVOREModel const narrow(Vector3(0, 0, 0), Vector3(0, 0, 1), Vector3(100, 0, 0),
                            Vector3(0, 100, 0), Vector3(0, 0, 1), Vector3(0, 0, 0),
                            Vector3(0, 0, 0), 2);
  EXPECT_NO_THROW(narrow.point_to_pixel(Vector3(0.9, 0, 1)));
  EXPECT_THROW(narrow.point_to_pixel(Vector3(1.1, 0, 1)), PointToPixelErr);
  // chi = tan(2 * 30 deg) / 2 = sqrt(3) / 2: pixel radius 100 chi.
  Vector2 const pix = narrow.point_to_pixel(Vector3(std::sin(kPi / 6), 0, std::cos(kPi / 6)));
  EXPECT_NEAR(pix[0], 50 * std::sqrt(3.0), 1e-12);
  // L = -0.5: chi = sin(theta / 2) / 0.5 stays below 2, so pixels farther than 200 from the
  // axis see nothing.
  CAHVOREModel const stereo(Vector3(0, 0, 0), Vector3(0, 0, 1), Vector3(100, 0, 0),
                            Vector3(0, 100, 0), Vector3(0, 0, 1), Vector3(0, 0, 0),
                            Vector3(0, 0, 0), -0.5);
  EXPECT_NO_THROW(stereo.pixel_to_vector(Vector2(150, 0)));
  try {
    stereo.pixel_to_vector(Vector2(210, 0));
    ADD_FAILURE() << "expected PixelToRayErr";
  } catch (PixelToRayErr const& e) {
    EXPECT_NE(std::string(e.what()).find("beyond the field"), std::string::npos) << e.what();
  }
  // A fold of the radial distortion, as for CAHVOR.
  CAHVOREModel const folded(Vector3(0, 0, 0), Vector3(0, 0, 1), Vector3(100, 0, 0),
                            Vector3(0, 100, 0), Vector3(0, 0, 1), Vector3(0, -0.3, 0),
                            Vector3(0, 0, 0), 0);
  EXPECT_THROW(folded.pixel_to_vector(Vector2(500, 0)), PixelToRayErr);
  EXPECT_THROW(folded.camera_center(Vector2(500, 0)), PixelToRayErr);
}

TEST(CAHVOREModel, BadParameters) {
  Vector3 const C(0, 0, 0), A(0, 0, 1), H(100, 0, 0), V(0, 100, 0), Z(0, 0, 0);
  EXPECT_THROW(CAHVOREModel(C, A, H, V, Vector3(0, 0, -1), Z, Z, 1), ArgumentErr);
  EXPECT_THROW(CAHVOREModel(C, A, H, V, Z, Z, Z, 1), ArgumentErr);
  EXPECT_THROW(CAHVOREModel(C, A, H, V, A, Vector3(-1, 0, 0), Z, 1), ArgumentErr);
  EXPECT_THROW(CAHVOREModel(C, A, H, V, A, Z, Vector3(NAN, 0, 0), 1), ArgumentErr);
  EXPECT_THROW(CAHVOREModel(C, A, H, V, A, Z, Z, INFINITY), ArgumentErr);
  EXPECT_THROW(CAHVOREModel(C, A, H, H, A, Z, Z, 1), ArgumentErr);
}

TEST(CAHVOREModel, FileRoundTrip) {
  for (CAHVOREModel const& cam : {perspective_lens(), fisheye_lens(), general_lens()}) {
    std::string const path = temp_path("copy.cahvore");
    cam.write_cahvore(path);
    CAHVOREModel const back(path);
    EXPECT_EQ(back.C, cam.C);
    EXPECT_EQ(back.A, cam.A);
    EXPECT_EQ(back.H, cam.H);
    EXPECT_EQ(back.V, cam.V);
    EXPECT_EQ(back.R, cam.R);
    EXPECT_EQ(back.E, cam.E);
    EXPECT_EQ(back.L, cam.L);
    expect_near(back.O, cam.O, 1e-16);
    std::ifstream in(path);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    char const* const type = cam.L == 1 ? "T = 1\n" : cam.L == 0 ? "T = 2\n" : "T = 3\n";
    EXPECT_NE(text.find(type), std::string::npos) << text;
    EXPECT_NE(text.find("\nP = "), std::string::npos) << text;
  }
}

TEST(CAHVOREModel, ReadsJPLStyleFile) {
  // A Model line without a lens type, so that T and P alone decide (the Model line's own
  // type is tested in TestCAHVFile.cc).
  std::string const head =
      "Dimensions = 1024 1024\n"
      "Model = CAHVORE = general\n"
      "C = 0.1 0.2 1.5\nA = 0 0 1\nH = 700 0 512\nV = 0 700 510\n"
      "O = 0 0.01 1\nR = 0.01 -0.03 0.002\nE = 0.01 -0.005 0.001\n";
  CAHVOREModel const general(write_text("general.cahvore", head + "T = 3\nP = 0.4\nS =\n 1 0\n 0 1\n"));
  EXPECT_EQ(general.L, 0.4);
  EXPECT_EQ(general.E, Vector3(0.01, -0.005, 0.001));
  expect_near(general.O, normalize(Vector3(0, 0.01, 1)), 1e-16);
  EXPECT_EQ(CAHVOREModel(write_text("fish.cahvore", head + "T = 2\n")).L, 0);
  EXPECT_EQ(CAHVOREModel(write_text("persp.cahvore", head + "T = 1\nP = 0.7\n")).L, 1);
  EXPECT_EQ(CAHVOREModel(write_text("ponly.cahvore", head + "P = 0.25\n")).L, 0.25);

  auto const message = [&](std::string const& name, std::string const& text) {
    try {
      CAHVOREModel const m(write_text(name, text));
      ADD_FAILURE() << name << " was accepted";
    } catch (ArgumentErr const& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  std::string msg = message("t4.cahvore", head + "T = 4\n");
  EXPECT_NE(msg.find("line 10"), std::string::npos) << msg;
  EXPECT_NE(msg.find("t4.cahvore"), std::string::npos) << msg;
  msg = message("t3.cahvore", head + "T = 3\n");
  EXPECT_NE(msg.find("'P'"), std::string::npos) << msg;
  msg = message("none.cahvore", head);
  EXPECT_NE(msg.find("'T'"), std::string::npos) << msg;
  msg = message("noe.cahvore", "C = 0 0 0\nA = 0 0 1\nH = 1 0 0\nV = 0 1 0\nO = 0 0 1\nR = 0 0 0\nT = 1\n");
  EXPECT_NE(msg.find("'E'"), std::string::npos) << msg;
  msg = message("badp.cahvore", head + "T = 3\nP = fast\n");
  EXPECT_NE(msg.find("line 11"), std::string::npos) << msg;
  msg = message("back.cahvore", "C = 0 0 0\nA = 0 0 1\nH = 1 0 0\nV = 0 1 0\nO = 0 0 -1\n"
                                "R = 0 0 0\nE = 0 0 0\nT = 2\n");
  EXPECT_NE(msg.find("O.A"), std::string::npos) << msg;
  EXPECT_THROW(CAHVOREModel(temp_path("missing.cahvore")), IOErr);
  // A CAHVORE file is not a CAHVOR one.
  EXPECT_THROW(CAHVORModel(write_text("not_cahvor.cahvore", head + "T = 2\n")), ArgumentErr);
}

TEST(CAHVOREModel, Linearize) {
  // A fixed-pupil perspective lens fits as its CAHVOR does.
  CAHVORModel const cahvor = navcam_cahvor();
  double worst_or = 0, worst_ore = 0;
  CAHVModel const a = linearize_camera(cahvor, 1024, 1024, &worst_or);
  CAHVModel const b = linearize_camera(CAHVOREModel(cahvor), 1024, 1024, &worst_ore);
  EXPECT_NEAR(worst_or, worst_ore, 1e-9);
  expect_near(a.A, b.A, 1e-12);
  expect_near(a.H, b.H, 1e-8);
  expect_near(a.V, b.V, 1e-8);

  // Only r0 with L = 1 is linear: the fit is exact whatever E (directions only).
  CAHVOREModel const linear = make_camera(1236, Vector3(0.05, 0, 0), kPupil, 1);
  double worst = 1;
  CAHVModel const lin = linearize_camera(linear, 1024, 1024, &worst);
  EXPECT_LT(worst, 1e-6);
  Vector2 const pix(100, 900);
  Vector2 const back = lin.point_to_pixel(lin.C + linear.pixel_to_vector(pix) * 1000.0);
  EXPECT_NEAR(back[0], pix[0], 1e-6);
  EXPECT_NEAR(back[1], pix[1], 1e-6);

  // The general lens: the residual reported is the true largest error over the grid, and
  // far smaller than that of its CAHV part as it stands.
  CAHVOREModel const cam = general_lens();
  CAHVModel const fit = linearize_camera(cam, 1024, 1024, &worst);
  double check = 0, naive = 0;
  CAHVModel const part = cam.cahv();
  for (int j = 0; j < 32; ++j)
    for (int i = 0; i < 32; ++i) {
      Vector2 const p(1023.0 * i / 31, 1023.0 * j / 31);
      Vector3 const d = cam.pixel_to_vector(p);
      check = std::max(check, norm_2(fit.point_to_pixel(fit.C + d) - p));
      naive = std::max(naive, norm_2(part.point_to_pixel(part.C + d) - p));
    }
  std::cout << "general lens (L = 0.4) linearized: max residual " << worst << " px (its CAHV part: "
            << naive << " px)\n";
  EXPECT_NEAR(worst, check, 1e-9);
  EXPECT_GT(worst, 1);
  EXPECT_LT(worst, 0.5 * naive);
  EXPECT_THROW(linearize_camera(cam, 1, 100), ArgumentErr);
}

TEST(CAHVOREModel, LinearizeCameraTransform) {
  // A fixed-pupil CAHVORE resamples exactly as its CAHVOR (barrel distortion, 96x80).
  CAHVORModel const cahvor(Vector3(), Vector3(0, 0, 1), Vector3(125, 0, 47.5), Vector3(0, 125, 39.5),
                           normalize(Vector3(0.01, 0, 1)), Vector3(0, -0.25, 0.05));
  CAHVOREModel const cahvore(cahvor);
  ImageView<float> image(96, 80);
  for (int y = 0; y < 80; ++y)
    for (int x = 0; x < 96; ++x) image(x, y) = float(100 + 60 * std::sin(0.3 * x) * std::cos(0.2 * y));
  ImageView<float> const a = linearize_camera_transform(image, cahvor);
  ImageView<float> const b = linearize_camera_transform(image, cahvore);
  double worst = 0, moved = 0;
  for (int y = 0; y < 80; ++y)
    for (int x = 0; x < 96; ++x) {
      worst = std::max(worst, double(std::abs(a(x, y) - b(x, y))));
      moved = std::max(moved, double(std::abs(a(x, y) - image(x, y))));
    }
  EXPECT_LT(worst, 1e-3);
  EXPECT_GT(moved, 5);  // the transform did resample
}

TEST(CAHVOREModel, RowMapsMatchTheSinglePointFunctions) {
  using namespace vw::camera::test;
  Vector3 const C(0.2, -0.1, 0.3), A(0, 0, 1), H(100, 0, 0), V(0, 100, 0), O(0, 0, 1);
  // A perspective lens with a moving pupil, a narrow one (nothing 45 degrees off the axis),
  // a stereographic-like one whose field ends (|L chi| > 1), a folded fisheye, and a pupil so
  // far out that the incidence-angle solve fails for points close to the lens.
  CAHVOREModel const models[] = {
      CAHVOREModel(C, A, H, V, O, Vector3(0, -0.05, 0.01), Vector3(0.01, -0.005, 0.001), 1),
      CAHVOREModel(C, A, H, V, O, Vector3(), Vector3(), 2),
      CAHVOREModel(C, A, H, V, O, Vector3(), Vector3(0.02, 0, 0), -0.5),
      CAHVOREModel(C, A, H, V, O, Vector3(0, -0.3, 0), Vector3(), 0),
      CAHVOREModel(C, A, H, V, O, Vector3(), Vector3(5, 0, 0), 0)};
  for (CAHVOREModel const& cam : models) {
    std::vector<Vector3> points = sphere_points(C, 2, 400);
    for (Vector3 const& p : sphere_points(C, 0.05, 200)) points.push_back(p);
    points.push_back(C);
    points.push_back(Vector3(NAN, NAN, 0));
    std::vector<Vector2> pixels = pixel_grid(-600, 600, -500, 500, 49, 41);
    pixels.push_back(Vector2(INFINITY, 0));
    RowMapCounts const n = check_row_maps(cam, points, pixels);
    EXPECT_GT(n.points_imaged, 30) << cam;
    EXPECT_GT(n.points_refused, 0) << cam;  // the fisheyes image nearly the whole sphere
    EXPECT_GT(n.pixels_with_ray, 20) << cam;
    EXPECT_GT(n.pixels_without, 0) << cam;
  }
  // The failures the row maps must report, each seen through the single-point API.
  auto refused = [](CAHVOREModel const& cam, std::vector<Vector3> const& pts, char const* why) {
    int count = 0;
    for (Vector3 const& p : pts)
      count += what_of([&] { cam.point_to_pixel(p); }).find(why) != std::string::npos;
    return count;
  };
  EXPECT_GT(refused(models[1], sphere_points(C, 2, 400), "more than the lens"), 0);
  EXPECT_GT(refused(models[4], sphere_points(C, 0.05, 200), "did not converge"), 0);
  EXPECT_NE(what_of([&] { models[2].pixel_to_vector(Vector2(590, 0)); }).find("beyond the field"), std::string::npos);
  EXPECT_NE(what_of([&] { models[3].pixel_to_vector(Vector2(500, 0)); }).find("fold"), std::string::npos);
}
