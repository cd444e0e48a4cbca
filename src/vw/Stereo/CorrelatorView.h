// CorrelatorView (guide §12.2 and chapter 14's listing): a lazy disparity map.
//
//   CorrelatorView<PixelGray<float>, vw::uint8, SlogStereoPreprocessingFilter> corr_view(
//       left, right, left_mask, right_mask, SlogStereoPreprocessingFilter(1.5));
//   corr_view.set_search_range(BBox2i(-40, -5, 80, 10));   // dx in [-40, 40], dy in [-5, 5]
//   corr_view.set_kernel_size(Vector2i(25, 25));
//   corr_view.set_correlator_options(1, ABS_DIFF_CORRELATOR);
//   ImageView<PixelMask<Vector2f>> disparity_map = corr_view;   // computed tile by tile
//
// The map is computed on a fixed grid of square blocks aligned to (0, 0) (block_side():
// 256 pixels, a multiple of 256 up to 1024 for a wide search range, whose crops would
// otherwise be mostly margin), whatever region the rasterizer asks for: a block reads only zero-extended crops of its
// inputs (the left one the block grown by the kernel and the cost blur; the right one the
// same shifted by the search range's start and grown by the range), correlates them
// (PyramidCorrelator, or OptimizedCorrelator or ReferenceCorrelator over the whole range:
// set_algorithm), and keeps the block's
// pixels. Because a pyramid's result depends on the crop it sees, a pixel's value thus
// depends only on its block: the output is the same for any thread count and tile size.
// Blocks are kept in vw_system_cache(), so tiles that do not fall on blocks reuse them.
#ifndef VW_STEREO_CORRELATORVIEW_H
#define VW_STEREO_CORRELATORVIEW_H

#include <vw/Core/Exception.h>
#include <vw/Core/Log.h>
#include <vw/Image/BlockRasterize.h>
#include <vw/Image/BufferView.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/ImageViewBase.h>
#include <vw/Image/ImageViewRef.h>
#include <vw/Image/Manipulation.h>
#include <vw/Image/PixelMask.h>
#include <vw/Image/PixelTypeInfo.h>
#include <vw/Math/BBox.h>
#include <vw/Math/Vector.h>
#include <vw/Stereo/Correlate.h>
#include <vw/Stereo/OptimizedCorrelator.h>
#include <vw/Stereo/PyramidCorrelator.h>
#include <vw/Stereo/ReferenceCorrelator.h>

#include <algorithm>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>

namespace vw::stereo {

/// Which correlator a CorrelatorView runs on each block: PyramidCorrelator (the default),
/// OptimizedCorrelator over the whole range, or the slow ReferenceCorrelator (the same map
/// as OPTIMIZED; correlate's --reference).
enum class CorrelatorAlgorithm { PYRAMID, OPTIMIZED, REFERENCE };

namespace detail {

/// The settings of a CorrelatorView (its setters' values).
struct CorrelatorSettings {
  BBox2i search_range = BBox2i(-50, -50, 100, 100);  ///< both ends included
  Vector2i kernel = Vector2i(24, 24);
  int cost_blur = 1;
  CorrelatorType type = ABS_DIFF_CORRELATOR;
  float cross_corr_threshold = 2.0f;
  float corr_score_threshold = 1.3f;
  CorrelatorAlgorithm algorithm = CorrelatorAlgorithm::PYRAMID;
  int pyramid_levels = 4;
  BitImageMode bit_image = BitImageMode::Auto;
  std::string debug_prefix;
};

/// The box of `view` as an image of the box's size, zero outside the view; reads the view
/// over the part of the box inside it only.
template <class P> ImageView<P> read_zero_extended(ImageViewRef<P> const& view, BBox2i const& box) {
  ImageView<P> out(box.width(), box.height());
  BBox2i const inside = intersection(box, BBox2i(0, 0, view.cols(), view.rows()));
  if (!inside.empty())
    view.rasterize(crop(out, inside.min().x() - box.min().x(), inside.min().y() - box.min().y(), inside.width(),
                        inside.height()),
                   inside);
  return out;
}

/// The view a CorrelatorView caches: rasterize(dest, bbox) computes one block of the grid
/// (bbox is always exactly one block: BlockRasterizeView asks for nothing else).
template <class ImagePixelT, class MaskPixelT, class PreProcFuncT>
class CorrelatorBlocks : public ImageViewBase<CorrelatorBlocks<ImagePixelT, MaskPixelT, PreProcFuncT>> {
public:
  using pixel_type = PixelMask<Vector2f>;
  using result_type = pixel_type;
  using prerasterize_type = BufferView<pixel_type>;

