// Tests of vw/Camera/PinholeModel.h: hand-derived projections for poses and coordinate
// frames, round trips over the whole image for every distortion, validation, camera files
// (round trip and malformed content) and linearize_camera.
#include <vw/Camera/CAHVModel.h>
#include <vw/Camera/PinholeModel.h>

#include <gtest/gtest.h>

#include "RowMapCheck.h"

#include "CameraTestSupport.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

using namespace vw;
using namespace vw::camera;

namespace {
using namespace vw::camera::test;


// Camera to world: 90 degrees about world +z (camera x -> world y, camera y -> world -x).
Matrix3x3 rot_z90() { return Matrix3x3(0, -1, 0, 1, 0, 0, 0, 0, 1); }

Matrix3x3 some_rotation() {
  return Quat::from_axis_angle(Vector3(0.3, -1, 0.5), 0.8).rotation_matrix();
}

TsaiLensDistortion left_camera_tsai() {
  return TsaiLensDistortion(vec({-2.6637260909660682e-01, -3.8588898922304653e-02,
                                 1.7831947042852964e-03, -2.8122100441115472e-04,
                                 2.3839153080878486e-01}));
}

BrownConradyDistortion some_brown_conrady() {
  return BrownConradyDistortion(vec({0.02, -0.01, -2e-3, 4e-5, -1e-7, 3e-4, -2e-6, 0.7}));
}

PinholeModel posed_camera(LensDistortion const& d, double pitch = 1) {
  return PinholeModel(Vector3(10, -4, 2.5), some_rotation(), 535.9, 530.2, 342.3, 235.6,
                      Vector3(1, 0, 0), Vector3(0, 1, 0), Vector3(0, 0, 1), d, pitch);
}

class PinholeFiles : public ::testing::Test {
protected:
  void SetUp() override {
    m_dir = std::filesystem::temp_directory_path() /
            ("vw_pinhole_" + std::to_string(::getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(m_dir);
  }
  void TearDown() override { std::filesystem::remove_all(m_dir); }
  std::string path(std::string const& name) const { return (m_dir / name).string(); }
  std::string write(std::string const& name, std::string const& text) const {
    std::ofstream(path(name)) << text;
    return path(name);
  }
  std::filesystem::path m_dir;
};

std::string const kHeader = "PinholeModel 1\n";
std::string const kBody =
    "camera_center 1 2 3\nrotation 1 0 0 0 1 0 0 0 1\nfocal_length 500 400\n"
    "point_offset 320 240\n";

} // namespace

TEST(PinholeModel, DefaultIsTheUnitCameraAtTheOrigin) {
  PinholeModel cam;
  EXPECT_EQ(cam.type(), "Pinhole");
  EXPECT_EQ(cam.point_to_pixel(Vector3(1, 2, 4)), Vector2(0.25, 0.5));
  EXPECT_EQ(cam.pixel_to_vector(Vector2(0, 0)), Vector3(0, 0, 1));
  EXPECT_EQ(cam.camera_center(), Vector3());
  EXPECT_EQ(cam.focal_length(), Vector2(1, 1));
  EXPECT_EQ(cam.point_offset(), Vector2(0, 0));
  EXPECT_EQ(cam.pixel_pitch(), 1);
  EXPECT_EQ(cam.lens_distortion().name(), "Null");
  EXPECT_EQ(cam.camera_pose(), Quat());
}

TEST(PinholeModel, HandDerivedProjectionsWithPoseAndFrames) {
  // C = (1, 2, 3), R = 90 degrees about z. P - C = (-0.4, 0.2, 2) has camera coordinates
  // R^T (P - C) = (0.2, 0.4, 2), so x/z = 0.1, y/z = 0.2 and the pixel is
  // (500 * 0.1 + 320, 400 * 0.2 + 240) = (370, 320).
  Vector3 const c(1, 2, 3), p = c + Vector3(-0.4, 0.2, 2);
  PinholeModel cam(c, rot_z90(), 500, 400, 320, 240);
  Vector2 pix = cam.point_to_pixel(p);
  EXPECT_NEAR(pix(0), 370, 1e-12);
  EXPECT_NEAR(pix(1), 320, 1e-12);
  Vector3 const dir = cam.pixel_to_vector(Vector2(370, 320));
  Vector3 const expected = normalize(Vector3(-0.4, 0.2, 2));
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(dir(i), expected(i), 1e-15);
  Quat const q = cam.camera_pose();
  Vector3 const r = q.rotate(Vector3(1, 0, 0));
  EXPECT_NEAR(r(1), 1, 1e-15);  // camera x is world y

  // Image +v along camera -y ("v up"): the same point is 80 px above the centre.
  PinholeModel up(c, rot_z90(), 500, 400, 320, 240, Vector3(1, 0, 0), Vector3(0, -1, 0),
                  Vector3(0, 0, 1));
  pix = up.point_to_pixel(p);
  EXPECT_NEAR(pix(0), 370, 1e-12);
  EXPECT_NEAR(pix(1), 160, 1e-12);

  // Optical axis along camera +x, image +u along camera +y, +v along camera -z: camera
  // coordinates (0.2, 0.4, 2) give (x, y, z) = (0.4, -2, 0.2), pixel (500*2 + 320, 400*-10 + 240).
  PinholeModel side(c, rot_z90(), 500, 400, 320, 240, Vector3(0, 1, 0), Vector3(0, 0, -1),
                    Vector3(1, 0, 0));
  pix = side.point_to_pixel(p);
  EXPECT_NEAR(pix(0), 1320, 1e-9);
  EXPECT_NEAR(pix(1), -3760, 1e-9);
  Vector3 u, v, w;
  side.coordinate_frame(u, v, w);
  EXPECT_EQ(w, Vector3(1, 0, 0));

  // Behind the camera and at its centre: PointToPixelErr naming the point.
  EXPECT_THROW(cam.point_to_pixel(c - Vector3(0, 0, 1)), PointToPixelErr);
  EXPECT_THROW(cam.point_to_pixel(c), PointToPixelErr);
  std::string const msg = what_of([&] { cam.point_to_pixel(c + Vector3(5, 0, -1)); });
  EXPECT_NE(msg.find("not in front of the camera"), std::string::npos) << msg;
}

TEST(PinholeModel, RoundTripOverTheWholeImageForEveryDistortion) {
  NullLensDistortion const null;
  TsaiLensDistortion const tsai = left_camera_tsai();
  BrownConradyDistortion const bc = some_brown_conrady();
  for (LensDistortion const* d : {static_cast<LensDistortion const*>(&null),
                                  static_cast<LensDistortion const*>(&tsai),
                                  static_cast<LensDistortion const*>(&bc)}) {
    SCOPED_TRACE(d->name());
    PinholeModel const cam = posed_camera(*d, d == &bc ? 0.01 : 1.0);
    CameraModel const& base = cam;  // the virtual path must agree with the inline one
    double worst = 0, worst_unit = 0;
    for (double v = 0; v <= 479; v += 479.0 / 24)
      for (double u = 0; u <= 639; u += 639.0 / 32) {
        Vector2 const p(u, v);
        Vector3 const dir = cam.pixel_to_vector(p);
        worst_unit = std::max(worst_unit, std::abs(norm_2(dir) - 1));
        EXPECT_EQ(base.pixel_to_vector(p), dir);
        for (double t : {0.5, 20.0, 3000.0}) {
          Vector3 const point = cam.camera_center(p) + dir * t;
          Vector2 const back = cam.point_to_pixel(point);
          worst = std::max(worst, norm_2(back - p));
          if (t == 20.0) {
            EXPECT_EQ(base.point_to_pixel(point), back);
          }
        }
      }
    EXPECT_LT(worst, 1e-6) << "worst round-trip error in pixels";
    EXPECT_LT(worst_unit, 1e-14);
  }
}

TEST(PinholeModel, DistortionMovesPixelsAsTheDistortionSays) {
  TsaiLensDistortion const tsai = left_camera_tsai();
  PinholeModel const cam = posed_camera(tsai);
  PinholeModel ideal = cam;
  ideal.set_lens_distortion(NullLensDistortion());
  Vector3 const point = cam.camera_center() + cam.pixel_to_vector(Vector2(20, 30)) * 7.0;
  Vector2 const expected = tsai.distorted_coordinates(cam, ideal.point_to_pixel(point));
  Vector2 const got = cam.point_to_pixel(point);
  EXPECT_NEAR(got(0), expected(0), 1e-9);
  EXPECT_NEAR(got(1), expected(1), 1e-9);
  EXPECT_GT(norm_2(ideal.point_to_pixel(point) - got), 10.0);  // a corner moves a lot
}

TEST(PinholeModel, CopiesOwnTheirDistortionAndSettersValidate) {
  PinholeModel a = posed_camera(left_camera_tsai());
  PinholeModel b = a;
  b.set_lens_distortion(some_brown_conrady());
  EXPECT_EQ(a.lens_distortion().name(), "Tsai");
  EXPECT_EQ(b.lens_distortion().name(), "BrownConrady");
  b = a;
  EXPECT_EQ(b.lens_distortion().parameters(), a.lens_distortion().parameters());
  PinholeModel moved = std::move(b);
  EXPECT_EQ(moved.point_to_pixel(Vector3(10, -4, 12)), a.point_to_pixel(Vector3(10, -4, 12)));
  EXPECT_EQ(b.lens_distortion().name(), "Tsai");  // a "moved-from" model stays whole
  PinholeModel const& same = b;
  b = same;  // self-assignment
  EXPECT_EQ(b.point_to_pixel(Vector3(10, -4, 12)), a.point_to_pixel(Vector3(10, -4, 12)));

  Quat const q = Quat::from_axis_angle(Vector3(1, 1, 0), 0.3);
  a.set_camera_pose(q);
  Matrix3x3 const r = a.camera_rotation(), expected = q.rotation_matrix();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(r(i, j), expected(i, j), 1e-15);
  a.set_focal_length(Vector2(800, 810));
  a.set_point_offset(Vector2(1, 2));
  a.set_camera_center(Vector3(0, 0, 0));
  Vector2 const centre = a.point_to_pixel(q.rotate(Vector3(0, 0, 5)));
  EXPECT_NEAR(centre(0), 1, 1e-12);
  EXPECT_NEAR(centre(1), 2, 1e-12);

  EXPECT_THROW(a.set_focal_length(Vector2(0, 1)), ArgumentErr);
  EXPECT_THROW(a.set_focal_length(Vector2(1, NAN)), ArgumentErr);
  EXPECT_THROW(a.set_pixel_pitch(0), ArgumentErr);
  EXPECT_THROW(a.set_camera_rotation(Matrix3x3(1, 0, 0, 0, 1, 0, 0, 0, -1)), ArgumentErr);
  EXPECT_THROW(a.set_camera_rotation(Matrix3x3(2, 0, 0, 0, 1, 0, 0, 0, 1)), ArgumentErr);
  EXPECT_THROW(a.set_coordinate_frame(Vector3(1, 0, 0), Vector3(1, 1, 0), Vector3(0, 0, 1)),
               ArgumentErr);
  EXPECT_THROW(a.set_coordinate_frame(Vector3(), Vector3(0, 1, 0), Vector3(0, 0, 1)), ArgumentErr);
  EXPECT_THROW(a.set_camera_center(Vector3(INFINITY, 0, 0)), ArgumentErr);
  EXPECT_THROW(PinholeModel(Vector3(), identity(), -5, 5, 0, 0), ArgumentErr);
  // Unnormalized frame directions are normalized.
  a.set_coordinate_frame(Vector3(2, 0, 0), Vector3(0, 3, 0), Vector3(0, 0, 0.5));
  Vector3 u, v, w;
  a.coordinate_frame(u, v, w);
  EXPECT_EQ(v, Vector3(0, 1, 0));
}

TEST_F(PinholeFiles, WriteReadRoundTripForEveryDistortion) {
  for (PinholeModel const& cam :
       {posed_camera(NullLensDistortion()), posed_camera(left_camera_tsai()),
        posed_camera(some_brown_conrady(), 0.0074)}) {
    SCOPED_TRACE(cam.lens_distortion().name());
    cam.write_file(path("cam.pinhole"));
    PinholeModel const back(path("cam.pinhole"));
    EXPECT_EQ(back.camera_center(), cam.camera_center());
    EXPECT_EQ(back.camera_rotation(), cam.camera_rotation());
    EXPECT_EQ(back.focal_length(), cam.focal_length());
    EXPECT_EQ(back.point_offset(), cam.point_offset());
    EXPECT_EQ(back.pixel_pitch(), cam.pixel_pitch());
    EXPECT_EQ(back.lens_distortion().name(), cam.lens_distortion().name());
    EXPECT_EQ(back.lens_distortion().parameters(), cam.lens_distortion().parameters());
    Vector3 const p(12, -3, 20);
    EXPECT_EQ(back.point_to_pixel(p), cam.point_to_pixel(p));
  }
  // A hand-written file with the optional fields left out.
  PinholeModel minimal(write("min.pinhole", "# mine\n" + kHeader + kBody));
  EXPECT_EQ(minimal.point_to_pixel(Vector3(1, 2, 5)), Vector2(320, 240));
  EXPECT_EQ(minimal.lens_distortion().name(), "Null");
  PinholeModel tsai(write("tsai.pinhole", kHeader + kBody +
                                              "pixel_pitch 0.5\ndistortion Tsai\nk1 -0.2\n"
                                              "k2 0.01\np1 0\np2 0\nk3 0\n"));
  EXPECT_EQ(tsai.lens_distortion().parameters()(0), -0.2);
  EXPECT_EQ(tsai.pixel_pitch(), 0.5);
}

TEST_F(PinholeFiles, MalformedFilesNameTheFileAndLine) {
  auto error_of = [&](std::string const& text) {
    std::string const file = write("bad.pinhole", text);
    PinholeModel cam;
    try {
      cam.read_file(file);
    } catch (ArgumentErr const& e) {
      EXPECT_EQ(cam.focal_length(), Vector2(1, 1)) << "a failed read changes nothing";
      return std::string(e.what());
    }
    return std::string("(no ArgumentErr)");
  };
  auto expect_has = [](std::string const& msg, std::string const& part) {
    EXPECT_NE(msg.find(part), std::string::npos) << "message: " << msg;
  };
  std::string const file = path("bad.pinhole");
  expect_has(error_of(""), file + ": empty");
  expect_has(error_of("CAHV\n"), file + ":1: not a pinhole camera file");
  expect_has(error_of("PinholeModel 7\n"), file + ":1: unsupported pinhole file version 7");
  expect_has(error_of(kHeader + "camera_center 1 2\n"), file + ":2: camera_center needs 3 numbers");
  expect_has(error_of(kHeader + "\n\nfocal_length 1 abc\n"), file + ":4: \"abc\" is not");
  expect_has(error_of(kHeader + "colour red\n"), file + ":2: unknown keyword \"colour\"");
  expect_has(error_of(kHeader + kBody + "point_offset 1 2\n"),
             file + ":6: point_offset given twice (first on line 5)");
  expect_has(error_of(kHeader + "camera_center 1 2 3\n"), file + ": rotation is missing");
  expect_has(error_of(kHeader + kBody + "distortion Fisheye\n"),
             file + ":6: unknown lens distortion \"Fisheye\"");
  expect_has(error_of(kHeader + kBody + "distortion Tsai\nk1 0\nk2 0\np1 0\np2 0\nk3 oops\n"),
             file + ":11: k3 needs one finite number");
  expect_has(error_of(kHeader + kBody + "distortion Tsai\nk1 0\n"), "k2, which is missing");
  expect_has(error_of(kHeader + "camera_center 1 2 3\nrotation 1 0 0 0 1 0 0 0 2\n"
                                "focal_length 500 400\npoint_offset 320 240\n"),
             file + ": PinholeModel: the camera rotation is not a rotation");
  expect_has(error_of(kHeader + kBody + "pixel_pitch -1\n"), "pixel pitch must be positive");

  EXPECT_THROW(PinholeModel(path("does-not-exist.pinhole")), IOErr);
  EXPECT_THROW(posed_camera(NullLensDistortion()).write_file(path("no/such/dir/x.pinhole")), IOErr);
  EXPECT_THROW(PinholeModel(m_dir.string()), IOErr);  // a directory
}

TEST(PinholeModel, ConvertsExactlyToCAHV) {
  // A non-default frame (image +u along camera -y) and a pose: the CAHV must image every
  // point where the distortion-free pinhole does.
  PinholeModel const cam(Vector3(10, -4, 2.5), some_rotation(), 535.9, 530.2, 342.3, 235.6,
                         Vector3(0, -1, 0), Vector3(1, 0, 0), Vector3(0, 0, 1));
  CAHVModel const cahv(cam);
  EXPECT_NEAR(cahv.hc(), 342.3, 1e-9);
  EXPECT_NEAR(cahv.vs(), 530.2, 1e-9);
  for (double x = 0; x <= 640; x += 80)
    for (double y = 0; y <= 480; y += 60) {
      Vector3 const p = cam.camera_center() + cam.pixel_to_vector(Vector2(x, y)) * 7.5;
      Vector2 const q = cahv.point_to_pixel(p);
      EXPECT_NEAR(q(0), x, 1e-9);
      EXPECT_NEAR(q(1), y, 1e-9);
    }
  // A distorted pinhole converts through its linearization.
  PinholeModel const lin = linearize_camera(posed_camera(left_camera_tsai()), 640, 480);
  CAHVModel const from_lin(lin);
  Vector2 const q = from_lin.point_to_pixel(lin.camera_center() + lin.pixel_to_vector(Vector2(100, 50)));
  EXPECT_NEAR(q(0), 100, 1e-9);
  EXPECT_NEAR(q(1), 50, 1e-9);
}

TEST(LinearizePinhole, UndistortedModelIsItsOwnFit) {
  PinholeModel const cam = posed_camera(NullLensDistortion());
  double residual = -1;
  PinholeModel const lin = linearize_camera(cam, 640, 480, &residual);
  EXPECT_LT(residual, 1e-9);
  EXPECT_NEAR(lin.focal_length()(0), cam.focal_length()(0), 1e-9);
  EXPECT_NEAR(lin.focal_length()(1), cam.focal_length()(1), 1e-9);
  EXPECT_NEAR(lin.point_offset()(0), cam.point_offset()(0), 1e-9);
  EXPECT_NEAR(lin.point_offset()(1), cam.point_offset()(1), 1e-9);
  EXPECT_THROW(linearize_camera(cam, 1, 480), ArgumentErr);
}

TEST(LinearizePinhole, PrincipalPointShiftIsFittedExactly) {
  // Brown-Conrady with only xp, yp is a pure shift of -xp / pitch: the fit is exact.
  PinholeModel const cam =
      posed_camera(BrownConradyDistortion(vec({0.05, -0.02, 0, 0, 0, 0, 0, 0})), 0.01);
  double residual = -1;
  PinholeModel const lin = linearize_camera(cam, 640, 480, &residual);
  EXPECT_LT(residual, 1e-9);
  EXPECT_NEAR(lin.point_offset()(0), 342.3 + 5, 1e-9);
  EXPECT_NEAR(lin.point_offset()(1), 235.6 - 2, 1e-9);
  EXPECT_NEAR(lin.focal_length()(0), 535.9, 1e-9);
  EXPECT_EQ(lin.pixel_pitch(), 0.01);
}

TEST(LinearizePinhole, RealCalibrationResidualIsReportedAndMeasured) {
  PinholeModel const cam = posed_camera(left_camera_tsai());
  double residual = -1;
  PinholeModel const lin = linearize_camera(cam, 640, 480, &residual);
  EXPECT_EQ(lin.lens_distortion().name(), "Null");
  EXPECT_EQ(lin.camera_center(), cam.camera_center());
  EXPECT_EQ(lin.camera_rotation(), cam.camera_rotation());
  // The barrel distortion pulls the image's edges in, so the best fit's focal lengths are
  // smaller than the calibrated ones (535.9, 530.2); the centre stays close to (342, 236).
  EXPECT_LT(lin.focal_length()(0), 500);
  EXPECT_LT(lin.focal_length()(1), 500);
  EXPECT_NEAR(lin.point_offset()(0), 342.3, 2);
  EXPECT_NEAR(lin.point_offset()(1), 235.6, 2);
  // The reported residual is the largest distance between a pixel and the linear model's
  // projection of its ray over the grid: measure it independently on a finer grid.
  double measured = 0;
  for (double v = 0; v <= 479; v += 479.0 / 60)
    for (double u = 0; u <= 639; u += 639.0 / 80) {
      Vector3 const point = cam.camera_center() + cam.pixel_to_vector(Vector2(u, v)) * 5.0;
      measured = std::max(measured, norm_2(lin.point_to_pixel(point) - Vector2(u, v)));
    }
  EXPECT_GT(residual, 1.0);  // this lens is far from a pinhole
  EXPECT_NEAR(measured, residual, 0.02 * residual);
  std::cout << "linearize_camera residual for left_intrinsics.yml: " << residual << " px, f = "
            << lin.focal_length() << ", c = " << lin.point_offset() << "\n";
}

// map_pixel_row must give what the per-pixel expression gives, NaN where that throws.
TEST(PinholeModel, MapPixelRowEqualsThePerPixelMap) {
  Matrix3x3 const turned = Quat::from_axis_angle(Vector3(0, 1, 0), 1.2).rotation_matrix();
  PinholeModel const ideal = posed_camera(NullLensDistortion());
  PinholeModel const tsai = posed_camera(left_camera_tsai());
  PinholeModel const brown = posed_camera(some_brown_conrady(), 0.01);
  PinholeModel const strong = posed_camera(TsaiLensDistortion(vec({-1.0, 0, 0, 0})));  // fold at r 0.58
  PinholeModel const side(Vector3(10, -4, 2.5), some_rotation() * turned, 400, 410, 300, 200);
  PinholeModel const elsewhere(Vector3(10.3, -4.1, 2.2), some_rotation(), 535.9, 530.2, 342.3,
                               235.6, Vector3(1, 0, 0), Vector3(0, 1, 0), Vector3(0, 0, 1),
                               left_camera_tsai());
  struct Pair {
    char const* what;
    PinholeModel const &from, &to;
  };
  Pair const pairs[] = {{"undistort (ideal -> Tsai)", ideal, tsai},
                        {"ideal -> ideal turned 69 degrees (half behind)", ideal, side},
                        {"ideal -> strong barrel (beyond its fold)", ideal, strong},
                        {"ideal -> Tsai, another centre", ideal, elsewhere},
                        {"Tsai -> ideal (per-pixel route)", tsai, ideal},
                        {"ideal -> Brown-Conrady (per-pixel route)", ideal, brown}};
  for (Pair const& pair : pairs) {
    SCOPED_TRACE(pair.what);
    int nan_count = 0;
    double worst = 0;
    std::vector<double> sx(660), sy(660);
    for (int y = -10; y < 490; y += 20) {
      map_pixel_row(pair.from, pair.to, -10, y, 660, sx.data(), sy.data());
      for (int i = 0; i < 660; ++i) {
        Vector2 const p(i - 10, y);
        Vector2 expected(NAN, NAN);
        try {
          expected = pair.to.point_to_pixel(pair.from.camera_center(p) + pair.from.pixel_to_vector(p));
        } catch (PointToPixelErr const&) {
        } catch (PixelToRayErr const&) {
        }
        if (std::isnan(expected(0))) {
          ++nan_count;
          EXPECT_TRUE(std::isnan(sx[i]) && std::isnan(sy[i])) << "at " << p;
        } else {
          // relative: near the edge of the field the pixels are far away (1e5 px and more)
          worst = std::max(worst, norm_2(Vector2(sx[i], sy[i]) - expected) /
                                      std::max(1.0, norm_2(expected) / 1000));
        }
      }
    }
    EXPECT_LT(worst, 1e-8) << "pixels (per 1000 px of distance for far pixels)";
    if (&pair.to == &side || &pair.to == &strong) {
      EXPECT_GT(nan_count, 100) << "some rays must miss";
    }
  }
}

namespace {
// A lens distortion of a user's own (only the throwing API): a shift of the pixel, defined
// only for pixels within 300 of the point offset. Exercises the catching try_ defaults.
class WindowDistortion final : public LensDistortion {
public:
  std::string name() const override { return "Window"; }
  std::unique_ptr<LensDistortion> clone() const override { return std::make_unique<WindowDistortion>(*this); }
  Vector2 distorted_coordinates(PinholeModel const& m, Vector2 const& p) const override {
    if (norm_2(p - m.point_offset()) > 300) vw_throw(PointToPixelErr() << "outside the window");
    return p + Vector2(1.5, -0.5);
  }
  Vector2 undistorted_coordinates(PinholeModel const& m, Vector2 const& p) const override {
    if (norm_2(p - m.point_offset()) > 300) vw_throw(PixelToRayErr() << "outside the window");
    return p - Vector2(1.5, -0.5);
  }
  std::vector<std::string> parameter_names() const override { return {}; }
  Vector<double> parameters() const override { return Vector<double>(); }
  void set_parameters(Vector<double> const&) override {}
};
} // namespace

TEST(PinholeModel, RowMapsMatchTheSinglePointFunctions) {
  PinholeModel const cams[] = {posed_camera(NullLensDistortion()), posed_camera(left_camera_tsai()),
                               posed_camera(TsaiLensDistortion(vec({-1.0, 0, 0, 0}))),  // fold at r 0.58
                               posed_camera(some_brown_conrady(), 0.01),
                               posed_camera(WindowDistortion())};
  for (PinholeModel const& cam : cams) {
    SCOPED_TRACE(cam.lens_distortion().name());
    std::vector<Vector3> points = sphere_points(cam.camera_center(), 4, 2000);
    points.push_back(cam.camera_center());
    points.push_back(Vector3(1, NAN, 2));
    std::vector<Vector2> pixels = pixel_grid(-700, 1400, -700, 1200, 31, 29);
    pixels.push_back(Vector2(NAN, NAN));
    RowMapCounts const n = check_row_maps(cam, points, pixels);
    EXPECT_GT(n.points_imaged, 100);
    EXPECT_GT(n.points_refused, 1000);  // behind, and beyond the lenses' domains
    EXPECT_GT(n.pixels_with_ray, 20);
    EXPECT_GT(n.pixels_without, 0);
  }
  // The failures that are not "behind the camera" happen on this grid: the strong barrel
  // does not undistort far out, the window refuses both ways.
  EXPECT_THROW(cams[2].pixel_to_vector(Vector2(1400, 1200)), PixelToRayErr);
  EXPECT_THROW(cams[4].pixel_to_vector(Vector2(1400, 1200)), PixelToRayErr);
  EXPECT_THROW(cams[4].point_to_pixel(cams[0].camera_center() + cams[0].pixel_to_vector(Vector2(-300, 235))),
               PointToPixelErr);
}
