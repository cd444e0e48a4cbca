// Linescan (pushbroom) cameras, guide 7.3.2 and figure 7.2: a 1-D sensor of `samples`
// pixels read out every `line_period` seconds while the platform moves. Column u indexes
// the pixels of the sensor line (the across-track, perspective direction); row v indexes
// the lines, i.e. time: line v is read at line_to_time(v) = first_line_time + v * line_period.
//
// Camera frame (the frame camera_pose rotates to world): +X along the sensor line (u grows
// with X), +Z the optical axis, +Y = Z x X, the along-track direction. With the platform
// moving along +Y, later lines see ground further along +Y, so the image is not mirrored
// relative to a frame camera with the same axes. Pixel u of any line looks along
//   d_cam = ((u - principal_sample) * pixel_pitch, along_track_offset, focal_length)
// (focal_length, pixel_pitch and along_track_offset in one unit, e.g. metres, or pixels
// with pixel_pitch = 1). The sensor's plane at time t passes through the instantaneous
// centre C(t) and is spanned by the rotated sensor line and d_cam; a point is imaged on the
// line whose time puts it in that plane.
//
// Subclasses supply the trajectory (camera_center_at_time, camera_pose_at_time); this base
// builds rays from it and inverts it with a robust time solve (see point_to_pixel):
//
//   LinescanSensor s;  s.lines = 4000;  s.samples = 2000;  s.line_period = 5e-3;
//   s.focal_length = 5000;  s.principal_sample = 999.5;  // pixels, pixel_pitch 1
//   OrbitingPushbroomModel cam(s, 0.0, 4.0, positions, 0.0, 4.0, orientations);
//   Vector2 pix = cam.point_to_pixel(ground_point);        // (column, line)
//   Vector3 dir = cam.pixel_to_vector(pix), origin = cam.camera_center(pix);
#ifndef VW_CAMERA_LINESCANMODEL_H
#define VW_CAMERA_LINESCANMODEL_H

#include <vw/Camera/CameraModel.h>
#include <vw/FundamentalTypes.h>

#include <cstddef>

namespace vw {
namespace camera {

/// What a linescan camera's sensor and readout are, independent of its trajectory.
struct LinescanSensor {
  int32 lines = 0;                 ///< image rows (scan lines)
  int32 samples = 0;               ///< image columns (pixels on the sensor line)
  double first_line_time = 0;      ///< time (s) at which line 0 is read
  double line_period = 0;          ///< seconds between consecutive lines, > 0
  double focal_length = 0;         ///< > 0, in the unit of pixel_pitch
  double pixel_pitch = 1;          ///< size of one sensor pixel, > 0
  double principal_sample = 0;     ///< column u where the optical axis meets the sensor line
  double along_track_offset = 0;   ///< the sensor line's y in the focal plane (0: on the axis)
};

class LinescanModel : public CameraModel {
public:
  /// ArgumentErr for sizes < 1 or non-positive / non-finite period, focal length or pitch.
  explicit LinescanModel(LinescanSensor const& sensor);

  LinescanSensor const& sensor() const { return m_sensor; }
  int32 number_of_lines() const { return m_sensor.lines; }
  int32 samples_per_line() const { return m_sensor.samples; }
  double line_period() const { return m_sensor.line_period; }

  /// Time (s) at which line v (fractional) is read, and its inverse.
  double line_to_time(double v) const { return m_sensor.first_line_time + v * m_sensor.line_period; }
  double time_to_line(double t) const { return (t - m_sensor.first_line_time) / m_sensor.line_period; }

  /// The trajectory: centre of projection and camera->world rotation at time t.
  virtual Vector3 camera_center_at_time(double t) const = 0;
  virtual Quat camera_pose_at_time(double t) const = 0;