  CorrelatorBlocks(ImageViewRef<ImagePixelT> left, ImageViewRef<ImagePixelT> right, ImageViewRef<MaskPixelT> lmask,
                   ImageViewRef<MaskPixelT> rmask, PreProcFuncT preproc, CorrelatorSettings settings)
      : m_left(std::move(left)), m_right(std::move(right)), m_lmask(std::move(lmask)), m_rmask(std::move(rmask)),
        m_preproc(std::move(preproc)), m_settings(std::move(settings)) {}

  int32 cols() const { return m_left.cols(); }
  int32 rows() const { return m_left.rows(); }
  int32 planes() const { return 1; }
  /// One pixel: its whole block computed (BlockRasterizeView never asks for this).
  pixel_type operator()(int32 x, int32 y, int32 = 0) const {
    return compute(BBox2i(x, y, 1, 1))(0, 0);
  }
  prerasterize_type prerasterize(BBox2i const& bbox) const {
    return prerasterize_type(compute(bbox), bbox.min().x(), bbox.min().y(), cols(), rows());
  }
  template <class DestT> void rasterize(DestT const& dest, BBox2i const& bbox) const {
    vw::rasterize(prerasterize(bbox), dest, bbox);
  }

  /// The disparities of bbox, from crops of the inputs around it.
  ImageView<pixel_type> compute(BBox2i const& bbox) const {
    CorrelatorSettings const& s = m_settings;
    Vector2i const smin = s.search_range.min(), smax = s.search_range.max();  // both included
    Vector2i const reach = s.kernel + Vector2i(s.cost_blur, s.cost_blur);
    BBox2i const lbox(bbox.min() - reach, bbox.max() + reach);
    BBox2i const rbox(bbox.min() + smin - reach, bbox.max() + smax + reach + Vector2i(1, 1));
    vw_out(DebugMessage, "stereo") << "CorrelatorView block " << bbox << ": left " << lbox << ", right " << rbox
                                   << "\n";
    BBox2 const crop_range(0, 0, s.search_range.width(), s.search_range.height());
    ImageView<pixel_type> d;  // in the crops' coordinates: bbox.min() is at reach
    if (s.algorithm == CorrelatorAlgorithm::PYRAMID) {
      PyramidCorrelator corr(crop_range, s.kernel, s.cross_corr_threshold, s.corr_score_threshold, s.cost_blur,
                             s.type, s.pyramid_levels);
      if (!s.debug_prefix.empty()) {
        std::ostringstream ostr;
        ostr << s.debug_prefix << "-" << bbox.min().x() << "-" << bbox.max().x() << "_" << bbox.min().y() << "-"
             << bbox.max().y() << "-";
        corr.set_debug_mode(ostr.str());
      }
      corr.set_threads(1);
      corr.set_bit_image(s.bit_image);
      d = corr(read_zero_extended(m_left, lbox), read_zero_extended(m_right, rbox), read_zero_extended(m_lmask, lbox),
               read_zero_extended(m_rmask, rbox), m_preproc);
    } else {
      // OptimizedCorrelator takes equal-size images: the left crop grows to the right's size.
      BBox2i const lbig(lbox.min(), lbox.min() + rbox.size());
      auto const l = read_zero_extended(m_left, lbig), r = read_zero_extended(m_right, rbox);
      auto const lm = read_zero_extended(m_lmask, lbig), rm = read_zero_extended(m_rmask, rbox);
      if (s.algorithm == CorrelatorAlgorithm::OPTIMIZED) {
        OptimizedCorrelator corr(BBox2i(crop_range), s.kernel, s.cross_corr_threshold, s.corr_score_threshold,
                                 s.cost_blur, s.type);
        corr.set_threads(1);
        corr.set_bit_image(s.bit_image);
        d = corr(l, r, lm, rm, m_preproc);
      } else {
        ReferenceCorrelator corr(0, s.search_range.width(), 0, s.search_range.height(), s.kernel.x(), s.kernel.y(),
                                 false, s.cross_corr_threshold, false, false, false);
        corr.set_correlator_options(s.cost_blur, s.type);
        corr.set_corr_score_threshold(s.corr_score_threshold);
        d = corr(l, r, lm, rm, m_preproc);
      }
    }
    ImageView<pixel_type> out(bbox.width(), bbox.height());
    for (int32 y = 0; y < bbox.height(); ++y)
      for (int32 x = 0; x < bbox.width(); ++x) {
        pixel_type v = d(x + reach.x(), y + reach.y());
        if (v.valid()) v.child() += Vector2f(float(smin.x()), float(smin.y()));
        out(x, y) = v;
      }
    return out;
  }

private:
  ImageViewRef<ImagePixelT> m_left, m_right;
  ImageViewRef<MaskPixelT> m_lmask, m_rmask;
  PreProcFuncT m_preproc;
  CorrelatorSettings m_settings;
};

}  // namespace detail

template <class ImagePixelT, class MaskPixelT, class PreProcFuncT>
class CorrelatorView : public ImageViewBase<CorrelatorView<ImagePixelT, MaskPixelT, PreProcFuncT>> {
  using Blocks = detail::CorrelatorBlocks<ImagePixelT, MaskPixelT, PreProcFuncT>;
  using Cached = BlockRasterizeView<Blocks>;

public:
  using pixel_type = PixelMask<Vector2f>;
  using result_type = pixel_type;
  using prerasterize_type = BufferView<pixel_type>;
  /// Square tiles: the rasterizer's 256² squares fall on the blocks.
  static constexpr TileHint tile_hint = TileHint::squares;
  /// The side of the blocks the map is computed in: 256, or for a search range wider than
  /// 128 the multiple of 256 at least twice the range's extent (at most 1024), so a block's
  /// right crop (the block grown by the range) is not mostly margin.
  int32 block_side() const {
    int32 const extent = std::max(m_settings.search_range.width(), m_settings.search_range.height());
    return 256 * std::clamp((2 * extent + 255) / 256, 1, 4);
  }

