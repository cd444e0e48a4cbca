// Tests of vw/Camera/CameraModel.h: the base class's defaults.
#include <vw/Camera/CameraModel.h>

#include <gtest/gtest.h>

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
