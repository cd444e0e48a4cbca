// Semi-global matching (Hirschmüller 2008) and more-global matching (MGM, Facciolo et al.
// 2015) on census costs, beyond the guide.
//
//   SemiGlobalOptions opt;                     // 4 paths, 9x7 census, coarse-to-fine ranges
//   opt.mgm = true;
//   ImageView<PixelMask<Vector2f>> d = semi_global_matching(left, right, BBox2i(-64, 0, 64, 0), opt);
//   write_image("D.tif", semi_global_view(left_file, right_file, search, opt));   // any size
//
// The search box is in the library's convention (left(x, y) + d = right; both ends
// inclusive: BBox2i(-64, 0, 64, 0) searches dx in [-64, 0] with dy = 0, the rectified case).
// A 2-D box searches dy as well (the smoothness term then links the 4 neighbouring labels).
//
// Pipeline: census codes of both images; the image is first matched at 1/2^k resolution
// (full range there), and each finer level searches, per pixel, the min..max of the coarser
// disparities around it ± range_margin, so the cost volume is ragged and its size follows
// the true disparity spread. Then the path costs are summed over 4 (or 8) directions,
// winner-take-all with a uniqueness ratio, sub-pixel fit on the summed costs, left/right
// check against the right image's winners in the same volume, speckle filter (and
// optionally a 3x3 median). On Aloe 4 paths without the median are both the faster and the
// more accurate choice (docs/stereo.md has the figures); 8 paths and the median are options.
#ifndef VW_STEREO_SEMIGLOBALMATCHER_H
#define VW_STEREO_SEMIGLOBALMATCHER_H

#include <vw/Core/Exception.h>
#include <vw/Image/BufferView.h>
#include <vw/Image/Aliasing.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/ImageViewBase.h>
#include <vw/Image/Manipulation.h>
#include <vw/Image/PixelMask.h>
#include <vw/Image/PixelTypes.h>
#include <vw/Math/BBox.h>
#include <vw/Math/Vector.h>

#include <atomic>
#include <deque>
#include <future>
#include <map>
#include <memory>
#include <mutex>
#include <type_traits>

