// Tests of <vw/Camera/CameraTransform.h> on a small pinhole model defined here (so the test
// depends on nothing but the transform): two concentric pinholes differ by the homography
// K_dst R_dst^T R_src K_src^-1, so camera_transform must equal transform() with it; points
// behind the source camera give zeros; an abstract model type is held by reference. And on
// the library's models, where many pixels have no projection: camera_transform (by the
// models' non-throwing row maps) gives the pixels of the per-pixel try/catch map it replaced.
#include <vw/Camera/CAHVModel.h>
#include <vw/Camera/CAHVORModel.h>
#include <vw/Camera/CameraTransform.h>
#include <vw/Camera/LinearPushbroomModel.h>
#include <vw/Camera/PinholeModel.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/Rasterize.h>
#include <vw/Math/Quaternion.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace vw;
using namespace vw::camera;

namespace {

// f, principal point c, camera->world rotation R, centre at the origin.
class SimplePinhole final : public CameraModel {
public:
  SimplePinhole(double f, Vector2 c, Matrix3x3 const& R) : m_f(f), m_c(c), m_R(R), m_Rt(transpose(R)) {}
  std::string type() const override { return "SimplePinhole"; }
  Vector2 point_to_pixel(Vector3 const& p) const override {
    Vector3 q = m_Rt * p;
    if (q(2) <= 0) vw_throw(PointToPixelErr() << "behind the camera");
    return Vector2(m_f * q(0) / q(2) + m_c(0), m_f * q(1) / q(2) + m_c(1));
  }
  Vector3 pixel_to_vector(Vector2 const& pix) const override {
    return normalize(m_R * Vector3((pix(0) - m_c(0)) / m_f, (pix(1) - m_c(1)) / m_f, 1.0));
  }
  Vector3 camera_center(Vector2 const&) const override { return Vector3(); }
  Matrix3x3 K() const { return Matrix3x3(m_f, 0, m_c(0), 0, m_f, m_c(1), 0, 0, 1); }
  Matrix3x3 const& R() const { return m_R; }

private:
  double m_f;
  Vector2 m_c;
  Matrix3x3 m_R, m_Rt;
};

ImageView<float> smooth_pattern(int32 cols, int32 rows) {
  ImageView<float> im(cols, rows);
  for (int32 y = 0; y < rows; ++y)
    for (int32 x = 0; x < cols; ++x) im(x, y) = float(100 + 50 * std::sin(x * 0.3) * std::cos(y * 0.21) + x * 0.5);
  return im;
}

Matrix3x3 rotation(Vector3 axis, double angle) { return Quat::from_axis_angle(axis, angle).rotation_matrix(); }

} // namespace

TEST(CameraTransform, ConcentricPinholesEqualTheirHomography) {
  ImageView<float> image = smooth_pattern(64, 48);
  SimplePinhole src(80, Vector2(31.5, 23.5), rotation(Vector3(0, 1, 0), 0.0));
  SimplePinhole dst(95, Vector2(30, 25), rotation(Vector3(0.2, 1, 0), 0.08));
  ImageView<float> by_camera = camera_transform(image, src, dst);
  // forward (source pixel -> destination pixel) = K_dst R_dst^T R_src K_src^-1
  Matrix3x3 H = dst.K() * transpose(dst.R()) * src.R() * inverse(src.K());
  ImageView<float> by_homography = transform(image, HomographyTransform(H));
  ASSERT_EQ(by_camera.cols(), 64);
  double max_diff = 0;
  int nonzero = 0;
  for (int32 y = 0; y < 48; ++y)
    for (int32 x = 0; x < 64; ++x) {
      max_diff = std::max(max_diff, double(std::abs(by_camera(x, y) - by_homography(x, y))));
      nonzero += by_camera(x, y) != 0;
    }
  EXPECT_LT(max_diff, 1e-3);
  EXPECT_GT(nonzero, 64 * 48 / 2);  // the rotation is small: most of the image is still seen

  CameraTransform<SimplePinhole, SimplePinhole> ctx(src, dst);
  Vector2 p(10.25, 40.5);
  Vector2 back = ctx.forward(ctx.reverse(p));
  EXPECT_NEAR(back(0), p(0), 1e-9);
  EXPECT_NEAR(back(1), p(1), 1e-9);
}

TEST(CameraTransform, IdentityModelsCopyTheImage) {
  ImageView<float> image = smooth_pattern(40, 30);
  SimplePinhole cam(50, Vector2(20, 15), rotation(Vector3(1, 1, 1), 0.4));
  ImageView<float> out = camera_transform(image, cam, cam, ConstantEdgeExtension(), BicubicInterpolation());
  for (int32 y = 0; y < 30; ++y)
    for (int32 x = 0; x < 40; ++x) ASSERT_NEAR(out(x, y), image(x, y), 1e-3) << x << "," << y;
}

