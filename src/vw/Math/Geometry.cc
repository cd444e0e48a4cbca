// The fits behind the functors of Geometry.h, on arrays of Euclidean point pairs.
#include <vw/Math/Geometry.h>

#include <vw/Math/LevenbergMarquardt.h>

#include <algorithm>
#include <cmath>

namespace vw::math::detail {
namespace {

constexpr char const* kHomography = "HomographyFittingFunctor";

struct Centroid {
  Vector2 c;     ///< the mean point
  double rms;    ///< root mean square distance to it
};

Centroid centroid(Vector2 const* p, std::size_t n) {
  double cx = 0, cy = 0;
  for (std::size_t i = 0; i < n; ++i) cx += p[i](0), cy += p[i](1);
  cx /= double(n), cy /= double(n);
  double s = 0;
  for (std::size_t i = 0; i < n; ++i) {
    double const dx = p[i](0) - cx, dy = p[i](1) - cy;
    s += dx * dx + dy * dy;
  }
  return {Vector2(cx, cy), std::sqrt(s / double(n))};
}

// All points coincide (up to rounding of the mean): no direction, no scale to fit.
void check_spread(Centroid const& c, char const* who, char const* which) {
  double const scale = 1 + std::max(std::abs(c.c(0)), std::abs(c.c(1)));
  if (!(c.rms > 1e-12 * scale))
    vw_throw(MathErr() << who << ": all points of the " << which << " set coincide");
}

Matrix3x3 affine_matrix(double a, double b, double c, double d, Vector2 const& t) {
  return Matrix3x3(a, b, t(0), c, d, t(1), 0, 0, 1);
}

// ---- Homography ------------------------------------------------------------------------

// Hartley's normalization q = s (p - c): centroid at the origin, mean distance sqrt(2).
struct Normalization {
  Vector2 c;
  double s = 1;
  Vector2 apply(Vector2 const& p) const { return Vector2(s * (p(0) - c(0)), s * (p(1) - c(1))); }
  Matrix3x3 forward() const { return Matrix3x3(s, 0, -s * c(0), 0, s, -s * c(1), 0, 0, 1); }
  Matrix3x3 backward() const { return Matrix3x3(1 / s, 0, c(0), 0, 1 / s, c(1), 0, 0, 1); }
};

Normalization hartley(Vector2 const* p, std::size_t n, char const* which) {
  Centroid const c = centroid(p, n);
  check_spread(c, kHomography, which);
  double d = 0;
  for (std::size_t i = 0; i < n; ++i) {
    double const dx = p[i](0) - c.c(0), dy = p[i](1) - c.c(1);
    d += std::sqrt(dx * dx + dy * dy);
  }
  return {c.c, std::sqrt(2.0) * double(n) / d};
}

// Three of the (normalized) points on one line leave a 4-point homography undetermined.
void check_no_three_collinear(Vector2 const* q, char const* which) {
  for (int skip = 0; skip < 4; ++skip) {
    Vector2 t[3];
    for (int i = 0, k = 0; i < 4; ++i)
      if (i != skip) t[k++] = q[i];
    double const cross = (t[1](0) - t[0](0)) * (t[2](1) - t[0](1)) -
                         (t[1](1) - t[0](1)) * (t[2](0) - t[0](0));
    if (std::abs(cross) < 1e-8)
      vw_throw(MathErr() << kHomography << ": three of the four points of the " << which
                         << " set are on one line");
  }
}

// The two DLT rows of a pair q1 -> q2: [0, -q1, v q1; q1, 0, -u q1] with q1 = (x, y, 1).
void dlt_rows(Vector2 const& a, Vector2 const& b, double* r0, double* r1) {
  double const x = a(0), y = a(1), u = b(0), v = b(1);
  double const row0[9] = {0, 0, 0, -x, -y, -1, v * x, v * y, v};
  double const row1[9] = {x, y, 1, 0, 0, 0, -u * x, -u * y, -u};
  std::copy(row0, row0 + 9, r0);
  std::copy(row1, row1 + 9, r1);
}

// The null vector of the 8 x 9 DLT system of four pairs, by Gaussian elimination with
// complete pivoting: exact for exact data like the SVD, at a fraction of its cost (RANSAC
// makes one such fit per sample). MathErr when the system has rank below 8.
void null_vector_8x9(double (&a)[8][9], double (&h)[9]) {
  int col[9] = {0, 1, 2, 3, 4, 5, 6, 7, 8};
  double first_pivot = 0;
  for (int k = 0; k < 8; ++k) {
    int pr = k, pc = k;
    double best = -1;
    for (int i = k; i < 8; ++i)
      for (int j = k; j < 9; ++j)
        if (std::abs(a[i][j]) > best) best = std::abs(a[i][j]), pr = i, pc = j;
    if (k == 0) first_pivot = best;
    if (!(best > 1e-10 * first_pivot))
      vw_throw(MathErr() << kHomography << ": the four point pairs do not determine a homography");
    if (pr != k)
      for (int j = 0; j < 9; ++j) std::swap(a[k][j], a[pr][j]);
    if (pc != k) {
      for (int i = 0; i < 8; ++i) std::swap(a[i][k], a[i][pc]);
      std::swap(col[k], col[pc]);
    }
    for (int i = k + 1; i < 8; ++i) {
      double const f = a[i][k] / a[k][k];
      if (f == 0) continue;
      for (int j = k; j < 9; ++j) a[i][j] -= f * a[k][j];
    }
  }
  double x[9];
  x[8] = 1;  // the free unknown (the column left unpivoted), then back substitution
  for (int k = 7; k >= 0; --k) {
    double s = 0;
    for (int j = k + 1; j < 9; ++j) s += a[k][j] * x[j];
    x[k] = -s / a[k][k];
  }
  for (int j = 0; j < 9; ++j) h[col[j]] = x[j];
}

// The eigen decomposition a = V diag(e) V^T of a symmetric 9 x 9 matrix by cyclic Jacobi
// rotations (a is destroyed; the eigenvectors are the columns of v, unsorted). Here rather
// than LAPACK's sym_eigen, whose OpenBLAS threads spend ~50 us waking and yielding for a
// matrix this small: more than the rest of a RANSAC run's final fit.
void jacobi_eigen_9(double (&a)[9][9], double (&e)[9], double (&v)[9][9]) {
  for (int i = 0; i < 9; ++i)
    for (int j = 0; j < 9; ++j) v[i][j] = i == j ? 1.0 : 0.0;
  for (int sweep = 0; sweep < 60; ++sweep) {
    double off = 0, diag = 0;
    for (int p = 0; p < 9; ++p) {
      diag += a[p][p] * a[p][p];
      for (int q = p + 1; q < 9; ++q) off += a[p][q] * a[p][q];
    }
    if (!(off > 1e-32 * diag)) break;  // converged to rounding (or NaN input: stop)
    for (int p = 0; p < 8; ++p)
      for (int q = p + 1; q < 9; ++q) {
        double const apq = a[p][q];
        if (apq == 0) continue;
        // The rotation zeroing a[p][q]: t = tan(angle), cot(2 angle) = (aqq - app) / (2 apq).
        double const theta = (a[q][q] - a[p][p]) / (2 * apq);
        double const t = (theta >= 0 ? 1.0 : -1.0) / (std::abs(theta) + std::sqrt(theta * theta + 1));
        double const c = 1 / std::sqrt(t * t + 1), s = t * c;
        for (int k = 0; k < 9; ++k) {
          if (k == p || k == q) continue;
          double const akp = a[k][p], akq = a[k][q];
          a[k][p] = a[p][k] = c * akp - s * akq;
          a[k][q] = a[q][k] = s * akp + c * akq;
        }
        a[p][p] -= t * apq;
        a[q][q] += t * apq;
        a[p][q] = a[q][p] = 0;
        for (int k = 0; k < 9; ++k) {
          double const vkp = v[k][p], vkq = v[k][q];
          v[k][p] = c * vkp - s * vkq;
          v[k][q] = s * vkp + c * vkq;
        }
      }
  }
  for (int i = 0; i < 9; ++i) e[i] = a[i][i];
}

// The normalized DLT: h spans the null space of the 2n x 9 system A h = 0. Four pairs: by
// elimination (above). More: the eigenvector of A^T A of the smallest eigenvalue (Jacobi,
// above), i.e. the last right singular vector of A; Levenberg-Marquardt refines it after.
Matrix3x3 dlt(Vector2 const* q1, Vector2 const* q2, std::size_t n) {
  double h[9];
  if (n == 4) {
    double a[8][9];
    for (std::size_t i = 0; i < 4; ++i) dlt_rows(q1[i], q2[i], a[2 * i], a[2 * i + 1]);
    null_vector_8x9(a, h);
  } else {
    double ata[9][9] = {};
    double r[2][9];
    // Each row has three zeros: the first in columns 0-2, the second in 3-5.
    static constexpr int nonzero[2][6] = {{3, 4, 5, 6, 7, 8}, {0, 1, 2, 6, 7, 8}};
    for (std::size_t i = 0; i < n; ++i) {
      dlt_rows(q1[i], q2[i], r[0], r[1]);
      for (int w = 0; w < 2; ++w)
        for (int a = 0; a < 6; ++a)
          for (int b = 0; b <= a; ++b) {
            int const j = nonzero[w][a], k = nonzero[w][b];
            ata[j][k] += r[w][j] * r[w][k];
          }
    }
    for (std::size_t j = 0; j < 9; ++j)
      for (std::size_t k = 0; k < j; ++k) ata[k][j] = ata[j][k];
    double e[9], v[9][9];
    jacobi_eigen_9(ata, e, v);
    int order[9] = {0, 1, 2, 3, 4, 5, 6, 7, 8};
    std::sort(order, order + 9, [&](int x, int y) { return e[x] < e[y]; });
    if (!(e[order[1]] > 1e-14 * e[order[8]]))
      vw_throw(MathErr() << kHomography << ": the " << n << " point pairs do not determine a "
                         << "homography (too many of the points are on one line)");
    for (std::size_t j = 0; j < 9; ++j) h[j] = v[j][order[0]];
  }
  return Matrix3x3(h[0], h[1], h[2], h[3], h[4], h[5], h[6], h[7], h[8]);
}

// Levenberg-Marquardt over the 8 entries of a normalized H with H(2,2) = 1: the model is
// H q1 for each pair, dehomogenized (forward), or that and H^-1 q2 (symmetric). Residuals
// are in pixels: the normalized ones divided by the scale of their set.
struct TransferModel {
  Vector2 const* q1;
  Vector2 const* q2;
  std::size_t n;
  double s1, s2;
  bool symmetric;

