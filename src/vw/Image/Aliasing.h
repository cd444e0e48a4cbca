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
// The question is about the whole view, so it does not use source_bbox (ViewTraits.h): for
// a whole output the box read is, for every library view but a lazy crop, all of its
// child. Narrowing it (`crop(im, 0, 0, 8, 8) = crop(gaussian_filter(im), 50, 50, 8, 8)` reads
// none of the destination) would need the question asked per region; today such an
// assignment is right, through a temporary.
#ifndef VW_IMAGE_ALIASING_H
#define VW_IMAGE_ALIASING_H

#include <vw/FundamentalTypes.h>

#include <algorithm>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <limits>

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

/// How reading the memory pixels `src` at each (x, y, p) meets the pixels `dest` written at
/// the same (x, y, p): disjoint byte ranges are none; the same address for every pixel (same
/// origin, pixel size and strides, where the size is above 1) is pointwise; else overlapping.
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
  return aligned ? MemoryReads::pointwise : MemoryReads::overlapping;
}

/// The answer of view.reads_memory(dest), or overlapping for a view that has no such member.
template <class V> MemoryReads view_reads_memory(V const& view, MemoryLayout const& dest) {
  if constexpr (requires { { view.reads_memory(dest) } -> std::same_as<MemoryReads>; })
    return view.reads_memory(dest);
  else
    return MemoryReads::overlapping;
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
