// Tests of vw/Camera/CameraModel.h: the base class's defaults.
#include <vw/Camera/CameraModel.h>

#include <gtest/gtest.h>

#include "RowMapCheck.h"

using namespace vw;
using namespace vw::camera;

namespace {
// An orthographic camera looking down +z: the smallest complete model.
class OrthoCamera : public CameraModel {
public:
  std::string type() const override { return "Ortho"; }
  Vector2 point_to_pixel(Vector3 const& p) const override {
    if (p(2) <= 0) vw_throw(PointToPixelErr() << "behind the camera");
    return Vector2(p(0), p(1));
  }
  Vector3 pixel_to_vector(Vector2 const&) const override { return Vector3(0, 0, 1); }
  Vector3 camera_center(Vector2 const& pix) const override { return Vector3(pix(0), pix(1), 0); }
};
} // namespace

TEST(CameraModel, SubclassRoundTripAndDefaultPose) {
  OrthoCamera cam;
  CameraModel const& base = cam;
  Vector2 pix(3.5, -2);
  Vector3 p = base.camera_center(pix) + base.pixel_to_vector(pix) * 7.0;
  EXPECT_EQ(base.point_to_pixel(p), pix);
  EXPECT_THROW(base.point_to_pixel(Vector3(0, 0, -1)), PointToPixelErr);
  try {
    base.camera_pose(pix);
    FAIL() << "camera_pose should throw";
  } catch (NoImplErr const& e) {
    EXPECT_NE(std::string(e.what()).find("Ortho"), std::string::npos) << e.what();
  }
}

namespace {
// A model of a user's own with only the single-point API: pixels with x > 100 have no ray,
// points with x > 50 throw an exception that does not mean "no projection", and every call
// is counted.
class PickyCamera : public OrthoCamera {
public:
  mutable int calls = 0;
  std::string type() const override { return "Picky"; }
  Vector2 point_to_pixel(Vector3 const& p) const override {
    ++calls;
    if (p(0) > 50) vw_throw(LogicErr() << "not a projection failure");
    return OrthoCamera::point_to_pixel(p);
  }
  Vector3 pixel_to_vector(Vector2 const& pix) const override {
    ++calls;
    if (pix(0) > 100) vw_throw(PixelToRayErr() << "no ray");
    return OrthoCamera::pixel_to_vector(pix);
  }
};
} // namespace

TEST(CameraModel, DefaultRowMapsCatchOnlyNoProjection) {
  using namespace vw::camera::test;
  PickyCamera cam;
  std::vector<Vector3> const points = {Vector3(1, 2, 3), Vector3(1, 2, -3), Vector3(NAN, 0, 1),
                                       Vector3(-4, 0.5, 1e-9)};
  std::vector<Vector2> const pixels = {Vector2(1, 2), Vector2(101, 0), Vector2(0, NAN), Vector2(-7, 3)};
  RowMapCounts const n = check_row_maps(cam, points, pixels);
  EXPECT_EQ(n.points_imaged, 2);
  EXPECT_EQ(n.points_refused, 2);
  EXPECT_EQ(n.pixels_with_ray, 2);
  EXPECT_EQ(n.pixels_without, 2);
  // NaN inputs are not passed to the model.
  cam.calls = 0;
  Vector2 out;
  cam.point_to_pixel_row(&points[2], &out, 1);
  Vector3 c, d;
  cam.pixel_to_ray_row(&pixels[2], &c, &d, 1);
  EXPECT_EQ(cam.calls, 0);
  EXPECT_TRUE(all_nan(out) && all_nan(c) && all_nan(d));
  // Other exceptions propagate: they are errors, not "no projection".
  Vector3 const far(60, 0, 1);
  EXPECT_THROW(cam.point_to_pixel_row(&far, &out, 1), LogicErr);
}

TEST(CameraModel, MapPixelRowByRaysComposesTheRowMaps) {
  OrthoCamera from;
  PickyCamera to;
  // Pixel (x, y) of `from` sees (x, y, 0) + (0, 0, 1): `to` images it at (x, y), except that
  // `to` throws for x > 50 (not caught) - so stay below.
  std::vector<double> sx(120), sy(120);
  map_pixel_row_by_rays(from, to, -69, 4, 120, sx.data(), sy.data());  // 120 > one chunk of 64
  for (int i = 0; i < 120; ++i) {
    EXPECT_EQ(sx[i], -69 + i);
    EXPECT_EQ(sy[i], 4);
  }
  // Pixels of `to` beyond x = 100 have no ray: NaN.
  map_pixel_row_by_rays(to, from, 90, -2, 20, sx.data(), sy.data());
  for (int i = 0; i < 20; ++i) {
    EXPECT_EQ(std::isnan(sx[i]), 90 + i > 100) << i;
    EXPECT_EQ(std::isnan(sy[i]), 90 + i > 100) << i;
  }
}