  template <ViewConvertibleTo<ImagePixelT> L, ViewConvertibleTo<ImagePixelT> R, ViewConvertibleTo<MaskPixelT> LM,
            ViewConvertibleTo<MaskPixelT> RM>
  CorrelatorView(L const& left, R const& right, LM const& left_mask, RM const& right_mask,
                 PreProcFuncT const& preproc, bool do_pyramid = true)
      : m_left(left), m_right(right), m_lmask(left_mask), m_rmask(right_mask), m_preproc(preproc) {
    if (PixelNumChannels<ImagePixelT>::value != 1 || PixelNumChannels<MaskPixelT>::value != 1 || m_left.planes() != 1 ||
        m_right.planes() != 1 || m_lmask.planes() != 1 || m_rmask.planes() != 1)
      vw_throw(ArgumentErr() << "CorrelatorView: the images and masks must have one channel and one plane");
    auto const size = [](auto const& v) { return Vector2i(v.cols(), v.rows()); };
    if (size(m_left) != size(m_right) || size(m_lmask) != size(m_left) || size(m_rmask) != size(m_right))
      vw_throw(ArgumentErr() << "CorrelatorView: left " << m_left.cols() << "x" << m_left.rows() << ", right "
                             << m_right.cols() << "x" << m_right.rows() << ", left mask " << m_lmask.cols() << "x"
                             << m_lmask.rows() << ", right mask " << m_rmask.cols() << "x" << m_rmask.rows()
                             << ": all four must be the same size");
    m_settings.algorithm = do_pyramid ? CorrelatorAlgorithm::PYRAMID : CorrelatorAlgorithm::OPTIMIZED;
    reset();
  }

  int32 cols() const { return m_left.cols(); }
  int32 rows() const { return m_left.rows(); }
  int32 planes() const { return 1; }

