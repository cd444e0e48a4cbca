// The lens distortion models: closed-form directions, Newton inverses, parameter text.
#include <vw/Camera/LensDistortion.h>

#include <vw/Camera/CameraModel.h>
#include <vw/Camera/PinholeModel.h>
#include <vw/Core/Exception.h>

#include <charconv>
#include <cmath>
#include <iomanip>
#include <istream>
#include <limits>
#include <ostream>
#include <sstream>

namespace vw::camera {

namespace {

// Solves g(p) = target for p by Newton's method from the initial p, halving the step until
// the residual decreases. g(p, J) returns g(p) and sets J to its 2x2 Jacobian there (both at
// once: they share most of their arithmetic). True when |g(p) - target| <= tol at a p where
// the map is a valid lens map (below).
template <class G> bool newton_2d(G const& g, Vector2 const& target, Vector2& p, double tol) {
  Matrix2x2 jm;
  Vector2 r = g(p, jm) - target;
  double rn = norm_2(r);
  for (int it = 0; it < 60 && !(rn <= tol); ++it) {
    if (!std::isfinite(rn)) return false;
    double const det = jm(0, 0) * jm(1, 1) - jm(0, 1) * jm(1, 0);
    if (!std::isfinite(det) || det == 0) return false;
    Vector2 const step((jm(1, 1) * r(0) - jm(0, 1) * r(1)) / det,
                       (jm(0, 0) * r(1) - jm(1, 0) * r(0)) / det);
    bool decreased = false;
    double t = 1;
    for (int k = 0; k < 40 && !decreased; ++k, t *= 0.5) {
      Vector2 const q = p - step * t;
      Matrix2x2 jq;
      Vector2 const rq = g(q, jq) - target;
      double const nq = norm_2(rq);
      if (nq < rn) {
        p = q;
        r = rq;
        rn = nq;
        jm = jq;
        decreased = true;
      }
    }
    if (!decreased) return false;  // no descent along Newton's direction: a fold or a limit
  }
  if (!(rn <= tol)) return false;
  // A lens maps the neighbourhood of a valid point without folding or flipping it: the
  // Jacobian's eigenvalues have positive real parts (det > 0 and trace > 0). A solution
  // beyond the fold of the model (say, radii past the zero of a barrel polynomial, mirrored
  // through the centre) satisfies the equation but sees nothing, so it is refused.
  return jm(0, 0) * jm(1, 1) - jm(0, 1) * jm(1, 0) > 0 && jm(0, 0) + jm(1, 1) > 0;
}

void check_count(std::string const& model, Vector<double> const& v, std::size_t n0,
                 std::size_t n1) {
  if (v.size() != n0 && v.size() != n1)
    vw_throw(ArgumentErr() << model << " lens distortion takes " << n0
                           << (n1 != n0 ? " or " + std::to_string(n1) : std::string())
                           << " parameters, given " << v.size());
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v(i)))
      vw_throw(ArgumentErr() << model << " lens distortion: parameter " << i
                             << " is not finite (" << v(i) << ")");
}

bool parse_double(std::string const& token, double& value) {
  char const* const end = token.data() + token.size();
  auto const [ptr, ec] = std::from_chars(token.data(), end, value);
  return ec == std::errc() && ptr == end && std::isfinite(value);
}

} // namespace

// ---- LensDistortion ---------------------------------------------------------------------

LensDistortion::~LensDistortion() = default;

void LensDistortion::write_parameters(std::ostream& os) const {
  std::vector<std::string> const names = parameter_names();
  Vector<double> const values = parameters();
  auto const old_precision = os.precision(std::numeric_limits<double>::max_digits10);
  for (std::size_t i = 0; i < names.size(); ++i) os << names[i] << " " << values(i) << "\n";
  os.precision(old_precision);
}

