#include <vw/Stereo/StereoModel.h>

#include <vw/Core/Exception.h>
#include <vw/Core/ThreadPool.h>

#include <cmath>
#include <vector>

namespace vw::stereo {

StereoModel::StereoModel(camera::CameraModel const* camera1, camera::CameraModel const* camera2)
    : m_camera1(camera1), m_camera2(camera2) {
  if (!camera1 || !camera2) vw_throw(ArgumentErr() << "StereoModel: a camera model is null");
}

Vector3 StereoModel::closest_point(Vector3 const& o1, Vector3 const& d1, Vector3 const& o2, Vector3 const& d2,
                                   double& err) {
  err = 0;
  // Minimize |o1 + s d1 - (o2 + t d2)|: the normal equations of (s, t).
  Vector3 const w = o1 - o2;
  double const a = dot_prod(d1, d1), b = dot_prod(d1, d2), c = dot_prod(d2, d2);
  double const d = dot_prod(d1, w), e = dot_prod(d2, w);
  double const denom = a * c - b * b;  // |d1|^2 |d2|^2 sin^2(angle)
  if (!(denom > 1e-16 * a * c) || !std::isfinite(denom) || !std::isfinite(d) || !std::isfinite(e))
    return Vector3();
  double const s = (b * e - c * d) / denom, t = (a * e - b * d) / denom;
  Vector3 const p1 = o1 + s * d1, p2 = o2 + t * d2;
  err = norm_2(p1 - p2);
  return 0.5 * (p1 + p2);
}

Vector3 StereoModel::operator()(Vector2 const& pix1, Vector2 const& pix2, double& err) const {
  Vector3 point;
  triangulate_row(&pix1, &pix2, &point, &err, 1);
  return point;
}

void StereoModel::triangulate_row(Vector2 const* pix1, Vector2 const* pix2, Vector3* points, double* errors,
                                  std::size_t n) const {
  constexpr std::size_t chunk = 256;
  Vector3 o1[chunk], d1[chunk], o2[chunk], d2[chunk];
  for (std::size_t i0 = 0; i0 < n; i0 += chunk) {
    std::size_t const m = std::min(chunk, n - i0);
    m_camera1->pixel_to_ray_row(pix1 + i0, o1, d1, m);
    m_camera2->pixel_to_ray_row(pix2 + i0, o2, d2, m);
    for (std::size_t i = 0; i < m; ++i) {
      double err = 0;
      points[i0 + i] = closest_point(o1[i], d1[i], o2[i], d2[i], err);  // NaN rays fail its checks
      if (errors) errors[i0 + i] = err;
    }
  }
}

ImageView<Vector3> StereoModel::operator()(ImageView<PixelMask<Vector2f>> const& disparity,
                                           ImageView<double>& err) const {
  int32 const cols = disparity.cols(), rows = disparity.rows();
  ImageView<Vector3> points(cols, rows);
  err.set_size(cols, rows);
  parallel_for(std::size_t(rows), [&](std::size_t yi) {
    int32 const y = int32(yi);
    std::vector<Vector2> p1(cols), p2(cols);
    double const nan = std::nan("");
    for (int32 x = 0; x < cols; ++x) {
      PixelMask<Vector2f> const& d = disparity(x, y);
      p1[x] = Vector2(double(x), double(y));
      p2[x] = d.valid() ? Vector2(x + double(d.child()[0]), y + double(d.child()[1])) : Vector2(nan, nan);
    }
    triangulate_row(p1.data(), p2.data(), &points(0, y), &err(0, y), std::size_t(cols));
  });
  return points;
}

}  // namespace vw::stereo
