// PinholeModel: construction and validation, the camera file format, linearize_camera.
#include <vw/Camera/PinholeModel.h>

#include <vw/Core/Exception.h>
#include <vw/Core/detail/TargetClones.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <type_traits>
#include <vector>

namespace vw::camera {

namespace {

bool finite(Vector3 const& v) {
  return std::isfinite(v(0)) && std::isfinite(v(1)) && std::isfinite(v(2));
}

void check_rotation(Matrix3x3 const& r) {
  for (double e : r)
    if (!std::isfinite(e)) vw_throw(ArgumentErr() << "PinholeModel: the rotation is not finite");
  Matrix3x3 const rtr = transpose(r) * r;
  double err = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) err = std::max(err, std::abs(rtr(i, j) - (i == j ? 1.0 : 0.0)));
  double const det = r(0, 0) * (r(1, 1) * r(2, 2) - r(1, 2) * r(2, 1)) -
                     r(0, 1) * (r(1, 0) * r(2, 2) - r(1, 2) * r(2, 0)) +
                     r(0, 2) * (r(1, 0) * r(2, 1) - r(1, 1) * r(2, 0));
  if (err > 1e-6 || det < 0)
    vw_throw(ArgumentErr() << "PinholeModel: the camera rotation is not a rotation matrix "
                           << "(|R^T R - I| = " << err << ", det = " << det << ")");
}

Vector3 unit(Vector3 const& v, char const* what) {
  double const n = norm_2(v);
  if (!(n > 0) || !std::isfinite(n))
    vw_throw(ArgumentErr() << "PinholeModel: the " << what << " direction " << v
                           << " is zero or not finite");
  return v / n;
}

double parse_number(std::string const& token, std::string const& where) {
  double value = 0;
  char const* const end = token.data() + token.size();
  auto const [ptr, ec] = std::from_chars(token.data(), end, value);
  if (ec != std::errc() || ptr != end || !std::isfinite(value))
    vw_throw(ArgumentErr() << where << "\"" << token << "\" is not a finite number");
  return value;
}

// The keywords of a camera file before its distortion block, with their value counts.
struct Field {
  char const* key;
  int count;
  bool required;
};
constexpr Field kFields[] = {{"camera_center", 3, true}, {"rotation", 9, true},
                             {"focal_length", 2, true},  {"point_offset", 2, true},
                             {"u_direction", 3, false},  {"v_direction", 3, false},
                             {"w_direction", 3, false},  {"pixel_pitch", 1, false}};
constexpr int kFileVersion = 1;

} // namespace

// ---- Construction -----------------------------------------------------------------------

PinholeModel::PinholeModel() : m_distortion(std::make_unique<NullLensDistortion>()) {
  m_rotation.set_identity();
  update_derived();
}

PinholeModel::PinholeModel(Vector3 const& camera_center, Matrix3x3 const& rotation, double f_u,
                           double f_v, double c_u, double c_v, Vector3 const& u_direction,
                           Vector3 const& v_direction, Vector3 const& w_direction,
                           LensDistortion const& distortion, double pixel_pitch)
    : m_distortion(distortion.clone()) {
  set_camera_center(camera_center);
  check_rotation(rotation);
  m_rotation = rotation;
  if (!(f_u > 0) || !(f_v > 0) || !std::isfinite(f_u) || !std::isfinite(f_v))
    vw_throw(ArgumentErr() << "PinholeModel: focal lengths must be positive and finite, given "
                           << f_u << ", " << f_v);
  m_focal = Vector2(f_u, f_v);
  if (!std::isfinite(c_u) || !std::isfinite(c_v))
    vw_throw(ArgumentErr() << "PinholeModel: the point offset is not finite");
  m_offset = Vector2(c_u, c_v);
  set_coordinate_frame(u_direction, v_direction, w_direction);
  set_pixel_pitch(pixel_pitch);
  update_derived();
}

PinholeModel::PinholeModel(std::string const& filename) : PinholeModel() { read_file(filename); }

PinholeModel::PinholeModel(PinholeModel const& o)
    : CameraModel(o), m_center(o.m_center), m_rotation(o.m_rotation), m_u(o.m_u), m_v(o.m_v),
      m_w(o.m_w), m_focal(o.m_focal), m_offset(o.m_offset), m_pitch(o.m_pitch),
      m_distortion(o.m_distortion->clone()), m_to_image(o.m_to_image),
      m_from_image(o.m_from_image), m_inv_focal(o.m_inv_focal), m_kind(o.m_kind),
      m_tsai(o.m_tsai) {}

