// Tests of vw/Camera/CAHVModel.h: hand-derived projections, the verbose constructor, derived
// intrinsics and pose, the pixel -> ray -> pixel round trip over a whole 1024x1024 image,
// and the .cahv file (round trip, JPL-style extras, malformed files).
#include <vw/Camera/CAHVModel.h>

#include <gtest/gtest.h>

#include "RowMapCheck.h"

#include <cmath>
#include <fstream>
#include <random>
#include <string>

using namespace vw;
using namespace vw::camera;

namespace {

// The hand-derived camera: centre (1, 2, 3) looking down +z, columns along +x and rows
// along +y, hs = 100, vs = 200 pixels, principal point (50, 40):
//   H = hs x + hc A = (100, 0, 50),  V = vs y + vc A = (0, 200, 40).
// The point P = (2, 4, 5) is p = P - C = (1, 2, 2) from the centre:
//   p.A = 2, p.H = 100 + 100 = 200, p.V = 400 + 80 = 480  ->  (u, v) = (100, 240),
// which is the pinhole answer hs * x / z + hc = 100 * 0.5 + 50, vs * y / z + vc = 200 + 40.
CAHVModel hand_camera() {
  return CAHVModel(Vector3(1, 2, 3), Vector3(0, 0, 1), Vector3(100, 0, 50), Vector3(0, 200, 40));
}

void expect_near(Vector3 const& a, Vector3 const& b, double tol) {
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(a[i], b[i], tol) << "component " << i << " of " << a << " vs " << b;
}

std::string temp_path(std::string const& name) { return testing::TempDir() + "/vw_cahv_" + name; }

std::string write_text(std::string const& name, std::string const& text) {
  std::string const path = temp_path(name);
  std::ofstream(path) << text;
  return path;
}

// The message of the ArgumentErr that reading `text` as a .cahv file throws ("" if none).
std::string read_error(std::string const& name, std::string const& text) {
  std::string const path = write_text(name, text);
  try {
    CAHVModel m(path);
  } catch (ArgumentErr const& e) {
    std::string const msg = e.what();
    EXPECT_NE(msg.find(path), std::string::npos) << "the message names no file: " << msg;
    return msg;
  }
  ADD_FAILURE() << "no ArgumentErr for " << name;
  return "";
}

// A camera turned away from the axes: the verbose constructor with a rotation.
CAHVModel tilted_camera(double hs = 800, double hc = 511.5, double vc = 520.25) {
  Quat const q = Quat::from_axis_angle(Vector3(0.3, -0.5, 0.8), 0.7);
  return CAHVModel(8.0, Vector2(8.0 / hs, 8.0 / (hs * 1.01)), hc, vc, Vector3(10, -4, 2.5),
                   q.rotate(Vector3(0, 0, 1)), q.rotate(Vector3(1, 0, 0)), q.rotate(Vector3(0, 1, 0)));
}

} // namespace

TEST(CAHVModel, HandDerivedProjection) {
  CAHVModel const cam = hand_camera();
  EXPECT_EQ(cam.type(), "CAHV");
  Vector2 const pix = cam.point_to_pixel(Vector3(2, 4, 5));
  EXPECT_DOUBLE_EQ(pix[0], 100);
  EXPECT_DOUBLE_EQ(pix[1], 240);
  // The ray of (100, 240) is along p = (1, 2, 2), of length 3.
  expect_near(cam.pixel_to_vector(Vector2(100, 240)), Vector3(1, 2, 2) / 3.0, 1e-15);
  // The principal point sees the axis.
  expect_near(cam.pixel_to_vector(Vector2(50, 40)), Vector3(0, 0, 1), 1e-15);
  EXPECT_EQ(cam.camera_center(Vector2(7, 9)), Vector3(1, 2, 3));
  EXPECT_DOUBLE_EQ(cam.hs(), 100);
  EXPECT_DOUBLE_EQ(cam.vs(), 200);
  EXPECT_DOUBLE_EQ(cam.hc(), 50);
  EXPECT_DOUBLE_EQ(cam.vc(), 40);
  expect_near(cam.hprime(), Vector3(1, 0, 0), 1e-15);
  expect_near(cam.vprime(), Vector3(0, 1, 0), 1e-15);
}

