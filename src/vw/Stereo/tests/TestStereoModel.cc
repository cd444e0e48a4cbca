#include <vw/Stereo/StereoModel.h>
#include <vw/Stereo/StereoView.h>

#include <vw/Camera/CAHVModel.h>
#include <vw/Camera/PinholeModel.h>
#include <vw/Core/Exception.h>
#include <vw/Image/Rasterize.h>
#include <vw/Math/Quaternion.h>

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

using namespace vw;
using namespace vw::camera;
using namespace vw::stereo;

namespace {
using Px = PixelMask<Vector2f>;

/// Points in front of both cameras of the rigs below, a few metres away.
std::vector<Vector3> scene_points() {
  return {Vector3(0.3, -0.2, 5), Vector3(-1.5, 0.7, 12.25), Vector3(2, 1, 8), Vector3(0, 0, 30), Vector3(0.01, 2.5, 4)};
}

void expect_triangulates(CameraModel const& c1, CameraModel const& c2) {
  StereoModel const model(&c1, &c2);
  for (Vector3 const& p : scene_points()) {
    double err = -1;
    Vector3 const q = model(c1.point_to_pixel(p), c2.point_to_pixel(p), err);
    EXPECT_LT(norm_2(q - p), 1e-6) << p << " came back as " << q;
    EXPECT_LT(err, 1e-6);
    EXPECT_GE(err, 0.0);
  }
}

/// A left camera at the origin looking down +z and a right one 0.5 m to its right, turned
/// 3 degrees towards it: f = 400 px, principal point (160, 120).
PinholeModel left_pinhole() { return PinholeModel(Vector3(0, 0, 0), Matrix3x3(Quat().rotation_matrix()), 400, 400, 160, 120); }
PinholeModel right_pinhole() {
  Matrix3x3 const R = Quat::from_axis_angle(Vector3(0, 1, 0), -3 * M_PI / 180).rotation_matrix();
  return PinholeModel(Vector3(0.5, 0.02, -0.1), R, 410, 395, 158, 122);
}
}  // namespace

TEST(StereoModel, PinholePairsTriangulateToAMicrometre) { expect_triangulates(left_pinhole(), right_pinhole()); }

TEST(StereoModel, CAHVPairsTriangulateToAMicrometre) {
  // Rover-like CAHV vectors: A the axis, H and V carrying the focal lengths and centre.
  Vector3 const A1 = normalize(Vector3(0.05, 0, 1)), A2 = normalize(Vector3(-0.05, 0.01, 1));
  CAHVModel const c1(Vector3(0, 0, 0), A1, 500 * normalize(Vector3(1, 0, -0.05)) + 256 * A1,
                     500 * Vector3(0, 1, 0) + 192 * A1);
  CAHVModel const c2(Vector3(0.3, 0, 0), A2, 490 * normalize(Vector3(1, 0, 0.05)) + 250 * A2,
                     505 * normalize(Vector3(0, 1, -0.01)) + 190 * A2);
  expect_triangulates(c1, c2);
  expect_triangulates(CAHVModel(left_pinhole()), CAHVModel(right_pinhole()));  // and mixed kinds:
  PinholeModel const p2 = right_pinhole();
  expect_triangulates(c1, p2);
}

TEST(StereoModel, MissDistanceOfSkewRays) {
  // Camera 1's ray through its principal point is the z axis; camera 2 at (1, -5, 0) sees
  // direction (0, 1, 1) at pixel (0, 1) (f = 1, principal point 0). The rays pass 1 apart at
  // (0, 0, 5) and (1, 0, 5).
  PinholeModel const c1(Vector3(0, 0, 0), Matrix3x3(Quat().rotation_matrix()), 1, 1, 0, 0);
  PinholeModel const c2(Vector3(1, -5, 0), Matrix3x3(Quat().rotation_matrix()), 1, 1, 0, 0);
  StereoModel const model(&c1, &c2);
  double err = 0;
  Vector3 const p = model(Vector2(0, 0), Vector2(0, 1), err);
  EXPECT_NEAR(err, 1.0, 1e-12);
  EXPECT_LT(norm_2(p - Vector3(0.5, 0, 5)), 1e-12);
}

TEST(StereoModel, ParallelRaysGiveTheOriginAndNoError) {
  PinholeModel const c1(Vector3(0, 0, 0), Matrix3x3(Quat().rotation_matrix()), 100, 100, 0, 0);
  PinholeModel const c2(Vector3(1, 0, 0), Matrix3x3(Quat().rotation_matrix()), 100, 100, 0, 0);
  StereoModel const model(&c1, &c2);
  double err = 7;
  EXPECT_EQ(model(Vector2(3, 4), Vector2(3, 4), err), Vector3(0, 0, 0));
  EXPECT_EQ(err, 0.0);
  err = 7;
  EXPECT_EQ(StereoModel::closest_point(Vector3(), Vector3(0, 0, 1), Vector3(1, 0, 0), Vector3(0, 0, -2), err),
            Vector3());  // anti-parallel too
  EXPECT_EQ(err, 0.0);
  EXPECT_THROW(StereoModel(&c1, nullptr), ArgumentErr);
}

