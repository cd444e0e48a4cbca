// Internal to the Stereo library (SubpixelRefine.cc, SubpixelAffine.cc): the per-pixel
// kernels of SubpixelView and the padded level buffers they read.
#ifndef VW_STEREO_DETAIL_SUBPIXELKERNELS_H
#define VW_STEREO_DETAIL_SUBPIXELKERNELS_H

#include <vw/Stereo/SubpixelRefine.h>

#include <vector>

namespace vw::stereo::detail {

/// A level's preprocessed pixels over a read region, the image border repeated past it, so
/// the kernels read whole rows with no bounds test. pix(0, 0) is level pixel (x0, y0).
struct LevelBuffer {
  ImageView<float> pix;
  int32 x0 = 0, y0 = 0;
  float const* at(int32 x, int32 y) const { return pix.data() + int64(y - y0) * pix.cols() + (x - x0); }
  int32 stride() const { return pix.cols(); }
};

/// The window of a level: offsets lo .. lo + n - 1 on each axis. Level 0 is the kernel
/// (kern_w x kern_h); coarser levels halve its half-size, down to 2 (5 x 5).
struct LevelWindow {
  int32 lo_x, lo_y, n_x, n_y;
};
LevelWindow subpixel_window(SubpixelParams const& p, int32 level);

/// Mode 1 at (x, y): the 3 x 3 sums of squared differences around the rounded disparity,
/// a least-squares paraboloid, its stationary point clamped to ±1 on the enabled axes.
Vector2f refine_parabola(SubpixelParams const& p, int32 x, int32 y, Vector2f d, LevelBuffer const& left,
                         LevelBuffer const& right);

/// Modes 2 and 3: the per-pixel affine EM, coarse to fine. One per tile: it owns the work
/// arrays, sized once, so no pixel allocates.
class AffineRefiner {
public:
  AffineRefiner(SubpixelParams const& p, int32 levels);
  /// Refines d at (x, y) into out; false when it diverges (no texture, or it left the bounds).
  bool refine(int32 x, int32 y, Vector2f d, LevelBuffer const* left, LevelBuffer const* right, Vector2f& out);

private:
  struct Level {
    LevelWindow win;
    std::vector<float> u, v, w;  // offsets and Gaussian window weights, row-major
  };
  void set_template(Level const& lv, LevelBuffer const& left, double cx, double cy);
  bool solve_level(Level const& lv, int32 level, LevelBuffer const& left, LevelBuffer const& right, double cx,
                   double cy, Vector2f d0);

  SubpixelParams m_p;
  int32 m_levels;
  std::vector<Level> m_level;
  std::vector<float> m_patch;                  // the template with a one-pixel border
  std::vector<float> m_t, m_gx, m_gy, m_e, m_om, m_tmp, m_tap;  // m_gx, m_gy: reused once the sd are made
  std::vector<int32> m_idx;
  std::vector<float> m_sd[6], m_wsd[6];
  double m_a[4] = {1, 0, 0, 1};                // the warp's linear part, row-major
  double m_tr[2] = {0, 0};                     // its translation: the disparity (full resolution)
};

}  // namespace vw::stereo::detail

#endif  // VW_STEREO_DETAIL_SUBPIXELKERNELS_H
