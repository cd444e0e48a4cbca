// Aliasing between the view an assignment evaluates and the memory it writes (`image =
// gaussian_filter(image, 3)`). The rasterizer asks the source view, before writing,
//
//   view_reads_memory(src, layout)   how evaluating src reads the memory described by layout:
//     MemoryReads::none              not at all (proven disjoint)
//     MemoryReads::pointwise         only pixel (x, y, p) of it while computing pixel (x, y, p),
//                                    through the same addresses (a = a * 2 + b): safe in place
//     MemoryReads::overlapping       any other way, or unknown: assign through a temporary
//
// A view answers through a member `MemoryReads reads_memory(MemoryLayout const&) const`. A view
// without one is taken to read the memory in any way (so it is assigned through a temporary,
// and is right whatever it does). Memory views compare their own layout; per-pixel views
// combine their children's answers; views that read their child elsewhere (filters, transforms,
// flips, crops) turn any read of their child into `overlapping` (reads_elsewhere below).
//
// Per region: view_reads_memory(src, layout, region) asks about the pixels `region` of src
// only (the rasterizer asks about all of them). A view that knows which child pixels a region
// reads answers `MemoryReads reads_memory(MemoryLayout const&, BBox2i const& region) const`
// with its child's answer over source_bbox(region) (ViewTraits.h): the filters, the
// convolution view, the lazy crop and ImageViewRef do, so `crop(im, 0, 0, 8, 8) =
// crop(gaussian_filter(im, 1), 50, 50, 8, 8)` reads none of the destination and is written
// in place, while a source box that reaches it is still assigned through a temporary. A
// memory view answers for the window of itself; any other view gives its whole answer.
// Layouts are compared row by row (memory_reads), so two windows of one image that interleave
// in memory but share no pixel (`crop(im, 0, 0, 8, 8)` and `crop(im, 30, 0, 8, 8)`) are none.
#ifndef VW_IMAGE_ALIASING_H
#define VW_IMAGE_ALIASING_H

#include <vw/FundamentalTypes.h>
#include <vw/Math/BBox.h>

#include <algorithm>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <utility>

namespace vw {

/// How a view reads one region of memory; ordered, so combining two answers is their max.
enum class MemoryReads : uint8 { none = 0, pointwise = 1, overlapping = 2 };

constexpr MemoryReads operator|(MemoryReads a, MemoryReads b) { return a < b ? b : a; }

/// What a view that reads its child at other positions than the one it computes reports.
constexpr MemoryReads reads_elsewhere(MemoryReads child) {
  return child == MemoryReads::none ? MemoryReads::none : MemoryReads::overlapping;
}

/// Memory pixels of a view: pixel (x, y, p) occupies the pixel_bytes bytes at address
/// origin + x * cstride + y * rstride + p * pstride (strides in bytes, any sign) for x < cols,
/// y < rows, p < planes. Addresses are integers, so no out-of-range pointer is ever formed.
struct MemoryLayout {
  std::uintptr_t origin = 0;
  std::ptrdiff_t cstride = 0, rstride = 0, pstride = 0;
  int32 cols = 0, rows = 0, planes = 0;
  std::size_t pixel_bytes = 0;
  bool everything = false;  ///< stands for all of memory (a destination that tells nothing)

  template <class T>
  static MemoryLayout of(T const* origin, int32 cols, int32 rows, int32 planes, std::ptrdiff_t cstride,
                         std::ptrdiff_t rstride, std::ptrdiff_t pstride) {
    auto const b = std::ptrdiff_t(sizeof(T));
    return {reinterpret_cast<std::uintptr_t>(origin), cstride * b, rstride * b, pstride * b,
            cols, rows, planes, sizeof(T), false};
  }
  static MemoryLayout all_memory() {
    MemoryLayout m;
    m.everything = true;
    return m;
  }

