// `image = camera_transform(image, src, dst)` (undistortion in place) must give the pixels of
// the same transform into a fresh image, at any thread count and tile size: the transform
// reads the image around other positions, so the rasterizer must go through a temporary.
#include <vw/Camera/CameraTransform.h>
#include <vw/Camera/LensDistortion.h>
#include <vw/Camera/PinholeModel.h>
#include <vw/Image/Algorithms.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/Rasterize.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>

using namespace vw;
using namespace vw::camera;

namespace {

ImageView<float> pattern(int32 cols, int32 rows) {
  ImageView<float> im(cols, rows);
  for (int32 y = 0; y < rows; ++y)
    for (int32 x = 0; x < cols; ++x) im(x, y) = float(std::sin(x * 0.37) * std::cos(y * 0.23) + 0.01 * x * y);
  return im;
}

std::size_t differing(ImageView<float> const& a, ImageView<float> const& b) {
  std::size_t n = 0;
  for (int32 y = 0; y < a.rows(); ++y)
    for (int32 x = 0; x < a.cols(); ++x) n += a(x, y) != b(x, y);
  return n;
}

} // namespace

TEST(CameraTransformAliasing, UndistortionInPlaceEqualsFreshImage) {
  Matrix3x3 const R(1, 0, 0, 0, 1, 0, 0, 0, 1);
  TsaiLensDistortion::Coefficients k;
  k.k1 = -0.25;
  k.k2 = 0.05;
  k.p1 = 0.002;
  PinholeModel const distorted(Vector3(), R, 60, 62, 40.5, 30.5, Vector3(1, 0, 0), Vector3(0, 1, 0),
                               Vector3(0, 0, 1), TsaiLensDistortion(k));
  PinholeModel const ideal(Vector3(), R, 55, 55, 39, 31);
  ImageView<float> const input = pattern(80, 60);
  ImageView<float> const src = copy(input);

  ImageView<float> const fresh = camera_transform(src, distorted, ideal);
  ImageView<float> image = copy(input);
  float const* const buffer = image.data();
  image = camera_transform(image, distorted, ideal);
  EXPECT_EQ(differing(image, fresh), 0u);
  EXPECT_EQ(image.data(), buffer);  // the same buffer, overwritten
  EXPECT_GT(differing(image, input), 1000u);  // and the transform does move pixels

  for (int threads : {1, 2})
    for (int32 tile_rows : {0, 1, 7, 32}) {
      SCOPED_TRACE(::testing::Message() << threads << " threads, tile_rows " << tile_rows);
      RasterizeOptions const opt{threads, Vector2i(0, tile_rows), nullptr};
      ImageView<float> expected(80, 60), in_place = copy(input);
      rasterize(camera_transform(src, distorted, ideal), expected, opt);
      rasterize(camera_transform(in_place, distorted, ideal), in_place, opt);
      EXPECT_EQ(differing(in_place, expected), 0u);
    }
}
