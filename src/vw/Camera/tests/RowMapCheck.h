// What the camera model tests share for the row maps (CameraModel.h): a model's
// point_to_pixel_row and pixel_to_ray_row must give, bit for bit, what its single-point
// functions return, and NaN exactly where those throw PointToPixelErr / PixelToRayErr.
#ifndef VW_CAMERA_TESTS_ROWMAPCHECK_H
#define VW_CAMERA_TESTS_ROWMAPCHECK_H

#include <vw/Camera/CameraModel.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <vector>

namespace vw::camera::test {

/// How many inputs the single-point functions mapped and how many they refused.
struct RowMapCounts {
  int points_imaged = 0, points_refused = 0, pixels_with_ray = 0, pixels_without = 0;
};

inline bool all_nan(Vector2 const& v) { return std::isnan(v[0]) && std::isnan(v[1]); }
inline bool all_nan(Vector3 const& v) { return std::isnan(v[0]) && std::isnan(v[1]) && std::isnan(v[2]); }

/// Compares the row maps of `cam` (called once on the whole arrays, through the virtual
/// interface) with its single-point functions on every element; gtest failures name the
/// element. A NaN input must give NaN without the model being asked.
inline RowMapCounts check_row_maps(CameraModel const& cam, std::vector<Vector3> const& points,
                                   std::vector<Vector2> const& pixels) {
  RowMapCounts counts;
  std::vector<Vector2> rows(points.size());
  cam.point_to_pixel_row(points.data(), rows.data(), points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    bool threw = false;
    Vector2 single;
    try {
      single = cam.point_to_pixel(points[i]);
    } catch (PointToPixelErr const&) {
      threw = true;
    } catch (PixelToRayErr const&) {
      threw = true;
    }
    if (threw || std::isnan(points[i][0]) || std::isnan(points[i][1]) || std::isnan(points[i][2])) {
      EXPECT_TRUE(all_nan(rows[i])) << cam.type() << " point " << i << " " << points[i] << ": row gives "
                                    << rows[i] << " where point_to_pixel throws";
      ++counts.points_refused;
    } else {
      EXPECT_EQ(rows[i][0], single[0]) << cam.type() << " point " << i << " " << points[i];
      EXPECT_EQ(rows[i][1], single[1]) << cam.type() << " point " << i << " " << points[i];
      ++counts.points_imaged;
    }
  }
  std::vector<Vector3> centers(pixels.size()), dirs(pixels.size());
  cam.pixel_to_ray_row(pixels.data(), centers.data(), dirs.data(), pixels.size());
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    bool threw = false;
    Vector3 c, d;
    try {
      c = cam.camera_center(pixels[i]);
      d = cam.pixel_to_vector(pixels[i]);
    } catch (PixelToRayErr const&) {
      threw = true;
    } catch (PointToPixelErr const&) {
      threw = true;
    }
    if (threw || std::isnan(pixels[i][0]) || std::isnan(pixels[i][1])) {
      EXPECT_TRUE(all_nan(centers[i]) && all_nan(dirs[i]))
          << cam.type() << " pixel " << i << " " << pixels[i] << ": row gives " << centers[i] << ", "
          << dirs[i] << " where the single-point functions throw";
      ++counts.pixels_without;
    } else {
      for (int k = 0; k < 3; ++k) {
        EXPECT_EQ(centers[i][k], c[k]) << cam.type() << " pixel " << i << " " << pixels[i];
        EXPECT_EQ(dirs[i][k], d[k]) << cam.type() << " pixel " << i << " " << pixels[i];
      }
      ++counts.pixels_with_ray;
    }
  }
  return counts;
}

/// A grid of nx x ny pixels over [x0, x1] x [y0, y1] (corners included).
inline std::vector<Vector2> pixel_grid(double x0, double x1, double y0, double y1, int nx, int ny) {
  std::vector<Vector2> out;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      out.emplace_back(x0 + (x1 - x0) * i / (nx - 1), y0 + (y1 - y0) * j / (ny - 1));
  return out;
}

/// Points `range` along the rays of directions spread over the whole sphere (a Fibonacci
/// lattice of n directions) from `center`: in front of, beside and behind any camera there.
inline std::vector<Vector3> sphere_points(Vector3 const& center, double range, int n) {
  std::vector<Vector3> out;
  double const golden = M_PI * (3 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    double const z = 1 - 2 * (i + 0.5) / n, r = std::sqrt(1 - z * z), phi = golden * i;
    out.push_back(center + Vector3(r * std::cos(phi), r * std::sin(phi), z) * range);
  }
  return out;
}

} // namespace vw::camera::test

#endif // VW_CAMERA_TESTS_ROWMAPCHECK_H