namespace vw::stereo {

/// How the sub-pixel offset is fitted on the summed costs at d - 1, d, d + 1.
enum class SemiGlobalSubpixel { none, parabola, equiangular };

struct SemiGlobalOptions {
  int paths = 4;                     ///< 4 (horizontal, vertical) or 8 (and the diagonals)
  bool mgm = false;                  ///< more-global matching: each step averages two neighbours
  Vector2i census_window{9, 7};      ///< odd sides; at most 64 neighbours (32 for ternary)
  bool ternary_census = false;       ///< ternary codes (needs a window of ≤ 32 neighbours, e.g. 7x3)
  float ternary_epsilon = 0.01f;     ///< "similar" band of the ternary census, image units
  int p1 = 7;                        ///< penalty of a ±1 disparity step
  int p2 = 100;                      ///< penalty of a larger step (P1 ≤ P2, P2 + census bits < 8000)
  float p2_gradient_scale = 0;       ///< P2 / (1 + scale |ΔI|) along a path (ΔI with the left image's
                                     ///< range scaled to 1), never below P1; 0 keeps P2 constant
  float uniqueness = 0.05f;          ///< keep d if its cost ≤ (1 − uniqueness) × the best non-adjacent
  SemiGlobalSubpixel subpixel = SemiGlobalSubpixel::equiangular;
  int lr_threshold = 1;              ///< left/right check tolerance in pixels; < 0 disables it
  bool median = false;               ///< 3x3 median of the valid disparities
  int speckle_size = 100;            ///< drop connected regions of fewer pixels; 0 disables
  float speckle_range = 1.0f;        ///< neighbours differing by at most this are connected
  int pyramid_levels = -1;           ///< coarser levels (each 1/2); -1 = until the range is ≤ 48
  int range_margin = 3;              ///< ± pixels around the coarser level's local min..max
  double max_memory_mb = 4096;       ///< cap on one matching's cost volume and buffers
  int threads = 0;                   ///< 0 = the default thread count
  int block_size = 1024;             ///< semi_global_view: its fixed block grid
  int block_margin = 64;             ///< semi_global_view: context matched around each block
};

/// What a matching used: the labels and bytes of its finest cost volume and of the largest.
struct SemiGlobalStats {
  int64 labels = 0;          ///< labels of the finest level
  int64 peak_bytes = 0;      ///< largest cost volume + buffers of any level
  int levels = 0;            ///< coarser levels used
};

/// Dense disparity from left to right; invalid where the checks fail. ArgumentErr on images
/// of different sizes, an empty search, bad options; ArgumentErr naming max_memory_mb when
/// the cost volume would exceed it.
ImageView<PixelMask<Vector2f>> semi_global_matching(ImageView<float> const& left, ImageView<float> const& right,
                                                    BBox2i search, SemiGlobalOptions const& options = {},
                                                    SemiGlobalStats* stats = nullptr);

/// The same with masks (uint8, non-zero = valid, each the size of its image): masked left
/// pixels are invalid, masked right pixels match nothing.
ImageView<PixelMask<Vector2f>> semi_global_matching(ImageView<float> const& left, ImageView<float> const& right,
                                                    ImageView<uint8> const& left_mask,
                                                    ImageView<uint8> const& right_mask, BBox2i search,
                                                    SemiGlobalOptions const& options = {},
                                                    SemiGlobalStats* stats = nullptr);

/// ArgumentErr naming `what` for options out of range.
void check_semi_global_options(char const* what, SemiGlobalOptions const& options);

namespace detail {
/// One matching where right's pixel (0, 0) sits at right_origin in left's coordinates
/// (right may be of any size; outside it nothing matches). Empty masks = all valid.
ImageView<PixelMask<Vector2f>> semi_global_core(ImageView<float> const& left, ImageView<float> const& right,
                                                ImageView<uint8> const& left_mask,
                                                ImageView<uint8> const& right_mask, Vector2i right_origin,
                                                BBox2i search, SemiGlobalOptions const& options,
                                                SemiGlobalStats* stats);

/// No mask given to semi_global_view.
struct NoMask {};

/// Rasterizes `box` of a view (clipped to it; outside stays 0) into floats, and its mask
/// (1 inside the view, then the view's mask if any).
template <class V> ImageView<float> read_float(V const& view, BBox2i box) {
  ImageView<float> out(box.width(), box.height());
  BBox2i in = box;
  in.crop(BBox2i(0, 0, view.cols(), view.rows()));
  if (in.empty()) return out;
  ImageView<typename V::pixel_type> buf = crop(view, in);
  for (int32 y = 0; y < in.height(); ++y)
    for (int32 x = 0; x < in.width(); ++x) {
      auto const p = buf(x, y);
      out(x + in.min().x() - box.min().x(), y + in.min().y() - box.min().y()) =
          float(compound_select_channel<PixelChannelType_t<decltype(p)> const&>(p, 0));
    }
  return out;
}
template <class M> ImageView<uint8> read_mask(M const& mask, int32 cols, int32 rows, BBox2i box) {
  ImageView<uint8> out(box.width(), box.height());
  BBox2i in = box;
  in.crop(BBox2i(0, 0, cols, rows));
  if (in.empty()) return out;
  for (int32 y = 0; y < in.height(); ++y)
    for (int32 x = 0; x < in.width(); ++x) out(x + in.min().x() - box.min().x(), y + in.min().y() - box.min().y()) = 1;
  if constexpr (!std::is_same_v<M, NoMask>) {
    ImageView<typename M::pixel_type> buf = crop(mask, in);
    for (int32 y = 0; y < in.height(); ++y)
      for (int32 x = 0; x < in.width(); ++x)
        if (buf(x, y) == 0) out(x + in.min().x() - box.min().x(), y + in.min().y() - box.min().y()) = 0;
  }
  return out;
}
}  // namespace detail

/// A lazy disparity map: each pixel comes from its block of a fixed grid (block_size),
/// matched with block_margin pixels of context around it, so the output is the same for any
/// tile size and thread count of the caller, and only the input regions a block needs are
/// read. Blocks are computed once and kept while tiles of them are still likely to come.
template <class LeftT, class RightT, class LeftMaskT = detail::NoMask, class RightMaskT = detail::NoMask>
class SemiGlobalView : public ImageViewBase<SemiGlobalView<LeftT, RightT, LeftMaskT, RightMaskT>> {
public:
  using pixel_type = PixelMask<Vector2f>;
  using result_type = pixel_type;
  using prerasterize_type = BufferView<pixel_type>;

