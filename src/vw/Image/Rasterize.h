// The rasterizer: evaluates a view into a writable one, row span by row span, and in tiles
// in parallel on the Core thread pool. Every assignment of a view goes through here.
//
//   rasterize(src, dest, bbox)      dest(i, j, p) = src(bbox.min.x + i, bbox.min.y + j, p)
//   rasterize(src, dest)            the whole of src into a dest of the same size
//   rasterize_parallel(src, dest, options)
//                                   the same in tiles: each tile asks src.prerasterize(tile)
//                                   for what it reads (a filter materializes its padded
//                                   input there), then runs the row loops on it
// Results are identical for any thread count and tile size.
//
// rasterize(src, dest) and rasterize_parallel first ask src whether it reads dest's memory
// (Aliasing.h). A source that reads it other than pixel for pixel (`a = transpose(a)`,
// `a = gaussian_filter(a, 3)`, or a view that cannot tell) is rasterized into a fresh image
// that is then copied into dest, so the result is always that of a fresh destination; a
// per-pixel update (`a = a * 2 + b`, `a += b`) is written in place. rasterize(src, dest, bbox)
// is the unchecked inner step views use to fill their own buffers.
#ifndef VW_IMAGE_RASTERIZE_H
#define VW_IMAGE_RASTERIZE_H

#include <vw/Core/Exception.h>
#include <vw/Core/Progress.h>
#include <vw/Core/Thread.h>
#include <vw/Core/ThreadPool.h>
#include <vw/Image/ImageViewBase.h>
#include <vw/Image/ViewTraits.h>

#include <algorithm>
#include <cstddef>
#include <cstring>
#include <utility>
#include <type_traits>

namespace vw {

template <class PixelT> class ImageView;

/// How rasterize_parallel splits and runs the work.
struct RasterizeOptions {
  int num_threads = 0;          ///< 0: Thread::default_num_threads()
  int32 tile_rows = 0;          ///< rows per tile; 0: about 64K pixels per tile
  ProgressCallback const* progress = nullptr;  ///< told the fraction of tiles done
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

} // namespace detail

/// Writes the bbox region of src into dest, which must be bbox-sized. src must be readable
/// over bbox as it is (call src.prerasterize(bbox) first for views that need it), and must
/// not read dest's memory other than pixel for pixel (nothing here checks).
template <class SrcT, class DestT> void rasterize(SrcT const& src, DestT const& dest, BBox2i const& bbox) {
  detail::check_rasterize_sizes(src.planes(), bbox, dest.cols(), dest.rows(), dest.planes());
  detail::rasterize_rows(src, dest, bbox, 0, 0);
}

namespace detail {

/// True when src reads the memory dest writes other than pixel for pixel (or cannot tell),
/// so that writing dest while src is evaluated would change what src reads.
template <class SrcT, class DestT> bool must_rasterize_through_temporary(SrcT const& src, DestT const& dest) {
  return view_reads_memory(src, written_memory(dest)) == MemoryReads::overlapping;
}

/// run(src, dest), through a fresh image of dest's pixel type when src reads dest's memory.
template <class SrcT, class DestT, class RunT> void rasterize_checked(SrcT const& src, DestT const& dest, RunT&& run) {
  if (must_rasterize_through_temporary(src, dest)) {
    ImageView<typename std::remove_cvref_t<DestT>::pixel_type> fresh(src.cols(), src.rows(), src.planes());
    run(src, fresh, true);
    run(fresh, dest, false);  // a plain copy: fresh shares no memory with dest
  } else {
    run(src, dest, true);
  }
}

/// The tiles of rasterize_parallel, unchecked (dest must be fresh or not read by src).
template <class SrcT, class DestT>
void rasterize_bands(SrcT const& src, DestT const& dest, RasterizeOptions const& options) {
  int32 const cols = src.cols(), rows = src.rows();
  if (cols == 0 || rows == 0 || src.planes() == 0) return;
  int32 tile_rows = options.tile_rows > 0 ? options.tile_rows : std::max<int32>(1, 65536 / cols);
  tile_rows = std::min(tile_rows, rows);
  std::size_t const tiles = std::size_t((rows + tile_rows - 1) / tile_rows);
  auto body = [&](std::size_t t) {
    int32 const y = int32(t) * tile_rows;
    BBox2i const tile(0, y, cols, std::min(tile_rows, rows - y));
    detail::rasterize_rows(src.prerasterize(tile), dest, tile, 0, y);
  };
  if (options.progress) vw::parallel_for(tiles, body, *options.progress, options.num_threads);
  else vw::parallel_for(tiles, body, options.num_threads);
}

} // namespace detail

template <class SrcT, class DestT> void rasterize(SrcT const& src, DestT const& dest) {
  BBox2i const bbox(0, 0, src.cols(), src.rows());
  detail::check_rasterize_sizes(src.planes(), bbox, dest.cols(), dest.rows(), dest.planes());
  detail::rasterize_checked(src, dest, [&](auto const& s, auto const& d, bool) {
    detail::rasterize_rows(s.prerasterize(bbox), d, bbox, 0, 0);
  });
}

/// Rasterizes all of src into the same-sized dest, in bands of rows run in parallel.
template <class SrcT, class DestT>
void rasterize_parallel(SrcT const& src, DestT const& dest, RasterizeOptions const& options = {}) {
  int32 const cols = src.cols(), rows = src.rows();
  detail::check_rasterize_sizes(src.planes(), BBox2i(0, 0, cols, rows), dest.cols(), dest.rows(),
                                dest.planes());
  if (cols == 0 || rows == 0 || src.planes() == 0) {
    if (options.progress) options.progress->report_finished();
    return;
  }
  detail::rasterize_checked(src, dest, [&](auto const& s, auto const& d, bool first) {
    RasterizeOptions o = options;
    if (!first) o.progress = nullptr;  // the copy out of a temporary is not reported
    detail::rasterize_bands(s, d, o);
  });
}

} // namespace vw

#endif // VW_IMAGE_RASTERIZE_H