PinholeModel& PinholeModel::operator=(PinholeModel const& o) {
  if (this == &o) return *this;
  m_distortion = o.m_distortion->clone();  // first: the only step that can throw
  m_center = o.m_center;
  m_rotation = o.m_rotation;
  m_u = o.m_u;
  m_v = o.m_v;
  m_w = o.m_w;
  m_focal = o.m_focal;
  m_offset = o.m_offset;
  m_pitch = o.m_pitch;
  m_to_image = o.m_to_image;
  m_from_image = o.m_from_image;
  m_inv_focal = o.m_inv_focal;
  m_kind = o.m_kind;
  m_tsai = o.m_tsai;
  return *this;
}

PinholeModel::~PinholeModel() = default;

void PinholeModel::update_derived() {
  Vector3 const ru = m_rotation * m_u, rv = m_rotation * m_v, rw = m_rotation * m_w;
  m_to_image = Matrix3x3(ru(0), ru(1), ru(2), rv(0), rv(1), rv(2), rw(0), rw(1), rw(2));
  // Orthonormal to 1e-6; the exact inverse keeps pixel_to_vector the inverse of
  // point_to_pixel to rounding even for a slightly non-orthonormal rotation.
  m_from_image = inverse(m_to_image);
  m_inv_focal = Vector2(1 / m_focal(0), 1 / m_focal(1));
  if (auto const* tsai = dynamic_cast<TsaiLensDistortion const*>(m_distortion.get())) {
    m_kind = DistortionKind::Tsai;
    m_tsai = tsai->coefficients();
  } else if (dynamic_cast<NullLensDistortion const*>(m_distortion.get())) {
    m_kind = DistortionKind::None;
  } else {
    m_kind = DistortionKind::Other;
  }
}

void PinholeModel::throw_not_in_front(Vector3 const& point, double z) const {
  vw_throw(PointToPixelErr() << "PinholeModel: the point " << point
                             << " is not in front of the camera (depth along the optical axis "
                             << z << ")");
}

void PinholeModel::throw_outside_lens(Vector3 const& point) const {
  vw_throw(PointToPixelErr() << "PinholeModel: the point " << point
                             << " is outside the field of the lens distortion model (beyond "
                                "the fold of its radial polynomial)");
}

Vector2 PinholeModel::undistorted_normalized(Vector2 const& pix) const {
  if (m_kind == DistortionKind::Tsai)
    return TsaiLensDistortion::undistort_normalized(m_tsai, pixel_to_normalized(pix));
  return pixel_to_normalized(m_distortion->undistorted_coordinates(*this, pix));
}

bool PinholeModel::try_undistorted_normalized(Vector2 const& pix, Vector2& n) const {
  if (m_kind == DistortionKind::Tsai)
    return TsaiLensDistortion::try_undistort_normalized(m_tsai, pixel_to_normalized(pix), n);
  Vector2 ideal;
  if (!m_distortion->try_undistorted_coordinates(*this, pix, ideal)) return false;
  n = pixel_to_normalized(ideal);
  return true;
}

Quat PinholeModel::camera_pose(Vector2 const&) const { return Quat(m_rotation); }

void PinholeModel::coordinate_frame(Vector3& u, Vector3& v, Vector3& w) const {
  u = m_u;
  v = m_v;
  w = m_w;
}

// ---- Setters ----------------------------------------------------------------------------

void PinholeModel::set_camera_center(Vector3 const& center) {
  if (!finite(center)) vw_throw(ArgumentErr() << "PinholeModel: the camera centre is not finite");
  m_center = center;
}

void PinholeModel::set_camera_rotation(Matrix3x3 const& rotation) {
  check_rotation(rotation);
  m_rotation = rotation;
  update_derived();
}

void PinholeModel::set_camera_pose(Quat const& pose) { set_camera_rotation(pose.rotation_matrix()); }

