// Tests of vw/Camera/CAHVORModel.h: hand-derived distorted projections, the Newton back
// projection (round trip over a whole 1024x1024 navcam-like image, the fold of the
// distortion), the .cahvor file, and linearize_camera with its residual.
#include <vw/Camera/CAHVORModel.h>
#include <vw/Camera/CameraTransform.h>
#include <vw/Image/ImageView.h>

#include <gtest/gtest.h>

#include "CameraTestSupport.h"
#include "RowMapCheck.h"

#include <cmath>
#include <fstream>
#include <iostream>
#include <random>
#include <string>

using namespace vw;
using namespace vw::camera;

namespace {

void expect_near(Vector3 const& a, Vector3 const& b, double tol) {
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(a[i], b[i], tol) << "component " << i << " of " << a << " vs " << b;
}

std::string temp_path(std::string const& name) { return testing::TempDir() + "/vw_cahvor_" + name; }

std::string write_text(std::string const& name, std::string const& text) {
  std::string const path = temp_path(name);
  std::ofstream(path) << text;
  return path;
}

// A MER-navcam-like camera: 1024x1024, 45 degree field (hs ~ 1236 px), the optical axis half
// a degree off A, barrel distortion R = (0, -0.1, 0.02) on tan^2 of the angle off O (about 30
// pixels at the corners), somewhere in the world and turned.
CAHVORModel navcam() {
  Quat const q = Quat::from_axis_angle(Vector3(-0.2, 0.9, 0.4), 1.1);
  CAHVModel const lin(1.0, Vector2(1 / 1236.0, 1 / 1240.0), 512.3, 509.7, Vector3(2.5, -1, 1.2),
                      q.rotate(Vector3(0, 0, 1)), q.rotate(Vector3(1, 0, 0)), q.rotate(Vector3(0, 1, 0)));
  Vector3 const O = q.rotate(normalize(Vector3(0.006, -0.004, 1)));
  return CAHVORModel(lin.C, lin.A, lin.H, lin.V, O, Vector3(0, -0.1, 0.02));
}

// Max pixel distance over a grid of `cam`'s rays between the pixels and where `lin` images
// the rays; and the RMS.
void fit_error(CAHVORModel const& cam, CAHVModel const& lin, double& worst, double& rms) {
  worst = 0;
  double sum = 0;
  int n = 0;
  for (int v = 0; v <= 1023; v += 31)
    for (int u = 0; u <= 1023; u += 31) {
      Vector2 const pix(u, v);
      double const e = norm_2(lin.point_to_pixel(cam.C + cam.pixel_to_vector(pix)) - pix);
      worst = std::max(worst, e);
      sum += e * e;
      ++n;
    }
  rms = std::sqrt(sum / n);
}

} // namespace

TEST(CAHVORModel, HandDerivedProjections) {
  // O = A = +z, C = 0, hs = vs = 100, principal point 0: H = (100, 0, 0), V = (0, 100, 0),
  // R = (0, -0.1, 0.02). P = (1, 0, 2): zeta = 2, l = (1, 0, 0), tau = 1/4,
  // mu = -0.1 / 4 + 0.02 / 16 = -0.02375, p' = (0.97625, 0, 2): u = 100 * 0.97625 / 2.
  CAHVORModel const a(Vector3(0, 0, 0), Vector3(0, 0, 1), Vector3(100, 0, 0), Vector3(0, 100, 0),
                      Vector3(0, 0, 1), Vector3(0, -0.1, 0.02));
  EXPECT_EQ(a.type(), "CAHVOR");
  Vector2 pix = a.point_to_pixel(Vector3(1, 0, 2));
  EXPECT_NEAR(pix[0], 48.8125, 1e-12);
  EXPECT_NEAR(pix[1], 0, 1e-12);
  expect_near(a.pixel_to_vector(Vector2(48.8125, 0)), Vector3(1, 0, 2) / std::sqrt(5.0), 1e-14);

  // O tilted from A: O = (0, 0.6, 0.8), only r0 = 0.1. P = (0, 0, 10): zeta = 8,
  // l = P - 8 O = (0, -4.8, 3.6), mu = r0, p' = P + 0.1 l = (0, -0.48, 10.36):
  // u = 0, v = 100 * -0.48 / 10.36. (O is given unnormalized: the constructor normalizes it.)
  CAHVORModel const b(Vector3(0, 0, 0), Vector3(0, 0, 1), Vector3(100, 0, 0), Vector3(0, 100, 0),
                      Vector3(0, 3, 4), Vector3(0.1, 0, 0));
  expect_near(b.O, Vector3(0, 0.6, 0.8), 1e-16);
  pix = b.point_to_pixel(Vector3(0, 0, 10));
  EXPECT_NEAR(pix[0], 0, 1e-12);
  EXPECT_NEAR(pix[1], -48.0 / 10.36, 1e-12);
  expect_near(b.pixel_to_vector(pix), Vector3(0, 0, 1), 1e-14);

  // Without distortion it is its CAHV.
  CAHVModel const lin(Vector3(1, 2, 3), Vector3(0, 0, 1), Vector3(100, 0, 50), Vector3(0, 200, 40));
  CAHVORModel const plain(lin);
  pix = plain.point_to_pixel(Vector3(2, 4, 5));
  EXPECT_DOUBLE_EQ(pix[0], 100);
  EXPECT_DOUBLE_EQ(pix[1], 240);
  EXPECT_EQ(plain.camera_pose(), lin.camera_pose());
  EXPECT_EQ(plain.camera_center(), lin.C);
}