TEST(CameraTransform, RaysBehindTheSourceGiveZeros) {
  ImageView<float> image = smooth_pattern(32, 32);
  SimplePinhole src(40, Vector2(16, 16), rotation(Vector3(0, 1, 0), 0.0));
  SimplePinhole away(40, Vector2(16, 16), rotation(Vector3(0, 1, 0), M_PI));  // looks backwards
  ImageView<float> out = camera_transform(image, src, away, ConstantEdgeExtension());
  for (int32 y = 0; y < 32; ++y)
    for (int32 x = 0; x < 32; ++x) ASSERT_EQ(out(x, y), 0.0f);
}

TEST(CameraTransform, AbstractModelsAreHeldByReferenceAndSizesChosen) {
  ImageView<float> image = smooth_pattern(64, 48);
  SimplePinhole src(80, Vector2(31.5, 23.5), rotation(Vector3(0, 0, 1), 0.0));
  SimplePinhole dst(40, Vector2(15.75, 11.75), rotation(Vector3(0, 0, 1), 0.0));  // half scale
  CameraModel const& s = src;
  CameraModel const& d = dst;
  ImageView<float> half = camera_transform(image, s, d, 32, 24, ConstantEdgeExtension(), BilinearInterpolation());
  ImageView<float> concrete = camera_transform(image, src, dst, 32, 24, ConstantEdgeExtension(), BilinearInterpolation());
  ASSERT_EQ(half.cols(), 32);
  ASSERT_EQ(half.rows(), 24);
  for (int32 y = 0; y < 24; ++y)
    for (int32 x = 0; x < 32; ++x) ASSERT_EQ(half(x, y), concrete(x, y));
  // Destination column x sees source column 2 (x - 15.75) + 31.5 = 2x (rows alike).
  CameraTransform<CameraModel, CameraModel> ctx(s, d);
  Vector2 r = ctx.reverse(Vector2(5, 7));
  EXPECT_NEAR(r(0), 10, 1e-12);
  EXPECT_NEAR(r(1), 14, 1e-12);
}

namespace {
// The map camera_transform used before the row maps: the single-point API, exceptions
// caught per pixel.
template <class Src, class Dst> struct CatchingCameraTransform : TransformBase<CatchingCameraTransform<Src, Dst>> {
  Src src;
  Dst dst;
  CatchingCameraTransform(Src const& s, Dst const& d) : src(s), dst(d) {}
  Vector2 reverse(Vector2 const& p) const {
    try {
      return src.point_to_pixel(dst.camera_center(p) + dst.pixel_to_vector(p));
    } catch (PointToPixelErr const&) {
    } catch (PixelToRayErr const&) {
    }
    return Vector2(NAN, NAN);
  }
};

template <class Src, class Dst, class E>
void expect_same_as_catching(ImageView<float> const& image, Src const& src, Dst const& dst, E edge,
                             int32 cols, int32 rows, double min_nan_fraction) {
  ImageView<float> const now = camera_transform(image, src, dst, cols, rows, edge, BilinearInterpolation());
  ImageView<float> const before = transform(image, CatchingCameraTransform<Src, Dst>(src, dst), cols, rows,
                                            edge, BilinearInterpolation());
  CameraTransform<Src, Dst> const ctx(src, dst);
  int no_projection = 0;
  for (int32 y = 0; y < rows; ++y)
    for (int32 x = 0; x < cols; ++x) {
      ASSERT_EQ(now(x, y), before(x, y)) << x << "," << y;
      Vector2 const r = ctx.reverse(Vector2(x, y));
      no_projection += std::isnan(r[0]);
      if (std::isnan(r[0])) {
        ASSERT_EQ(now(x, y), 0.0f) << "no projection gives a zero pixel";
      }
    }
  EXPECT_GE(no_projection, min_nan_fraction * cols * rows);
  EXPECT_LT(no_projection, cols * rows);
}
} // namespace