void PinholeModel::set_focal_length(Vector2 const& f) {
  if (!(f(0) > 0) || !(f(1) > 0) || !std::isfinite(f(0)) || !std::isfinite(f(1)))
    vw_throw(ArgumentErr() << "PinholeModel: focal lengths must be positive and finite, given "
                           << f);
  m_focal = f;
  update_derived();
}

void PinholeModel::set_point_offset(Vector2 const& c) {
  if (!std::isfinite(c(0)) || !std::isfinite(c(1)))
    vw_throw(ArgumentErr() << "PinholeModel: the point offset is not finite");
  m_offset = c;
}

void PinholeModel::set_coordinate_frame(Vector3 const& u, Vector3 const& v, Vector3 const& w) {
  Vector3 const uu = unit(u, "u"), vv = unit(v, "v"), ww = unit(w, "w");
  double const worst = std::max({std::abs(dot_prod(uu, vv)), std::abs(dot_prod(uu, ww)),
                                 std::abs(dot_prod(vv, ww))});
  if (worst > 1e-6)
    vw_throw(ArgumentErr() << "PinholeModel: the u, v, w directions " << u << ", " << v << ", "
                           << w << " are not orthogonal");
  m_u = uu;
  m_v = vv;
  m_w = ww;
  update_derived();
}

void PinholeModel::set_lens_distortion(LensDistortion const& distortion) {
  m_distortion = distortion.clone();
  update_derived();
}

void PinholeModel::set_pixel_pitch(double pitch) {
  if (!(pitch > 0) || !std::isfinite(pitch))
    vw_throw(ArgumentErr() << "PinholeModel: the pixel pitch must be positive and finite, given "
                           << pitch);
  m_pitch = pitch;
}

// ---- Camera files -----------------------------------------------------------------------

void PinholeModel::write_file(std::string const& filename) const {
  std::ostringstream os;
  os.precision(std::numeric_limits<double>::max_digits10);
  auto vec = [&os](auto const& v) {
    for (std::size_t i = 0; i < v.size(); ++i) os << " " << v(i);
    os << "\n";
  };
  os << "# Vision Workbench pinhole camera model (format: docs/camera-pinhole.md)\n";
  os << "PinholeModel " << kFileVersion << "\n";
  os << "camera_center";
  vec(m_center);
  os << "rotation";  // camera to world, row by row
  for (double e : m_rotation) os << " " << e;
  os << "\nfocal_length";
  vec(m_focal);
  os << "point_offset";
  vec(m_offset);
  os << "u_direction";
  vec(m_u);
  os << "v_direction";
  vec(m_v);
  os << "w_direction";
  vec(m_w);
  os << "pixel_pitch " << m_pitch << "\n";
  os << "distortion " << m_distortion->name() << "\n";
  m_distortion->write_parameters(os);

  std::ofstream file(filename, std::ios::binary | std::ios::trunc);
  if (!file) vw_throw(IOErr() << "PinholeModel: cannot open " << filename << " for writing");
  std::string const text = os.str();
  file.write(text.data(), std::streamsize(text.size()));
  file.close();
  if (!file) vw_throw(IOErr() << "PinholeModel: failed writing " << filename);
}

