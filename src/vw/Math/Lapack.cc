// The LAPACK drivers behind Lapack.h: Fortran prototypes, workspace queries, and the
// translation of a negative `info` into LogicErr.
#include <vw/Math/Lapack.h>

#include <vw/Core/Exception.h>

#include <algorithm>
#include <cstddef>
#include <vector>

// Fortran LAPACK entry points. gfortran passes the length of each CHARACTER argument as a
// trailing hidden size_t; passing it keeps the calls correct for LAPACK built that way.
extern "C" {
void dgesdd_(char const* jobz, int const* m, int const* n, double* a, int const* lda, double* s,
             double* u, int const* ldu, double* vt, int const* ldvt, double* work,
             int const* lwork, int* iwork, int* info, std::size_t);
void sgesdd_(char const* jobz, int const* m, int const* n, float* a, int const* lda, float* s,
             float* u, int const* ldu, float* vt, int const* ldvt, float* work, int const* lwork,
             int* iwork, int* info, std::size_t);
void dgeev_(char const* jobvl, char const* jobvr, int const* n, double* a, int const* lda,
            double* wr, double* wi, double* vl, int const* ldvl, double* vr, int const* ldvr,
            double* work, int const* lwork, int* info, std::size_t, std::size_t);
void sgeev_(char const* jobvl, char const* jobvr, int const* n, float* a, int const* lda,
            float* wr, float* wi, float* vl, int const* ldvl, float* vr, int const* ldvr,
            float* work, int const* lwork, int* info, std::size_t, std::size_t);
void dsyevd_(char const* jobz, char const* uplo, int const* n, double* a, int const* lda,
             double* w, double* work, int const* lwork, int* iwork, int const* liwork, int* info,
             std::size_t, std::size_t);
void ssyevd_(char const* jobz, char const* uplo, int const* n, float* a, int const* lda,
             float* w, float* work, int const* lwork, int* iwork, int const* liwork, int* info,
             std::size_t, std::size_t);
void dgesv_(int const* n, int const* nrhs, double* a, int const* lda, int* ipiv, double* b,
            int const* ldb, int* info);
void sgesv_(int const* n, int const* nrhs, float* a, int const* lda, int* ipiv, float* b,
            int const* ldb, int* info);
void dgelsd_(int const* m, int const* n, int const* nrhs, double* a, int const* lda, double* b,
             int const* ldb, double* s, double const* rcond, int* rank, double* work,
             int const* lwork, int* iwork, int* info);
void sgelsd_(int const* m, int const* n, int const* nrhs, float* a, int const* lda, float* b,
             int const* ldb, float* s, float const* rcond, int* rank, float* work,
             int const* lwork, int* iwork, int* info);
void dgetrf_(int const* m, int const* n, double* a, int const* lda, int* ipiv, int* info);
void sgetrf_(int const* m, int const* n, float* a, int const* lda, int* ipiv, int* info);
void dgetri_(int const* n, double* a, int const* lda, int const* ipiv, double* work,
             int const* lwork, int* info);
void sgetri_(int const* n, float* a, int const* lda, int const* ipiv, float* work,
             int const* lwork, int* info);
}

