// What the reference and the optimized block matchers share, so that both compute the same
// function: the parameters, the geometry (which pixels and disparities are candidates), the
// exact integer costs, and the decision (valid or not) at a pixel.
//
// Every cost is an exact integer, so a window sum is the same whatever the order of its terms:
// that is what lets the box-filter accumulator equal the brute-force reference pixel for
// pixel. ABS/SQR/NCC read the preprocessed images quantized to 16-bit fixed point (a common
// power-of-two scale putting the larger image's largest magnitude in [2^14, 2^15]; 8-bit data
// stays exact); NCC's 1 − ncc is a function of integer window sums, rounded to 2^-30; census
// costs are Hamming distances.
//
// Geometry: the kernel covers [x − k/2, x + k − 1 − k/2] (odd k: centred), the cost blur b
// adds [−b/2, b − 1 − b/2] around it. A pixel is correlated only where its whole combined
// window lies inside the left image, and a disparity is a candidate only where the window
// shifted by it lies inside the right image. Scan order is dy, then dx, ascending; the first
// minimum wins ties.
#ifndef VW_STEREO_BLOCKMATCH_H
#define VW_STEREO_BLOCKMATCH_H

#include <vw/Core/Exception.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/PixelTypeInfo.h>
#include <vw/Image/PixelMask.h>
#include <vw/Math/BBox.h>
#include <vw/Math/Vector.h>
#include <vw/Stereo/Correlate.h>

#include <algorithm>

