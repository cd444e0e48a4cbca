// Lens distortion models for PinholeModel: each maps the pixel where an ideal pinhole camera
// would image a point ("undistorted") to the pixel where the real lens images it
// ("distorted"), and back.
//
//   TsaiLensDistortion tsai({-0.266, -0.0386, 0.00178, -0.00028, 0.238});  // k1 k2 p1 p2 k3
//   PinholeModel cam(C, R, fu, fv, cu, cv, Vector3(1,0,0), Vector3(0,1,0), Vector3(0,0,1), tsai);
//   Vector2 seen = tsai.distorted_coordinates(cam, ideal_pixel);
//   Vector2 ideal = tsai.undistorted_coordinates(cam, seen);           // by iteration
//
// A model has one direction in closed form and the other by a Newton iteration (to 1e-9
// pixel or better); when the iteration cannot converge (the pixel has no preimage, e.g.
// beyond the fold of a strong barrel distortion) undistorted_coordinates throws PixelToRayErr
// and distorted_coordinates throws PointToPixelErr. try_distorted_coordinates and
// try_undistorted_coordinates are their non-throwing forms (false where those throw), which
// PinholeModel's row maps use; the defaults call the throwing ones and catch, the built-in
// models throw nothing.
//
// Text form of the parameters: one "name value" line per parameter, in the order of
// parameter_names() when written; read in any order, every parameter exactly once, blank
// lines and "#" comments allowed. Malformed text is ArgumentErr naming the source and line.
#ifndef VW_CAMERA_LENSDISTORTION_H
#define VW_CAMERA_LENSDISTORTION_H

#include <vw/Math/Matrix.h>
#include <vw/Math/Vector.h>

#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

namespace vw {
namespace camera {

class PinholeModel;

class LensDistortion {
public:
  virtual ~LensDistortion();

  /// "Null", "Tsai", "BrownConrady": the name in camera files.
  virtual std::string name() const = 0;
  virtual std::unique_ptr<LensDistortion> clone() const = 0;

  /// Where the lens images what an ideal pinhole `model` would image at `undistorted_pixel`.
  virtual Vector2 distorted_coordinates(PinholeModel const& model,
                                        Vector2 const& undistorted_pixel) const = 0;
  /// The inverse: the ideal pixel of what the lens images at `distorted_pixel`.
  virtual Vector2 undistorted_coordinates(PinholeModel const& model,
                                          Vector2 const& distorted_pixel) const = 0;

  /// distorted_coordinates without exceptions: true and `distorted_pixel` set where it
  /// returns, false where it throws PointToPixelErr or PixelToRayErr.
  virtual bool try_distorted_coordinates(PinholeModel const& model, Vector2 const& undistorted_pixel,
                                         Vector2& distorted_pixel) const;
  /// undistorted_coordinates without exceptions, likewise.
  virtual bool try_undistorted_coordinates(PinholeModel const& model, Vector2 const& distorted_pixel,
                                           Vector2& undistorted_pixel) const;

  /// Parameter names and values, in the same order.
  virtual std::vector<std::string> parameter_names() const = 0;
  virtual Vector<double> parameters() const = 0;
  /// ArgumentErr for a wrong count or a non-finite value.
  virtual void set_parameters(Vector<double> const& values) = 0;

  /// Writes the "name value" lines, with enough digits to read back the same doubles.
  void write_parameters(std::ostream& os) const;
  /// Reads the rest of `is` as "name value" lines. `source` and `first_line` (the line
  /// number of the stream's first line) name the place of an error in the message.
  void read_parameters(std::istream& is, std::string const& source, int first_line = 1);

protected:
  LensDistortion() = default;
  LensDistortion(LensDistortion const&) = default;
  LensDistortion& operator=(LensDistortion const&) = default;
};

/// A default-constructed (zero-distortion) model of the given name; ArgumentErr if unknown.
std::unique_ptr<LensDistortion> make_lens_distortion(std::string const& name);

/// No distortion: both directions are the identity.
class NullLensDistortion final : public LensDistortion {
public:
  std::string name() const override { return "Null"; }
  std::unique_ptr<LensDistortion> clone() const override;
  Vector2 distorted_coordinates(PinholeModel const&, Vector2 const& p) const override { return p; }
  Vector2 undistorted_coordinates(PinholeModel const&, Vector2 const& p) const override { return p; }
  bool try_distorted_coordinates(PinholeModel const&, Vector2 const& p, Vector2& out) const override {
    out = p;
    return true;
  }
  bool try_undistorted_coordinates(PinholeModel const&, Vector2 const& p, Vector2& out) const override {
    out = p;
    return true;
  }
  std::vector<std::string> parameter_names() const override { return {}; }
  Vector<double> parameters() const override { return Vector<double>(); }
  void set_parameters(Vector<double> const& values) override;
};

/// Radial and tangential distortion in normalized image coordinates, exactly OpenCV's
/// 4- and 5-coefficient model (k3 = 0 gives the 4-coefficient one). With
/// x = (u - c_u) / f_u, y = (v - c_v) / f_v the undistorted normalized coordinates and
/// r^2 = x^2 + y^2:
///   x' = x (1 + k1 r^2 + k2 r^4 + k3 r^6) + 2 p1 x y + p2 (r^2 + 2 x^2)
///   y' = y (1 + k1 r^2 + k2 r^4 + k3 r^6) + p1 (r^2 + 2 y^2) + 2 p2 x y
/// and the distorted pixel is (f_u x' + c_u, f_v y' + c_v). Distortion is closed form;
/// undistortion is Newton's method on these equations (their Jacobian is analytic).
class TsaiLensDistortion final : public LensDistortion {
public:
  /// Coefficients in OpenCV's order: k1, k2, p1, p2, k3.
  struct Coefficients {
    double k1 = 0, k2 = 0, p1 = 0, p2 = 0, k3 = 0;
  };

