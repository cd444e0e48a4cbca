// PyramidCorrelator (guide §12.2.2): block matching coarse to fine on Gaussian pyramids.
//
//   PyramidCorrelator corr(BBox2(0, 0, 223, 0), Vector2i(15, 15));   // dx in [0, 223], dy = 0
//   ImageView<PixelMask<Vector2f>> d = corr(left, right, left_mask, right_mask,
//                                           LogStereoPreprocessingFilter(1.5));
//
// Both images and both masks are reduced `levels - 1` times (blur [1 4 6 4 1]/16, every
// second pixel; a coarse mask pixel is valid iff its 2×2 fine pixels are). The top level is
// searched over the whole range divided by 2^(levels-1). Every finer level is cut into
// square patches; a patch searches only the range its seeds need: the valid coarse
// disparities over the patch (grown by one coarse pixel; the extreme 2 % at each end left
// out, so that a few wrong matches do not widen it), doubled, with a margin of two pixels,
// inside the level's share of the range. A patch without any seed looks for seeds
// in a wider neighbourhood, and stays invalid when there are none. Each patch is matched
// with OptimizedCorrelator (the same costs, cost blur, left/right and score thresholds at
// every level) on zero-extended crops of the preprocessed level images.
//
// The right image may be larger than the left one: left(x, y) matches right(x + dx, y + dy)
// in both images' own coordinates, and a candidate outside the right image is never taken.
// A result is invalid where the left mask is 0 or where its match falls on a right-mask 0.
#ifndef VW_STEREO_PYRAMIDCORRELATOR_H
#define VW_STEREO_PYRAMIDCORRELATOR_H

#include <vw/Core/Exception.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/PixelMask.h>
#include <vw/Image/PixelTypeInfo.h>
#include <vw/Math/BBox.h>
#include <vw/Math/Vector.h>
#include <vw/Stereo/Correlate.h>
#include <vw/Stereo/OptimizedCorrelator.h>

#include <string>
#include <vector>

namespace vw::stereo {

namespace detail {

/// A disparity search range with both ends included.
struct SearchRange {
  Vector2i min, max;
  int32 width() const { return max.x() - min.x() + 1; }
  int32 height() const { return max.y() - min.y() + 1; }
};

/// The next pyramid level: [1 4 6 4 1]/16 in both directions (nearest pixel beyond the
/// edges), then every second pixel from (0, 0); the size is halved, rounded up.
ImageView<float> pyramid_down(ImageView<float> const& image);
/// The next mask level: valid (1) iff every one of its (up to) 2×2 fine pixels is non-zero.
ImageView<uint8> pyramid_down_mask(ImageView<uint8> const& mask);
/// The number of levels actually used: at most `requested` (at least 1), fewer while the top
/// level of a left image of `size` would be under twice the kernel on either axis.
int32 pyramid_levels(Vector2i const& size, Vector2i const& kernel, int32 requested);

/// One patch of a level and the range it searches.
struct PatchSearch {
  BBox2i patch;
  SearchRange search;
};
/// The patches (a grid of `patch_size` squares over a cols × rows level) and their ranges
/// from the coarser level's disparities, as described at the top of this file; patches
/// without seeds are left out. `level_range` bounds every range.
std::vector<PatchSearch> seeded_patches(ImageView<PixelMask<Vector2f>> const& coarse, int32 cols, int32 rows,
                                        SearchRange const& level_range, int32 patch_size, int32 margin);

/// Everything the correlator does once the levels are built and preprocessed (images of
/// float, masks non-zero = valid, level 0 first); level_left[k] and level_right[k] are in
/// the same coordinates.
struct PyramidInput {
  std::vector<ImageView<float>> left, right;
  std::vector<ImageView<uint8>> left_mask, right_mask;
};
}  // namespace detail

class PyramidCorrelator {
public:
  /// `search` is the disparity range, both ends included (rounded outwards to integers);
  /// kernel is the window (width, height); thresholds and cost as for OptimizedCorrelator.
  /// levels ≥ 1 (1: no pyramid); fewer are used when the images are too small for them.
  PyramidCorrelator(BBox2 const& search, Vector2i const& kernel, float xcorr_thr = 1, float score_thr = 1,
                    int cost_blur = 1, CorrelatorType type = ABS_DIFF_CORRELATOR, int levels = 4);