TEST(CAHVModel, PointsNotInFrontThrow) {
  CAHVModel const cam = hand_camera();
  EXPECT_THROW(cam.point_to_pixel(Vector3(2, 4, 3)), PointToPixelErr);   // in the centre's plane
  EXPECT_THROW(cam.point_to_pixel(Vector3(2, 4, 1)), PointToPixelErr);   // behind
  EXPECT_THROW(cam.point_to_pixel(Vector3(1, 2, 3)), PointToPixelErr);   // the centre itself
  EXPECT_THROW(cam.point_to_pixel(Vector3(NAN, 0, 9)), PointToPixelErr);
}

TEST(CAHVModel, VerboseConstructorMatchesVectors) {
  // f = 10 mm, pixels 0.1 x 0.05 mm: hs = 100, vs = 200; the pointing vector need not be unit
  // and the horizontal one's component along it is dropped.
  CAHVModel const cam(10.0, Vector2(0.1, 0.05), 50, 40, Vector3(1, 2, 3), Vector3(0, 0, 2),
                      Vector3(3, 0, 1), Vector3(0, 1, 0));
  CAHVModel const ref = hand_camera();
  expect_near(cam.C, ref.C, 0);
  expect_near(cam.A, ref.A, 1e-15);
  expect_near(cam.H, ref.H, 1e-12);
  expect_near(cam.V, ref.V, 1e-12);

  EXPECT_THROW(CAHVModel(0.0, Vector2(0.1, 0.1), 0, 0, Vector3(), Vector3(0, 0, 1),
                         Vector3(1, 0, 0), Vector3(0, 1, 0)), ArgumentErr);
  EXPECT_THROW(CAHVModel(1.0, Vector2(0.1, -0.1), 0, 0, Vector3(), Vector3(0, 0, 1),
                         Vector3(1, 0, 0), Vector3(0, 1, 0)), ArgumentErr);
  EXPECT_THROW(CAHVModel(1.0, Vector2(0.1, 0.1), 0, 0, Vector3(), Vector3(0, 0, 0),
                         Vector3(1, 0, 0), Vector3(0, 1, 0)), ArgumentErr);
  EXPECT_THROW(CAHVModel(1.0, Vector2(0.1, 0.1), 0, 0, Vector3(), Vector3(0, 0, 1),
                         Vector3(0, 0, 5), Vector3(0, 1, 0)), ArgumentErr);  // H along A
  EXPECT_THROW(CAHVModel(1.0, Vector2(0.1, 0.1), 0, 0, Vector3(), Vector3(0, 0, 1),
                         Vector3(1, 0, 0), Vector3(2, 0, 0)), ArgumentErr);  // H' = V'
}

TEST(CAHVModel, DegenerateVectorsThrow) {
  EXPECT_THROW(CAHVModel(Vector3(), Vector3(0, 0, 0), Vector3(1, 0, 0), Vector3(0, 1, 0)), ArgumentErr);
  // V in the plane of A and H: no image plane.
  EXPECT_THROW(CAHVModel(Vector3(), Vector3(0, 0, 1), Vector3(1, 0, 5), Vector3(2, 0, 1)), ArgumentErr);
  EXPECT_THROW(CAHVModel(Vector3(INFINITY, 0, 0), Vector3(0, 0, 1), Vector3(1, 0, 0), Vector3(0, 1, 0)),
               ArgumentErr);
}

