// The rasterizer: evaluates a view tile by tile, in parallel on the Core thread pool. Every
// assignment of a view and every file write goes through it.
//
//   rasterize(view, dest)                  dest = view (dest of the same size)
//   rasterize(view, dest, options)         the same with a thread count, a tile size, progress
//   rasterize_to_sink(view, sink, options) each tile to sink(ImageView<P> const& tile,
//                                          BBox2i const& where), from worker threads
//   rasterize(src, dest, bbox)             the inner step: dest(i, j, p) =
//                                          src(bbox.min.x + i, bbox.min.y + j, p), unchecked
//
// The output is cut into a grid of tiles (BlockGrid) whose shape comes from the view's tile
// hint (TileHint.h: full-width bands of rows for per-pixel views and filters, 256 x 256 squares
// for transforms, FFT convolution and block caches; a composed view takes its children's
// strictest), unless
// options.tile_size says otherwise. Each tile asks the view for what it reads
// (view.prerasterize(tile): a filter materializes its padded input there) and runs the row
// loops on it; a view that PrefersDirectRasterize writes a memory destination's window itself.
// Each pixel is computed by exactly one tile and no tile reads another's output, so results
// are identical for any tile size and thread count. Tiles are handed out in row-major order;
// progress is the fraction of tiles done, an abort request stops starting tiles and throws
// vw::Aborted, and the first exception of a tile is rethrown once the running ones return.
//
// rasterize(view, dest) first asks the view whether it reads dest's memory (Aliasing.h). A
// view that reads it other than pixel for pixel (`a = transpose(a)`, `a = gaussian_filter(a,
// 3)`, or a view that cannot tell) is rasterized into a fresh image that is then copied into
// dest, so the result is always that of a fresh destination; a per-pixel update (`a = a * 2 +
// b`, `a += b`) is written in place. rasterize(src, dest, bbox) is the unchecked inner step
// views use to fill their own buffers.
#ifndef VW_IMAGE_RASTERIZE_H
#define VW_IMAGE_RASTERIZE_H

#include <vw/Core/Exception.h>
#include <vw/Core/Progress.h>
#include <vw/Core/ScratchArena.h>
#include <vw/Core/Thread.h>
#include <vw/Core/ThreadPool.h>
#include <vw/Image/ImageViewBase.h>
#include <vw/Image/ViewTraits.h>
#include <vw/Image/TileHint.h>
#include <vw/Math/Vector.h>

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstring>
#include <memory>
#include <type_traits>
#include <utility>

namespace vw {

template <class PixelT> class ImageView;
template <class PixelT> class StridedView;

/// How the rasterizer splits and runs the work.
struct RasterizeOptions {
  int num_threads = 0;  ///< 0: Thread::default_num_threads(); 1: serially on the caller
  /// Tiles of this size; a component <= 0 is the view's hint's (TileHint.h): {0, 0} lets the
  /// view choose, {0, 16} is bands of 16 rows for a per-pixel view, {w, h} is w x h blocks.
  Vector2i tile_size = Vector2i(0, 0);
  ProgressCallback const* progress = nullptr;  ///< told the fraction of tiles done
};

/// The division of a cols x rows image into tiles (blocks) of (at most) block_size, numbered
/// row-major: block (i, j) covers [i * bw, min((i + 1) * bw, cols)) x [j * bh, min((j + 1) *
/// bh, rows)), so blocks at the right and bottom edges are smaller when the size does not
/// divide the image.
class BlockGrid {
public:
  BlockGrid(int32 cols, int32 rows, Vector2i const& block_size)
      : m_cols(cols), m_rows(rows), m_bw(block_size.x()), m_bh(block_size.y()) {
    if (m_bw <= 0 || m_bh <= 0)
      vw_throw(ArgumentErr() << "Block size must be positive, not " << m_bw << "x" << m_bh);
    if (cols < 0 || rows < 0)
      vw_throw(ArgumentErr() << "BlockGrid: negative image size " << cols << "x" << rows);
    m_nx = cols == 0 ? 0 : int32((int64(cols) + m_bw - 1) / m_bw);
    m_ny = rows == 0 ? 0 : int32((int64(rows) + m_bh - 1) / m_bh);
  }

