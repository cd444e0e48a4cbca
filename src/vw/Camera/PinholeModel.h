// PinholeModel: a frame camera with a perspective centre, a pose, focal lengths and a
// principal point in pixels, and an optional lens distortion (LensDistortion.h).
//
//   // 640x480 camera at the origin looking down world +z, image +u along +x, +v along +y:
//   Matrix3x3 R;
//   R.set_identity();
//   PinholeModel cam(Vector3(0, 0, 0), R, 535.9, 535.9, 342.3, 235.6,
//                    Vector3(1, 0, 0), Vector3(0, 1, 0), Vector3(0, 0, 1),
//                    TsaiLensDistortion({-0.266, -0.0386, 0.00178, -0.00028, 0.238}));
//   Vector2 pix = cam.point_to_pixel(Vector3(0.1, -0.2, 2));
//   Vector3 dir = cam.pixel_to_vector(pix);          // unit, world frame
//   cam.write_file("left.pinhole");                   // text, see docs/camera-pinhole.md
//   PinholeModel ideal = linearize_camera(cam, 640, 480, &max_residual_px);
//
// Geometry. R (camera_rotation) turns camera coordinates into world ones; u, v, w (the
// coordinate frame, in camera coordinates, orthonormal) are the camera axes along image +u
// (columns), image +v (rows) and the optical axis. A world point P has the image-frame
// coordinates (x, y, z) = (u.d, v.d, w.d) with d = R^T (P - C); it is in front of the camera
// when z > 0 and projects to the ideal (undistorted) pixel (f_u x/z + c_u, f_v y/z + c_v),
// which the lens distortion then moves to the pixel seen. pixel_to_vector inverts both steps.
//
// f and c are in pixels. pixel_pitch (length per pixel, e.g. mm) only gives the unit of
// length-based distortion parameters (Brown-Conrady); it does not change the projection.
//
// Speed: the class is final and point_to_pixel / pixel_to_vector are inline, so calls on a
// PinholeModel (not through CameraModel&) compile to straight-line code; no distortion and
// Tsai distortion are evaluated without a virtual call (the Tsai coefficients are copied
// into the model), other models through LensDistortion's virtual functions.
#ifndef VW_CAMERA_PINHOLEMODEL_H
#define VW_CAMERA_PINHOLEMODEL_H

#include <vw/Camera/CameraModel.h>
#include <vw/Camera/LensDistortion.h>
#include <vw/Math/Matrix.h>
#include <vw/Math/Quaternion.h>
#include <vw/Math/Vector.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

namespace vw {
namespace camera {

class PinholeModel final : public CameraModel {
public:
  /// Identity pose at the origin, unit focal lengths, zero point offset, no distortion.
  PinholeModel();

  /// ArgumentErr for a rotation that is not a proper rotation (orthonormal, determinant +1,
  /// to 1e-6), non-positive or non-finite focal lengths or pixel pitch, non-finite centre or
  /// offset, or u, v, w that are not orthonormal (they are normalized first; to 1e-6).
  PinholeModel(Vector3 const& camera_center, Matrix3x3 const& rotation, double f_u, double f_v,
               double c_u, double c_v, Vector3 const& u_direction = Vector3(1, 0, 0),
               Vector3 const& v_direction = Vector3(0, 1, 0),
               Vector3 const& w_direction = Vector3(0, 0, 1),
               LensDistortion const& distortion = NullLensDistortion(), double pixel_pitch = 1.0);

  /// Reads a camera file (read_file).
  explicit PinholeModel(std::string const& filename);

  /// Copies clone the distortion. (No move operations: a moved-from model would have no
  /// distortion object; copying one is cheap.)
  PinholeModel(PinholeModel const& other);
  PinholeModel& operator=(PinholeModel const& other);
  ~PinholeModel() override;

  /// The text format of docs/camera-pinhole.md. IOErr when the file cannot be read or
  /// written; ArgumentErr naming the file and line for malformed content. read_file leaves
  /// the model unchanged when it throws.
  void read_file(std::string const& filename);
  void write_file(std::string const& filename) const;