TEST(CAHVModel, DerivedIntrinsicsOfATiltedCamera) {
  CAHVModel const cam = tilted_camera(800, 511.5, 520.25);
  EXPECT_NEAR(cam.hs(), 800, 1e-9);
  EXPECT_NEAR(cam.vs(), 808, 1e-9);
  EXPECT_NEAR(cam.hc(), 511.5, 1e-9);
  EXPECT_NEAR(cam.vc(), 520.25, 1e-9);
  Quat const q = Quat::from_axis_angle(Vector3(0.3, -0.5, 0.8), 0.7);
  expect_near(cam.hprime(), q.rotate(Vector3(1, 0, 0)), 1e-14);
  expect_near(cam.vprime(), q.rotate(Vector3(0, 1, 0)), 1e-14);
  // The pose is that rotation (up to the sign of the quaternion).
  Matrix3x3 const R = cam.camera_pose().rotation_matrix(), Rq = q.rotation_matrix();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(R(i, j), Rq(i, j), 1e-14);
  // A non-unit A scales H and V with it and changes nothing.
  CAHVModel const scaled(cam.C, cam.A * 3.0, cam.H * 3.0, cam.V * 3.0);
  EXPECT_NEAR(scaled.hs(), 800, 1e-9);
  EXPECT_NEAR(scaled.vc(), 520.25, 1e-9);
}

TEST(CAHVModel, MirroredAxesHaveNoPose) {
  CAHVModel const mirrored(Vector3(), Vector3(0, 0, 1), Vector3(100, 0, 0), Vector3(0, -100, 0));
  EXPECT_THROW(mirrored.camera_pose(), NoImplErr);
  EXPECT_EQ(hand_camera().camera_pose(), Quat());  // axis-aligned: the identity
}

TEST(CAHVModel, RoundTripOverA1024Image) {
  CAHVModel const cam = tilted_camera();
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> range(0.5, 2000);
  double worst = 0;
  for (int v = 0; v <= 1024; v += 16)
    for (int u = 0; u <= 1024; u += 16) {
      Vector2 const pix(u - 0.5, v - 0.5);  // the image's outer edges included
      Vector3 const dir = cam.pixel_to_vector(pix);
      ASSERT_NEAR(norm_2(dir), 1.0, 1e-14);
      ASSERT_GT(dot_prod(dir, cam.A), 0);
      Vector2 const back = cam.point_to_pixel(cam.camera_center(pix) + dir * range(rng));
      worst = std::max(worst, norm_2(back - pix));
    }
  EXPECT_LT(worst, 1e-6);
  // And point -> pixel -> ray is the point's direction.
  Vector3 const P = cam.C + cam.pixel_to_vector(Vector2(100, 900)) * 37.0 + cam.A * 2.0;
  Vector3 const dir = cam.pixel_to_vector(cam.point_to_pixel(P));
  expect_near(dir, normalize(P - cam.C), 1e-12);
}

TEST(CAHVModel, FileRoundTripIsExact) {
  CAHVModel const cam = tilted_camera();
  std::string const path = temp_path("roundtrip.cahv");
  cam.write_cahv(path);
  CAHVModel const back(path);
  EXPECT_EQ(back.C, cam.C);
  EXPECT_EQ(back.A, cam.A);
  EXPECT_EQ(back.H, cam.H);
  EXPECT_EQ(back.V, cam.V);
  EXPECT_THROW(cam.write_cahv(temp_path("no/such/dir/x.cahv")), IOErr);
}

TEST(CAHVModel, ReadsJplStyleFileWithExtras) {
  std::string const path = write_text("jpl.cahv",
                                      "# a model as JPL's tools write it\n"
                                      "Dimensions = 1024 1024\n"
                                      "Model = CAHV = perspective, linear\n"
                                      "\n"
                                      "C =  1.000000e+00 2.000000e+00 3.000000e+00\n"
                                      "A =  0.0 0.0 1.0\n"
                                      "H =  100.0 0.0 50.0   # trailing comment\n"
                                      "V =  0.0 200.0 +40.0\r\n"
                                      "S = \n"
                                      "  1 0 0 0\n"
                                      "  0 1 0 0\n"
                                      "Hs = 100.0\nHc = 50.0\nVs = 200.0\nVc = 40.0\n"
                                      "Theta = -1.5707963\n"
                                      "Some future key = text we do not need\n");
  CAHVModel const cam(path);
  CAHVModel const ref = hand_camera();
  EXPECT_EQ(cam.C, ref.C);
  EXPECT_EQ(cam.A, ref.A);
  EXPECT_EQ(cam.H, ref.H);
  EXPECT_EQ(cam.V, ref.V);
}