  static Matrix3x3 matrix(Vector<double> const& h) {
    return Matrix3x3(h(0), h(1), h(2), h(3), h(4), h(5), h(6), h(7), 1.0);
  }
  static void apply(Matrix3x3 const& H, Vector2 const& p, double scale, double* out) {
    double const w = H(2, 0) * p(0) + H(2, 1) * p(1) + H(2, 2);
    out[0] = (H(0, 0) * p(0) + H(0, 1) * p(1) + H(0, 2)) / w / scale;
    out[1] = (H(1, 0) * p(0) + H(1, 1) * p(1) + H(1, 2)) / w / scale;
  }
  Vector<double> observation() const {
    Vector<double> o(symmetric ? 4 * n : 2 * n);
    for (std::size_t i = 0; i < n; ++i) {
      o(2 * i) = q2[i](0) / s2, o(2 * i + 1) = q2[i](1) / s2;
      if (symmetric) o(2 * (n + i)) = q1[i](0) / s1, o(2 * (n + i) + 1) = q1[i](1) / s1;
    }
    return o;
  }
  Vector<double> operator()(Vector<double> const& h) const {
    Vector<double> f(symmetric ? 4 * n : 2 * n);
    Matrix3x3 const H = matrix(h);
    for (std::size_t i = 0; i < n; ++i) apply(H, q1[i], s2, &f(2 * i));
    if (symmetric) {
      Matrix3x3 Hi;
      try {
        Hi = inverse(H);
      } catch (MathErr const&) {  // singular: no backward transfer (LM rejects the step)
        for (std::size_t i = 2 * n; i < 4 * n; ++i) f(i) = std::numeric_limits<double>::infinity();
        return f;
      }
      for (std::size_t i = 0; i < n; ++i) apply(Hi, q2[i], s1, &f(2 * (n + i)));
    }
    return f;
  }
  double cost(Vector<double> const& h, Vector<double> const& obs) const {
    Vector<double> const f = (*this)(h);
    double c = 0;
    for (std::size_t i = 0; i < f.size(); ++i) c += (f(i) - obs(i)) * (f(i) - obs(i));
    return std::isfinite(c) ? c : std::numeric_limits<double>::infinity();
  }
};

// The forward model with its analytic Jacobian (the symmetric one uses forward differences).
struct ForwardTransfer : TransferModel {
  Matrix<double> jacobian(Vector<double> const& h) const {
    Matrix<double> j(2 * n, 8);
    for (std::size_t i = 0; i < n; ++i) {
      double const x = q1[i](0), y = q1[i](1);
      double const w = h(6) * x + h(7) * y + 1;
      double const u = (h(0) * x + h(1) * y + h(2)) / w, v = (h(3) * x + h(4) * y + h(5)) / w;
      double const k = 1 / (w * s2);
      double* ru = j[2 * i];
      double* rv = j[2 * i + 1];
      ru[0] = x * k, ru[1] = y * k, ru[2] = k, ru[6] = -u * x * k, ru[7] = -u * y * k;
      rv[3] = x * k, rv[4] = y * k, rv[5] = k, rv[6] = -v * x * k, rv[7] = -v * y * k;
    }
    return j;
  }
};

// hn scaled to hn(2,2) = 1 as 8 parameters; false when that entry is (nearly) zero.
bool parameters(Matrix3x3 const& hn, Vector<double>& x) {
  double big = 0;
  for (double e : hn) big = std::max(big, std::abs(e));
  if (!(std::abs(hn(2, 2)) > 1e-8 * big)) return false;
  x.set_size(8);
  for (std::size_t k = 0; k < 8; ++k) x(k) = hn(k / 3, k % 3) / hn(2, 2);
  return true;
}

Matrix3x3 scaled(Matrix3x3 h) {
  if (h(2, 2) != 0) return h / h(2, 2);
  return h / norm_frobenius(h);
}

} // namespace

Matrix3x3 fit_homography(Vector2 const* p1, Vector2 const* p2, std::size_t n,
                         Matrix3x3 const* seed, bool symmetric_error) {
  Normalization const n1 = hartley(p1, n, "first"), n2 = hartley(p2, n, "second");
  Vector2 local[8];  // minimal samples stay off the heap
  std::vector<Vector2> heap;
  if (2 * n > 8) heap.resize(2 * n);
  Vector2* q1 = 2 * n > 8 ? heap.data() : local;
  Vector2* q2 = q1 + n;
  for (std::size_t i = 0; i < n; ++i) q1[i] = n1.apply(p1[i]), q2[i] = n2.apply(p2[i]);
  if (n == 4) {
    check_no_three_collinear(q1, "first");
    check_no_three_collinear(q2, "second");
  }
  Matrix3x3 hn = dlt(q1, q2, n);
  if (n > 4) {
    ForwardTransfer model{{q1, q2, n, n1.s, n2.s, symmetric_error}};
    Vector<double> const obs = model.observation();
    Vector<double> x;
    bool have = parameters(hn, x);
    if (seed) {  // start from whichever of the seed and the DLT fits better
      Vector<double> xs;
      if (parameters(n2.forward() * *seed * n1.backward(), xs) &&
          (!have || model.cost(xs, obs) < model.cost(x, obs))) {
        x = xs;
        have = true;
      }
    }
    if (have) {
      LMOptions opt;
      opt.max_iterations = 50;
      opt.cost_tol = 1e-12;
      LMResult const r = symmetric_error
                             ? levenberg_marquardt(static_cast<TransferModel const&>(model), x, obs, opt)
                             : levenberg_marquardt(model, x, obs, opt);
      if (std::isfinite(r.cost)) hn = TransferModel::matrix(r.x);
    }
  }
  return scaled(n2.backward() * hn * n1.forward());
}

Matrix3x3 fit_affine(Vector2 const* p1, Vector2 const* p2, std::size_t n) {
  char const* who = "AffineFittingFunctor";
  Centroid const c1 = centroid(p1, n), c2 = centroid(p2, n);
  check_spread(c1, who, "first");
  // Centered normal equations: A = B C^-1 with C = sum q1 q1^T and B = sum q2 q1^T.
  double cxx = 0, cxy = 0, cyy = 0, bxx = 0, bxy = 0, byx = 0, byy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    double const x = p1[i](0) - c1.c(0), y = p1[i](1) - c1.c(1);
    double const u = p2[i](0) - c2.c(0), v = p2[i](1) - c2.c(1);
    cxx += x * x, cxy += x * y, cyy += y * y;
    bxx += u * x, bxy += u * y, byx += v * x, byy += v * y;
  }
  double const det = cxx * cyy - cxy * cxy, tr = cxx + cyy;
  if (!(det > 1e-12 * tr * tr))
    vw_throw(MathErr() << who << ": the points of the first set are on one line");
  double const a = (bxx * cyy - bxy * cxy) / det, b = (bxy * cxx - bxx * cxy) / det;
  double const c = (byx * cyy - byy * cxy) / det, d = (byy * cxx - byx * cxy) / det;
  Vector2 const t(c2.c(0) - a * c1.c(0) - b * c1.c(1), c2.c(1) - c * c1.c(0) - d * c1.c(1));
  return affine_matrix(a, b, c, d, t);
}