TEST(CAHVORModel, RoundTripOverA1024NavcamImage) {
  CAHVORModel const cam = navcam();
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> range(0.3, 500);
  double worst = 0, worst_dir = 0;
  for (int v = 0; v <= 1024; v += 16)
    for (int u = 0; u <= 1024; u += 16) {
      Vector2 const pix(u - 0.5, v - 0.5);
      Vector3 const dir = cam.pixel_to_vector(pix);
      ASSERT_NEAR(norm_2(dir), 1.0, 1e-14);
      Vector3 const P = cam.camera_center(pix) + dir * range(rng);
      worst = std::max(worst, norm_2(cam.point_to_pixel(P) - pix));
      // And the other way: the ray of a point's pixel is the point's direction.
      Vector3 const Q = P + cam.A * 3.0;
      worst_dir = std::max(worst_dir, norm_2(cam.pixel_to_vector(cam.point_to_pixel(Q)) - normalize(Q - cam.C)));
    }
  EXPECT_LT(worst, 1e-6);
  EXPECT_LT(worst_dir, 1e-12);
  // The distortion is real: the corner moves by tens of pixels from the CAHV projection.
  Vector3 const corner = cam.C + cam.pixel_to_vector(Vector2(0, 0));
  EXPECT_GT(norm_2(cam.cahv().point_to_pixel(corner)), 20);
}

TEST(CAHVORModel, FoldOfTheDistortionAndBadPixels) {
  // R = (0, -0.5, 0): t' = t (1 - 0.5 t^2) rises to its largest, 0.5443 at t = 0.8165, then
  // folds back. With hs = 1000 about (512, 512), column 512 + 600 (t' = 0.6) has no ray.
  CAHVORModel const cam(Vector3(0, 0, 0), Vector3(0, 0, 1), Vector3(1000, 0, 512),
                        Vector3(0, 1000, 512), Vector3(0, 0, 1), Vector3(0, -0.5, 0));
  try {
    cam.pixel_to_vector(Vector2(1112, 512));
    FAIL() << "no PixelToRayErr beyond the fold";
  } catch (PixelToRayErr const& e) {
    EXPECT_NE(std::string(e.what()).find("fold"), std::string::npos) << e.what();
  }
  // t' = 0.5 is inside: t solves t - 0.5 t^3 = 0.5; the ray round-trips.
  Vector3 const dir = cam.pixel_to_vector(Vector2(1012, 512));
  double const t = dir[0] / dir[2];
  EXPECT_NEAR(t - 0.5 * t * t * t, 0.5, 1e-14);
  EXPECT_LT(t, std::sqrt(2.0 / 3.0));  // on the increasing branch
  EXPECT_NEAR(cam.point_to_pixel(dir * 10.0)[0], 1012, 1e-9);
  EXPECT_THROW(cam.pixel_to_vector(Vector2(NAN, 0)), PixelToRayErr);
  // Points behind the lens (along O) or on its centre.
  EXPECT_THROW(cam.point_to_pixel(Vector3(1, 1, -1)), PointToPixelErr);
  EXPECT_THROW(cam.point_to_pixel(Vector3(0, 0, 0)), PointToPixelErr);
  // Strong pincushion (r2 > 0, never folds) still inverts far out.
  CAHVORModel const pin(Vector3(0, 0, 0), Vector3(0, 0, 1), Vector3(1000, 0, 512),
                        Vector3(0, 1000, 512), Vector3(0, 0, 1), Vector3(0.02, 0.3, 0.5));
  Vector2 const far(512 + 5000, 512 - 3000);
  EXPECT_LT(norm_2(pin.point_to_pixel(pin.pixel_to_vector(far) * 2.0) - far), 1e-6);
}

