// The FFTW side of <vw/Image/FFT.h>: a process-wide cache of plans (made under one mutex,
// FFTW's planner not being thread-safe; executed concurrently through FFTW's new-array
// execute functions, which are), the raw transforms, and overlap-save convolution.
#include <vw/Image/FFT.h>

#include <vw/Core/ScratchArena.h>
#include <vw/Core/Thread.h>
#include <vw/Core/ThreadPool.h>

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <mutex>
#include <new>
#include <tuple>
#include <vector>

namespace vw {

int32 fft_good_size(int32 n) {
  if (n <= 1) return 1;
  int64 best = std::numeric_limits<int64>::max();
  for (int64 a = 1; a < best; a *= 2)
    for (int64 b = a; b < best; b *= 3)
      for (int64 c = b; c < best; c *= 5)
        for (int64 d = c; d < best; d *= 7)
          if (d >= n) {
            best = d;
            break;
          }
  if (best > std::numeric_limits<int32>::max())
    vw_throw(ArgumentErr() << "fft_good_size: no 7-smooth 32-bit length reaches " << n);
  return int32(best);
}

namespace detail {
namespace {

// ---- FFTW in float and double behind one interface ------------------------------------

template <class T> struct Fftw;
template <> struct Fftw<float> {
  using plan = fftwf_plan;
  using cpx = fftwf_complex;
  static plan c2c(int r, int c, cpx* in, cpx* out, int sign, unsigned f) { return fftwf_plan_dft_2d(r, c, in, out, sign, f); }
  static plan r2c(int r, int c, float* in, cpx* out, unsigned f) { return fftwf_plan_dft_r2c_2d(r, c, in, out, f); }
  static plan c2r(int r, int c, cpx* in, float* out, unsigned f) { return fftwf_plan_dft_c2r_2d(r, c, in, out, f); }
  static plan many_c2c(int rank, int const* n, int count, cpx* in, cpx* out, int stride, int dist, int ostride, int odist, int sign, unsigned f) {
    return fftwf_plan_many_dft(rank, n, count, in, nullptr, stride, dist, out, nullptr, ostride, odist, sign, f);
  }
  static plan many_r2c(int rank, int const* n, int count, float* in, int idist, cpx* out, int const* onembed, int odist, unsigned f) {
    return fftwf_plan_many_dft_r2c(rank, n, count, in, nullptr, 1, idist, out, onembed, 1, odist, f);
  }
  static plan many_c2r(int rank, int const* n, int count, cpx* in, int idist, float* out, int odist, unsigned f) {
    return fftwf_plan_many_dft_c2r(rank, n, count, in, nullptr, 1, idist, out, nullptr, 1, odist, f);
  }
  static void run(plan p, cpx* in, cpx* out) { fftwf_execute_dft(p, in, out); }
  static void run(plan p, float* in, cpx* out) { fftwf_execute_dft_r2c(p, in, out); }
  static void run(plan p, cpx* in, float* out) { fftwf_execute_dft_c2r(p, in, out); }
  static void destroy(plan p) { fftwf_destroy_plan(p); }
  static bool aligned(void const* p) { return fftwf_alignment_of(static_cast<float*>(const_cast<void*>(p))) == 0; }
};
template <> struct Fftw<double> {
  using plan = fftw_plan;
  using cpx = fftw_complex;
  static plan c2c(int r, int c, cpx* in, cpx* out, int sign, unsigned f) { return fftw_plan_dft_2d(r, c, in, out, sign, f); }
  static plan r2c(int r, int c, double* in, cpx* out, unsigned f) { return fftw_plan_dft_r2c_2d(r, c, in, out, f); }
  static plan c2r(int r, int c, cpx* in, double* out, unsigned f) { return fftw_plan_dft_c2r_2d(r, c, in, out, f); }
  static plan many_c2c(int rank, int const* n, int count, cpx* in, cpx* out, int stride, int dist, int ostride, int odist, int sign, unsigned f) {
    return fftw_plan_many_dft(rank, n, count, in, nullptr, stride, dist, out, nullptr, ostride, odist, sign, f);
  }
  static plan many_r2c(int rank, int const* n, int count, double* in, int idist, cpx* out, int const* onembed, int odist, unsigned f) {
    return fftw_plan_many_dft_r2c(rank, n, count, in, nullptr, 1, idist, out, onembed, 1, odist, f);
  }
  static plan many_c2r(int rank, int const* n, int count, cpx* in, int idist, double* out, int odist, unsigned f) {
    return fftw_plan_many_dft_c2r(rank, n, count, in, nullptr, 1, idist, out, nullptr, 1, odist, f);
  }
  static void run(plan p, cpx* in, cpx* out) { fftw_execute_dft(p, in, out); }
  static void run(plan p, double* in, cpx* out) { fftw_execute_dft_r2c(p, in, out); }
  static void run(plan p, cpx* in, double* out) { fftw_execute_dft_c2r(p, in, out); }
  static void destroy(plan p) { fftw_destroy_plan(p); }
  static bool aligned(void const* p) { return fftw_alignment_of(static_cast<double*>(const_cast<void*>(p))) == 0; }
};

template <class T> typename Fftw<T>::cpx* as_fftw(std::complex<T>* p) {
  return reinterpret_cast<typename Fftw<T>::cpx*>(p);  // same layout, guaranteed by both
}

/// The one lock around FFTW's planner (and plan destruction), for both precisions.
std::mutex& planner_mutex() {
  static std::mutex mutex;
  return mutex;
}

/// 64-byte aligned memory (aligned for every SIMD width FFTW uses).
template <class T> struct AlignedArray {
  T* data = nullptr;
  std::size_t size = 0;
  AlignedArray() = default;
  explicit AlignedArray(std::size_t n) { resize(n); }
  AlignedArray(AlignedArray const&) = delete;
  AlignedArray& operator=(AlignedArray const&) = delete;
  ~AlignedArray() { release(); }
  void resize(std::size_t n) {  // grows only; contents are not kept
    if (n <= size) return;
    release();
    data = static_cast<T*>(::operator new(n * sizeof(T), std::align_val_t(64)));
    size = n;
  }
  void release() {
    if (data) ::operator delete(data, std::align_val_t(64));
    data = nullptr;
    size = 0;
  }
};

/// What a plan does. The 2-D kinds are out of place over cols x rows. The batched 1-D kinds
/// (for the threaded transforms) run over `count` rows of an array `cols` values wide (out of
/// place) or `count` columns of `rows` values of an array `cols` wide (in place).
enum class Kind : int { forward, backward, r2c, c2r, rows_forward, rows_backward, rows_r2c, rows_c2r, cols_forward, cols_backward };

/// A plan, destroyed under the planner lock when its last user lets go.
template <class T> struct Plan {
  typename Fftw<T>::plan plan;
  explicit Plan(typename Fftw<T>::plan p) : plan(p) {}
  Plan(Plan const&) = delete;
  Plan& operator=(Plan const&) = delete;
  ~Plan() {
    std::lock_guard<std::mutex> lock(planner_mutex());
    Fftw<T>::destroy(plan);
  }
};

/// The cached plan of a kind for the arrays in and out (FFTW_ESTIMATE planning leaves them
/// untouched). FFTW's new-array execute needs arrays of the alignment the plan was made for,
/// so aligned and unaligned arrays get different plans.
template <class T>
std::shared_ptr<Plan<T>> plan_for(Kind kind, int32 cols, int32 rows, int32 count, void* in, void* out) {
  using Key = std::tuple<int, int32, int32, int32, bool, bool>;
  static auto& cache = *new std::map<Key, std::shared_ptr<Plan<T>>>();  // never destroyed: plans
                                                                        // may run until exit
  constexpr std::size_t max_plans = 64;
  bool const aligned = Fftw<T>::aligned(in) && Fftw<T>::aligned(out);
  Key const key(int(kind), cols, rows, count, aligned, in == out);
  std::shared_ptr<Plan<T>> evicted;  // destroyed after the lock is released
  std::unique_lock<std::mutex> lock(planner_mutex());
  if (auto it = cache.find(key); it != cache.end()) return it->second;
  unsigned const flags = FFTW_ESTIMATE | (aligned ? 0u : FFTW_UNALIGNED);
  using cpx = typename Fftw<T>::cpx;
  auto* const ci = static_cast<cpx*>(in);
  auto* const co = static_cast<cpx*>(out);
  auto* const ri = static_cast<T*>(in);
  auto* const ro = static_cast<T*>(out);
  int const n_cols[] = {cols}, n_rows[] = {rows};
  int const half = cols / 2 + 1;
  typename Fftw<T>::plan plan = nullptr;
  switch (kind) {
    case Kind::forward: plan = Fftw<T>::c2c(rows, cols, ci, co, FFTW_FORWARD, flags); break;
    case Kind::backward: plan = Fftw<T>::c2c(rows, cols, ci, co, FFTW_BACKWARD, flags); break;
    case Kind::r2c: {  // count: the output's row stride (0: the half spectrum's width)
      int const n2[] = {rows, cols}, onembed[] = {rows, count ? count : half};
      plan = Fftw<T>::many_r2c(2, n2, 1, ri, 0, co, onembed, 0, flags);
      break;
    }
    case Kind::c2r: plan = Fftw<T>::c2r(rows, cols, ci, ro, flags | FFTW_DESTROY_INPUT); break;
    case Kind::rows_forward:
    case Kind::rows_backward:
      plan = Fftw<T>::many_c2c(1, n_cols, count, ci, co, 1, cols, 1, cols,
                               kind == Kind::rows_forward ? FFTW_FORWARD : FFTW_BACKWARD, flags);
      break;
    case Kind::rows_r2c:  // rows: the output's row stride (0: the half spectrum's width)
      plan = Fftw<T>::many_r2c(1, n_cols, count, ri, cols, co, nullptr, rows ? rows : half, flags);
      break;
    case Kind::rows_c2r: plan = Fftw<T>::many_c2r(1, n_cols, count, ci, half, ro, cols, flags | FFTW_DESTROY_INPUT); break;
    case Kind::cols_forward:
    case Kind::cols_backward:
      plan = Fftw<T>::many_c2c(1, n_rows, count, ci, co, cols, 1, cols, 1,
                               kind == Kind::cols_forward ? FFTW_FORWARD : FFTW_BACKWARD, flags);
      break;
  }
  if (!plan) vw_throw(LogicErr() << "FFTW could not plan a " << cols << "x" << rows << " transform");
  if (cache.size() >= max_plans) {
    evicted = std::move(cache.begin()->second);
    cache.erase(cache.begin());
  }
  auto made = std::make_shared<Plan<T>>(plan);
  cache.emplace(key, made);
  lock.unlock();
  return made;
}

template <class T> void check_size(char const* what, int32 cols, int32 rows) {
  if (cols < 1 || rows < 1) vw_throw(ArgumentErr() << what << ": empty " << cols << "x" << rows << " transform");
}

// ---- Overlap-save convolution -------------------------------------------------------------

/// Relative cost of the FFT work per value of a block beyond the log2 term: the copies in
/// and out, the zero padding and the product with the kernel spectrum.
constexpr double block_overhead = 3.0;

/// Block sizes of the FFTs (per dimension) to try for an output of `out` values and a kernel
/// of `k`: about 15% apart, from just above the kernel to one block for the whole output.
std::vector<int32> block_candidates(int32 out, int32 k) {
  int32 const whole = fft_good_size(out + k - 1);
  int32 const cap = std::max(fft_good_size(2 * k), int32(8192));
  std::vector<int32> c;
  for (double m = k + 1; m < whole && m <= cap; m *= 1.15) c.push_back(fft_good_size(int32(m)));
  if (whole <= cap || c.empty()) c.push_back(std::min(whole, std::max(cap, fft_good_size(k + 1))));
  std::sort(c.begin(), c.end());
  c.erase(std::unique(c.begin(), c.end()), c.end());
  return c;
}

struct BlockChoice {
  int32 nx = 0, ny = 0;
  double cost = 0;  // in units of "one value through one log2 stage"
};

/// The FFT block size that minimizes the work of convolving out_cols x out_rows outputs.
BlockChoice choose_blocks(int32 out_cols, int32 out_rows, int32 kc, int32 kr) {
  BlockChoice best;
  best.cost = std::numeric_limits<double>::infinity();
  for (int32 nx : block_candidates(out_cols, kc))
    for (int32 ny : block_candidates(out_rows, kr)) {
      double const n = double(nx) * ny;
      if (n > double(1 << 24)) continue;  // 64 MiB of complex floats per block at most
      double const blocks = std::ceil(double(out_cols) / (nx - kc + 1)) * std::ceil(double(out_rows) / (ny - kr + 1));
      double const cost = blocks * n * (std::log2(n) + block_overhead);
      if (cost < best.cost) best = {nx, ny, cost};
    }
  if (best.nx == 0) {  // a kernel too large for the cap: one block anyway
    best.nx = fft_good_size(out_cols + kc - 1);
    best.ny = fft_good_size(out_rows + kr - 1);
    double const n = double(best.nx) * best.ny;
    best.cost = n * (std::log2(n) + block_overhead);
  }
  return best;
}

} // namespace

namespace {

/// Threads for a transform of n values: below 2^18 values one (threads would cost more
/// than they save), else the default count.
int transform_threads(std::size_t n) { return n < (std::size_t(1) << 18) ? 1 : Thread::default_num_threads(); }

/// body(first, count) over [first, first + count) chunks of [0, total), in parallel: equal
/// chunks whose size is a multiple of `multiple` (so each chunk's start keeps the alignment
/// of the array), the last one shorter. Equal chunks share one plan.
template <class F> void in_chunks(int32 total, int threads, int32 multiple, F const& body) {
  int32 const chunks = std::min<int32>(total, 4 * threads);
  int32 size = (total + chunks - 1) / chunks;
  size = (size + multiple - 1) / multiple * multiple;
  int32 const n = (total + size - 1) / size;
  auto chunk = [&](std::size_t i) {
    int32 const first = int32(i) * size;
    body(first, std::min(size, total - first));
  };
  vw::parallel_for(std::size_t(n), chunk, threads);
}

/// Columns per chunk so that chunks start 64 bytes apart.
template <class T> constexpr int32 column_multiple = int32(64 / sizeof(std::complex<T>));

} // namespace

/// dst (rows x cols) = the transpose of src (cols x rows), in 32x32 blocks, in parallel.
template <class T>
void transpose(std::complex<T> const* src, std::complex<T>* dst, int32 cols, int32 rows, int threads) {
  constexpr int32 b = 32;
  in_chunks((rows + b - 1) / b, threads, 1, [&](int32 first, int32 count) {
    for (int32 y0 = first * b; y0 < std::min(rows, (first + count) * b); y0 += b)
      for (int32 x0 = 0; x0 < cols; x0 += b)
        for (int32 y = y0; y < std::min(rows, y0 + b); ++y)
          for (int32 x = x0; x < std::min(cols, x0 + b); ++x)
            dst[std::size_t(x) * rows + y] = src[std::size_t(y) * cols + x];
  });
}

/// count 1-D transforms of length n over contiguous rows, in -> out (which may be in), in
/// parallel bands.
template <class T>
void row_transforms(std::complex<T>* in, std::complex<T>* out, int32 n, int32 count, bool inverse, int threads) {
  in_chunks(count, threads, 1, [&](int32 first, int32 k) {
    std::complex<T>* const a = in + std::size_t(first) * n;
    std::complex<T>* const b = out + std::size_t(first) * n;
    auto const plan = plan_for<T>(inverse ? Kind::rows_backward : Kind::rows_forward, n, 0, k, a, b);
    Fftw<T>::run(plan->plan, as_fftw(a), as_fftw(b));
  });
}

template <class T>
void dft_c2c(std::complex<T> const* in_const, std::complex<T>* out, int32 cols, int32 rows, bool inverse) {
  check_size<T>("fft", cols, rows);
  // FFTW leaves the input of an out-of-place complex transform alone; its API is not const.
  auto* const in = const_cast<std::complex<T>*>(in_const);
  std::size_t const n = std::size_t(cols) * rows;
  if (n < (std::size_t(1) << 18) || rows < 2 || cols < 2) {
    auto const plan = plan_for<T>(inverse ? Kind::backward : Kind::forward, cols, rows, 0, in, out);
    Fftw<T>::run(plan->plan, as_fftw(in), as_fftw(out));
    return;
  }
  // Large: row transforms, transpose, row transforms, transpose back. Every FFT then runs
  // over contiguous memory (FFTW_ESTIMATE's 2-D plans and strided column passes are several
  // times slower at power-of-two sizes, whose column stride thrashes the cache), and the
  // bands run in parallel.
  int const threads = transform_threads(n);
  ImageView<std::complex<T>> columns(rows, cols);  // the transposed image, rows x cols
  row_transforms<T>(in, out, cols, rows, inverse, threads);
  transpose<T>(out, columns.data(), cols, rows, threads);
  row_transforms<T>(columns.data(), columns.data(), rows, cols, inverse, threads);
  transpose<T>(columns.data(), out, rows, cols, threads);
}

/// The half spectrum of real input into out, whose rows are out_stride values apart.
template <class T> void r2c_strided(T const* in_const, std::complex<T>* out, int32 cols, int32 rows, int32 out_stride) {
  T* const in = const_cast<T*>(in_const);  // out-of-place r2c leaves its input alone
  int const threads = transform_threads(std::size_t(cols) * rows);
  int32 const half = cols / 2 + 1;
  int32 const stride_key = out_stride == half ? 0 : out_stride;
  if (threads == 1 || rows < 2 || cols < 2) {
    auto const plan = plan_for<T>(Kind::r2c, cols, rows, stride_key, in, out);
    Fftw<T>::run(plan->plan, in, as_fftw(out));
    return;
  }
  in_chunks(rows, threads, 1, [&](int32 first, int32 count) {
    T* const a = in + std::size_t(first) * cols;
    std::complex<T>* const b = out + std::size_t(first) * out_stride;
    auto const plan = plan_for<T>(Kind::rows_r2c, cols, stride_key, count, a, b);
    Fftw<T>::run(plan->plan, a, as_fftw(b));
  });
  in_chunks(half, threads, column_multiple<T>, [&](int32 first, int32 count) {
    std::complex<T>* const a = out + first;
    auto const plan = plan_for<T>(Kind::cols_forward, out_stride, rows, count, a, a);
    Fftw<T>::run(plan->plan, as_fftw(a), as_fftw(a));
  });
}

template <class T> void dft_r2c(T const* in, std::complex<T>* out, int32 cols, int32 rows) {
  check_size<T>("rfft", cols, rows);
  r2c_strided(in, out, cols, rows, cols / 2 + 1);
}

template <class T> void dft_r2c_full(T const* in, std::complex<T>* out, int32 cols, int32 rows) {
  check_size<T>("fft", cols, rows);
  int32 const half = cols / 2 + 1;
  // The half spectrum apart, then mirrored: transforming straight into the wider rows of out
  // would give the column FFTs a power-of-two stride for power-of-two sizes (cache thrashing).
  // An ImageView, not a plain allocation: its huge pages make first touch cheap.
  ImageView<std::complex<T>> spectrum(half, rows);
  r2c_strided(in, spectrum.data(), cols, rows, half);
  // X(u, v) = conj(X(cols - u, rows - v)) for the columns the half spectrum leaves out.
  int const threads = transform_threads(std::size_t(cols) * rows);
  in_chunks(rows, threads, 1, [&](int32 first, int32 count) {
    for (int32 v = first; v < first + count; ++v) {
      std::complex<T>* const row = out + std::size_t(v) * cols;
      std::copy_n(&spectrum(0, v), half, row);
      std::complex<T> const* const mirror = &spectrum(0, v == 0 ? 0 : rows - v);
      for (int32 u = half; u < cols; ++u) row[u] = std::conj(mirror[cols - u]);
    }
  });
}

template <class T> void dft_c2r(std::complex<T> const* in, T* out, int32 cols, int32 rows) {
  check_size<T>("irfft", cols, rows);
  // The complex-to-real transform overwrites its input: work on a copy.
  int32 const half = cols / 2 + 1;
  std::size_t const n = std::size_t(half) * std::size_t(rows);
  ImageView<std::complex<T>> copy_image(half, rows);
  struct { std::complex<T>* data; } copy{copy_image.data()};
  std::copy_n(in, n, copy.data);
  int const threads = transform_threads(std::size_t(cols) * rows);
  if (threads == 1 || rows < 2 || cols < 2) {
    auto const plan = plan_for<T>(Kind::c2r, cols, rows, 0, copy.data, out);
    Fftw<T>::run(plan->plan, as_fftw(copy.data), out);
    return;
  }
  in_chunks(half, threads, column_multiple<T>, [&](int32 first, int32 count) {
    std::complex<T>* const a = copy.data + first;
    auto const plan = plan_for<T>(Kind::cols_backward, half, rows, count, a, a);
    Fftw<T>::run(plan->plan, as_fftw(a), as_fftw(a));
  });
  in_chunks(rows, threads, 1, [&](int32 first, int32 count) {
    std::complex<T>* const a = copy.data + std::size_t(first) * half;
    T* const b = out + std::size_t(first) * cols;
    auto const plan = plan_for<T>(Kind::rows_c2r, cols, 0, count, a, b);
    Fftw<T>::run(plan->plan, as_fftw(a), b);
  });
}

template <class T> struct FftKernel<T>::Impl {
  ImageView<T> kernel;
  std::mutex mutex;
  /// Spectrum of the kernel zero-padded to nx x ny, times 1 / (nx * ny), per (nx, ny).
  std::map<std::pair<int32, int32>, std::shared_ptr<AlignedArray<std::complex<T>> const>> spectra;

  std::shared_ptr<AlignedArray<std::complex<T>> const> spectrum(int32 nx, int32 ny) {
    std::lock_guard<std::mutex> lock(mutex);
    auto const key = std::make_pair(nx, ny);
    if (auto it = spectra.find(key); it != spectra.end()) return it->second;
    AlignedArray<T> padded(std::size_t(nx) * ny);
    std::fill_n(padded.data, std::size_t(nx) * ny, T(0));
    T const scale = T(1) / (T(nx) * T(ny));
    for (int32 v = 0; v < kernel.rows(); ++v)
      for (int32 u = 0; u < kernel.cols(); ++u) padded.data[std::size_t(v) * nx + u] = kernel(u, v) * scale;
    auto s = std::make_shared<AlignedArray<std::complex<T>>>(std::size_t(nx / 2 + 1) * ny);
    dft_r2c<T>(padded.data, s->data, nx, ny);
    if (spectra.size() >= 16) spectra.erase(spectra.begin());  // users keep theirs alive
    spectra.emplace(key, s);
    return s;
  }
};

template <class T> FftKernel<T>::FftKernel(ImageView<T> const& kernel) : m_impl(std::make_shared<Impl>()) {
  if (kernel.cols() < 1 || kernel.rows() < 1 || kernel.planes() != 1)
    vw_throw(ArgumentErr() << "FFT convolution: the kernel must be a non-empty single-plane image, not "
                           << kernel.cols() << "x" << kernel.rows() << "x" << kernel.planes());
  m_impl->kernel = ImageView<T>(kernel.cols(), kernel.rows());
  std::copy(kernel.begin(), kernel.end(), m_impl->kernel.begin());
}

template <class T> int32 FftKernel<T>::cols() const { return m_impl->kernel.cols(); }
template <class T> int32 FftKernel<T>::rows() const { return m_impl->kernel.rows(); }

template <class T>
void FftKernel<T>::convolve(T const* in, std::ptrdiff_t in_stride, T* out, std::ptrdiff_t out_stride,
                            int32 out_cols, int32 out_rows) const {
  if (out_cols <= 0 || out_rows <= 0) return;
  int32 const kc = cols(), kr = rows();
  BlockChoice const block = choose_blocks(out_cols, out_rows, kc, kr);
  int32 const nx = block.nx, ny = block.ny, hx = nx / 2 + 1;
  int32 const step_x = nx - kc + 1, step_y = ny - kr + 1;  // valid outputs per block
  auto const spectrum = m_impl->spectrum(nx, ny);
  // The work arrays, from the thread's scratch arena (64-byte aligned, reused tile after tile).
  ScratchArray<T> const work_real(std::size_t(nx) * ny);
  ScratchArray<std::complex<T>> const work_freq(std::size_t(hx) * ny);
  T* const real = work_real.data();
  std::complex<T>* const freq = work_freq.data();
  auto const forward = plan_for<T>(Kind::r2c, nx, ny, 0, real, freq);
  auto const backward = plan_for<T>(Kind::c2r, nx, ny, 0, freq, real);
  std::complex<T> const* const k = spectrum->data;
  std::size_t const nfreq = std::size_t(hx) * ny;
  for (int32 by = 0; by < out_rows; by += step_y) {
    int32 const bh = std::min(step_y, out_rows - by), in_rows = bh + kr - 1;
    for (int32 bx = 0; bx < out_cols; bx += step_x) {
      int32 const bw = std::min(step_x, out_cols - bx), in_cols = bw + kc - 1;
      // The block's input at the top left, zeros around it (any finite value would do: the
      // circular wrap only reaches outputs that are not kept).
      for (int32 j = 0; j < in_rows; ++j) {
        T* row = real + std::size_t(j) * nx;
        std::memcpy(row, in + (by + j) * in_stride + bx, sizeof(T) * std::size_t(in_cols));
        std::fill(row + in_cols, row + nx, T(0));
      }
      std::fill(real + std::size_t(in_rows) * nx, real + std::size_t(ny) * nx, T(0));
      Fftw<T>::run(forward->plan, real, as_fftw(freq));
      for (std::size_t i = 0; i < nfreq; ++i) freq[i] *= k[i];
      Fftw<T>::run(backward->plan, as_fftw(freq), real);
      // Circular output r[n] for n >= k - 1 is the linear convolution at output n - (k - 1).
      for (int32 j = 0; j < bh; ++j)
        std::memcpy(out + (by + j) * out_stride + bx, real + std::size_t(j + kr - 1) * nx + (kc - 1),
                    sizeof(T) * std::size_t(bw));
    }
  }
}

double fft_convolution_cost(int32 kernel_cols, int32 kernel_rows, int32 tile_cols, int32 tile_rows) {
  return choose_blocks(tile_cols, tile_rows, kernel_cols, kernel_rows).cost;
}

template void dft_c2c<float>(std::complex<float> const*, std::complex<float>*, int32, int32, bool);
template void dft_c2c<double>(std::complex<double> const*, std::complex<double>*, int32, int32, bool);
template void dft_r2c<float>(float const*, std::complex<float>*, int32, int32);
template void dft_r2c<double>(double const*, std::complex<double>*, int32, int32);
template void dft_r2c_full<float>(float const*, std::complex<float>*, int32, int32);
template void dft_r2c_full<double>(double const*, std::complex<double>*, int32, int32);
template void dft_c2r<float>(std::complex<float> const*, float*, int32, int32);
template void dft_c2r<double>(std::complex<double> const*, double*, int32, int32);
template class FftKernel<float>;
template class FftKernel<double>;

} // namespace detail

// Calibration (bench/Image/BenchFFT.cc, see its header): nanoseconds per kernel tap per
// output pixel of a vectorized spatial loop, and per "value through one log2 stage" of the
// FFT route (choose_blocks' cost unit), single-threaded, float, 2048x2048 in 32-row tiles.
// Measured on the 2-core AVX2 build machine (loaded): spatial 0.066-0.089 ns per tap, FFT
// 0.67-1.12 ns per unit for 63x63 ... 15x15 kernels; only their ratio matters. The crossover
// for full-width 32-row tiles is then between 15x15 (spatial faster) and 31x31 (FFT faster).
namespace {
constexpr double spatial_ns_per_tap = 0.08;
constexpr double fft_ns_per_unit = 0.95;
} // namespace

bool fft_convolution_is_faster(int32 kernel_cols, int32 kernel_rows, int32 tile_cols, int32 tile_rows) {
  if (kernel_cols < 1 || kernel_rows < 1 || tile_cols < 1 || tile_rows < 1) return false;
  double const spatial = spatial_ns_per_tap * double(kernel_cols) * kernel_rows * double(tile_cols) * tile_rows;
  double const fft = fft_ns_per_unit * detail::fft_convolution_cost(kernel_cols, kernel_rows, tile_cols, tile_rows);
  return fft < spatial;
}

} // namespace vw
