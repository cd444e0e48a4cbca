// Sub-pixel refinement of a disparity map (guide §12.3): a lazy view that turns integer
// disparities into real ones.
//
//   disparity_map = SubpixelView<LogStereoPreprocessingFilter>(disparity_map_integer,
//                       left_image, right_image, 25, 25,   // kernel size
//                       true, true,                         // do H, V subpixel
//                       2,                                  // mode
//                       LogStereoPreprocessingFilter(1.5), false);  // verbose
//
// Modes (table 12.4; the numbers the guide's table gives, module-notes §6):
//   0  none: the input disparities.
//   1  parabola: the sums of squared differences of the preprocessed images over the kernel
//      at the 3 x 3 integer disparities around the rounded input, a least-squares paraboloid
//      through them, and its stationary point (clamped to ±1) on the enabled axes. Squared,
//      not absolute, differences: near the minimum SSD is quadratic in the shift (it is the
//      window's autocorrelation), so the paraboloid fits it, where the V of absolute
//      differences pulls the fit toward the integers (pixel-locking).
//   2  affine-adaptive: per pixel, the 6-parameter affine warp of the right window onto the
//      left one under a Gaussian-weighted window, by EM (the noise variance) around MAP
//      Gauss-Newton steps, coarse to fine on a 3-level pyramid from the input disparity.
//      Pixels that diverge (no texture, more than 2 px of drift, a warp far from the
//      identity) become invalid.
//   3  mode 2 with the residuals a mixture of Gaussian inliers and gamma-distributed
//      outliers, whose EM down-weights the occluded or mismatched part of the window.
// Invalid pixels stay invalid; on a disabled axis the input disparity stays as it is. A
// valid pixel whose disparity is not finite, or sends its window wholly off the right image,
// cannot be refined and becomes invalid (modes 1-3).
//
// The view is lazy and tiled: a tile reads its disparities, then only the crops of the left
// and right images its pixels need (its box grown by the kernel, the tile's disparity range,
// the preprocessing filter's reach and, for the pyramid, the warp's bounds), preprocesses
// those crops, and refines each pixel on its own; the result does not depend on the tiling
// or the thread count. A preprocessing filter that reads around a pixel states how far with
// a `sigma` member (a Gaussian of that sigma and a 3 x 3 Laplacian, like the library's) or an
// `int32 margin() const`; one with neither is taken to work pixel by pixel.
#ifndef VW_STEREO_SUBPIXELVIEW_H
#define VW_STEREO_SUBPIXELVIEW_H

#include <vw/Core/Exception.h>
#include <vw/Core/Log.h>
#include <vw/Image/BufferView.h>
#include <vw/Image/FilterKernels.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/ImageViewBase.h>
#include <vw/Image/ImageViewRef.h>
#include <vw/Image/PerPixelViews.h>
#include <vw/Image/PixelMask.h>
#include <vw/Image/Rasterize.h>
#include <vw/Image/TileHint.h>
#include <vw/Image/ViewTraits.h>
#include <vw/Math/Vector.h>
#include <vw/Stereo/Correlate.h>
#include <vw/Stereo/SubpixelRefine.h>

#include <algorithm>
#include <atomic>
#include <memory>
#include <utility>
#include <vector>