  SemiGlobalView(LeftT left, RightT right, LeftMaskT left_mask, RightMaskT right_mask, BBox2i search,
                 SemiGlobalOptions options)
      : m_left(std::move(left)), m_right(std::move(right)), m_lmask(std::move(left_mask)),
        m_rmask(std::move(right_mask)), m_search(search), m_options(options),
        m_state(std::make_shared<State>()) {
    check_semi_global_options("semi_global_view", options);
    if (search.width() < 0 || search.height() < 0)
      vw_throw(ArgumentErr() << "semi_global_view: empty search range");
    if constexpr (!std::is_same_v<LeftMaskT, detail::NoMask>)
      if (m_lmask.cols() != m_left.cols() || m_lmask.rows() != m_left.rows())
        vw_throw(ArgumentErr() << "semi_global_view: the left mask is not the size of the left image");
    if constexpr (!std::is_same_v<RightMaskT, detail::NoMask>)
      if (m_rmask.cols() != m_right.cols() || m_rmask.rows() != m_right.rows())
        vw_throw(ArgumentErr() << "semi_global_view: the right mask is not the size of the right image");
  }

  int32 cols() const { return m_left.cols(); }
  int32 rows() const { return m_left.rows(); }
  int32 planes() const { return 1; }

  pixel_type operator()(int32 x, int32 y, int32 = 0) const {
    ImageView<pixel_type> const b = block(x / m_options.block_size, y / m_options.block_size);
    return b(x % m_options.block_size, y % m_options.block_size);
  }

  prerasterize_type prerasterize(BBox2i const& bbox) const {
    ImageView<pixel_type> out(bbox.width(), bbox.height());
    int32 const bs = m_options.block_size;
    for (int32 by = bbox.min().y() / bs; by * bs < bbox.max().y(); ++by)
      for (int32 bx = bbox.min().x() / bs; bx * bs < bbox.max().x(); ++bx) {
        ImageView<pixel_type> const b = block(bx, by);
        BBox2i part(bx * bs, by * bs, b.cols(), b.rows());
        part.crop(bbox);
        for (int32 y = part.min().y(); y < part.max().y(); ++y)
          for (int32 x = part.min().x(); x < part.max().x(); ++x)
            out(x - bbox.min().x(), y - bbox.min().y()) = b(x - bx * bs, y - by * bs);
      }
    return prerasterize_type(std::move(out), bbox.min().x(), bbox.min().y(), cols(), rows());
  }

  MemoryReads reads_memory(MemoryLayout const& dest) const {
    return reads_elsewhere(view_reads_memory(m_left, dest) | view_reads_memory(m_right, dest));
  }

  /// The largest cost volume and buffers one block has used so far, in bytes.
  int64 peak_block_bytes() const { return m_state->peak_bytes.load(); }

private:
  using Block = ImageView<pixel_type>;
  struct State {
    std::mutex mutex;
    std::map<int64, std::shared_future<Block>> blocks;
    std::deque<int64> order;  // oldest first, for eviction
    std::atomic<int64> peak_bytes{0};
  };

