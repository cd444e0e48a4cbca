// The compiled half of SubpixelView (<vw/Stereo/SubpixelView.h>): everything that does not
// depend on the view's template arguments, on ImageView<float>. The view reads its inputs,
// runs the preprocessing filter (a template) on each pyramid level, and hands the rest here:
//
//   plan_subpixel_tile     which crops of the raw left and right images a tile needs
//   downsample_levels      the tile's crop as a pyramid (binomial blur, subsample by 2)
//   refine_subpixel_tile   the per-pixel work of modes 1 (parabola) and 2, 3 (affine EM)
//
// Every value a pixel gets depends only on the images and its own disparity, never on the
// tile: the crops are wide enough that no filter or pyramid edge effect reaches what a pixel
// reads, reads past the image border are clamped to it as if the whole image were there,
// and the pyramid crops start at multiples of 4 so their levels fall on the image's grid.
#ifndef VW_STEREO_SUBPIXELREFINE_H
#define VW_STEREO_SUBPIXELREFINE_H

#include <vw/Image/ImageView.h>
#include <vw/Image/PixelMask.h>
#include <vw/Math/BBox.h>
#include <vw/Math/Vector.h>

#include <array>
#include <vector>

namespace vw::stereo::detail {

/// The pyramid levels of modes 2 and 3 (full resolution and two halvings).
inline constexpr int32 kSubpixelLevels = 3;
/// Modes 2 and 3 declare a pixel diverged (invalid) when its translation moves farther than
/// this from the input disparity (full-resolution pixels, either component)...
inline constexpr double kSubpixelMaxDrift = 2.0;
/// ...or an entry of the warp's linear part moves farther than this from the identity's.
inline constexpr double kSubpixelMaxDeform = 0.5;

/// A SubpixelView's settings, as the compiled code needs them.
struct SubpixelParams {
  int32 kern_w = 0, kern_h = 0;
  bool do_h = true, do_v = true;
  int32 mode = 0;
  int32 filter_margin = 0;  ///< how far the preprocessing filter reads around a pixel
  int32 cols = 0, rows = 0; ///< the size of both images and of the disparity map
};

/// What one tile reads. levels == 0: nothing to refine (mode 0 or no valid pixel).
struct SubpixelPlan {
  int32 levels = 0;
  BBox2i left_raw, right_raw;  ///< the crops of the raw images to rasterize (inside the image)
  /// Per level, the region (level coordinates, possibly past the image) the refinement
  /// reads; it is filled from the level's crop with the image border repeated.
  std::array<BBox2i, kSubpixelLevels> left_read{}, right_read{};
};

/// Whether modes 1-3 can refine d at (x, y): d finite, and the window around its match at
/// least partly on the right image (else the pixel becomes invalid).
bool subpixel_refinable(SubpixelParams const& p, int32 x, int32 y, Vector2f d);

/// The crops a tile at bbox needs, from its (bbox-sized) disparities.
SubpixelPlan plan_subpixel_tile(SubpixelParams const& p, BBox2i const& bbox,
                                ImageView<PixelMask<Vector2f>> const& disparity);

/// levels images: [0] is raw itself, [k] the [1 4 6 4 1]/16 blur of [k - 1] sampled at its
/// even pixels (ceil(size / 2) of them), the crop's border repeated.
std::vector<ImageView<float>> downsample_levels(ImageView<float> const& raw, int32 levels);

/// Refines the valid pixels of `disparity` (the tile at bbox) in place, from the
/// preprocessed levels of the plan's crops (level k of a crop starting at c starts at c / 2^k).
void refine_subpixel_tile(SubpixelParams const& p, SubpixelPlan const& plan, BBox2i const& bbox,
                          std::vector<ImageView<float>> const& left, std::vector<ImageView<float>> const& right,
                          ImageView<PixelMask<Vector2f>>& disparity);

}  // namespace vw::stereo::detail

#endif  // VW_STEREO_SUBPIXELREFINE_H