void PinholeModel::read_file(std::string const& filename) {
  std::ifstream is(filename, std::ios::binary);
  if (!is) vw_throw(IOErr() << "PinholeModel: cannot open " << filename);

  std::vector<double> values[std::size(kFields)];
  std::vector<int> seen_at(std::size(kFields), 0);
  std::unique_ptr<LensDistortion> distortion = std::make_unique<NullLensDistortion>();
  bool header = false;
  std::string line;
  int line_no = 0;
  while (std::getline(is, line)) {
    ++line_no;
    if (auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream fields(line);
    std::string key;
    if (!(fields >> key)) continue;
    std::string const where = filename + ":" + std::to_string(line_no) + ": ";
    std::vector<std::string> tokens;
    for (std::string t; fields >> t;) tokens.push_back(t);

    if (!header) {
      if (key != "PinholeModel" || tokens.size() != 1)
        vw_throw(ArgumentErr() << where << "not a pinhole camera file (expected \"PinholeModel "
                               << kFileVersion << "\" first)");
      if (tokens[0] != std::to_string(kFileVersion))
        vw_throw(ArgumentErr() << where << "unsupported pinhole file version " << tokens[0]);
      header = true;
      continue;
    }
    if (key == "distortion") {  // the distortion block ends the file
      if (tokens.size() != 1)
        vw_throw(ArgumentErr() << where << "\"distortion\" needs one model name");
      try {
        distortion = make_lens_distortion(tokens[0]);
      } catch (ArgumentErr const& e) {
        vw_throw(ArgumentErr() << where << e.what());
      }
      distortion->read_parameters(is, filename, line_no + 1);
      break;
    }
    std::size_t f = 0;
    while (f < std::size(kFields) && key != kFields[f].key) ++f;
    if (f == std::size(kFields))
      vw_throw(ArgumentErr() << where << "unknown keyword \"" << key << "\"");
    if (seen_at[f])
      vw_throw(ArgumentErr() << where << key << " given twice (first on line " << seen_at[f]
                             << ")");
    if (int(tokens.size()) != kFields[f].count)
      vw_throw(ArgumentErr() << where << key << " needs " << kFields[f].count << " numbers, given "
                             << tokens.size());
    for (std::string const& t : tokens) values[f].push_back(parse_number(t, where));
    seen_at[f] = line_no;
  }
  if (is.bad()) vw_throw(IOErr() << "PinholeModel: failed reading " << filename);
  if (!header) vw_throw(ArgumentErr() << filename << ": empty, not a pinhole camera file");
  for (std::size_t f = 0; f < std::size(kFields); ++f)
    if (kFields[f].required && !seen_at[f])
      vw_throw(ArgumentErr() << filename << ": " << kFields[f].key << " is missing");

  auto vec3 = [&](std::size_t f, Vector3 fallback) {
    return seen_at[f] ? Vector3(values[f][0], values[f][1], values[f][2]) : fallback;
  };
  try {
    *this = PinholeModel(vec3(0, Vector3()), Matrix3x3(values[1].data()), values[2][0],
                         values[2][1], values[3][0], values[3][1], vec3(4, Vector3(1, 0, 0)),
                         vec3(5, Vector3(0, 1, 0)), vec3(6, Vector3(0, 0, 1)), *distortion,
                         seen_at[7] ? values[7][0] : 1.0);
  } catch (ArgumentErr const& e) {
    vw_throw(ArgumentErr() << filename << ": " << e.what());
  }
}

// ---- Row maps ---------------------------------------------------------------------------

// The steps of point_to_pixel and pixel_to_vector, with "no projection" as NaN instead of
// an exception (the same inline helpers, so the same values to the bit).
void PinholeModel::point_to_pixel_row(Vector3 const* points, Vector2* pixels, std::size_t n) const {
  for (std::size_t i = 0; i < n; ++i) {
    double x, y, z;
    Vector2 out = detail::nan_pixel();
    if (ideal_normalized(points[i], x, y, z)) {  // false for NaN (z is NaN)
      switch (m_kind) {
      case DistortionKind::None: out = normalized_to_pixel(Vector2(x, y)); break;
      case DistortionKind::Tsai:
        if (TsaiLensDistortion::in_domain(m_tsai, x * x + y * y))
          out = normalized_to_pixel(TsaiLensDistortion::distort_normalized(m_tsai, x, y));
        break;
      case DistortionKind::Other:
        if (!m_distortion->try_distorted_coordinates(*this, normalized_to_pixel(Vector2(x, y)), out))
          out = detail::nan_pixel();
        break;
      }
    }
    pixels[i] = out;
  }
}

void PinholeModel::pixel_to_ray_row(Vector2 const* pixels, Vector3* centers, Vector3* directions,
                                    std::size_t n) const {
  for (std::size_t i = 0; i < n; ++i) {
    Vector2 const& pix = pixels[i];
    Vector2 nc;
    bool const ok = !detail::has_nan(pix) &&
                    (m_kind == DistortionKind::None ? (nc = pixel_to_normalized(pix), true)
                                                    : try_undistorted_normalized(pix, nc));
    centers[i] = ok ? m_center : detail::nan_vector();
    directions[i] = ok ? ray_of_normalized(nc) : detail::nan_vector();
  }
}

namespace {
/// Projects the image-frame point q of the destination pinhole: Tsai-distorted (k all zero:
/// the same arithmetic, exact identity) into pixel (out_x, out_y), NaN where there is no
/// projection. Branch-free, so that the row loops calling it vectorize.
inline void project_tsai(double qx, double qy, double qz, TsaiLensDistortion::Coefficients const& k,
                         double fu, double fv, double cu, double cv, double& out_x, double& out_y) {
  double const inv_z = 1 / qz;
  double const x = qx * inv_z, y_n = qy * inv_z;
  double const r2 = x * x + y_n * y_n;
  double const radial = 1 + r2 * (k.k1 + r2 * (k.k2 + r2 * k.k3));
  double const slope = radial + 2 * r2 * (k.k1 + r2 * (2 * k.k2 + 3 * k.k3 * r2));
  double const xy2 = 2 * x * y_n;
  double const xd = x * radial + k.p1 * xy2 + k.p2 * (r2 + 2 * x * x);
  double const yd = y_n * radial + k.p1 * (r2 + 2 * y_n * y_n) + k.p2 * xy2;
  bool const ok = (qz > 0) & (radial > 0) & (slope > 0);
  // NaN added rather than selected: GCC (trapping math) does not if-convert a choice
  // between computed values, and would not vectorize; x + 0 is x.
  double const no_projection = ok ? 0.0 : std::numeric_limits<double>::quiet_NaN();
  out_x = (fu * xd + cu) + no_projection;
  out_y = (fv * yd + cv) + no_projection;
}

/// The concentric pinhole-to-pinhole row map's loop: q = q0 + i dq in the destination's image
/// frame, projected. Compiled for AVX2 as well as the baseline and picked at load time (GCC's
/// target_clones): IEEE +, *, / give the same bits in any vector width and -ffp-contract=off
/// forbids fused multiply-adds, so the pixels do not depend on the CPU.
VW_TARGET_CLONES
void concentric_row(double const* q0, double const* dq, TsaiLensDistortion::Coefficients const& k, double fu,
                    double fv, double cu, double cv, std::int32_t n, double* __restrict out_x,
                    double* __restrict out_y) {
  for (std::int32_t i = 0; i < n; ++i) {
    double const di = double(i);
    project_tsai(q0[0] + di * dq[0], q0[1] + di * dq[1], q0[2] + di * dq[2], k, fu, fv, cu, cv,
                 out_x[i], out_y[i]);
  }
}
} // namespace

void map_pixel_row(PinholeModel const& from, PinholeModel const& to, std::int32_t x0,
                   std::int32_t y, std::int32_t n, double* sx, double* sy) {
  using Kind = PinholeModel::DistortionKind;
  // The general route, by the two models' row maps: a source with distortion needs its
  // iterative undistortion per pixel anyway, and a destination without the fast Tsai path
  // calls its distortion model per pixel.
  if (from.m_kind != Kind::None || to.m_kind == Kind::Other) {
    map_pixel_row_by_rays(from, to, x0, y, n, sx, sy);
    return;
  }
  // Pixel (x, y) of `from` has the world direction d = F (nx, ny, 1) with nx, ny its
  // normalized coordinates (F = from.m_from_image), affine in x: d(i) = d0 + i dd. Its point
  // one unit along has the image-frame coordinates q = T (d / |d| + C_from - C_to) in `to`
  // (T = to.m_to_image). For concentric cameras the positive factor 1 / |d| changes neither
  // the sign of q_z nor q_x / q_z, q_y / q_z, so q = T d0 + i T dd needs no square root.
  Matrix3x3 const& f = from.m_from_image;
  Matrix3x3 const& t = to.m_to_image;
  double const nx0 = (double(x0) - from.m_offset(0)) * from.m_inv_focal(0);
  double const dnx = from.m_inv_focal(0);
  double const ny = (double(y) - from.m_offset(1)) * from.m_inv_focal(1);
  Vector3 const d0(f(0, 0) * nx0 + f(0, 1) * ny + f(0, 2), f(1, 0) * nx0 + f(1, 1) * ny + f(1, 2),
                   f(2, 0) * nx0 + f(2, 1) * ny + f(2, 2));
  Vector3 const dd(f(0, 0) * dnx, f(1, 0) * dnx, f(2, 0) * dnx);
  Vector3 const q0 = t * d0, dq = t * dd;
  Vector3 const offset = from.m_center - to.m_center;
  bool const concentric = offset == Vector3();
  Vector3 const q_offset = t * offset;
  double const fu = to.m_focal(0), fv = to.m_focal(1), cu = to.m_offset(0), cv = to.m_offset(1);
  TsaiLensDistortion::Coefficients const k =
      to.m_kind == Kind::Tsai ? to.m_tsai : TsaiLensDistortion::Coefficients{};
  // The other case's loop (not cloned: it calls sqrt, which sets errno, so it does not
  // vectorize anyway). The point one unit along the ray: q / |d| + T (C_from - C_to).
  auto offset_row = [&](double* __restrict out_x, double* __restrict out_y) {
    for (std::int32_t i = 0; i < n; ++i) {
      double const di = double(i);
      double const dx = d0(0) + di * dd(0), dy = d0(1) + di * dd(1), dz = d0(2) + di * dd(2);
      double const inv_len = 1 / std::sqrt(dx * dx + dy * dy + dz * dz);
      project_tsai((q0(0) + di * dq(0)) * inv_len + q_offset(0), (q0(1) + di * dq(1)) * inv_len + q_offset(1),
                   (q0(2) + di * dq(2)) * inv_len + q_offset(2), k, fu, fv, cu, cv, out_x[i], out_y[i]);
    }
  };
  if (concentric) {
    double const q0a[3] = {q0(0), q0(1), q0(2)}, dqa[3] = {dq(0), dq(1), dq(2)};
    concentric_row(q0a, dqa, k, fu, fv, cu, cv, n, sx, sy);
  } else {
    offset_row(sx, sy);
  }
}

// ---- Linearization ----------------------------------------------------------------------

PinholeModel linearize_camera(PinholeModel const& model, int cols, int rows,
                               double* max_residual) {
  if (cols < 2 || rows < 2)
    vw_throw(ArgumentErr() << "linearize_camera: the image must be at least 2x2, given "
                           << cols << "x" << rows);
  // A grid of up to 41 x 41 pixels from corner to corner. For each pixel p the normalized
  // undistorted coordinate n of its ray; the fit p = f n + c is two independent linear
  // regressions (u on n_x, v on n_y).
  int const nx = std::min(cols, 41), ny = std::min(rows, 41);
  std::vector<Vector2> pix, norm;
  pix.reserve(std::size_t(nx) * ny);
  norm.reserve(pix.capacity());
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      Vector2 const p(double(i) * (cols - 1) / (nx - 1), double(j) * (rows - 1) / (ny - 1));
      try {
        norm.push_back(model.pixel_to_normalized(model.lens_distortion().undistorted_coordinates(model, p)));
        pix.push_back(p);
      } catch (PixelToRayErr const&) {
        // outside the distortion's domain: fit on the rest
      }
    }
  if (pix.size() < 4)
    vw_throw(PixelToRayErr() << "linearize_camera: only " << pix.size()
                             << " grid pixels could be undistorted");

  Vector2 f, c;
  for (int axis = 0; axis < 2; ++axis) {
    double sn = 0, sp = 0;
    for (std::size_t k = 0; k < pix.size(); ++k) {
      sn += norm[k](axis);
      sp += pix[k](axis);
    }
    double const mn = sn / double(pix.size()), mp = sp / double(pix.size());
    double snn = 0, snp = 0;
    for (std::size_t k = 0; k < pix.size(); ++k) {
      snn += (norm[k](axis) - mn) * (norm[k](axis) - mn);
      snp += (norm[k](axis) - mn) * (pix[k](axis) - mp);
    }
    if (!(snn > 0))
      vw_throw(ArgumentErr() << "linearize_camera: the grid's rays do not span the image");
    f(axis) = snp / snn;
    c(axis) = mp - f(axis) * mn;
  }
  if (max_residual) {
    double worst = 0;
    for (std::size_t k = 0; k < pix.size(); ++k)
      worst = std::max(worst, norm_2(Vector2(f(0) * norm[k](0) + c(0), f(1) * norm[k](1) + c(1)) - pix[k]));
    *max_residual = worst;
  }
  Vector3 u, v, w;
  model.coordinate_frame(u, v, w);
  return PinholeModel(model.camera_center(), model.camera_rotation(), f(0), f(1), c(0), c(1), u,
                      v, w, NullLensDistortion(), model.pixel_pitch());
}

} // namespace vw::camera
