// The float and double implementations behind LinearAlgebra.h: argument checks, conversion
// to LAPACK's column-major layout and back, and the LAPACK drivers of Lapack.h.
#include <vw/Math/LinearAlgebra.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace vw::math::detail {
namespace {

template <class F> void check_square(Matrix<F> const& a, char const* what) {
  if (a.rows() != a.cols())
    vw_throw(ArgumentErr() << what << ": matrix must be square, is " << a.rows() << "x"
                           << a.cols());
}

template <class F> void svd_values(Matrix<F> const& a, Vector<F>& s) {
  const std::size_t m = a.rows(), n = a.cols();
  s.set_size(std::min(m, n));
  auto buf = lapack::to_column_major<F>(a);
  if (lapack::gesdd('N', int(m), int(n), buf.data(), int(m), s.data(), nullptr, 1, nullptr, 1) > 0)
    vw_throw(MathErr() << "svd: did not converge");
}

template <class F>
void svd_vectors(Matrix<F> const& a, Matrix<F>& u, Vector<F>& s, Matrix<F>& vt, bool complete) {
  const std::size_t m = a.rows(), n = a.cols(), k = std::min(m, n);
  const std::size_t ucols = complete ? m : k, vtrows = complete ? n : k;
  s.set_size(k);
  u.set_size(m, ucols);
  vt.set_size(vtrows, n);
  if (m == 0 || n == 0) {
    // Nothing to decompose; the complete factors are still identities.
    if (complete) {
      u.set_identity();
      vt.set_identity();
    }
    return;
  }
  auto buf = lapack::to_column_major<F>(a);
  std::vector<F> ubuf(m * ucols), vtbuf(vtrows * n);
  if (lapack::gesdd(complete ? 'A' : 'S', int(m), int(n), buf.data(), int(m), s.data(),
                    ubuf.data(), int(m), vtbuf.data(), int(vtrows)) > 0)
    vw_throw(MathErr() << "svd: did not converge");
  lapack::from_column_major(ubuf.data(), m, m, ucols, u);
  lapack::from_column_major(vtbuf.data(), vtrows, vtrows, n, vt);
}

template <class F>
void eigen_general(Matrix<F> const& a, Vector<std::complex<F>>& e,
                   Matrix<std::complex<F>>* v) {
  check_square(a, "eigen");
  const std::size_t n = a.rows();
  auto buf = lapack::to_column_major<F>(a);
  std::vector<F> wr(n), wi(n), vr(v ? n * n : 0);
  if (lapack::geev(v ? 'V' : 'N', int(n), buf.data(), int(n), wr.data(), wi.data(),
                   v ? vr.data() : nullptr, int(n)) > 0)
    vw_throw(MathErr() << "eigen: the QR algorithm did not converge");
  e.set_size(n);
  for (std::size_t j = 0; j < n; ++j) e(j) = std::complex<F>(wr[j], wi[j]);
  if (!v) return;
  // LAPACK packs a complex-conjugate pair's vectors as two real columns: re, im.
  v->set_size(n, n);
  for (std::size_t j = 0; j < n; ++j) {
    if (wi[j] == 0) {
      for (std::size_t i = 0; i < n; ++i) (*v)(i, j) = vr[j * n + i];
    } else if (j + 1 < n) {
      for (std::size_t i = 0; i < n; ++i) {
        const std::complex<F> z(vr[j * n + i], vr[(j + 1) * n + i]);
        (*v)(i, j) = z;
        (*v)(i, j + 1) = std::conj(z);
      }
      ++j;
    }
  }
}

template <class F> void eigen_symmetric(Matrix<F> const& a, Vector<F>& e, Matrix<F>* v) {
  check_square(a, "sym_eigen");
  const std::size_t n = a.rows();
  auto buf = lapack::to_column_major<F>(a);
  e.set_size(n);
  if (lapack::syevd(v ? 'V' : 'N', int(n), buf.data(), int(n), e.data()) > 0)
    vw_throw(MathErr() << "sym_eigen: did not converge");
  if (v) {
    v->set_size(n, n);
    lapack::from_column_major(buf.data(), n, n, n, *v);
  }
}

template <class F> Matrix<F> solve_square(Matrix<F> const& a, Matrix<F> const& b) {
  check_square(a, "solve");
  if (b.rows() != a.rows())
    vw_throw(ArgumentErr() << "solve: A is " << a.rows() << "x" << a.cols() << " but b has "
                           << b.rows() << " rows");
  const std::size_t n = a.rows(), nrhs = b.cols();
  auto abuf = lapack::to_column_major<F>(a);
  auto bbuf = lapack::to_column_major<F>(b);
  std::vector<int> ipiv(n);
  if (lapack::gesv(int(n), int(nrhs), abuf.data(), int(n), ipiv.data(), bbuf.data(), int(n)) > 0)
    vw_throw(MathErr() << "solve: matrix is singular");
  Matrix<F> x(n, nrhs);
  lapack::from_column_major(bbuf.data(), n, n, nrhs, x);
  return x;
}

template <class F> Matrix<F> least_squares_solve(Matrix<F> const& a, Matrix<F> const& b) {
  if (b.rows() != a.rows())
    vw_throw(ArgumentErr() << "least_squares: A is " << a.rows() << "x" << a.cols()
                           << " but b has " << b.rows() << " rows");
  const std::size_t m = a.rows(), n = a.cols(), nrhs = b.cols(), ldb = std::max(m, n);
  auto abuf = lapack::to_column_major<F>(a);
  // b goes into a max(m, n)-row buffer: gelsd writes the n-row solution over it.
  std::vector<F> bbuf(ldb * nrhs);
  for (std::size_t j = 0; j < nrhs; ++j)
    for (std::size_t i = 0; i < m; ++i) bbuf[j * ldb + i] = b(i, j);
  std::vector<F> s(std::min(m, n));
  int rank = 0;
  if (lapack::gelsd(int(m), int(n), int(nrhs), abuf.data(), int(m), bbuf.data(), int(ldb),
                    s.data(), F(-1), &rank) > 0)
    vw_throw(MathErr() << "least_squares: SVD did not converge");
  Matrix<F> x(n, nrhs);
  lapack::from_column_major(bbuf.data(), ldb, n, nrhs, x);
  return x;
}

template <class F> Matrix<F> pinv(Matrix<F> const& a, double tol) {
  const std::size_t m = a.rows(), n = a.cols();
  Matrix<F> u, vt;
  Vector<F> s;
  svd_vectors(a, u, s, vt, false);
  Matrix<F> r(n, m);
  if (s.size() == 0) return r;
  if (tol < 0) tol = double(std::max(m, n)) * double(s(0)) * std::numeric_limits<F>::epsilon();
  // pinv = V diag(1/s) U^T over the singular values above tol.
  for (std::size_t k = 0; k < s.size(); ++k) {
    if (!(double(s(k)) > tol)) break;
    const F inv = F(1) / s(k);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < m; ++j) r(i, j) += vt(k, i) * inv * u(j, k);
  }
  return r;
}

} // namespace