namespace {
/// The disparity a plane z = depth gives the two pinhole cameras, pixel by pixel, with a
/// hole at every 7th pixel; `truth` gets the points.
ImageView<Px> plane_disparity(CameraModel const& c1, CameraModel const& c2, double depth, ImageView<Vector3>& truth) {
  ImageView<Px> d(64, 48);
  truth.set_size(64, 48);
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 64; ++x) {
      Vector3 const o = c1.camera_center(Vector2(x, y)), v = c1.pixel_to_vector(Vector2(x, y));
      Vector3 const p = o + ((depth - o[2]) / v[2]) * v;
      Vector2 const q = c2.point_to_pixel(p) - Vector2(x, y);
      d(x, y) = Px::with_validity(Vector2f(float(q[0]), float(q[1])), (x + 64 * y) % 7 != 3);
      truth(x, y) = d(x, y).valid() ? p : Vector3();
    }
  return d;
}
}  // namespace

TEST(StereoModel, DisparityMapsTriangulateToPointClouds) {
  PinholeModel const c1 = left_pinhole(), c2 = right_pinhole();
  ImageView<Vector3> truth;
  ImageView<Px> const d = plane_disparity(c1, c2, 6.0, truth);
  StereoModel const model(&c1, &c2);
  ImageView<double> err;
  ImageView<Vector3> const cloud = model(d, err);
  ASSERT_EQ(err.cols(), 64);
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 64; ++x) {
      // The disparity is stored in float: a 1e-6 px error is about 1e-7 * depth^2 / (f b) m.
      EXPECT_LT(norm_2(cloud(x, y) - truth(x, y)), 1e-4) << x << "," << y;
      double e = 0;
      Vector3 const one = d(x, y).valid() ? model(Vector2(x, y), Vector2(x + double(d(x, y).child()[0]), y + double(d(x, y).child()[1])), e)
                                          : Vector3();
      ASSERT_EQ(cloud(x, y), one);  // the image is the point form, pixel by pixel
      ASSERT_EQ(err(x, y), e);
      EXPECT_LT(err(x, y), 1e-3);
    }
  EXPECT_EQ(cloud(3, 0), Vector3());  // a hole
}

TEST(StereoView, IsTheLazyPointCloudWithErrors) {
  PinholeModel const c1 = left_pinhole(), c2 = right_pinhole();
  ImageView<Vector3> truth;
  ImageView<Px> d = plane_disparity(c1, c2, 9.5, truth);
  BBox2 const range = get_disparity_range(d);
  d(10, 10) = Px(Vector2f(d(10, 10).child()[0], d(10, 10).child()[1] + 30));  // off the epipolar line
  StereoModel const model(&c1, &c2);
  ImageView<double> err;
  ImageView<Vector3> const want = model(d, err);
  StereoView<ImageView<Px>> const view(d, &c1, &c2);
  EXPECT_EQ(view(5, 6), want(5, 6));
  EXPECT_EQ(view.error(10, 10), err(10, 10));
  EXPECT_GT(view.error(10, 10), 1e-3);  // the rays miss
  EXPECT_EQ(view.error(3, 0), 0.0);     // a hole
  for (Vector2i block : {Vector2i(1, 1), Vector2i(7, 5), Vector2i(256, 256)})
    for (int threads : {1, 2}) {
      ImageView<Vector3> out(64, 48);
      rasterize(view, out, RasterizeOptions{threads, block, nullptr});
      for (int y = 0; y < 48; ++y)
        for (int x = 0; x < 64; ++x) ASSERT_EQ(out(x, y), want(x, y)) << x << "," << y << " " << block;
    }
  // Over a lazy disparity, from a model, by the free function.
  ImageView<Vector3> const masked = stereo_triangulate(disparity_range_mask(d, Vector2f(-1000, -1000), Vector2f(1000, float(range.max().y()) + 1)), model);
  EXPECT_EQ(masked(5, 6), want(5, 6));
  EXPECT_EQ(masked(10, 10), Vector3());  // its dy left the range
  ImageView<Vector3> const by_cameras = stereo_triangulate(d, &c1, &c2);
  EXPECT_EQ(by_cameras(20, 30), want(20, 30));
}
