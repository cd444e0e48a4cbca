// The optimized block correlator (guide §12.2): box-filter cost accumulation, with output
// identical to ReferenceCorrelator's pixel for pixel.
//
//   OptimizedCorrelator corr(BBox2i(-223, 0, 223, 0), Vector2i(9, 7), 1.0f, 1.3f, 1, CENSUS_CORRELATOR);
//   ImageView<PixelMask<Vector2f>> d = corr(left, right, NullStereoPreprocessingFilter());
//
// The search range is inclusive at both ends (BBox2i(-50, -50, 100, 100) searches
// [−50, 50]²); the result has left(x, y) + d = right(x + dx, y + dy), invalid where no match
// was kept. A pixel is correlated where the kernel (plus the cost blur) fits inside the left
// image, against the disparities for which it also fits inside the right image. A match is
// rejected where every candidate costs the same (no texture), where the best does not beat
// the best candidate more than one pixel away from it by the factor score_thr (≤ 1: off),
// and where the right-to-left pass does not map back within xcorr_thr (< 0: off). Costs:
// Correlate.h; the exact-integer definition they share with the reference:
// BlockMatch.h. Census costs use 3×3 codes unless set_census_window says otherwise.
//
// When the preprocessed images hold only 0 and 1 (SlogStereoPreprocessingFilter) and the
// cost is ABS_DIFF, the bit-image correlator runs: XOR and popcount of packed bits, the same
// result; set_bit_image(On/Off) forces either path (correlate's --bitimage/--nonbitimage).
#ifndef VW_STEREO_OPTIMIZEDCORRELATOR_H
#define VW_STEREO_OPTIMIZEDCORRELATOR_H

#include <vw/Image/ImageView.h>
#include <vw/Image/PixelMask.h>
#include <vw/Math/BBox.h>
#include <vw/Math/Vector.h>
#include <vw/Stereo/Correlate.h>
#include <vw/Stereo/BlockMatch.h>

namespace vw::stereo {

using detail::BitImageMode;

class OptimizedCorrelator : public detail::BlockCorrelatorCalls<OptimizedCorrelator> {
 public:
  static constexpr char const* kName = "OptimizedCorrelator";

  OptimizedCorrelator(BBox2i search, Vector2i kernel, float xcorr_thr, float score_thr, int cost_blur = 1,
                      CorrelatorType type = ABS_DIFF_CORRELATOR);
  /// A square kernel × kernel.
  OptimizedCorrelator(BBox2i search, int kernel, float xcorr_thr, float score_thr, int cost_blur = 1,
                      CorrelatorType type = ABS_DIFF_CORRELATOR);

  /// The census / ternary census code window (odd sides; default 3×3) and the ternary band.
  void set_census_window(Vector2i window, float ternary_epsilon = 0);
  /// Auto (default): the bit-image path wherever it applies; On: required (ArgumentErr where
  /// it cannot run); Off: never.
  void set_bit_image(BitImageMode mode) { m_params.bit_image = mode; }
  /// Worker threads (0, the default: Thread::default_num_threads()). The result is the same for any.
  void set_threads(int threads) { m_params.threads = threads; }

  BBox2i search_range() const { return m_params.search; }
  Vector2i kernel_size() const { return m_params.kernel; }
  float cross_corr_threshold() const { return m_xcorr_thr; }
  detail::BlockMatchParams const& params() const { return m_params; }

  /// The compiled core, on preprocessed images; masks may be null.
  ImageView<PixelMask<Vector2f>> correlate(ImageView<float> const& left, ImageView<float> const& right,
                                           ImageView<uint8> const* left_mask, ImageView<uint8> const* right_mask) const;

 private:
  detail::BlockMatchParams m_params;
  float m_xcorr_thr;
};

}  // namespace vw::stereo

#endif  // VW_STEREO_OPTIMIZEDCORRELATOR_H