TEST(CameraTransform, CahvorToCahvEqualsThePerPixelCatchingMap) {
  ImageView<float> const image = smooth_pattern(96, 80);
  CAHVModel const cahv(1.0, Vector2(1 / 60.0, 1 / 60.0), 47.5, 39.5, Vector3(1, 2, 3), Vector3(0, 0, 1),
                       Vector3(1, 0, 0), Vector3(0, 1, 0));
  CAHVORModel const cahvor(cahv.C, cahv.A, cahv.H, cahv.V, normalize(Vector3(0.01, -0.02, 1)),
                           Vector3(0, -0.15, 0.02));
  // A wide destination turned 70 degrees: a good part of its rays are behind the source.
  Quat const q = Quat::from_axis_angle(Vector3(0, 1, 0), 1.22);
  CAHVModel const turned(1.0, Vector2(1 / 30.0, 1 / 30.0), 47.5, 39.5, cahv.C, q.rotate(Vector3(0, 0, 1)),
                         q.rotate(Vector3(1, 0, 0)), q.rotate(Vector3(0, 1, 0)));
  expect_same_as_catching(image, cahvor, turned, ConstantEdgeExtension(), 96, 80, 0.2);
  expect_same_as_catching(image, cahvor, turned, ZeroEdgeExtension(), 96, 80, 0.2);
  // And the other way round: the CAHVOR's pixels beyond its fold have no ray.
  expect_same_as_catching(image, turned, cahvor, ConstantEdgeExtension(), 96, 80, 0.0);
}

TEST(CameraTransform, LinescanToPinholeEqualsThePerPixelCatchingMap) {
  // A pushbroom 1 unit above the ground flying along +y (1 unit per 100 lines), and a frame
  // camera at its mid-line position tilted 60 degrees sideways with a wide field: rays above
  // the horizon are behind the sensor, those far along the track never in its plane.
  LinescanSensor s;
  s.lines = 100;
  s.samples = 90;
  s.line_period = 0.01;
  s.focal_length = 60;
  s.principal_sample = 44.5;
  Quat const down(Matrix3x3(1, 0, 0, 0, -1, 0, 0, 0, -1));
  LinearPushbroomModel const scan(s, Vector3(0, -0.5, 1), Vector3(0, 1, 0), down);
  Matrix3x3 const tilt = (down * Quat::from_axis_angle(Vector3(0, 1, 0), 1.05)).rotation_matrix();
  PinholeModel const frame(Vector3(0, 0, 1), tilt, 40, 40, 44.5, 39.5);
  ImageView<float> const image = smooth_pattern(90, 100);
  expect_same_as_catching(image, scan, frame, ConstantEdgeExtension(), 90, 80, 0.2);
}

namespace {
// A model that only has row maps: its single-point functions fail loudly, so a transform
// that still went pixel by pixel through them would throw.
class RowsOnlyCamera final : public CameraModel {
public:
  std::string type() const override { return "RowsOnly"; }
  Vector2 point_to_pixel(Vector3 const&) const override { vw_throw(LogicErr() << "point_to_pixel called"); }
  Vector3 pixel_to_vector(Vector2 const&) const override { vw_throw(LogicErr() << "pixel_to_vector called"); }
  Vector3 camera_center(Vector2 const&) const override { vw_throw(LogicErr() << "camera_center called"); }
  // Orthographic along +z, scaled by 2 on the way in; x >= 30 has no projection.
  void point_to_pixel_row(Vector3 const* p, Vector2* out, std::size_t n) const override {
    for (std::size_t i = 0; i < n; ++i) out[i] = p[i][0] < 30 ? Vector2(p[i][0] * 2, p[i][1] * 2) : Vector2(NAN, NAN);
  }
  void pixel_to_ray_row(Vector2 const* pix, Vector3* c, Vector3* d, std::size_t n) const override {
    for (std::size_t i = 0; i < n; ++i) {
      c[i] = Vector3(pix[i][0] / 2, pix[i][1] / 2, 0);
      d[i] = Vector3(0, 0, 1);
    }
  }
};
} // namespace

TEST(CameraTransform, UsesTheRowMapsNotTheSinglePointFunctions) {
  ImageView<float> const image = smooth_pattern(40, 30);
  RowsOnlyCamera const cam;
  ImageView<float> out;
  ASSERT_NO_THROW(out = camera_transform(image, cam, cam, ConstantEdgeExtension(), NearestPixelInterpolation()));
  for (int32 y = 0; y < 30; ++y)
    for (int32 x = 0; x < 40; ++x) {
      // The destination pixel (x, y) sees the point (x/2, y/2, 1); the source images it at
      // (x, y) when x/2 < 30 (every x here).
      ASSERT_EQ(out(x, y), image(x, y)) << x << "," << y;
    }
  CameraTransform<RowsOnlyCamera, RowsOnlyCamera> const ctx(cam, cam);
  EXPECT_TRUE(std::isnan(ctx.reverse(Vector2(70, 3))[0]));  // 35 >= 30: no projection
  EXPECT_EQ(ctx.forward(Vector2(7, 3)), Vector2(7, 3));
}
