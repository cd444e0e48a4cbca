// The reference block correlator (guide §12.2): every window's cost summed afresh, for every
// pixel and every disparity. Far too slow for real use; it is the oracle OptimizedCorrelator
// is tested against, and computes the same function (BlockMatch.h).
//
//   ReferenceCorrelator corr(-10, 10, -2, 2, 7, 7, false, 1.0, false, false, false);
//   ImageView<PixelMask<Vector2f>> d = corr(left, right, LogStereoPreprocessingFilter());
//
// dx ∈ [minH, maxH], dy ∈ [minV, maxV] (inclusive). The cost type and blur default to
// ABS_DIFF and 1, the corr-score threshold to 1 (off); set them with the setters.
// Sub-pixel refinement is SubpixelView's (<vw/Stereo/SubpixelView.h>): the three sub-pixel
// flags are kept for the caller (do_h_subpixel() ...) and the output here is always integer.
#ifndef VW_STEREO_REFERENCECORRELATOR_H
#define VW_STEREO_REFERENCECORRELATOR_H

#include <vw/Image/ImageView.h>
#include <vw/Image/PixelMask.h>
#include <vw/Math/BBox.h>
#include <vw/Math/Vector.h>
#include <vw/Stereo/Correlate.h>
#include <vw/Stereo/BlockMatch.h>

namespace vw::stereo {

class ReferenceCorrelator : public detail::BlockCorrelatorCalls<ReferenceCorrelator> {
 public:
  static constexpr char const* kName = "ReferenceCorrelator";

  ReferenceCorrelator(int min_h, int max_h, int min_v, int max_v, int kern_width, int kern_height, bool verbose,
                      double xcorr_thr, bool h_subpixel, bool v_subpixel, bool affine_subpixel);

  void set_correlator_options(int cost_blur, CorrelatorType type);
  void set_corr_score_threshold(float score_thr);
  /// The census / ternary census code window (odd sides; default 3×3) and the ternary band.
  void set_census_window(Vector2i window, float ternary_epsilon = 0);

  bool do_h_subpixel() const { return m_h_subpixel; }
  bool do_v_subpixel() const { return m_v_subpixel; }
  bool do_affine_subpixel() const { return m_affine_subpixel; }
  detail::BlockMatchParams const& params() const { return m_params; }

  /// The compiled core, on preprocessed images; masks may be null.
  ImageView<PixelMask<Vector2f>> correlate(ImageView<float> const& left, ImageView<float> const& right,
                                           ImageView<uint8> const* left_mask, ImageView<uint8> const* right_mask) const;

 private:
  detail::BlockMatchParams m_params;
  double m_xcorr_thr;
  bool m_verbose, m_h_subpixel, m_v_subpixel, m_affine_subpixel;
};

}  // namespace vw::stereo

#endif  // VW_STEREO_REFERENCECORRELATOR_H
