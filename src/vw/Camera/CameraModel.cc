// Out-of-line members of CameraModel, so its vtable lives in one library, and the default
// (catching) row maps.
#include <vw/Camera/CameraModel.h>

#include <algorithm>

namespace vw::camera {

CameraModel::~CameraModel() = default;

Quat CameraModel::camera_pose(Vector2 const&) const {
  vw_throw(NoImplErr() << type() << " camera model: camera_pose is not defined");
}

// The defaults for models that only have the single-point API: the exceptions that mean
// "no projection" become NaN, any other exception propagates.
void CameraModel::point_to_pixel_row(Vector3 const* points, Vector2* pixels, std::size_t n) const {
  for (std::size_t i = 0; i < n; ++i) {
    pixels[i] = detail::nan_pixel();
    if (detail::has_nan(points[i])) continue;
    try {
      pixels[i] = point_to_pixel(points[i]);
    } catch (PointToPixelErr const&) {
    } catch (PixelToRayErr const&) {
    }
  }
}

void CameraModel::pixel_to_ray_row(Vector2 const* pixels, Vector3* centers, Vector3* directions,
                                   std::size_t n) const {
  for (std::size_t i = 0; i < n; ++i) {
    centers[i] = directions[i] = detail::nan_vector();
    if (detail::has_nan(pixels[i])) continue;
    try {
      Vector3 const c = camera_center(pixels[i]);
      Vector3 const d = pixel_to_vector(pixels[i]);
      centers[i] = c;
      directions[i] = d;
    } catch (PointToPixelErr const&) {
    } catch (PixelToRayErr const&) {
    }
  }
}

void map_pixel_row_by_rays(CameraModel const& from, CameraModel const& to, std::int32_t x0,
                           std::int32_t y, std::int32_t n, double* sx, double* sy) {
  // Chunks on the stack: no allocation, and one virtual call per model per chunk.
  constexpr std::int32_t kChunk = 64;
  Vector2 pix[kChunk], out[kChunk];
  Vector3 centers[kChunk], dirs[kChunk];
  for (std::int32_t start = 0; start < n; start += kChunk) {
    std::int32_t const m = std::min(kChunk, n - start);
    for (std::int32_t i = 0; i < m; ++i) pix[i] = Vector2(double(x0 + start + i), double(y));
    from.pixel_to_ray_row(pix, centers, dirs, std::size_t(m));
    for (std::int32_t i = 0; i < m; ++i) centers[i] = centers[i] + dirs[i];  // NaN stays NaN
    to.point_to_pixel_row(centers, out, std::size_t(m));
    for (std::int32_t i = 0; i < m; ++i) {
      sx[start + i] = out[i][0];
      sy[start + i] = out[i][1];
    }
  }
}

} // namespace vw::camera