  // ---- CameraModel ----
  std::string type() const override { return "Pinhole"; }
  /// Project, then distort. PointToPixelErr for a point behind the camera or on its centre,
  /// or outside the lens distortion's domain (see TsaiLensDistortion::in_domain).
  Vector2 point_to_pixel(Vector3 const& point) const override;
  /// Undistort, then back-project: the unit world direction of the pixel's ray.
  Vector3 pixel_to_vector(Vector2 const& pix) const override;
  Vector3 camera_center(Vector2 const& = Vector2()) const override { return m_center; }
  Quat camera_pose(Vector2 const& = Vector2()) const override;
  /// The row maps (CameraModel.h): the same arithmetic as the single-point functions, no
  /// exceptions (for lens distortions of your own, their try_ functions' defaults catch).
  void point_to_pixel_row(Vector3 const* points, Vector2* pixels, std::size_t n) const override;
  void pixel_to_ray_row(Vector2 const* pixels, Vector3* centers, Vector3* directions,
                        std::size_t n) const override;

  // ---- Parameters ----
  Vector2 focal_length() const { return m_focal; }
  Vector2 point_offset() const { return m_offset; }
  double pixel_pitch() const { return m_pitch; }
  /// Camera to world.
  Matrix3x3 camera_rotation() const { return m_rotation; }
  void coordinate_frame(Vector3& u, Vector3& v, Vector3& w) const;
  LensDistortion const& lens_distortion() const { return *m_distortion; }

  /// The setters validate as the constructor does (ArgumentErr).
  void set_camera_center(Vector3 const& center);
  void set_camera_rotation(Matrix3x3 const& rotation);
  void set_camera_pose(Quat const& pose);
  void set_focal_length(Vector2 const& f);
  void set_point_offset(Vector2 const& c);
  void set_coordinate_frame(Vector3 const& u, Vector3 const& v, Vector3 const& w);
  void set_lens_distortion(LensDistortion const& distortion);
  void set_pixel_pitch(double pitch);

  /// The ideal (distortion-free) pixel of a normalized image coordinate (x/z, y/z), and back.
  Vector2 normalized_to_pixel(Vector2 const& n) const {
    return Vector2(m_focal(0) * n(0) + m_offset(0), m_focal(1) * n(1) + m_offset(1));
  }
  Vector2 pixel_to_normalized(Vector2 const& pix) const {
    return Vector2((pix(0) - m_offset(0)) * m_inv_focal(0), (pix(1) - m_offset(1)) * m_inv_focal(1));
  }

private:
  friend void map_pixel_row(PinholeModel const&, PinholeModel const&, std::int32_t, std::int32_t,
                            std::int32_t, double*, double*);
  enum class DistortionKind : std::uint8_t { None, Tsai, Other };

  void update_derived();  // m_to_image, m_from_image, m_inv_focal, the distortion kind and Tsai copy
  [[noreturn]] void throw_not_in_front(Vector3 const& point, double z) const;
  [[noreturn]] void throw_outside_lens(Vector3 const& point) const;
  Vector2 undistorted_normalized(Vector2 const& pix) const;  // the non-None pixel_to_vector part
  bool try_undistorted_normalized(Vector2 const& pix, Vector2& n) const;  // and without exceptions
  // The image-frame coordinates of `point`: true (x = X/Z, y = Y/Z) when it is in front.
  bool ideal_normalized(Vector3 const& point, double& x, double& y, double& z) const;
  // The unit world direction of the normalized coordinate n.
  Vector3 ray_of_normalized(Vector2 const& n) const;

  Vector3 m_center;
  Matrix3x3 m_rotation;      // camera -> world
  Vector3 m_u{1, 0, 0}, m_v{0, 1, 0}, m_w{0, 0, 1};
  Vector2 m_focal{1, 1}, m_offset;
  double m_pitch = 1;
  std::unique_ptr<LensDistortion> m_distortion;