  bool empty() const { return !everything && (cols <= 0 || rows <= 0 || planes <= 0 || pixel_bytes == 0); }
  /// The pixels of region (clipped to cols x rows) as a layout of their own, whose pixel
  /// (0, 0) is (region.min.x, region.min.y) of this one.
  MemoryLayout window(BBox2i const& region) const {
    if (everything) return *this;
    int32 const x0 = std::max(region.min().x(), 0), y0 = std::max(region.min().y(), 0);
    int32 const x1 = std::min(region.max().x(), cols), y1 = std::min(region.max().y(), rows);
    MemoryLayout w = *this;
    w.cols = std::max(x1 - x0, 0), w.rows = std::max(y1 - y0, 0);
    if (w.cols > 0 && w.rows > 0) w.origin += std::uintptr_t(x0 * cstride + y0 * rstride);
    return w;
  }
  /// The bytes [begin, end) that hold the pixels (every byte in between, gaps included).
  std::uintptr_t begin() const {
    if (everything) return 0;
    return origin + std::uintptr_t(low(cstride, cols) + low(rstride, rows) + low(pstride, planes));
  }
  std::uintptr_t end() const {
    if (everything) return std::numeric_limits<std::uintptr_t>::max();
    return origin + std::uintptr_t(high(cstride, cols) + high(rstride, rows) + high(pstride, planes)) +
           pixel_bytes;
  }

private:
  static std::ptrdiff_t low(std::ptrdiff_t stride, int32 n) { return std::min<std::ptrdiff_t>(0, stride * (n - 1)); }
  static std::ptrdiff_t high(std::ptrdiff_t stride, int32 n) { return std::max<std::ptrdiff_t>(0, stride * (n - 1)); }
};

namespace detail {
inline std::ptrdiff_t floor_div(std::ptrdiff_t a, std::ptrdiff_t b) { return a / b - (a % b != 0 && (a < 0) != (b < 0)); }

/// True when no byte of a row of src lies in a row of dest, each row taken as the whole byte
/// span from its first to its last pixel (gaps between pixels included, so the answer errs on
/// the side of overlap). One test per src row and dest plane: dest's rows of a plane are spans
/// of the same length at a constant step. Above max_tests tests it gives up (false).
inline bool rows_disjoint(MemoryLayout const& src, MemoryLayout const& dest, std::ptrdiff_t max_tests = 1 << 20) {
  if (std::ptrdiff_t(src.rows) * src.planes * dest.planes > max_tests) return false;
  // Offsets relative to dest.origin: addresses differ by far less than 2^63.
  std::ptrdiff_t const shift = std::ptrdiff_t(src.origin - dest.origin);
  auto span = [](MemoryLayout const& m) {  // bytes of row 0 of plane 0, from the row's origin
    std::ptrdiff_t const c = m.cstride * (m.cols - 1);
    return std::pair{std::min<std::ptrdiff_t>(c, 0), std::max<std::ptrdiff_t>(c, 0) + std::ptrdiff_t(m.pixel_bytes)};
  };
  auto const [slo, shi] = span(src);
  auto const [dlo, dhi] = span(dest);
  std::ptrdiff_t const len = dhi - dlo;
  std::ptrdiff_t step = dest.rstride;
  std::ptrdiff_t first = dlo;  // of dest's lowest row of plane 0
  if (dest.rows <= 1) step = 0;
  if (step < 0) first += step * (dest.rows - 1), step = -step;
  for (int32 p = 0; p < src.planes; ++p)
    for (int32 y = 0; y < src.rows; ++y) {
      std::ptrdiff_t const a0 = shift + y * src.rstride + p * src.pstride + slo, a1 = a0 - slo + shi;
      for (int32 q = 0; q < dest.planes; ++q) {
        std::ptrdiff_t const b = first + q * dest.pstride;
        if (step == 0) {
          if (b < a1 && a0 < b + len) return false;
          continue;
        }
        // Rows k with b + k step < a1 and b + k step + len > a0.
        std::ptrdiff_t const kmin = std::max<std::ptrdiff_t>(floor_div(a0 - len - b, step) + 1, 0);
        std::ptrdiff_t const kmax = std::min<std::ptrdiff_t>(-floor_div(b - a1, step) - 1, dest.rows - 1);
        if (kmin <= kmax) return false;
      }
    }
  return true;
}
} // namespace detail

/// How reading the memory pixels `src` at each (x, y, p) meets the pixels `dest` written at
/// the same (x, y, p): disjoint byte ranges, or rows that share no byte, are none; the same
/// address for every pixel (same origin, pixel size and strides, where the size is above 1)
/// is pointwise; else overlapping.
inline MemoryReads memory_reads(MemoryLayout const& src, MemoryLayout const& dest) {
  if (src.empty() || dest.empty()) return MemoryReads::none;
  if (src.end() <= dest.begin() || dest.end() <= src.begin()) return MemoryReads::none;
  if (src.everything || dest.everything) return MemoryReads::overlapping;
  auto same = [](std::ptrdiff_t a, std::ptrdiff_t b, int32 n) { return n <= 1 || a == b; };
  bool const aligned = src.origin == dest.origin && src.pixel_bytes == dest.pixel_bytes &&
                       src.cols == dest.cols && src.rows == dest.rows && src.planes == dest.planes &&
                       same(src.cstride, dest.cstride, src.cols) &&
                       same(src.rstride, dest.rstride, src.rows) &&
                       same(src.pstride, dest.pstride, src.planes);
  if (aligned) return MemoryReads::pointwise;
  return detail::rows_disjoint(src, dest) ? MemoryReads::none : MemoryReads::overlapping;
}

/// The answer of view.reads_memory(dest), or overlapping for a view that has no such member.
template <class V> MemoryReads view_reads_memory(V const& view, MemoryLayout const& dest) {
  if constexpr (requires { { view.reads_memory(dest) } -> std::same_as<MemoryReads>; })
    return view.reads_memory(dest);
  else
    return MemoryReads::overlapping;
}

/// How evaluating the pixels `region` of view (its coordinates) reads dest: its answer
/// `view.reads_memory(dest, region)` when it has one; for a memory view (memory_layout())
/// that of its window over region (pointwise only when the window is all of it); else the
/// answer for the whole view, which holds for every region of it.
template <class V> MemoryReads view_reads_memory(V const& view, MemoryLayout const& dest, BBox2i const& region) {
  if (region.empty()) return MemoryReads::none;
  if constexpr (requires { { view.reads_memory(dest, region) } -> std::same_as<MemoryReads>; }) {
    return view.reads_memory(dest, region);
  } else if constexpr (requires { { view.memory_layout() } -> std::same_as<MemoryLayout>; }) {
    MemoryLayout const whole = view.memory_layout();
    if (region.min().x() <= 0 && region.min().y() <= 0 && region.max().x() >= whole.cols &&
        region.max().y() >= whole.rows)
      return view_reads_memory(view, dest);
    return reads_elsewhere(memory_reads(whole.window(region), dest));
  } else {
    return view_reads_memory(view, dest);
  }
}

/// The answer of a view that computes a region from the pixels `source` of child (its
/// source_bbox of the region; empty when it reads none): reads_elsewhere of the child's.
template <class ChildT>
MemoryReads reads_elsewhere_over(ChildT const& child, MemoryLayout const& dest, BBox2i const& source) {
  return source.empty() ? MemoryReads::none : reads_elsewhere(view_reads_memory(child, dest, source));
}

/// The memory a destination view writes: its memory_layout() when it has one, else all of
/// memory (so any source that reads memory is assigned through a temporary).
template <class V> MemoryLayout written_memory(V const& dest) {
  if constexpr (requires { { dest.memory_layout() } -> std::same_as<MemoryLayout>; })
    return dest.memory_layout();
  else
    return MemoryLayout::all_memory();
}

} // namespace vw

#endif // VW_IMAGE_ALIASING_H