TEST(CAHVORModel, InvalidParametersThrow) {
  Vector3 const C, A(0, 0, 1), H(100, 0, 0), V(0, 100, 0);
  EXPECT_THROW(CAHVORModel(C, A, H, V, Vector3(0, 0, 0), Vector3()), ArgumentErr);
  EXPECT_THROW(CAHVORModel(C, A, H, V, Vector3(0, 0, -1), Vector3()), ArgumentErr);
  EXPECT_THROW(CAHVORModel(C, A, H, V, A, Vector3(-1, 0, 0)), ArgumentErr);  // 1 + r0 = 0
  EXPECT_THROW(CAHVORModel(C, A, H, V, A, Vector3(0, NAN, 0)), ArgumentErr);
  EXPECT_THROW(CAHVORModel(C, A, H, Vector3(200, 0, 0), A, Vector3()), ArgumentErr);
}

TEST(CAHVORModel, Files) {
  CAHVORModel const cam = navcam();
  std::string const path = temp_path("roundtrip.cahvor");
  cam.write_cahvor(path);
  CAHVORModel const back(path);
  EXPECT_EQ(back.C, cam.C);
  EXPECT_EQ(back.A, cam.A);
  EXPECT_EQ(back.H, cam.H);
  EXPECT_EQ(back.V, cam.V);
  expect_near(back.O, cam.O, 1e-16);  // renormalized on reading
  EXPECT_EQ(back.R, cam.R);

  // A file the way JPL's tools write one, with the covariance blocks and derived values.
  std::string const jpl = write_text("jpl.cahvor",
                                     "Dimensions = 1024 1024\n"
                                     "Model = CAHVOR = perspective, distortion\n"
                                     "C = 0 0 0\nA = 0 0 1\nH = 100 0 0\nV = 0 100 0\n"
                                     "O = 0 0 1\nR = 0 -0.1 0.02\n"
                                     "S =\n 1 0\n 0 1\n"
                                     "Hs = 100\nHc = 0\nVs = 100\nVc = 0\nTheta = -1.5708\n"
                                     "S internal =\n 1 2 3\n");
  EXPECT_NEAR(CAHVORModel(jpl).point_to_pixel(Vector3(1, 0, 2))[0], 48.8125, 1e-12);

  auto const error = [](std::string const& name, std::string const& text) -> std::string {
    std::string const p = write_text(name, text);
    try {
      CAHVORModel m(p);
    } catch (ArgumentErr const& e) {
      std::string const msg = e.what();
      EXPECT_NE(msg.find(p), std::string::npos) << msg;
      return msg;
    }
    ADD_FAILURE() << "no ArgumentErr for " << name;
    return "";
  };
  std::string const cahv = "C = 0 0 0\nA = 0 0 1\nH = 100 0 0\nV = 0 100 0\n";
  std::string msg = error("nor.cahvor", cahv + "O = 0 0 1\n");
  EXPECT_NE(msg.find("'R'"), std::string::npos) << msg;
  msg = error("cahvore.cahvor", cahv + "O = 0 0 1\nR = 0 0 0\nE = 0 0 0\n");
  EXPECT_NE(msg.find("CAHVORE"), std::string::npos) << msg;
  EXPECT_NE(msg.find("line 7"), std::string::npos) << msg;
  msg = error("badr.cahvor", cahv + "O = 0 0 1\nR = 0 x 0\n");
  EXPECT_NE(msg.find("line 6"), std::string::npos) << msg;
  msg = error("backwards.cahvor", cahv + "O = 0 0 -1\nR = 0 0 0\n");
  EXPECT_NE(msg.find("O.A"), std::string::npos) << msg;
  EXPECT_THROW(CAHVORModel(temp_path("missing.cahvor")), IOErr);
}