  /// Writes each level's disparity as <prefix>level<k>-H.png and -V.png (each component
  /// scaled from the level's range to 0..255, invalid black) while correlating; "" = off.
  void set_debug_mode(std::string const& prefix) { m_debug_prefix = prefix; }
  /// The threads each patch's matching uses (0: the default count; results do not depend on it).
  void set_threads(int threads) { m_threads = threads; }
  /// Whether the SLoG bit-image path runs (Auto: for ABS_DIFF on 0/1 levels; same results).
  void set_bit_image(BitImageMode mode) { m_bit_image = mode; }

  /// The left image's disparities (see the top of the file). Images of one channel; masks
  /// the size of their image (non-zero = valid).
  template <ImageViewConcept L, ImageViewConcept R, ImageViewConcept LM, ImageViewConcept RM, class PreProcT>
  ImageView<PixelMask<Vector2f>> operator()(L const& left, R const& right, LM const& left_mask,
                                            RM const& right_mask, PreProcT const& preproc) const {
    check_inputs(left.cols(), left.rows(), left.planes() * int32(PixelNumChannels<view_pixel_t<L>>::value),
                 right.cols(), right.rows(), right.planes() * int32(PixelNumChannels<view_pixel_t<R>>::value),
                 Vector2i(left_mask.cols(), left_mask.rows()), Vector2i(right_mask.cols(), right_mask.rows()));
    int32 const levels = detail::pyramid_levels(Vector2i(left.cols(), left.rows()), m_kernel, m_levels);
    detail::PyramidInput in;
    in.left.push_back(stereo::detail::gray_float(left));
    in.right.push_back(stereo::detail::gray_float(right));
    in.left_mask.push_back(to_mask(left_mask));
    in.right_mask.push_back(to_mask(right_mask));
    for (int32 k = 1; k < levels; ++k) {
      in.left.push_back(detail::pyramid_down(in.left.back()));
      in.right.push_back(detail::pyramid_down(in.right.back()));
      in.left_mask.push_back(detail::pyramid_down_mask(in.left_mask.back()));
      in.right_mask.push_back(detail::pyramid_down_mask(in.right_mask.back()));
    }
    for (int32 k = 0; k < levels; ++k) {
      in.left[k] = preproc(in.left[k]);
      in.right[k] = preproc(in.right[k]);
    }
    return correlate(in);
  }

private:
  template <class M> static ImageView<uint8> to_mask(M const& mask) {
    ImageView<uint8> out(mask.cols(), mask.rows());
    for (int32 y = 0; y < mask.rows(); ++y)
      for (int32 x = 0; x < mask.cols(); ++x)
        out(x, y) = compound_select_channel<PixelChannelType_t<view_pixel_t<M>> const&>(mask(x, y), 0) != 0 ? 1 : 0;
    return out;
  }
  static void check_inputs(int32 lc, int32 lr, int32 lch, int32 rc, int32 rr, int32 rch, Vector2i lm, Vector2i rm);
  ImageView<PixelMask<Vector2f>> correlate(detail::PyramidInput const& in) const;

  detail::SearchRange m_search;
  Vector2i m_kernel;
  float m_xcorr_thr, m_score_thr;
  int m_cost_blur;
  CorrelatorType m_type;
  int m_levels;
  std::string m_debug_prefix;
  int m_threads = 0;
  BitImageMode m_bit_image = BitImageMode::Auto;
};

}  // namespace vw::stereo

#endif  // VW_STEREO_PYRAMIDCORRELATOR_H
