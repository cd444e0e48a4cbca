// The optimized block matcher: box-filter cost accumulation, disparities innermost.
//
// For one disparity row dy, a band of output rows is swept top to bottom keeping, for every
// column x and every dx, the column sum of the per-pixel costs over the kernel's rows: one
// row enters and one leaves per step. A horizontal running sum of the column sums gives the
// kernel costs of a whole image row for every dx at once; the cost blur sums the last rows of
// those. Every array is laid out [x][dx], so each inner loop reads contiguous right-image
// pixels against one left pixel and the compiler vectorizes it (AVX2 through
// VW_TARGET_CLONES). Costs are exact integers (BlockMatch.h), so running sums equal the
// reference's fresh sums; unsigned wrap-around is harmless as long as the true sums fit.
//
// The bit-image path (0/1 images, ABS_DIFF) packs the kernel's column of bits under each pixel
// into a word: a column sum is then popcount(left word XOR right word).
//
// Bands of rows run in parallel (vw::parallel_for); each band owns its buffers and writes its
// rows only, so the output is the same for any thread count.
#include <vw/Stereo/BlockMatch.h>

#include <vw/Core/Exception.h>
#include <vw/Core/ThreadPool.h>

#include <atomic>
#include <bit>
#if defined(__x86_64__)
#include <immintrin.h>
#endif
#include <limits>
#include <type_traits>
#include <vector>

namespace vw::stereo::detail {
namespace {
#define VW_BLOCK_MATCH_AVX2_COPY 0
namespace baseline {
#include "BlockMatchEngine.inc"
}  // namespace baseline
#undef VW_BLOCK_MATCH_AVX2_COPY

// The same engine compiled for AVX2 (GCC on x86-64), chosen at run time. Plain target
// pragmas rather than an IFUNC, so it runs under the sanitizers too. No FMA: the NCC costs
// are computed outside (ncc_cost) and every other operation is on integers.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define VW_BLOCK_MATCH_AVX2 1
#pragma GCC push_options
#pragma GCC target("avx2")
#define VW_BLOCK_MATCH_AVX2_COPY 1
namespace avx2 {
#include "BlockMatchEngine.inc"
}  // namespace avx2
#undef VW_BLOCK_MATCH_AVX2_COPY
#pragma GCC pop_options
#else
#define VW_BLOCK_MATCH_AVX2 0
#endif

std::atomic<bool> g_force_baseline{false};
}  // namespace

void set_block_match_baseline(bool force) { g_force_baseline.store(force); }
bool block_match_has_avx2() {
#if VW_BLOCK_MATCH_AVX2
  return __builtin_cpu_supports("avx2");
#else
  return false;
#endif
}

ImageView<PixelMask<Vector2f>> block_match(ImageView<float> const& left, ImageView<float> const& right,
                                           BlockMatchParams const& p) {
  check_block_match_params("OptimizedCorrelator", p);
  check_pair("OptimizedCorrelator", left.cols(), left.rows(), right.cols(), right.rows());
  Geometry const g(left.cols(), left.rows(), p);
  ImageView<PixelMask<Vector2f>> out(left.cols(), left.rows());
  if (g.xlo > g.xhi || g.ylo > g.yhi) return out;  // the window fits nowhere

  bool bits = false;
  if (p.bit_image != BitImageMode::Off && p.type == ABS_DIFF_CORRELATOR && p.kernel.y() <= 64)
    bits = is_zero_one(left, right);
  if (p.bit_image == BitImageMode::On && !bits)
    vw_throw(ArgumentErr() << "OptimizedCorrelator: the bit-image correlator needs ABS_DIFF_CORRELATOR, a kernel at "
                              "most 64 rows high and images of 0 and 1 only (SlogStereoPreprocessingFilter)");

#if VW_BLOCK_MATCH_AVX2
  if (!g_force_baseline.load(std::memory_order_relaxed) && __builtin_cpu_supports("avx2")) {
    avx2::run_engine(left, right, bits, g, p, out);
    return out;
  }
#endif
  baseline::run_engine(left, right, bits, g, p, out);
  return out;
}

}  // namespace vw::stereo::detail