TEST(CAHVModel, MalformedFilesNameFileAndLine) {
  std::string const good = "C = 1 2 3\nA = 0 0 1\nH = 100 0 50\nV = 0 200 40\n";
  EXPECT_NO_THROW(CAHVModel(write_text("good.cahv", good)));
  std::string msg = read_error("badnum.cahv", "C = 1 2 3\nA = 0 0 1\nH = 100 zero 50\nV = 0 200 40\n");
  EXPECT_NE(msg.find("line 3"), std::string::npos) << msg;
  msg = read_error("short.cahv", "C = 1 2 3\nA = 0 0 1\nH = 100 0\nV = 0 200 40\n");
  EXPECT_NE(msg.find("line 3"), std::string::npos) << msg;
  EXPECT_NE(msg.find("3 numbers"), std::string::npos) << msg;
  msg = read_error("missing.cahv", "C = 1 2 3\nA = 0 0 1\nH = 100 0 50\n");
  EXPECT_NE(msg.find("'V'"), std::string::npos) << msg;
  msg = read_error("twice.cahv", good + "A = 0 0 1\n");
  EXPECT_NE(msg.find("line 5"), std::string::npos) << msg;
  EXPECT_NE(msg.find("line 2"), std::string::npos) << msg;
  msg = read_error("garbage.cahv", "C = 1 2 3\nthis is not a model\n");
  EXPECT_NE(msg.find("line 2"), std::string::npos) << msg;
  msg = read_error("stray.cahv", "C = 1 2 3\n4 5 6\n");  // numbers after a vector entry
  EXPECT_NE(msg.find("line 2"), std::string::npos) << msg;
  msg = read_error("nan.cahv", "C = 1 nan 3\nA = 0 0 1\nH = 100 0 50\nV = 0 200 40\n");
  EXPECT_NE(msg.find("line 1"), std::string::npos) << msg;
  msg = read_error("nokey.cahv", good + " = 1 2 3\n");
  EXPECT_NE(msg.find("line 5"), std::string::npos) << msg;
  msg = read_error("cahvor.cahv", good + "O = 0 0 1\nR = 0 0 0\n");
  EXPECT_NE(msg.find("CAHVOR"), std::string::npos) << msg;
  EXPECT_NE(msg.find("line 5"), std::string::npos) << msg;
  msg = read_error("flat.cahv", "C = 1 2 3\nA = 0 0 1\nH = 1 0 0\nV = 2 0 0\n");
  EXPECT_NE(msg.find("linearly dependent"), std::string::npos) << msg;
  EXPECT_THROW(CAHVModel(temp_path("does-not-exist.cahv")), IOErr);
}

TEST(CAHVModel, LinearizeIsTheModelItself) {
  CAHVModel const cam = tilted_camera();
  double residual = -1;
  CAHVModel const lin = linearize_camera(cam, 1024, 768, &residual);
  EXPECT_EQ(residual, 0);
  EXPECT_EQ(lin.H, cam.H);
  EXPECT_EQ(lin.V, cam.V);
}

TEST(CAHVModel, RowMapsMatchTheSinglePointFunctions) {
  using namespace vw::camera::test;
  CAHVModel const cam(1.0, Vector2(1 / 800.0, 1 / 820.0), 511.5, 383.5, Vector3(2, -1, 0.5),
                      Vector3(0.1, 0.2, 1), Vector3(1, 0, -0.1), Vector3(0, 1, -0.2));
  std::vector<Vector3> points = sphere_points(cam.C, 7, 500);
  points.push_back(cam.C);                   // on the centre: depth 0
  points.push_back(Vector3(NAN, 0, 1));
  std::vector<Vector2> pixels = pixel_grid(-3000, 4000, -3000, 4000, 15, 15);
  pixels.push_back(Vector2(NAN, 3));
  RowMapCounts const n = check_row_maps(cam, points, pixels);
  EXPECT_GT(n.points_imaged, 200);
  EXPECT_GT(n.points_refused, 200);  // the half-sphere behind, the centre, NaN
  EXPECT_EQ(n.pixels_without, 1);    // every finite pixel has a ray
}