namespace vw::math::lapack {
namespace {

int checked(int info, char const* routine) {
  if (info < 0)
    vw_throw(LogicErr() << routine << ": illegal value in argument " << -info);
  return info;
}

// LAPACK rejects a leading dimension of 0 even for empty matrices.
int ld(int n) { return std::max(n, 1); }

template <class F> int work_size(F query) { return std::max(1, static_cast<int>(query)); }

// The two precisions differ only in which Fortran routine they call; these templates hold
// the shared workspace logic and take the routine as a parameter.
template <class T, class Fn>
int gesdd_impl(Fn fn, char const* name, char jobz, int m, int n, T* a, int lda, T* s, T* u,
               int ldu, T* vt, int ldvt) {
  if (m == 0 || n == 0) return 0;
  std::vector<int> iwork(8 * std::size_t(std::min(m, n)));
  int info = 0, lwork = -1;
  T query = 0, dummy = 0;
  lda = ld(lda), ldu = ld(ldu), ldvt = ld(ldvt);
  if (!u) u = &dummy;
  if (!vt) vt = &dummy;
  fn(&jobz, &m, &n, a, &lda, s, u, &ldu, vt, &ldvt, &query, &lwork, iwork.data(), &info, 1);
  checked(info, name);
  lwork = work_size(query);
  std::vector<T> work(lwork);
  fn(&jobz, &m, &n, a, &lda, s, u, &ldu, vt, &ldvt, work.data(), &lwork, iwork.data(), &info, 1);
  return checked(info, name);
}

template <class T, class Fn>
int geev_impl(Fn fn, char const* name, char jobvr, int n, T* a, int lda, T* wr, T* wi, T* vr,
              int ldvr) {
  if (n == 0) return 0;
  char jobvl = 'N';
  int info = 0, lwork = -1, one = 1;
  T query = 0, dummy = 0;
  lda = ld(lda), ldvr = ld(ldvr);
  if (!vr) vr = &dummy;
  fn(&jobvl, &jobvr, &n, a, &lda, wr, wi, &dummy, &one, vr, &ldvr, &query, &lwork, &info, 1, 1);
  checked(info, name);
  lwork = work_size(query);
  std::vector<T> work(lwork);
  fn(&jobvl, &jobvr, &n, a, &lda, wr, wi, &dummy, &one, vr, &ldvr, work.data(), &lwork, &info,
     1, 1);
  return checked(info, name);
}

template <class T, class Fn>
int syevd_impl(Fn fn, char const* name, char jobz, int n, T* a, int lda, T* w) {
  if (n == 0) return 0;
  char uplo = 'L';
  int info = 0, lwork = -1, liwork = -1, iquery = 0;
  T query = 0;
  lda = ld(lda);
  fn(&jobz, &uplo, &n, a, &lda, w, &query, &lwork, &iquery, &liwork, &info, 1, 1);
  checked(info, name);
  lwork = work_size(query);
  liwork = std::max(1, iquery);
  std::vector<T> work(lwork);
  std::vector<int> iwork(liwork);
  fn(&jobz, &uplo, &n, a, &lda, w, work.data(), &lwork, iwork.data(), &liwork, &info, 1, 1);
  return checked(info, name);
}

template <class T, class Fn>
int gelsd_impl(Fn fn, char const* name, int m, int n, int nrhs, T* a, int lda, T* b, int ldb,
               T* s, T rcond, int* rank) {
  if (m == 0 || n == 0 || nrhs == 0) {
    *rank = 0;
    return 0;
  }
  int info = 0, lwork = -1, iquery = 0;
  T query = 0;
  lda = ld(lda), ldb = ld(ldb);
  fn(&m, &n, &nrhs, a, &lda, b, &ldb, s, &rcond, rank, &query, &lwork, &iquery, &info);
  checked(info, name);
  lwork = work_size(query);
  std::vector<T> work(lwork);
  std::vector<int> iwork(std::max(1, iquery));
  fn(&m, &n, &nrhs, a, &lda, b, &ldb, s, &rcond, rank, work.data(), &lwork, iwork.data(), &info);
  return checked(info, name);
}

template <class T, class Fn>
int getri_impl(Fn fn, char const* name, int n, T* a, int lda, int const* ipiv) {
  if (n == 0) return 0;
  int info = 0, lwork = -1;
  T query = 0;
  lda = ld(lda);
  fn(&n, a, &lda, ipiv, &query, &lwork, &info);
  checked(info, name);
  lwork = work_size(query);
  std::vector<T> work(lwork);
  fn(&n, a, &lda, ipiv, work.data(), &lwork, &info);
  return checked(info, name);
}

} // namespace

int gesdd(char jobz, int m, int n, double* a, int lda, double* s, double* u, int ldu,
          double* vt, int ldvt) {
  return gesdd_impl(dgesdd_, "dgesdd", jobz, m, n, a, lda, s, u, ldu, vt, ldvt);
}
int gesdd(char jobz, int m, int n, float* a, int lda, float* s, float* u, int ldu, float* vt,
          int ldvt) {
  return gesdd_impl(sgesdd_, "sgesdd", jobz, m, n, a, lda, s, u, ldu, vt, ldvt);
}

int geev(char jobvr, int n, double* a, int lda, double* wr, double* wi, double* vr, int ldvr) {
  return geev_impl(dgeev_, "dgeev", jobvr, n, a, lda, wr, wi, vr, ldvr);
}
int geev(char jobvr, int n, float* a, int lda, float* wr, float* wi, float* vr, int ldvr) {
  return geev_impl(sgeev_, "sgeev", jobvr, n, a, lda, wr, wi, vr, ldvr);
}

int syevd(char jobz, int n, double* a, int lda, double* w) {
  return syevd_impl(dsyevd_, "dsyevd", jobz, n, a, lda, w);
}
int syevd(char jobz, int n, float* a, int lda, float* w) {
  return syevd_impl(ssyevd_, "ssyevd", jobz, n, a, lda, w);
}

int gesv(int n, int nrhs, double* a, int lda, int* ipiv, double* b, int ldb) {
  if (n == 0 || nrhs == 0) return 0;
  int info = 0;
  lda = ld(lda), ldb = ld(ldb);
  dgesv_(&n, &nrhs, a, &lda, ipiv, b, &ldb, &info);
  return checked(info, "dgesv");
}
int gesv(int n, int nrhs, float* a, int lda, int* ipiv, float* b, int ldb) {
  if (n == 0 || nrhs == 0) return 0;
  int info = 0;
  lda = ld(lda), ldb = ld(ldb);
  sgesv_(&n, &nrhs, a, &lda, ipiv, b, &ldb, &info);
  return checked(info, "sgesv");
}

int gelsd(int m, int n, int nrhs, double* a, int lda, double* b, int ldb, double* s,
          double rcond, int* rank) {
  return gelsd_impl(dgelsd_, "dgelsd", m, n, nrhs, a, lda, b, ldb, s, rcond, rank);
}
int gelsd(int m, int n, int nrhs, float* a, int lda, float* b, int ldb, float* s, float rcond,
          int* rank) {
  return gelsd_impl(sgelsd_, "sgelsd", m, n, nrhs, a, lda, b, ldb, s, rcond, rank);
}

int getrf(int m, int n, double* a, int lda, int* ipiv) {
  if (m == 0 || n == 0) return 0;
  int info = 0;
  lda = ld(lda);
  dgetrf_(&m, &n, a, &lda, ipiv, &info);
  return checked(info, "dgetrf");
}
int getrf(int m, int n, float* a, int lda, int* ipiv) {
  if (m == 0 || n == 0) return 0;
  int info = 0;
  lda = ld(lda);
  sgetrf_(&m, &n, a, &lda, ipiv, &info);
  return checked(info, "sgetrf");
}
int getri(int n, double* a, int lda, int const* ipiv) {
  return getri_impl(dgetri_, "dgetri", n, a, lda, ipiv);
}
int getri(int n, float* a, int lda, int const* ipiv) {
  return getri_impl(sgetri_, "sgetri", n, a, lda, ipiv);
}

} // namespace vw::math::lapack