  // Derived: rows are R u, R v, R w (world), so image-frame coordinates are m_to_image * d.
  Matrix3x3 m_to_image, m_from_image;  // and its inverse
  Vector2 m_inv_focal{1, 1};
  DistortionKind m_kind = DistortionKind::None;
  TsaiLensDistortion::Coefficients m_tsai;
};

inline bool PinholeModel::ideal_normalized(Vector3 const& point, double& x, double& y, double& z) const {
  double const dx = point(0) - m_center(0), dy = point(1) - m_center(1),
               dz = point(2) - m_center(2);
  Matrix3x3 const& m = m_to_image;
  z = m(2, 0) * dx + m(2, 1) * dy + m(2, 2) * dz;
  if (!(z > 0)) return false;
  double const inv_z = 1 / z;
  x = (m(0, 0) * dx + m(0, 1) * dy + m(0, 2) * dz) * inv_z;
  y = (m(1, 0) * dx + m(1, 1) * dy + m(1, 2) * dz) * inv_z;
  return true;
}

inline Vector2 PinholeModel::point_to_pixel(Vector3 const& point) const {
  double x, y, z;
  if (!ideal_normalized(point, x, y, z)) throw_not_in_front(point, z);
  switch (m_kind) {
  case DistortionKind::None: return normalized_to_pixel(Vector2(x, y));
  case DistortionKind::Tsai:
    if (!TsaiLensDistortion::in_domain(m_tsai, x * x + y * y)) throw_outside_lens(point);
    return normalized_to_pixel(TsaiLensDistortion::distort_normalized(m_tsai, x, y));
  case DistortionKind::Other: break;
  }
  return m_distortion->distorted_coordinates(*this, normalized_to_pixel(Vector2(x, y)));
}

inline Vector3 PinholeModel::ray_of_normalized(Vector2 const& n) const {
  Matrix3x3 const& m = m_from_image;  // takes (x, y, 1) to world
  double const wx = m(0, 0) * n(0) + m(0, 1) * n(1) + m(0, 2);
  double const wy = m(1, 0) * n(0) + m(1, 1) * n(1) + m(1, 2);
  double const wz = m(2, 0) * n(0) + m(2, 1) * n(1) + m(2, 2);
  double const inv_len = 1 / std::sqrt(wx * wx + wy * wy + wz * wz);
  return Vector3(wx * inv_len, wy * inv_len, wz * inv_len);
}

inline Vector3 PinholeModel::pixel_to_vector(Vector2 const& pix) const {
  return ray_of_normalized(m_kind == DistortionKind::None ? pixel_to_normalized(pix)
                                                          : undistorted_normalized(pix));
}

/// A row of CameraTransform's pixel map between two pinholes: for i < n, (sx[i], sy[i]) is
/// the pixel of `to` seeing the point one unit along the ray of pixel (x0 + i, y) of `from`,
/// i.e. to.point_to_pixel(from.camera_center(p) + from.pixel_to_vector(p)), or NaN where `to`
/// cannot image it. The same values as that per-pixel expression (to rounding), computed
/// without per-pixel virtual calls, exceptions or (for concentric cameras) normalization, in
/// a loop the compiler vectorizes when `from` has no distortion and `to` none or Tsai (the
/// undistortion case). Found by argument-dependent lookup, so a transform can use it for a
/// row of output pixels.
void map_pixel_row(PinholeModel const& from, PinholeModel const& to, std::int32_t x0,
                   std::int32_t y, std::int32_t n, double* sx, double* sy);

/// The best-fit distortion-free pinhole over a cols x rows image: the same centre, pose,
/// frame and pixel pitch, with f and c fitted by linear least squares so that the ideal
/// projections of the rays of a grid of pixels covering the image (corners included) land
/// on those pixels. The largest distance in pixels between a grid pixel and its refit goes
/// to *max_residual when given. ArgumentErr for an image smaller than 2x2; PixelToRayErr
/// when too few grid pixels can be undistorted.
PinholeModel linearize_camera(PinholeModel const& model, int cols, int rows,
                               double* max_residual = nullptr);

} // namespace camera
} // namespace vw

#endif // VW_CAMERA_PINHOLEMODEL_H