TEST(CAHVORModel, LinearizeCamera) {
  // No distortion: the CAHV itself comes back, exactly.
  CAHVORModel const nav = navcam();
  CAHVORModel const plain(nav.cahv());
  double residual = -1;
  CAHVModel lin = linearize_camera(plain, 1024, 1024, &residual);
  EXPECT_LT(residual, 1e-9);
  expect_near(lin.C, nav.C, 0);
  expect_near(lin.A, nav.A, 1e-12);
  expect_near(lin.H, nav.H, 1e-8);
  expect_near(lin.V, nav.V, 1e-8);

  // Only r0, with O off A: p' = (1 + r0) p - r0 (p.O) O is linear in p, so a CAHV fits
  // exactly (A' ~ (1 + r0) A - r0 (O.A) O, H' ~ (1 + r0) H - r0 (O.H) O).
  CAHVORModel const r0(nav.C, nav.A, nav.H, nav.V, nav.O, Vector3(0.05, 0, 0));
  lin = linearize_camera(r0, 1024, 1024, &residual);
  EXPECT_LT(residual, 1e-8);
  Vector3 const P = nav.C + nav.A * 20.0 + nav.cahv().hprime() * 5.0 - nav.cahv().vprime() * 3.0;
  EXPECT_LT(norm_2(lin.point_to_pixel(P) - r0.point_to_pixel(P)), 1e-8);

  // The navcam's barrel distortion cannot be fitted by a CAHV: the residual is that of the
  // best compromise, smaller (RMS) than that of the CAHV part itself.
  lin = linearize_camera(nav, 1024, 1024, &residual);
  double fit_max, fit_rms, part_max, part_rms;
  fit_error(nav, lin, fit_max, fit_rms);
  fit_error(nav, nav.cahv(), part_max, part_rms);
  std::cout << "navcam linearization residual: max " << residual << " px (grid check " << fit_max
            << ", RMS " << fit_rms << "); the CAHV part alone: max " << part_max << ", RMS "
            << part_rms << "\n";
  RecordProperty("navcam_linearization_max_residual_px", std::to_string(residual));
  EXPECT_GT(residual, 1.0);
  EXPECT_LT(residual, part_max);
  EXPECT_LT(fit_rms, part_rms);
  EXPECT_NEAR(fit_max, residual, 0.2 * residual);  // the same order on another grid
  // The fit keeps the image: the centre stays about the centre.
  EXPECT_LT(norm_2(lin.point_to_pixel(nav.C + nav.pixel_to_vector(Vector2(511.5, 511.5))) -
                   Vector2(511.5, 511.5)), 2.0);

  EXPECT_THROW(linearize_camera(nav, 0, 10), ArgumentErr);
  EXPECT_THROW(linearize_camera(nav, 1, 1024), ArgumentErr);  // one column fixes no H
  // The smallest image: its 8 rays are nearly parallel (an ill-conditioned fit), and the
  // distortion over 4 pixels is linear to about 1e-4 px (its curvature there is ~3e-4 / px).
  lin = linearize_camera(nav, 2, 4, &residual);
  EXPECT_LT(residual, 2e-4);
  // Every grid pixel beyond the fold: nothing to fit.
  CAHVORModel const folded(Vector3(), Vector3(0, 0, 1), Vector3(1000, 0, 5000), Vector3(0, 1000, 5000),
                           Vector3(0, 0, 1), Vector3(0, -0.5, 0));
  EXPECT_THROW(linearize_camera(folded, 100, 100), ArgumentErr);
}