namespace vw {
namespace stereo {

namespace detail {
/// A pixel's first channel as float (what the preprocessing filters work on).
struct FirstChannelAsFloat {
  template <class P> float operator()(P const& p) const {
    return float(compound_select_channel<PixelChannelType_t<P> const&>(p, 0));
  }
};

/// How far (pixels) a preprocessing filter reads around a pixel; see the top of the file.
template <class PreprocT> int32 preprocessing_margin(PreprocT const& f) {
  if constexpr (requires { f.margin(); }) {
    return int32(f.margin());
  } else if constexpr (requires { f.sigma; }) {
    return gaussian_kernel_size(double(f.sigma)) / 2 + 1;  // the Gaussian's taps, then the Laplacian's
  } else {
    return 0;
  }
}
}  // namespace detail

/// The refined disparity map of `d` (left(x, y) + d = right(x + dx, y + dy)) between `left`
/// and `right`, all three of the same size (else ArgumentErr); mode 0..3 (else ArgumentErr).
template <class PreprocT> class SubpixelView : public ImageViewBase<SubpixelView<PreprocT>> {
public:
  using pixel_type = PixelMask<Vector2f>;
  using result_type = pixel_type;
  using prerasterize_type = BufferView<pixel_type>;
  /// A tile pays for a margin of image around it: squares pay least.
  static constexpr TileHint tile_hint = TileHint::squares;

  template <ImageViewConcept DispT, ImageViewConcept LeftT, ImageViewConcept RightT>
  SubpixelView(DispT const& d, LeftT const& left, RightT const& right, int kern_w, int kern_h, bool do_h, bool do_v,
               int mode, PreprocT preproc, bool verbose = false)
      : m_disp(d), m_left(per_pixel_filter(left, detail::FirstChannelAsFloat())),
        m_right(per_pixel_filter(right, detail::FirstChannelAsFloat())), m_preproc(std::move(preproc)),
        m_verbose(verbose), m_done(std::make_shared<Progress>()) {
    if (d.cols() != left.cols() || d.rows() != left.rows() || left.cols() != right.cols() ||
        left.rows() != right.rows())
      vw_throw(ArgumentErr() << "SubpixelView: the disparity map (" << d.cols() << "x" << d.rows()
                             << "), left image (" << left.cols() << "x" << left.rows() << ") and right image ("
                             << right.cols() << "x" << right.rows() << ") must have the same size");
    if (mode < 0 || mode > 3)
      vw_throw(ArgumentErr() << "SubpixelView: unknown sub-pixel mode " << mode
                             << " (0 none, 1 parabola, 2 affine-adaptive, 3 affine with outlier mixture)");
    if (kern_w < 1 || kern_h < 1)
      vw_throw(ArgumentErr() << "SubpixelView: the kernel must be at least 1x1, not " << kern_w << "x" << kern_h);
    m_params.kern_w = kern_w;
    m_params.kern_h = kern_h;
    m_params.do_h = do_h;
    m_params.do_v = do_v;
    m_params.mode = mode;
    m_params.filter_margin = detail::preprocessing_margin(m_preproc);
    m_params.cols = d.cols();
    m_params.rows = d.rows();
  }

  int32 cols() const { return m_params.cols; }
  int32 rows() const { return m_params.rows; }
  int32 planes() const { return 1; }

  /// One pixel (computes a one-pixel tile: slow; rasterize the view instead).
  pixel_type operator()(int32 x, int32 y, int32 = 0) const { return prerasterize(BBox2i(x, y, 1, 1))(x, y); }

  prerasterize_type prerasterize(BBox2i const& bbox) const {
    ImageView<pixel_type> out = vw::detail::scratch_image<pixel_type>(bbox.width(), bbox.height(), 1);
    m_disp.rasterize(out, bbox);
    detail::SubpixelPlan const plan = detail::plan_subpixel_tile(m_params, bbox, out);
    std::vector<ImageView<float>> left, right;
    if (plan.levels > 0) {
      left = levels(m_left, plan.left_raw, plan.levels);
      right = levels(m_right, plan.right_raw, plan.levels);
    }
    detail::refine_subpixel_tile(m_params, plan, bbox, left, right, out);
    report(bbox);
    return prerasterize_type(std::move(out), bbox.min().x(), bbox.min().y(), cols(), rows());
  }
  template <class DestT> void rasterize(DestT const& dest, BBox2i const& bbox) const {
    vw::rasterize(prerasterize(bbox), dest, bbox);
  }

  /// Reads its inputs at other positions than the pixel it computes.
  MemoryReads reads_memory(MemoryLayout const& dest) const {
    return reads_elsewhere(std::max({view_reads_memory(m_disp, dest), view_reads_memory(m_left, dest),
                                     view_reads_memory(m_right, dest)}));
  }

private:
  struct Progress {
    std::atomic<int64> pixels{0};
    std::atomic<int32> reported{0};  // tenths already printed
  };

  /// The preprocessed pyramid of an image's crop `box`.
  std::vector<ImageView<float>> levels(ImageViewRef<float> const& image, BBox2i const& box, int32 count) const {
    ImageView<float> raw(box.width(), box.height());
    image.rasterize(raw, box);
    std::vector<ImageView<float>> out = detail::downsample_levels(raw, count);
    for (ImageView<float>& level : out) level = m_preproc(level);
    return out;
  }

  /// With verbose, one line per tenth of the pixels done, on vw_out.
  void report(BBox2i const& bbox) const {
    if (!m_verbose) return;
    int64 const total = int64(cols()) * rows();
    int64 const done = m_done->pixels += int64(bbox.width()) * bbox.height();
    int32 const tenth = int32(std::min<int64>(10, total > 0 ? done * 10 / total : 10));
    int32 seen = m_done->reported.load();
    while (seen < tenth && !m_done->reported.compare_exchange_weak(seen, tenth)) {
    }
    if (seen < tenth)
      vw_out(InfoMessage, "stereo") << "SubpixelView: mode " << m_params.mode << ", " << tenth * 10 << "% done\n";
  }

  ImageViewRef<PixelMask<Vector2f>> m_disp;
  ImageViewRef<float> m_left, m_right;
  PreprocT m_preproc;
  bool m_verbose;
  detail::SubpixelParams m_params;
  std::shared_ptr<Progress> m_done;
};

}  // namespace stereo
}  // namespace vw

#endif  // VW_STEREO_SUBPIXELVIEW_H