  TsaiLensDistortion() = default;
  explicit TsaiLensDistortion(Coefficients const& c);
  /// 4 values (k1, k2, p1, p2) or 5 (k1, k2, p1, p2, k3); ArgumentErr otherwise.
  explicit TsaiLensDistortion(Vector<double> const& k1_k2_p1_p2_k3);

  Coefficients const& coefficients() const { return m_c; }

  std::string name() const override { return "Tsai"; }
  std::unique_ptr<LensDistortion> clone() const override;
  Vector2 distorted_coordinates(PinholeModel const& model, Vector2 const& p) const override;
  Vector2 undistorted_coordinates(PinholeModel const& model, Vector2 const& p) const override;
  bool try_distorted_coordinates(PinholeModel const& model, Vector2 const& p, Vector2& out) const override;
  bool try_undistorted_coordinates(PinholeModel const& model, Vector2 const& p, Vector2& out) const override;
  std::vector<std::string> parameter_names() const override;
  Vector<double> parameters() const override;
  void set_parameters(Vector<double> const& values) override;

  /// The distortion in normalized coordinates (x, y) -> (x', y'): the formula above.
  static Vector2 distort_normalized(Coefficients const& c, double x, double y) {
    double const r2 = x * x + y * y;
    double const radial = 1 + r2 * (c.k1 + r2 * (c.k2 + r2 * c.k3));
    double const xy2 = 2 * x * y;
    return Vector2(x * radial + c.p1 * xy2 + c.p2 * (r2 + 2 * x * x),
                   y * radial + c.p1 * (r2 + 2 * y * y) + c.p2 * xy2);
  }
  /// Whether a point at squared normalized radius r2 is inside the lens model's domain:
  /// there the radial map r -> r (1 + k1 r^2 + k2 r^4 + k3 r^6) is positive and increasing.
  /// Beyond its fold (strong barrel coefficients) the formula folds rays back into the
  /// image; distorted_coordinates and PinholeModel::point_to_pixel throw PointToPixelErr
  /// there instead (OpenCV returns the folded pixel).
  static bool in_domain(Coefficients const& c, double r2) {
    double const radial = 1 + r2 * (c.k1 + r2 * (c.k2 + r2 * c.k3));
    double const slope = radial + 2 * r2 * (c.k1 + r2 * (2 * c.k2 + 3 * c.k3 * r2));
    return radial > 0 && slope > 0;
  }
  /// Its inverse by Newton's method; PixelToRayErr when it does not converge.
  static Vector2 undistort_normalized(Coefficients const& c, Vector2 const& distorted);
  /// The same without exceptions: false (and `undistorted` unspecified) where it throws.
  static bool try_undistort_normalized(Coefficients const& c, Vector2 const& distorted,
                                       Vector2& undistorted);

private:
  Coefficients m_c;
};

/// The Brown-Conrady model of close-range photogrammetry, as a correction of the measured
/// (distorted) image coordinates, in the length unit of the pixel pitch. With
///   x = (u_d - c_u) * pitch - xp,   y = (v_d - c_v) * pitch - yp,   r^2 = x^2 + y^2
/// (xp, yp: the principal point's offset from the model's point offset c):
///   radial:      dx_r = x (K1 r^2 + K2 r^4 + K3 r^6),   dy_r = y (K1 r^2 + K2 r^4 + K3 r^6)
///   decentering (Brown 1966: a tangential profile P(r) = P1 r^2 + P2 r^4 whose axis of
///   maximum tangential distortion is at angle phi):
///                dx_d = (P1 + P2 r^2) (2 x y cos(phi) - (r^2 + 2 x^2) sin(phi))
///                dy_d = (P1 + P2 r^2) ((r^2 + 2 y^2) cos(phi) - 2 x y sin(phi))
///   undistorted: u = c_u + (x + dx_r + dx_d) / pitch,  v = c_v + (y + dy_r + dy_d) / pitch.
/// (With P2 = 0 the decentering term is the familiar p1' (r^2 + 2x^2) + 2 p2' x y form with
/// p1' = -P1 sin(phi), p2' = P1 cos(phi).) Undistortion is closed form; distortion is
/// Newton's method on these equations.
class BrownConradyDistortion final : public LensDistortion {
public:
  struct Coefficients {
    double xp = 0, yp = 0, k1 = 0, k2 = 0, k3 = 0, p1 = 0, p2 = 0, phi = 0;
  };

  BrownConradyDistortion() = default;
  explicit BrownConradyDistortion(Coefficients const& c);
  /// 8 values: xp, yp, K1, K2, K3, P1, P2, phi (radians); ArgumentErr otherwise.
  explicit BrownConradyDistortion(Vector<double> const& values);

  Coefficients const& coefficients() const { return m_c; }

  std::string name() const override { return "BrownConrady"; }
  std::unique_ptr<LensDistortion> clone() const override;
  Vector2 distorted_coordinates(PinholeModel const& model, Vector2 const& p) const override;
  Vector2 undistorted_coordinates(PinholeModel const& model, Vector2 const& p) const override;
  bool try_distorted_coordinates(PinholeModel const& model, Vector2 const& p, Vector2& out) const override;
  bool try_undistorted_coordinates(PinholeModel const& model, Vector2 const& p, Vector2& out) const override;
  std::vector<std::string> parameter_names() const override;
  Vector<double> parameters() const override;
  void set_parameters(Vector<double> const& values) override;

private:
  Coefficients m_c;
  double m_cos = 1, m_sin = 0;  // of phi
};

} // namespace camera
} // namespace vw

#endif // VW_CAMERA_LENSDISTORTION_H