void svd_impl(Matrix<double> const& a, Vector<double>& s) { svd_values(a, s); }
void svd_impl(Matrix<float> const& a, Vector<float>& s) { svd_values(a, s); }
void svd_impl(Matrix<double> const& a, Matrix<double>& u, Vector<double>& s,
              Matrix<double>& vt, bool complete) {
  svd_vectors(a, u, s, vt, complete);
}
void svd_impl(Matrix<float> const& a, Matrix<float>& u, Vector<float>& s, Matrix<float>& vt,
              bool complete) {
  svd_vectors(a, u, s, vt, complete);
}
void eigen_impl(Matrix<double> const& a, Vector<std::complex<double>>& e,
                Matrix<std::complex<double>>* v) {
  eigen_general(a, e, v);
}
void eigen_impl(Matrix<float> const& a, Vector<std::complex<float>>& e,
                Matrix<std::complex<float>>* v) {
  eigen_general(a, e, v);
}
void sym_eigen_impl(Matrix<double> const& a, Vector<double>& e, Matrix<double>* v) {
  eigen_symmetric(a, e, v);
}
void sym_eigen_impl(Matrix<float> const& a, Vector<float>& e, Matrix<float>* v) {
  eigen_symmetric(a, e, v);
}
Matrix<double> solve_impl(Matrix<double> const& a, Matrix<double> const& b) {
  return solve_square(a, b);
}
Matrix<float> solve_impl(Matrix<float> const& a, Matrix<float> const& b) {
  return solve_square(a, b);
}
Matrix<double> least_squares_impl(Matrix<double> const& a, Matrix<double> const& b) {
  return least_squares_solve(a, b);
}
Matrix<float> least_squares_impl(Matrix<float> const& a, Matrix<float> const& b) {
  return least_squares_solve(a, b);
}
Matrix<double> pseudoinverse_impl(Matrix<double> const& a, double tol) { return pinv(a, tol); }
Matrix<float> pseudoinverse_impl(Matrix<float> const& a, double tol) { return pinv(a, tol); }

} // namespace vw::math::detail
