// BlockRasterizeView: a view that caches an expensive view block by block.
//
//   auto cached = block_cache(expensive, {256, 256});   // computed per block on demand,
//   cached(10, 20);                                      // kept in vw_system_cache()
//   ImageView<float> out = cached;                       // tiles fall on the blocks
//
// Blocks are those of a BlockGrid (Rasterize.h) over the image. DiskImageView reads files
// through one. The rasterizer itself (tiles, threads, sinks) is in Rasterize.h.
#ifndef VW_IMAGE_BLOCKRASTERIZE_H
#define VW_IMAGE_BLOCKRASTERIZE_H

#include <vw/Core/Cache.h>
#include <vw/Core/Exception.h>
#include <vw/Core/Progress.h>
#include <vw/Core/ThreadPool.h>
#include <vw/Image/BufferView.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/ImageViewBase.h>
#include <vw/Image/Rasterize.h>
#include <vw/Math/Vector.h>

#include <algorithm>
#include <cstddef>
#include <memory>
#include <type_traits>
#include <utility>
#include <vector>

namespace vw {

/// The block size used when none is given.
inline Vector2i default_block_size() { return Vector2i(256, 256); }

/// A view that computes the view it wraps one block at a time, on demand, and keeps the
/// blocks in a vw::Cache (each block is one cache entry of its size in bytes), so reading a
/// region again costs a copy, not a recomputation, while the cache holds it. Evicted blocks
/// are recomputed when read again. Copies share the blocks. Thread-safe: any number of
/// threads may read one BlockRasterizeView (the child's rasterize must be safe to call
/// concurrently, as for rasterize).
///
/// prerasterize(bbox) inside one block returns a BufferView on the cached block itself (no
/// copy); across blocks it assembles them into a buffer. The cached pixels are shared:
/// writing through a prerasterized view is not allowed.
template <class ViewT> class BlockRasterizeView : public ImageViewBase<BlockRasterizeView<ViewT>> {
  struct State;

public:
  using pixel_type = view_pixel_t<ViewT>;
  using result_type = pixel_type;
  using prerasterize_type = BufferView<pixel_type>;
  using block_type = ImageView<pixel_type>;
  /// Square tiles, so that the rasterizer's 256 x 256 tiles fall on default-sized blocks.
  static constexpr TileHint tile_hint = TileHint::squares;

  /// The cache generator of one block.
  struct BlockGenerator {
    using value_type = block_type;
    std::shared_ptr<ViewT const> view;
    BBox2i bbox;
    std::size_t size() const {
      return std::size_t(bbox.width()) * std::size_t(bbox.height()) * std::size_t(view->planes()) *
             sizeof(pixel_type);
    }
    std::shared_ptr<block_type> generate() const {
      auto block = std::make_shared<block_type>(bbox.width(), bbox.height(), view->planes());
      view->rasterize(*block, bbox);
      return block;
    }
  };

  BlockRasterizeView(ViewT view, Vector2i const& block_size = default_block_size(),
                     Cache& cache = vw_system_cache())
      : m_state(make_state(std::move(view), block_size, cache)) {}

  int32 cols() const { return m_state->cols; }
  int32 rows() const { return m_state->rows; }
  int32 planes() const { return m_state->planes; }

  /// One pixel (one cache access: for random reads; loops should use rasterize).
  pixel_type operator()(int32 x, int32 y, int32 p = 0) const {
    BlockGrid const& g = m_state->grid;
    int32 const i = g.block_col(x), j = g.block_row(y);
    std::shared_ptr<block_type> const b = block(i, j);
    Vector2i const bs = g.block_size();
    return (*b)(x - i * bs.x(), y - j * bs.y(), p);
  }

  /// Row accessor: keeps the block of the last index read and reads it through a pointer;
  /// moving to another block costs one cache access. Valid while a copy of the view lives.
  class Row {
  public:
    Row(BlockRasterizeView const* view, int32 y, int32 p) : m_state(view->m_state.get()), m_y(y), m_p(p) {}
    pixel_type operator[](int32 x) const {
      if (x < m_x0 || x >= m_x1) [[unlikely]] load(x);
      return m_ptr[x - m_x0];
    }

  private:
    void load(int32 x) const {
      BlockGrid const& g = m_state->grid;
      int32 const i = g.block_col(x), j = g.block_row(m_y);
      BBox2i const bb = g.bbox(i, j);
      m_block = m_state->handles[g.index(i, j)].get();
      m_ptr = &(*m_block)(0, m_y - bb.min().y(), m_p);
      m_x0 = bb.min().x();
      m_x1 = bb.max().x();
    }
    State const* m_state;
    int32 m_y, m_p;
    mutable std::shared_ptr<block_type> m_block;
    mutable pixel_type const* m_ptr = nullptr;
    mutable int32 m_x0 = 0, m_x1 = 0;
  };
  Row row(int32 y, int32 p = 0) const { return Row(this, y, p); }

  prerasterize_type prerasterize(BBox2i const& bbox) const {
    BlockGrid const& g = m_state->grid;
    if (!bbox.empty()) {
      int32 const i = g.block_col(bbox.min().x()), j = g.block_row(bbox.min().y());
      BBox2i const bb = g.bbox(i, j);
      if (bb.contains(bbox))
        return prerasterize_type(*block(i, j), bb.min().x(), bb.min().y(), cols(), rows());
    }
    return make_buffer_view(*this, bbox);
  }

  /// Copies the bbox region into dest from the blocks it meets.
  template <class DestT> void rasterize(DestT const& dest, BBox2i const& bbox) const {
    detail::check_rasterize_sizes(planes(), bbox, dest.cols(), dest.rows(), dest.planes());
    if (bbox.empty()) return;
    BlockGrid const& g = m_state->grid;
    int32 const i0 = g.block_col(bbox.min().x()), i1 = g.block_col(bbox.max().x() - 1);
    int32 const j0 = g.block_row(bbox.min().y()), j1 = g.block_row(bbox.max().y() - 1);
    for (int32 j = j0; j <= j1; ++j)
      for (int32 i = i0; i <= i1; ++i) {
        BBox2i const bb = g.bbox(i, j);
        BBox2i const part = intersection(bb, bbox);
        BufferView<pixel_type> const src(*block(i, j), bb.min().x(), bb.min().y(), cols(), rows());
        detail::rasterize_rows(src, dest, part, part.min().x() - bbox.min().x(),
                               part.min().y() - bbox.min().y());
      }
  }

  /// Block (i, j), from the cache or computed now.
  std::shared_ptr<block_type> block(int32 i, int32 j) const {
    return m_state->handles[m_state->grid.index(i, j)].get();
  }
  BlockGrid const& grid() const { return m_state->grid; }
  Vector2i block_size() const { return m_state->grid.block_size(); }
  /// Reads its child by blocks, and keeps them (Aliasing.h).
  MemoryReads reads_memory(MemoryLayout const& dest) const { return reads_elsewhere(view_reads_memory(*m_state->view, dest)); }
  ViewT const& child() const { return *m_state->view; }
  /// Drops every block of this view from the cache.
  void invalidate() const {
    for (auto const& h : m_state->handles) h.invalidate();
  }

private:
  struct State {
    std::shared_ptr<ViewT const> view;
    int32 cols, rows, planes;
    BlockGrid grid;
    std::vector<Cache::Handle<BlockGenerator>> handles;
  };

  static std::shared_ptr<State const> make_state(ViewT view, Vector2i const& block_size, Cache& cache) {
    auto v = std::make_shared<ViewT const>(std::move(view));
    BlockGrid grid(v->cols(), v->rows(), block_size);
    std::vector<Cache::Handle<BlockGenerator>> handles;
    handles.reserve(grid.size());
    for (std::size_t k = 0; k < grid.size(); ++k) handles.push_back(cache.insert(BlockGenerator{v, grid.bbox(k)}));
    return std::make_shared<State const>(State{v, v->cols(), v->rows(), v->planes(), grid, std::move(handles)});
  }

  std::shared_ptr<State const> m_state;
};

template <class V> struct PrefersDirectRasterize<BlockRasterizeView<V>> : std::true_type {};

/// view, computed block by block on demand and cached in `cache` (see BlockRasterizeView).
template <ImageViewConcept V>
BlockRasterizeView<V> block_cache(V const& view, Vector2i const& block_size = default_block_size(),
                                  Cache& cache = vw_system_cache()) {
  return BlockRasterizeView<V>(view, block_size, cache);
}

} // namespace vw

#endif // VW_IMAGE_BLOCKRASTERIZE_H