  /// The search range: BBox2i(x, y, w, h) searches dx in [x, x + w], dy in [y, y + h].
  void set_search_range(BBox2i const& range) {
    if (range.width() < 0 || range.height() < 0)
      vw_throw(ArgumentErr() << "CorrelatorView: empty search range " << range);
    m_settings.search_range = range;
    reset();
  }
  BBox2i search_range() const { return m_settings.search_range; }
  void set_kernel_size(Vector2i const& size) {
    if (size.x() < 1 || size.y() < 1)
      vw_throw(ArgumentErr() << "CorrelatorView: kernel " << size.x() << "x" << size.y() << " is not positive");
    m_settings.kernel = size;
    reset();
  }
  Vector2i kernel_size() const { return m_settings.kernel; }
  void set_correlator_options(int cost_blur, CorrelatorType type) {
    if (cost_blur < 1) vw_throw(ArgumentErr() << "CorrelatorView: cost blur " << cost_blur << " is below 1");
    check_correlator_type("CorrelatorView", int(type));
    m_settings.cost_blur = cost_blur;
    m_settings.type = type;
    reset();
  }
  int cost_blur() const { return m_settings.cost_blur; }
  CorrelatorType correlator_type() const { return m_settings.type; }
  /// The left/right consistency threshold (< 0: off).
  void set_cross_corr_threshold(float t) { m_settings.cross_corr_threshold = t, reset(); }
  float cross_corr_threshold() const { return m_settings.cross_corr_threshold; }
  /// The correlation-score threshold (1: off).
  void set_corr_score_threshold(float t) { m_settings.corr_score_threshold = t, reset(); }
  float corr_score_threshold() const { return m_settings.corr_score_threshold; }
  /// Writes each block's pyramid levels as <prefix>-x0-x1_y0-y1-level<k>-H/V.png; "" = off.
  void set_debug_mode(std::string const& prefix) { m_settings.debug_prefix = prefix, reset(); }
  /// The correlator run on each block (the constructor's do_pyramid: PYRAMID or OPTIMIZED).
  void set_algorithm(CorrelatorAlgorithm a) { m_settings.algorithm = a, reset(); }
  CorrelatorAlgorithm algorithm() const { return m_settings.algorithm; }
  /// set_algorithm(PYRAMID) or set_algorithm(OPTIMIZED).
  void set_pyramid(bool on) { set_algorithm(on ? CorrelatorAlgorithm::PYRAMID : CorrelatorAlgorithm::OPTIMIZED); }
  bool pyramid() const { return m_settings.algorithm == CorrelatorAlgorithm::PYRAMID; }
  /// Auto (default): the SLoG bit-image correlator wherever it applies (ABS_DIFF on 0/1
  /// images); On: required (ArgumentErr when a block cannot use it); Off: never. The same result.
  void set_bit_image(BitImageMode mode) { m_settings.bit_image = mode, reset(); }
  BitImageMode bit_image() const { return m_settings.bit_image; }
  /// The pyramid's levels (at most; fewer when a block is too small for them).
  void set_pyramid_levels(int levels) {
    if (levels < 1) vw_throw(ArgumentErr() << "CorrelatorView: " << levels << " pyramid levels (at least 1)");
    m_settings.pyramid_levels = levels;
    reset();
  }

  /// One pixel (its block computed or taken from the cache).
  pixel_type operator()(int32 x, int32 y, int32 p = 0) const { return cached()(x, y, p); }
  prerasterize_type prerasterize(BBox2i const& bbox) const { return cached().prerasterize(bbox); }
  template <class DestT> void rasterize(DestT const& dest, BBox2i const& bbox) const {
    cached().rasterize(dest, bbox);
  }
  /// Reads its inputs elsewhere than the pixel it computes.
  MemoryReads reads_memory(MemoryLayout const& dest) const {
    return reads_elsewhere(view_reads_memory(m_left, dest) | view_reads_memory(m_right, dest) |
                           view_reads_memory(m_lmask, dest) | view_reads_memory(m_rmask, dest));
  }

private:
  // The block cache of the current settings, built at the first read after a change (so
  // that a chain of setters inserts the blocks into the cache once).
  struct Lazy {
    std::once_flag once;
    std::unique_ptr<Cached> view;
  };
  void reset() { m_lazy = std::make_shared<Lazy>(); }
  Cached const& cached() const {
    Lazy& lazy = *m_lazy;
    std::call_once(lazy.once, [&] {
      lazy.view = std::make_unique<Cached>(Blocks(m_left, m_right, m_lmask, m_rmask, m_preproc, m_settings),
                                           Vector2i(block_side(), block_side()));
    });
    return *lazy.view;
  }

  ImageViewRef<ImagePixelT> m_left, m_right;
  ImageViewRef<MaskPixelT> m_lmask, m_rmask;
  PreProcFuncT m_preproc;
  detail::CorrelatorSettings m_settings;
  std::shared_ptr<Lazy> m_lazy;
};

}  // namespace vw::stereo

namespace vw {
template <class I, class M, class P> struct PrefersDirectRasterize<stereo::CorrelatorView<I, M, P>> : std::true_type {};
}  // namespace vw

#endif  // VW_STEREO_CORRELATORVIEW_H