  Block block(int32 bx, int32 by) const {
    int64 const key = int64(by) * ((cols() + m_options.block_size - 1) / m_options.block_size) + bx;
    std::promise<Block> promise;
    std::shared_future<Block> future;
    bool compute = false;
    {
      std::lock_guard<std::mutex> lock(m_state->mutex);
      auto it = m_state->blocks.find(key);
      if (it != m_state->blocks.end()) {
        future = it->second;
      } else {
        future = promise.get_future().share();
        m_state->blocks.emplace(key, future);
        m_state->order.push_back(key);
        compute = true;
        // Keep about one block row: a tiled writer visits the blocks row by row, each of its
        // tile rows crossing the same blocks.
        std::size_t const keep = std::size_t((cols() + m_options.block_size - 1) / m_options.block_size + 4);
        while (m_state->order.size() > keep) {
          m_state->blocks.erase(m_state->order.front());
          m_state->order.pop_front();
        }
      }
    }
    if (compute) {
      try {
        promise.set_value(compute_block(bx, by));
      } catch (...) {
        promise.set_exception(std::current_exception());
      }
    }
    return future.get();
  }

  Block compute_block(int32 bx, int32 by) const {
    int32 const bs = m_options.block_size, m = m_options.block_margin;
    BBox2i out(bx * bs, by * bs, bs, bs);
    out.crop(BBox2i(0, 0, cols(), rows()));
    BBox2i ctx = out;
    ctx.expand(m);
    ctx.crop(BBox2i(0, 0, cols(), rows()));
    // The right pixels ctx can match: ctx moved by the search box's corners.
    BBox2i rbox(ctx.min() + m_search.min(), ctx.max() + m_search.max());
    rbox.crop(BBox2i(0, 0, m_right.cols(), m_right.rows()));
    if (rbox.empty()) rbox = BBox2i(ctx.min().x(), ctx.min().y(), 0, 0);
    ImageView<float> const l = detail::read_float(m_left, ctx);
    ImageView<float> const r = detail::read_float(m_right, rbox);
    ImageView<uint8> lm, rm;
    if constexpr (!std::is_same_v<LeftMaskT, detail::NoMask>) lm = detail::read_mask(m_lmask, cols(), rows(), ctx);
    if constexpr (!std::is_same_v<RightMaskT, detail::NoMask>)
      rm = detail::read_mask(m_rmask, m_right.cols(), m_right.rows(), rbox);
    SemiGlobalStats stats;
    ImageView<pixel_type> const d =
        detail::semi_global_core(l, r, lm, rm, rbox.min() - ctx.min(), m_search, m_options, &stats);
    int64 prev = m_state->peak_bytes.load();
    while (stats.peak_bytes > prev && !m_state->peak_bytes.compare_exchange_weak(prev, stats.peak_bytes)) {
    }
    ImageView<pixel_type> b(out.width(), out.height());
    for (int32 y = 0; y < out.height(); ++y)
      for (int32 x = 0; x < out.width(); ++x)
        b(x, y) = d(x + out.min().x() - ctx.min().x(), y + out.min().y() - ctx.min().y());
    return b;
  }

  LeftT m_left;
  RightT m_right;
  LeftMaskT m_lmask;
  RightMaskT m_rmask;
  BBox2i m_search;
  SemiGlobalOptions m_options;
  std::shared_ptr<State> m_state;
};

/// A lazy semi-global disparity map of left against right (any views of one channel).
template <ImageViewConcept L, ImageViewConcept R>
SemiGlobalView<L, R> semi_global_view(L const& left, R const& right, BBox2i search, SemiGlobalOptions const& options = {}) {
  return SemiGlobalView<L, R>(left, right, {}, {}, search, options);
}
/// The same with masks (non-zero = valid).
template <ImageViewConcept L, ImageViewConcept R, ImageViewConcept LM, ImageViewConcept RM>
SemiGlobalView<L, R, LM, RM> semi_global_view(L const& left, R const& right, LM const& left_mask, RM const& right_mask,
                                              BBox2i search, SemiGlobalOptions const& options = {}) {
  return SemiGlobalView<L, R, LM, RM>(left, right, left_mask, right_mask, search, options);
}

}  // namespace vw::stereo

#endif  // VW_STEREO_SEMIGLOBALMATCHER_H
