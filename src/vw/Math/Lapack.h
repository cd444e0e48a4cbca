// The thin layer over LAPACK that Matrix.h and LinearAlgebra.h build on: one overloaded C++
// function per LAPACK driver, for float and double, on column-major buffers (the workspace
// queries happen inside), plus the row-major <-> column-major copies.
//
// Each returns LAPACK's `info` when it is >= 0; a negative info (an illegal argument) is a
// bug in this library and is raised as LogicErr.
#ifndef VW_MATH_LAPACK_H
#define VW_MATH_LAPACK_H

#include <vw/FundamentalTypes.h>

#include <cstddef>
#include <type_traits>
#include <vector>

namespace vw::math::lapack {

/// The LAPACK precision used for matrices of element type T: float stays float, every
/// other real type (double, integers) is computed in double.
template <class T>
using real_t = std::conditional_t<std::is_same_v<std::remove_cv_t<T>, float>, float, double>;

// SVD, divide and conquer. jobz: 'N' values only, 'S' thin U/VT, 'A' complete U/VT.
int gesdd(char jobz, int m, int n, double* a, int lda, double* s, double* u, int ldu,
          double* vt, int ldvt);
int gesdd(char jobz, int m, int n, float* a, int lda, float* s, float* u, int ldu, float* vt,
          int ldvt);

// General eigenproblem; right eigenvectors in vr when jobvr == 'V'.
int geev(char jobvr, int n, double* a, int lda, double* wr, double* wi, double* vr, int ldvr);
int geev(char jobvr, int n, float* a, int lda, float* wr, float* wi, float* vr, int ldvr);

// Symmetric eigenproblem (lower triangle used), ascending eigenvalues; jobz 'V' overwrites
// a with the orthonormal eigenvectors.
int syevd(char jobz, int n, double* a, int lda, double* w);
int syevd(char jobz, int n, float* a, int lda, float* w);

// Square solve by LU with partial pivoting; b (n x nrhs) is overwritten by x.
int gesv(int n, int nrhs, double* a, int lda, int* ipiv, double* b, int ldb);
int gesv(int n, int nrhs, float* a, int lda, int* ipiv, float* b, int ldb);

// Minimum-norm least squares by SVD; b (max(m,n) x nrhs) is overwritten by x in its first
// n rows. rcond < 0 means machine precision.
int gelsd(int m, int n, int nrhs, double* a, int lda, double* b, int ldb, double* s,
          double rcond, int* rank);
int gelsd(int m, int n, int nrhs, float* a, int lda, float* b, int ldb, float* s, float rcond,
          int* rank);

// LU factorization and the inverse from it.
int getrf(int m, int n, double* a, int lda, int* ipiv);
int getrf(int m, int n, float* a, int lda, int* ipiv);
int getri(int n, double* a, int lda, int const* ipiv);
int getri(int n, float* a, int lda, int const* ipiv);

/// A copy of the matrix m as a column-major buffer of F.
template <class F, class M> std::vector<F> to_column_major(M const& m) {
  const std::size_t rows = m.rows(), cols = m.cols();
  std::vector<F> out(rows * cols);
  for (std::size_t j = 0; j < cols; ++j)
    for (std::size_t i = 0; i < rows; ++i) out[j * rows + i] = static_cast<F>(m(i, j));
  return out;
}

/// Writes the leading rows x cols block of the column-major buffer (leading dimension ld)
/// into m, which has already that size.
template <class F, class M>
void from_column_major(F const* buf, std::size_t ld, std::size_t rows, std::size_t cols, M& m) {
  for (std::size_t i = 0; i < rows; ++i)
    for (std::size_t j = 0; j < cols; ++j)
      m(i, j) = static_cast<std::remove_cvref_t<decltype(m(i, j))>>(buf[j * ld + i]);
}

} // namespace vw::math::lapack

#endif // VW_MATH_LAPACK_H