namespace vw::stereo::detail {

/// Whether the bit-image (packed XOR + popcount) path runs: Auto takes it for ABS_DIFF on
/// images holding only 0 and 1; On requires it (ArgumentErr otherwise); Off never.
enum class BitImageMode { Auto, On, Off };

struct BlockMatchParams {
  BBox2i search;                 ///< dx ∈ [min.x, max.x], dy ∈ [min.y, max.y], both ends inclusive
  Vector2i kernel{9, 9};
  int cost_blur = 1;             ///< box side over which each cost slice is summed (1 = none)
  CorrelatorType type = ABS_DIFF_CORRELATOR;
  double score_thr = 1;          ///< keep iff best non-adjacent cost > score_thr × best (≤ 1: off)
  Vector2i census_window{3, 3};  ///< the census and ternary census code window
  float ternary_epsilon = 0;     ///< the ternary census "similar" band
  int threads = 0;               ///< 0: Thread::default_num_threads()
  BitImageMode bit_image = BitImageMode::Auto;
};

/// ArgumentErr naming `what` on an empty kernel, blur < 1, an inverted search range, an unknown
/// cost type, or a census window Census.h rejects.
void check_block_match_params(char const* what, BlockMatchParams const& p);
/// ArgumentErr unless both images have the same, non-empty size.
void check_pair(char const* what, int32 lcols, int32 lrows, int32 rcols, int32 rrows);

/// ArgumentErr unless both views have single-channel pixels.
template <class L, class R> void check_single_channel(char const* what) {
  constexpr std::size_t lc = PixelNumChannels_v<typename L::pixel_type>, rc = PixelNumChannels_v<typename R::pixel_type>;
  if constexpr (lc != 1 || rc != 1)
    vw_throw(ArgumentErr() << what << ": the images must have one channel (got " << lc << " and " << rc << ")");
}

inline int32 window_before(int32 k) { return k / 2; }
inline int32 window_after(int32 k) { return k - 1 - k / 2; }

/// The candidate sets. lo/hi: the rows and columns where the combined window fits.
struct Geometry {
  int32 cols, rows;
  int32 dx0, dx1, dy0, dy1;
  int32 kx0, kx1, ky0, ky1;  // kernel extent before/after the pixel
  int32 bx0, bx1, by0, by1;  // blur extent
  int32 xlo, xhi, ylo, yhi;  // correlated pixels (inclusive)
  Geometry(int32 cols, int32 rows, BlockMatchParams const& p);
  int32 nx() const { return dx1 - dx0 + 1; }
  int32 ny() const { return dy1 - dy0 + 1; }
  // Candidate disparities at a pixel (inclusive; empty when lo > hi).
  int32 dx_lo(int32 x) const { return std::max(dx0, xlo - x); }
  int32 dx_hi(int32 x) const { return std::min(dx1, xhi - x); }
  int32 dy_lo(int32 y) const { return std::max(dy0, ylo - y); }
  int32 dy_hi(int32 y) const { return std::min(dy1, yhi - y); }
};

/// The images a cost type reads, prepared from the preprocessed pair: quantized values
/// (ABS, SQR, NCC), or census codes (CENSUS, TERNARY_CENSUS).
struct PreparedPair {
  ImageView<int32> left, right;
  ImageView<uint64> left_code, right_code;
};
PreparedPair prepare_pair(ImageView<float> const& left, ImageView<float> const& right, BlockMatchParams const& p);

/// The exact per-pixel cost for ABS/SQR/census; NCC's per-pixel term is the product l·r.
inline int64 pixel_term(CorrelatorType type, PreparedPair const& pp, int32 xl, int32 yl, int32 xr, int32 yr) {
  switch (type) {
    case ABS_DIFF_CORRELATOR: return std::abs(int64(pp.left(xl, yl)) - pp.right(xr, yr));
    case SQR_DIFF_CORRELATOR: {
      int64 const d = int64(pp.left(xl, yl)) - pp.right(xr, yr);
      return d * d;
    }
    case NORM_XCORR_CORRELATOR: return int64(pp.left(xl, yl)) * pp.right(xr, yr);
    default: return std::popcount(pp.left_code(xl, yl) ^ pp.right_code(xr, yr));
  }
}

/// 1 − ncc in units of 2^-30, from n and the window sums Σlr, Σl, Σl², Σr, Σr² (exact
/// integers). A flat window (zero variance) correlates with nothing: cost 2^30.
int64 ncc_cost(int64 n, int64 slr, int64 sl, int64 sl2, int64 sr, int64 sr2);

/// The decision at a pixel from its best and worst costs and the best cost among candidates
/// not adjacent to the best (has_alt false when there is none).
inline bool keep_match(int64 best, int64 worst, bool has_alt, int64 alt, double score_thr) {
  if (best == worst) return false;
  // Strict, so that two perfect matches (both costs 0) are ambiguous too.
  if (score_thr > 1 && has_alt) return double(alt) > score_thr * double(best);
  return true;
}

/// The optimized matcher, one direction (left to right), over prepared preprocessed images.
ImageView<PixelMask<Vector2f>> block_match(ImageView<float> const& left, ImageView<float> const& right,
                                           BlockMatchParams const& p);
/// Tests: run the baseline copy of the engine even where AVX2 is there (false: the best).
void set_block_match_baseline(bool force);
/// Whether block_match runs its AVX2 copy on this CPU (when not forced to the baseline).
bool block_match_has_avx2();
/// The brute-force oracle, one direction.
ImageView<PixelMask<Vector2f>> reference_block_match(ImageView<float> const& left, ImageView<float> const& right,
                                                     BlockMatchParams const& p);

/// True when every pixel of both images is 0 or 1 (the bit-image path's input).
bool is_zero_one(ImageView<float> const& left, ImageView<float> const& right);

/// Both directions, the left/right check (xcorr_thr < 0: off), then the masks (null: none):
/// invalid where lmask is 0 or the matched right pixel is outside rmask's non-zero pixels.
/// `matcher` is block_match or reference_block_match.
using MatcherFn = ImageView<PixelMask<Vector2f>> (*)(ImageView<float> const&, ImageView<float> const&,
                                                     BlockMatchParams const&);
ImageView<PixelMask<Vector2f>> correlate_pair(MatcherFn matcher, ImageView<float> const& left,
                                              ImageView<float> const& right, BlockMatchParams const& p,
                                              double xcorr_thr, ImageView<uint8> const* lmask,
                                              ImageView<uint8> const* rmask);

/// A mask view's first channel as uint8: 1 where non-zero (valid), 0 elsewhere.
template <ImageViewConcept V> ImageView<uint8> mask_uint8(V const& view) {
  ImageView<float> const g = gray_float(view);
  ImageView<uint8> out(g.cols(), g.rows());
  for (int32 y = 0; y < g.rows(); ++y)
    for (int32 x = 0; x < g.cols(); ++x) out(x, y) = g(x, y) != 0 ? 1 : 0;
  return out;
}

/// The calls ReferenceCorrelator and OptimizedCorrelator share: check the inputs, run the
/// preprocessing filter, hand the result to Derived's compiled correlate(). Derived names
/// itself for messages with `static constexpr char const* kName`.
template <class Derived> class BlockCorrelatorCalls {
 public:
  /// Correlates two equal-size single-channel images after `preproc` (a Correlate.h filter).
  template <ImageViewConcept L, ImageViewConcept R, class PreprocT>
  ImageView<PixelMask<Vector2f>> operator()(L const& left, R const& right, PreprocT const& preproc) const {
    check_inputs(left, right);
    return self().correlate(preproc(left), preproc(right), nullptr, nullptr);
  }
  /// The same with masks (non-zero = valid): a disparity is invalid where the left mask is 0 or
  /// the matched right pixel's mask is 0. Masks must have the images' size.
  template <ImageViewConcept L, ImageViewConcept R, ImageViewConcept LM, ImageViewConcept RM, class PreprocT>
  ImageView<PixelMask<Vector2f>> operator()(L const& left, R const& right, LM const& left_mask, RM const& right_mask,
                                            PreprocT const& preproc) const {
    check_inputs(left, right);
    ImageView<uint8> const lm = mask_uint8(left_mask), rm = mask_uint8(right_mask);
    return self().correlate(preproc(left), preproc(right), &lm, &rm);
  }

 private:
  Derived const& self() const { return static_cast<Derived const&>(*this); }
  template <class L, class R> static void check_inputs(L const& left, R const& right) {
    check_single_channel<L, R>(Derived::kName);
    check_pair(Derived::kName, left.cols(), left.rows(), right.cols(), right.rows());
  }
};

}  // namespace vw::stereo::detail

#endif  // VW_STEREO_BLOCKMATCH_H