  int32 blocks_x() const { return m_nx; }
  int32 blocks_y() const { return m_ny; }
  std::size_t size() const { return std::size_t(m_nx) * std::size_t(m_ny); }
  Vector2i block_size() const { return Vector2i(m_bw, m_bh); }

  /// Block (i, j) of the grid.
  BBox2i bbox(int32 i, int32 j) const {
    int32 const x = i * m_bw, y = j * m_bh;
    return BBox2i(x, y, std::min(m_bw, m_cols - x), std::min(m_bh, m_rows - y));
  }
  /// Block number k, row-major.
  BBox2i bbox(std::size_t k) const { return bbox(int32(k % std::size_t(m_nx)), int32(k / std::size_t(m_nx))); }
  /// Column and row of the block holding pixel column x / row y.
  int32 block_col(int32 x) const { return x / m_bw; }
  int32 block_row(int32 y) const { return y / m_bh; }
  std::size_t index(int32 i, int32 j) const { return std::size_t(j) * std::size_t(m_nx) + std::size_t(i); }

private:
  int32 m_cols, m_rows, m_bw, m_bh, m_nx = 0, m_ny = 0;
};

namespace detail {

/// The inner loops: dest(dx + i, dy + j, p) = src(bbox.min.x + i, bbox.min.y + j, p). Rows
/// are fetched once per row and indexed per pixel, so memory rows become raw pointer loops.
template <class SrcT, class DestT>
void rasterize_rows(SrcT const& src, DestT const& dest, BBox2i const& bbox, int32 dx, int32 dy) {
  using DestPixel = typename std::remove_cvref_t<DestT>::pixel_type;
  using InRow = decltype(src.row(0, 0));
  using OutRow = decltype(dest.row(0, 0));
  // Memory rows of the same trivially copyable pixel type are copied whole: an element loop
  // over 3-byte pixels (RGB8) does not vectorize and stalls on every store.
  constexpr bool copy_whole_rows =
      IsUnitStrideRow_v<InRow> && IsUnitStrideRow_v<OutRow> &&
      std::is_lvalue_reference_v<decltype(std::declval<InRow>()[0])> &&
      std::is_same_v<std::remove_cvref_t<decltype(std::declval<InRow>()[0])>, DestPixel> &&
      std::is_trivially_copyable_v<DestPixel>;
  int32 const x0 = bbox.min().x(), y0 = bbox.min().y();
  int32 const width = bbox.width(), height = bbox.height();
  int32 const planes = dest.planes();
  for (int32 p = 0; p < planes; ++p) {
    for (int32 j = 0; j < height; ++j) {
      auto const in = src.row(y0 + j, p);
      auto const out = dest.row(dy + j, p);
      if constexpr (copy_whole_rows) {
        if (width > 0) std::memmove(&out[dx], &in[x0], std::size_t(width) * sizeof(DestPixel));
      } else {
        for (int32 i = 0; i < width; ++i)
          out[dx + i] = convert_pixel_for_assignment<DestPixel>(in[x0 + i]);
      }
    }
  }
}

inline void check_rasterize_sizes(int32 src_planes, BBox2i const& bbox, int32 cols, int32 rows,
                                  int32 planes) {
  if (bbox.width() != cols || bbox.height() != rows || src_planes != planes)
    vw_throw(ArgumentErr() << "rasterize: a " << bbox.width() << "x" << bbox.height() << "x"
                           << src_planes << " region into a " << cols << "x" << rows << "x"
                           << planes << " destination");
}

/// Views over memory with strides (ImageView, StridedView).
template <class M>
concept StridedMemory = requires(M const& m) {
  m.data();
  m.cstride();
  m.rstride();
  m.pstride();
};

/// The bbox region of memory view m as a StridedView onto its pixels (non-owning: valid while
/// m's memory lives).
template <StridedMemory M> auto memory_window(M const& m, BBox2i const& bbox) {
  using P = std::remove_pointer_t<decltype(m.data())>;
  P* const origin = m.data() + bbox.min().x() * m.cstride() + bbox.min().y() * m.rstride();
  return StridedView<P>(nullptr, origin, bbox.width(), bbox.height(), m.planes(), m.cstride(), m.rstride(),
                        m.pstride());
}

/// Scratch images at most this large are borrowed from the thread's scratch arena; larger
/// ones are allocated (in huge pages) like any ImageView.
inline constexpr std::size_t max_scratch_image_bytes = std::size_t(8) << 20;

/// A cols x rows x planes image for a tile buffer, its pixels unspecified (the caller
/// overwrites them all): borrowed from the calling thread's scratch arena (Core/ScratchArena.h)
/// and given back when the last view of it goes, so tile after tile reuses the same memory.
template <class PixelT> ImageView<PixelT> scratch_image(int32 cols, int32 rows, int32 planes) {
  if constexpr (std::is_trivially_copyable_v<PixelT> && std::is_trivially_destructible_v<PixelT> &&
                alignof(PixelT) <= scratch_alignment) {
    if (cols > 0 && rows > 0 && planes > 0) {
      std::size_t const bytes = std::size_t(cols) * std::size_t(rows) * std::size_t(planes) * sizeof(PixelT);
      if (bytes <= max_scratch_image_bytes) {
        std::shared_ptr<void> memory = borrow_scratch(bytes);
        auto* const data = static_cast<PixelT*>(memory.get());
        return ImageView<PixelT>(std::move(memory), data, cols, rows, planes);
      }
    }
  }
  return ImageView<PixelT>(cols, rows, planes);
}

/// The tile size the rasterizer cuts a cols x rows output of hint `hint` into (see
/// RasterizeOptions).
inline Vector2i rasterize_tile_size(TileHint hint, int32 cols, int32 rows, RasterizeOptions const& options) {
  Vector2i size = tile_size_of(hint, cols, rows);
  if (options.tile_size.x() > 0) size.x() = options.tile_size.x();
  if (options.tile_size.y() > 0) size.y() = options.tile_size.y();
  return size;
}
/// ... for a view type V (its compile-time hint).
template <class V> Vector2i rasterize_tile_size(int32 cols, int32 rows, RasterizeOptions const& options) {
  return rasterize_tile_size(tile_hint_v<V>, cols, rows, options);
}
/// ... for the view itself (its hint at run time: tile_hint_of, TileHint.h).
template <class V> Vector2i rasterize_tile_size(V const& view, RasterizeOptions const& options) {
  return rasterize_tile_size(tile_hint_of(view), view.cols(), view.rows(), options);
}

/// One tile of src into dest at the same position.
template <class SrcT, class DestT> void rasterize_tile(SrcT const& src, DestT const& dest, BBox2i const& tile) {
  if constexpr (PrefersDirectRasterize<SrcT>::value && StridedMemory<DestT>)
    src.rasterize(memory_window(dest, tile), tile);
  else
    rasterize_rows(src.prerasterize(tile), dest, tile, tile.min().x(), tile.min().y());
}

template <class F> void run_tiles(std::size_t count, F&& body, RasterizeOptions const& options) {
  if (options.progress) vw::parallel_for(count, body, *options.progress, options.num_threads);
  else vw::parallel_for(count, body, options.num_threads);
}

/// All of src into the same-sized dest, tile by tile, unchecked: dest must be fresh or not
/// read by src (rasterize(src, dest, options) checks).
template <class SrcT, class DestT>
void rasterize_tiles(SrcT const& src, DestT const& dest, RasterizeOptions const& options) {
  int32 const cols = src.cols(), rows = src.rows();
  if (cols == 0 || rows == 0 || src.planes() == 0) {
    if (options.progress) options.progress->report_finished();
    return;
  }
  BlockGrid const grid(cols, rows, rasterize_tile_size(src, options));
  run_tiles(grid.size(), [&](std::size_t k) { rasterize_tile(src, dest, grid.bbox(k)); }, options);
}

/// True when src reads the memory dest writes other than pixel for pixel (or cannot tell),
/// so that writing dest while src is evaluated would change what src reads. Asked of all of
/// src's pixels, so views that know what a region reads (Aliasing.h) narrow it.
template <class SrcT, class DestT> bool must_rasterize_through_temporary(SrcT const& src, DestT const& dest) {
  return view_reads_memory(src, written_memory(dest), BBox2i(0, 0, src.cols(), src.rows())) ==
         MemoryReads::overlapping;
}

/// The number of temporaries rasterize_checked has made, for tests that observe whether an
/// assignment went through one.
inline std::atomic<std::size_t> aliasing_temporaries{0};

/// run(src, dest, first), through a fresh image of dest's pixel type when src reads dest's
/// memory (first: whether this is the pass that evaluates src).
template <class SrcT, class DestT, class RunT> void rasterize_checked(SrcT const& src, DestT const& dest, RunT&& run) {
  if (must_rasterize_through_temporary(src, dest)) {
    aliasing_temporaries.fetch_add(1, std::memory_order_relaxed);
    ImageView<typename std::remove_cvref_t<DestT>::pixel_type> fresh(src.cols(), src.rows(), src.planes());
    run(src, fresh, true);
    run(fresh, dest, false);  // a plain copy: fresh shares no memory with dest
  } else {
    run(src, dest, true);
  }
}

} // namespace detail

/// Writes the bbox region of src into dest, which must be bbox-sized. src must be readable
/// over bbox as it is (call src.prerasterize(bbox) first for views that need it), and must
/// not read dest's memory other than pixel for pixel (nothing here checks).
template <class SrcT, class DestT> void rasterize(SrcT const& src, DestT const& dest, BBox2i const& bbox) {
  detail::check_rasterize_sizes(src.planes(), bbox, dest.cols(), dest.rows(), dest.planes());
  detail::rasterize_rows(src, dest, bbox, 0, 0);
}

/// Rasterizes all of view into the same-sized dest, tile by tile in parallel (see the top of
/// this file), through a temporary when view reads dest's memory.
template <ImageViewConcept V, class DestT>
void rasterize(V const& view, DestT const& dest, RasterizeOptions const& options = {}) {
  detail::check_rasterize_sizes(view.planes(), BBox2i(0, 0, view.cols(), view.rows()), dest.cols(), dest.rows(),
                                dest.planes());
  detail::rasterize_checked(view, dest, [&](auto const& src, auto const& out, bool first) {
    RasterizeOptions o = options;
    if (!first) o.progress = nullptr;  // the copy out of a temporary is not reported
    detail::rasterize_tiles(src, out, o);
  });
}

/// Computes view tile by tile (the tiles of rasterize(view, dest, options)) and calls
/// sink(ImageView<P> const& tile, BBox2i const& where) for each, exactly once, in no
/// particular order and possibly from several threads at once (the sink must be thread-safe).
/// `tile` holds the pixels of `where` (tile(0, 0) is view(where.min())); it is scratch memory
/// (Core/ScratchArena.h), reused for a later tile once the sink returns unless the sink keeps
/// a copy of it, so at most one tile per thread is alive beyond what the sink keeps.
/// Progress, abort and exceptions (the sink's too) as for rasterize.
template <ImageViewConcept V, class SinkT>
void rasterize_to_sink(V const& view, SinkT&& sink, RasterizeOptions const& options = {}) {
  using P = view_pixel_t<V>;
  int32 const cols = view.cols(), rows = view.rows(), planes = view.planes();
  if (cols == 0 || rows == 0 || planes == 0) {
    if (options.progress) options.progress->report_finished();
    return;
  }
  BlockGrid const grid(cols, rows, detail::rasterize_tile_size(view, options));
  auto body = [&](std::size_t k) {
    BBox2i const where = grid.bbox(k);
    ImageView<P> tile = detail::scratch_image<P>(where.width(), where.height(), planes);
    view.rasterize(tile, where);
    sink(std::as_const(tile), where);
  };
  detail::run_tiles(grid.size(), body, options);
}

} // namespace vw

#endif // VW_IMAGE_RASTERIZE_H