namespace {
// The centered sums of q1 . q2 and q1 x q2 (rotation and scale of the best similarity).
struct DotCross {
  Centroid c1, c2;
  double dot = 0, cross = 0, s11 = 0;
};
DotCross dot_cross(Vector2 const* p1, Vector2 const* p2, std::size_t n, char const* who) {
  DotCross r{centroid(p1, n), centroid(p2, n)};
  check_spread(r.c1, who, "first");
  for (std::size_t i = 0; i < n; ++i) {
    double const x = p1[i](0) - r.c1.c(0), y = p1[i](1) - r.c1.c(1);
    double const u = p2[i](0) - r.c2.c(0), v = p2[i](1) - r.c2.c(1);
    r.dot += x * u + y * v;
    r.cross += x * v - y * u;
    r.s11 += x * x + y * y;
  }
  return r;
}
Matrix3x3 rotation_scale(double a, double b, DotCross const& r) {  // [a -b; b a]
  Vector2 const t(r.c2.c(0) - a * r.c1.c(0) + b * r.c1.c(1), r.c2.c(1) - b * r.c1.c(0) - a * r.c1.c(1));
  return affine_matrix(a, -b, b, a, t);
}
} // namespace

Matrix3x3 fit_similarity(Vector2 const* p1, Vector2 const* p2, std::size_t n) {
  DotCross const r = dot_cross(p1, p2, n, "SimilarityFittingFunctor");
  return rotation_scale(r.dot / r.s11, r.cross / r.s11, r);
}

Matrix3x3 fit_translation_rotation(Vector2 const* p1, Vector2 const* p2, std::size_t n) {
  DotCross const r = dot_cross(p1, p2, n, "TranslationRotationFittingFunctor");
  double const theta = std::atan2(r.cross, r.dot);
  return rotation_scale(std::cos(theta), std::sin(theta), r);
}

Matrix3x3 fit_translation(Vector2 const* p1, Vector2 const* p2, std::size_t n) {
  double tx = 0, ty = 0;
  for (std::size_t i = 0; i < n; ++i) tx += p2[i](0) - p1[i](0), ty += p2[i](1) - p1[i](1);
  return affine_matrix(1, 0, 0, 1, Vector2(tx / double(n), ty / double(n)));
}

} // namespace vw::math::detail