void LensDistortion::read_parameters(std::istream& is, std::string const& source,
                                     int first_line) {
  std::vector<std::string> const names = parameter_names();
  Vector<double> values(names.size());
  std::vector<int> seen_at(names.size(), 0);
  std::string line;
  for (int line_no = first_line; std::getline(is, line); ++line_no) {
    if (auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream fields(line);
    std::string key, value, extra;
    if (!(fields >> key)) continue;  // blank or comment
    auto where = [&] { return source + ":" + std::to_string(line_no) + ": "; };
    std::size_t i = 0;
    while (i < names.size() && names[i] != key) ++i;
    if (i == names.size())
      vw_throw(ArgumentErr() << where() << "\"" << key << "\" is not a parameter of the "
                             << name() << " lens distortion");
    if (seen_at[i])
      vw_throw(ArgumentErr() << where() << key << " given twice (first on line "
                             << seen_at[i] << ")");
    if (!(fields >> value) || (fields >> extra) || !parse_double(value, values(i)))
      vw_throw(ArgumentErr() << where() << key << " needs one finite number");
    seen_at[i] = line_no;
  }
  for (std::size_t i = 0; i < names.size(); ++i)
    if (!seen_at[i])
      vw_throw(ArgumentErr() << source << ": the " << name() << " lens distortion needs "
                             << names[i] << ", which is missing");
  set_parameters(values);
}

std::unique_ptr<LensDistortion> make_lens_distortion(std::string const& name) {
  if (name == "Null") return std::make_unique<NullLensDistortion>();
  if (name == "Tsai") return std::make_unique<TsaiLensDistortion>();
  if (name == "BrownConrady") return std::make_unique<BrownConradyDistortion>();
  vw_throw(ArgumentErr() << "unknown lens distortion \"" << name
                         << "\" (known: Null, Tsai, BrownConrady)");
}

// The defaults for distortion models of users' own: the exceptions of "no such pixel" become
// false, any other propagates.
bool LensDistortion::try_distorted_coordinates(PinholeModel const& model, Vector2 const& p,
                                               Vector2& out) const {
  try {
    out = distorted_coordinates(model, p);
    return true;
  } catch (PointToPixelErr const&) {
  } catch (PixelToRayErr const&) {
  }
  return false;
}

bool LensDistortion::try_undistorted_coordinates(PinholeModel const& model, Vector2 const& p,
                                                 Vector2& out) const {
  try {
    out = undistorted_coordinates(model, p);
    return true;
  } catch (PointToPixelErr const&) {
  } catch (PixelToRayErr const&) {
  }
  return false;
}

// ---- Null -------------------------------------------------------------------------------

std::unique_ptr<LensDistortion> NullLensDistortion::clone() const {
  return std::make_unique<NullLensDistortion>(*this);
}

void NullLensDistortion::set_parameters(Vector<double> const& values) {
  check_count("Null", values, 0, 0);
}

// ---- Tsai -------------------------------------------------------------------------------

TsaiLensDistortion::TsaiLensDistortion(Coefficients const& c) {
  double const vals[5] = {c.k1, c.k2, c.p1, c.p2, c.k3};
  set_parameters(Vector<double>(5, vals));
}

TsaiLensDistortion::TsaiLensDistortion(Vector<double> const& values) { set_parameters(values); }

std::unique_ptr<LensDistortion> TsaiLensDistortion::clone() const {
  return std::make_unique<TsaiLensDistortion>(*this);
}

std::vector<std::string> TsaiLensDistortion::parameter_names() const {
  return {"k1", "k2", "p1", "p2", "k3"};
}

Vector<double> TsaiLensDistortion::parameters() const {
  Vector<double> v(5);
  v(0) = m_c.k1;
  v(1) = m_c.k2;
  v(2) = m_c.p1;
  v(3) = m_c.p2;
  v(4) = m_c.k3;
  return v;
}

void TsaiLensDistortion::set_parameters(Vector<double> const& v) {
  check_count("Tsai", v, 4, 5);
  m_c = Coefficients{v(0), v(1), v(2), v(3), v.size() == 5 ? v(4) : 0.0};
}

bool TsaiLensDistortion::try_undistort_normalized(Coefficients const& c, Vector2 const& target,
                                                  Vector2& result) {
  // The formula and its Jacobian d(x', y') / d(x, y): with R the radial factor and
  // R' = k1 + 2 k2 r^2 + 3 k3 r^4 its derivative in r^2 (the matrix is symmetric).
  auto g = [&c](Vector2 const& p, Matrix2x2& j) {
    double const x = p(0), y = p(1), r2 = x * x + y * y;
    double const radial = 1 + r2 * (c.k1 + r2 * (c.k2 + r2 * c.k3));
    double const dradial = c.k1 + r2 * (2 * c.k2 + 3 * c.k3 * r2);
    double const off = 2 * x * y * dradial + 2 * c.p1 * x + 2 * c.p2 * y;
    j = Matrix2x2(radial + 2 * x * x * dradial + 2 * c.p1 * y + 6 * c.p2 * x, off, off,
                  radial + 2 * y * y * dradial + 6 * c.p1 * y + 2 * c.p2 * x);
    double const xy2 = 2 * x * y;
    return Vector2(x * radial + c.p1 * xy2 + c.p2 * (r2 + 2 * x * x),
                   y * radial + c.p1 * (r2 + 2 * y * y) + c.p2 * xy2);
  };
  // First guess: the distorted point divided by the radial factor there (exact for a pure
  // radial model to first order in the change of r), or the distorted point itself.
  double const rd2 = target(0) * target(0) + target(1) * target(1);
  double const radial_d = 1 + rd2 * (c.k1 + rd2 * (c.k2 + rd2 * c.k3));
  Vector2 p = radial_d > 0.5 && radial_d < 2 ? Vector2(target / radial_d) : target;
  double const tol = 1e-13 * (1 + norm_2(target));
  if (!newton_2d(g, target, p, tol)) return false;
  result = p;
  return true;
}

Vector2 TsaiLensDistortion::undistort_normalized(Coefficients const& c, Vector2 const& target) {
  Vector2 p;
  if (!try_undistort_normalized(c, target, p))
    vw_throw(PixelToRayErr() << "Tsai lens distortion: cannot undistort the normalized point "
                             << target << " (no convergence; beyond the lens model's domain?)");
  return p;
}

bool TsaiLensDistortion::try_distorted_coordinates(PinholeModel const& model, Vector2 const& pix,
                                                   Vector2& out) const {
  Vector2 const f = model.focal_length(), c = model.point_offset();
  double const x = (pix(0) - c(0)) / f(0), y = (pix(1) - c(1)) / f(1);
  if (!in_domain(m_c, x * x + y * y)) return false;
  Vector2 const d = distort_normalized(m_c, x, y);
  out = Vector2(f(0) * d(0) + c(0), f(1) * d(1) + c(1));
  return true;
}

Vector2 TsaiLensDistortion::distorted_coordinates(PinholeModel const& model,
                                                  Vector2 const& pix) const {
  Vector2 out;
  if (!try_distorted_coordinates(model, pix, out))
    vw_throw(PointToPixelErr() << "Tsai lens distortion: the pixel " << pix
                               << " is beyond the fold of the radial distortion");
  return out;
}

bool TsaiLensDistortion::try_undistorted_coordinates(PinholeModel const& model, Vector2 const& pix,
                                                     Vector2& out) const {
  Vector2 const f = model.focal_length(), c = model.point_offset();
  Vector2 n;
  if (!try_undistort_normalized(m_c, Vector2((pix(0) - c(0)) / f(0), (pix(1) - c(1)) / f(1)), n))
    return false;
  out = Vector2(f(0) * n(0) + c(0), f(1) * n(1) + c(1));
  return true;
}

Vector2 TsaiLensDistortion::undistorted_coordinates(PinholeModel const& model,
                                                    Vector2 const& pix) const {
  Vector2 const f = model.focal_length(), c = model.point_offset();
  Vector2 const n =
      undistort_normalized(m_c, Vector2((pix(0) - c(0)) / f(0), (pix(1) - c(1)) / f(1)));
  return Vector2(f(0) * n(0) + c(0), f(1) * n(1) + c(1));
}

// ---- Brown-Conrady ----------------------------------------------------------------------

namespace {
// The closed-form correction of the header's equations, pixel to pixel; cs, sn are cos(phi)
// and sin(phi). With jac, also its Jacobian, d(ideal pixel) / d(measured pixel), which is
// I + d(dx, dy) / d(x, y) (the pitch cancels). With Q = K1 r^2 + K2 r^4 + K3 r^6,
// Q' = dQ / d(r^2), P = P1 + P2 r^2 and the decentering factors A, B (dx_d = P A,
// dy_d = P B):
//   d(x Q)/dx = Q + 2 x^2 Q',  d(x Q)/dy = d(y Q)/dx = 2 x y Q',  d(y Q)/dy = Q + 2 y^2 Q'
//   dA/dx = 2 y cs - 6 x sn,  dA/dy = dB/dx = 2 x cs - 2 y sn,  dB/dy = 6 y cs - 2 x sn
//   d(P A)/dx = 2 P2 x A + P dA/dx, and likewise for y and B.
Vector2 brown_conrady_undistort(BrownConradyDistortion::Coefficients const& k, double cs,
                                double sn, Vector2 const& c, double pitch, Vector2 const& pix,
                                Matrix2x2* jac = nullptr) {
  double const x = (pix(0) - c(0)) * pitch - k.xp, y = (pix(1) - c(1)) * pitch - k.yp;
  double const r2 = x * x + y * y, xy = x * y;
  double const q = r2 * (k.k1 + r2 * (k.k2 + r2 * k.k3));
  double const p = k.p1 + k.p2 * r2;
  double const a = 2 * xy * cs - (r2 + 2 * x * x) * sn;
  double const b = (r2 + 2 * y * y) * cs - 2 * xy * sn;
  if (jac) {
    double const dq = k.k1 + r2 * (2 * k.k2 + 3 * k.k3 * r2);
    double const cross = 2 * x * cs - 2 * y * sn;  // dA/dy = dB/dx
    *jac = Matrix2x2(1 + q + 2 * x * x * dq + 2 * k.p2 * x * a + p * (2 * y * cs - 6 * x * sn),
                     2 * xy * dq + 2 * k.p2 * y * a + p * cross,
                     2 * xy * dq + 2 * k.p2 * x * b + p * cross,
                     1 + q + 2 * y * y * dq + 2 * k.p2 * y * b + p * (6 * y * cs - 2 * x * sn));
  }
  return Vector2(c(0) + (x + x * q + p * a) / pitch, c(1) + (y + y * q + p * b) / pitch);
}
} // namespace

BrownConradyDistortion::BrownConradyDistortion(Coefficients const& c) {
  Vector<double> v(8);
  double const vals[8] = {c.xp, c.yp, c.k1, c.k2, c.k3, c.p1, c.p2, c.phi};
  for (int i = 0; i < 8; ++i) v(i) = vals[i];
  set_parameters(v);
}

BrownConradyDistortion::BrownConradyDistortion(Vector<double> const& v) { set_parameters(v); }

std::unique_ptr<LensDistortion> BrownConradyDistortion::clone() const {
  return std::make_unique<BrownConradyDistortion>(*this);
}

std::vector<std::string> BrownConradyDistortion::parameter_names() const {
  return {"xp", "yp", "K1", "K2", "K3", "P1", "P2", "phi"};
}

Vector<double> BrownConradyDistortion::parameters() const {
  double const vals[8] = {m_c.xp, m_c.yp, m_c.k1, m_c.k2, m_c.k3, m_c.p1, m_c.p2, m_c.phi};
  return Vector<double>(8, vals);
}

void BrownConradyDistortion::set_parameters(Vector<double> const& v) {
  check_count("BrownConrady", v, 8, 8);
  m_c = Coefficients{v(0), v(1), v(2), v(3), v(4), v(5), v(6), v(7)};
  m_cos = std::cos(m_c.phi);
  m_sin = std::sin(m_c.phi);
}

Vector2 BrownConradyDistortion::undistorted_coordinates(PinholeModel const& model,
                                                        Vector2 const& pix) const {
  return brown_conrady_undistort(m_c, m_cos, m_sin, model.point_offset(), model.pixel_pitch(), pix);
}

bool BrownConradyDistortion::try_undistorted_coordinates(PinholeModel const& model,
                                                         Vector2 const& pix, Vector2& out) const {
  out = undistorted_coordinates(model, pix);  // closed form: defined everywhere
  return true;
}

bool BrownConradyDistortion::try_distorted_coordinates(PinholeModel const& model,
                                                       Vector2 const& pix, Vector2& out) const {
  Vector2 const c = model.point_offset();
  double const pitch = model.pixel_pitch();
  auto g = [&](Vector2 const& p, Matrix2x2& j) {
    return brown_conrady_undistort(m_c, m_cos, m_sin, c, pitch, p, &j);
  };
  Vector2 p = pix;
  double const tol = 1e-12 * (1 + norm_2(pix));  // ~1e-9 px; rounding is ~1e-13 px
  if (!newton_2d(g, pix, p, tol)) return false;
  out = p;
  return true;
}

Vector2 BrownConradyDistortion::distorted_coordinates(PinholeModel const& model,
                                                      Vector2 const& pix) const {
  Vector2 p;
  if (!try_distorted_coordinates(model, pix, p))
    vw_throw(PointToPixelErr() << "Brown-Conrady lens distortion: cannot distort the pixel "
                               << pix << " (no convergence; beyond the lens model's domain?)");
  return p;
}

} // namespace vw::camera