namespace {
// What a camera centred at the origin looking down +z sees of the plane z = 10 painted with
// f(X, Y) = 128 + 60 sin(X) cos(Y) (periods of ~40 pixels at this scale).
template <class Model> ImageView<float> render_plane(Model const& cam, int cols, int rows) {
  ImageView<float> im(cols, rows);
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < cols; ++x) {
      Vector3 const d = cam.pixel_to_vector(Vector2(x, y));
      Vector3 const P = d * (10.0 / d[2]);
      im(x, y) = float(128 + 60 * std::sin(P[0] * 1.5) * std::cos(P[1] * 1.5));
    }
  return im;
}
} // namespace

TEST(CAHVORModel, LinearizeCameraTransformOfARenderedPlane) {
  // A 192x160 CAHVOR with strong barrel distortion (7 px at the corners).
  CAHVORModel const cam(Vector3(), Vector3(0, 0, 1), Vector3(250, 0, 95.5), Vector3(0, 250, 79.5),
                        normalize(Vector3(0.01, 0, 1)), Vector3(0, -0.25, 0.05));
  int const cols = 192, rows = 160;
  ImageView<float> const distorted = render_plane(cam, cols, rows);
  CAHVModel const lin = linearize_camera(cam, cols, rows);
  // The transform's map: each linear pixel reads the distorted pixel of the same ray.
  CameraTransform<CAHVORModel, CAHVModel> const ctx(cam, lin);
  Vector2 const p(20, 150);
  Vector2 const q = ctx.reverse(p);
  EXPECT_LT(norm_2(cam.point_to_pixel(lin.pixel_to_vector(p) * 3.0) - q), 1e-9);
  EXPECT_LT(norm_2(ctx.forward(q) - p), 1e-6);

  ImageView<float> const linear = linearize_camera_transform(distorted, cam);
  ImageView<float> const expected = render_plane(lin, cols, rows);
  double worst = 0, worst_unfixed = 0;
  for (int y = 12; y < rows - 12; ++y)
    for (int x = 12; x < cols - 12; ++x) {
      worst = std::max(worst, double(std::abs(linear(x, y) - expected(x, y))));
      worst_unfixed = std::max(worst_unfixed, double(std::abs(distorted(x, y) - expected(x, y))));
    }
  // Only bilinear interpolation error remains (a sinusoid of a ~40 px period, amplitude 60,
  // is interpolated to ~0.2 gray levels); without the transform the images differ by more.
  std::cout << "linearized vs rendered: max " << worst << " gray levels (" << worst_unfixed
            << " before the transform)\n";
  EXPECT_LT(worst, 0.2);
  EXPECT_GT(worst_unfixed, 10 * worst);
}

TEST(CAHVORModel, RowMapsMatchTheSinglePointFunctions) {
  using namespace vw::camera::test;
  // O tilted 26.6 degrees off A towards +x: far to the left, CAHV rays are 90 degrees or
  // more from O; R folds at t' = 0.544 (see BadParameters).
  CAHVORModel const cam(Vector3(0.5, 0, 0), Vector3(0, 0, 1), Vector3(1000, 0, 512),
                        Vector3(0, 1000, 512), normalize(Vector3(0.5, 0, 1)), Vector3(0, -0.5, 0));
  std::vector<Vector3> points = sphere_points(cam.C, 3, 600);
  points.push_back(cam.C);
  points.push_back(Vector3(0, NAN, 0));
  std::vector<Vector2> pixels = pixel_grid(-3000, 3000, -1000, 2000, 41, 21);
  pixels.push_back(Vector2(2500, 512));   // beyond the fold, 37 degrees from O
  pixels.push_back(Vector2(-3000, 512));  // ray more than 90 degrees from O
  pixels.push_back(Vector2(NAN, 0));
  EXPECT_NE(what_of([&] { cam.pixel_to_vector(Vector2(2500, 512)); }).find("fold"), std::string::npos);
  EXPECT_THROW(cam.pixel_to_vector(Vector2(-3000, 512)), PixelToRayErr);
  RowMapCounts const n = check_row_maps(cam, points, pixels);
  EXPECT_GT(n.points_imaged, 100);
  EXPECT_GT(n.points_refused, 250);
  EXPECT_GT(n.pixels_with_ray, 20);
  EXPECT_GT(n.pixels_without, 100);
}