  /// The same when line v is read; everything in this class goes through these. By default
  /// the *_at_time of line_to_time(v); the models here override them to work in time since
  /// the first line, which keeps full precision with large times such as seconds since
  /// J2000 (at 6e8 s a double resolves only 1e-7 s, 2e-5 of a 5 ms line).
  virtual Vector3 camera_center_at_line(double v) const { return camera_center_at_time(line_to_time(v)); }
  virtual Quat camera_pose_at_line(double v) const { return camera_pose_at_time(line_to_time(v)); }

  /// At the time of line pix(1); the column does not matter.
  Vector3 camera_center(Vector2 const& pix = Vector2()) const override;
  Quat camera_pose(Vector2 const& pix = Vector2()) const override;

  /// The pose at the line's time applied to the across-track perspective ray of column
  /// pix(0). PixelToRayErr for non-finite pixels.
  Vector3 pixel_to_vector(Vector2 const& pix) const override;

  /// Solves for the line whose sensor plane holds `point` (a root of the signed distance
  /// g(v) = n(v) . (point - C(v)), n the plane's normal), searching lines
  /// [-margin, lines - 1 + margin]. Fast path: the two ends of that range bracket a root,
  /// Brent's method refines it, and it is taken if the point is in front of the sensor there
  /// and the line is within the image (rows -0.5 to lines - 0.5). Otherwise the range is
  /// scanned in 64 pieces for every sign change, each refined by Brent, and of the roots in
  /// front of the sensor the one nearest the image's rows wins (the earliest on a tie).
  /// A physical pushbroom's plane sweeps past each point once; a pointing that swings back
  /// faster than the platform advances sees a point several times, and then any of its
  /// sightings within the image may be returned. PointToPixelErr when the point is never in
  /// the sensor plane in the range, or only behind the sensor.
  Vector2 point_to_pixel(Vector3 const& point) const override;

  /// The row maps (CameraModel.h): the same time solve, NaN where point_to_pixel throws
  /// (not seen, behind the sensor, not finite); rays NaN for non-finite pixels. The
  /// trajectory is evaluated once per run of pixels on the same line. A subclass that
  /// overrides point_to_pixel (as LinearPushbroomModel does) overrides point_to_pixel_row to
  /// match, or the row map keeps this class's solve.
  void point_to_pixel_row(Vector3 const* points, Vector2* pixels, std::size_t n) const override;
  void pixel_to_ray_row(Vector2 const* pixels, Vector3* centers, Vector3* directions,
                        std::size_t n) const override;

  /// Lines searched before line 0 and after the last line (default: half the image's lines,
  /// at least 16). ArgumentErr if negative or not finite.
  double search_margin_lines() const { return m_margin_lines; }
  void set_search_margin_lines(double margin);

protected:
  /// The sensor-plane normal and the pixel direction (un-normalized), in camera coordinates.
  Vector3 plane_normal_camera() const { return m_normal_cam; }
  Vector3 direction_camera(double u) const;

  /// The column at which `point` is imaged by the camera at (center, pose), provided it is
  /// in front (depth along the ray's z > 0); false if it is not in front.
  bool column_at(Vector3 const& point, Vector3 const& center, Quat const& pose, double& u) const;

  /// Throws PointToPixelErr naming the model for a point behind the sensor at line v.
  [[noreturn]] void throw_behind(Vector3 const& point, double v) const;

private:
  // point_to_pixel without exceptions: 0 and `pix`; 1 not finite; 2 only behind the sensor
  // (first at `line`); 3 never in the sensor's plane.
  int locate(Vector3 const& point, Vector2& pix, double& line) const;
  double plane_distance(Vector3 const& point, double v) const;
  bool solve_in(Vector3 const& point, double a, double ga, double b, double gb, double& v) const;

  LinescanSensor m_sensor;
  Vector3 m_normal_cam;  // unit normal of the sensor plane in camera coordinates
  double m_margin_lines;
};

} // namespace camera
} // namespace vw

#endif // VW_CAMERA_LINESCANMODEL_H
