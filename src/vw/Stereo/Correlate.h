// What every correlator shares (guide §12.2, tables 12.2 and 12.3): the cost functions, the
// preprocessing filters, and the left/right consistency check.
//
//   CorrelatorView<PixelGray<float>, uint8, SlogStereoPreprocessingFilter> view(
//       left, right, left_mask, right_mask, SlogStereoPreprocessingFilter(1.5));
//   view.set_correlator_options(1, ABS_DIFF_CORRELATOR);
//
// Every cost is minimized: normalized cross-correlation enters as 1 − ncc. The census costs
// are Hamming distances of census codes (<vw/Stereo/Census.h>).
#ifndef VW_STEREO_CORRELATE_H
#define VW_STEREO_CORRELATE_H

#include <vw/Image/Filter.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/PixelMask.h>
#include <vw/Image/PixelTypes.h>
#include <vw/Image/Manipulation.h>
#include <vw/Math/Vector.h>

#include <string>

namespace vw {
namespace stereo {

/// The cost of a pair of kernels (table 12.3). The guide's three keep its numbers; the
/// census costs are this library's addition.
enum CorrelatorType {
  ABS_DIFF_CORRELATOR = 0,        ///< sum of absolute differences
  SQR_DIFF_CORRELATOR = 1,        ///< sum of squared differences
  NORM_XCORR_CORRELATOR = 2,      ///< 1 − normalized cross-correlation
  CENSUS_CORRELATOR = 3,          ///< sum of Hamming distances of 3×3 census codes
  TERNARY_CENSUS_CORRELATOR = 4,  ///< the same with ternary codes (more robust on flat areas)
};

/// The name of a cost type, for messages and the tools' --help ("abs-diff", "census", ...).
std::string correlator_type_name(CorrelatorType type);
/// ArgumentErr naming `what` unless type is one of the enumerators.
void check_correlator_type(char const* what, int type);

namespace detail {
/// The float gray image a preprocessing filter works on: the view's first channel.
template <ImageViewConcept V> ImageView<float> gray_float(V const& view) {
  ImageView<float> out(view.cols(), view.rows());
  for (int32 y = 0; y < view.rows(); ++y)
    for (int32 x = 0; x < view.cols(); ++x) {
      auto const pixel = view(x, y);
      out(x, y) = float(compound_select_channel<PixelChannelType_t<decltype(pixel)> const&>(pixel, 0));
    }
  return out;
}
}  // namespace detail

// ---- Preprocessing filters (table 12.2) ----------------------------------------------------
// Each is a functor image -> ImageView<float> applied to both images before correlation.
// Edges are extended with the nearest pixel (ConstantEdgeExtension) so a kernel at the image
// border sees no false step. `is_binary` marks the filter whose output is only 0 and 1, which
// the bit-image correlator packs into bits and compares with XOR.

/// Sign of the Laplacian of Gaussian: 1 where the LoG is positive, else 0.
struct SlogStereoPreprocessingFilter {
  static constexpr bool is_binary = true;
  double sigma;
  explicit SlogStereoPreprocessingFilter(double sigma = 1.5) : sigma(sigma) {}
  template <ImageViewConcept V> ImageView<float> operator()(V const& view) const {
    ImageView<float> const log = laplacian_filter(gaussian_filter(detail::gray_float(view), sigma));
    ImageView<float> out(log.cols(), log.rows());
    for (int32 y = 0; y < log.rows(); ++y)
      for (int32 x = 0; x < log.cols(); ++x) out(x, y) = log(x, y) > 0 ? 1.0f : 0.0f;
    return out;
  }
};

/// Laplacian of Gaussian: only edges remain, so the correlator is blind to brightness.
struct LogStereoPreprocessingFilter {
  static constexpr bool is_binary = false;
  double sigma;
  explicit LogStereoPreprocessingFilter(double sigma = 1.5) : sigma(sigma) {}
  template <ImageViewConcept V> ImageView<float> operator()(V const& view) const {
    return laplacian_filter(gaussian_filter(detail::gray_float(view), sigma));
  }
};

/// Gaussian blur: the filter for NORM_XCORR_CORRELATOR.
struct BlurStereoPreprocessingFilter {
  static constexpr bool is_binary = false;
  double sigma;
  explicit BlurStereoPreprocessingFilter(double sigma = 1.5) : sigma(sigma) {}
  template <ImageViewConcept V> ImageView<float> operator()(V const& view) const {
    return gaussian_filter(detail::gray_float(view), sigma);
  }
};

/// No preprocessing: the first channel as float.
struct NullStereoPreprocessingFilter {
  static constexpr bool is_binary = false;
  template <ImageViewConcept V> ImageView<float> operator()(V const& view) const { return detail::gray_float(view); }
};

// ---- Left/right consistency ----------------------------------------------------------------

/// Invalidates every valid l2r(x, y) = d whose match does not map back: kept iff r2l at
/// (x, y) + d (rounded) is valid and |d + r2l(...)| ≤ threshold in both components. r2l's
/// pixel (0, 0) sits at r2l_origin in the right image's coordinates (l2r's at (0, 0) of the
/// left image's); matches landing outside r2l are invalidated. threshold < 0 disables the check.
/// Returns how many pixels it invalidated.
int64 cross_corr_consistency_check(ImageView<PixelMask<Vector2f>>& l2r, ImageView<PixelMask<Vector2f>> const& r2l,
                                   double threshold, Vector2i r2l_origin = Vector2i(0, 0));

}  // namespace stereo

// The guide's example names the cost types unqualified after `using namespace vw`.
using stereo::CorrelatorType;
using stereo::ABS_DIFF_CORRELATOR;
using stereo::SQR_DIFF_CORRELATOR;
using stereo::NORM_XCORR_CORRELATOR;
using stereo::CENSUS_CORRELATOR;
using stereo::TERNARY_CENSUS_CORRELATOR;
}  // namespace vw

#endif  // VW_STEREO_CORRELATE_H
