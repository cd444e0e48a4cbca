// The cost volume of the semi-global matchers (SemiGlobalMatcher.h) and its aggregation
// along scan-line paths. The volume is ragged: each pixel has its own box of disparity
// labels, stored one after the other, so memory follows the disparity spread each pixel
// really searches (set from a coarser pyramid level) rather than width x height x range.
#ifndef VW_STEREO_DETAIL_SEMIGLOBALAGGREGATE_H
#define VW_STEREO_DETAIL_SEMIGLOBALAGGREGATE_H

#include <vw/FundamentalTypes.h>
#include <vw/Image/ImageBuffer.h>
#include <vw/Image/ImageView.h>

#include <cstddef>
#include <memory>

namespace vw::stereo::detail {

/// n values of a type for which all-zero bytes are a value, zero-filled, from the image
/// allocator: from 4 MiB up on huge pages, which cost far less to touch than 4 KiB ones
/// (the volumes here are touched once per matching, so first-touch faults mattered).
template <class T> class ZeroedBuffer {
public:
  ZeroedBuffer() = default;
  explicit ZeroedBuffer(std::size_t n) : m_mem(n ? vw::detail::allocate_zeroed_pixels(n * sizeof(T)) : nullptr), m_n(n) {}
  T* data() const { return static_cast<T*>(m_mem.get()); }
  T& operator[](std::size_t i) const { return data()[i]; }
  std::size_t size() const { return m_n; }
  bool empty() const { return m_n == 0; }
  T* begin() const { return data(); }
  T* end() const { return data() + m_n; }
  T& back() const { return data()[m_n - 1]; }
  void reset() { m_mem.reset(), m_n = 0; }

private:
  std::shared_ptr<void> m_mem;
  std::size_t m_n = 0;
};

/// Labels are stored in rows of a multiple of this many (the vector loops then have no
/// scalar tails); the padding labels, "phantoms", have the cost kPhantomCost and never win.
inline constexpr int32 kLabelQuantum = 16;
inline constexpr uint8 kPhantomCost = 255;
/// The summed cost of a phantom label is at least this (4 or 8 paths of INF, modulo 2^16),
/// above any real sum (< 8 x kMaxPathCost).
inline constexpr uint16 kPhantomSum = 65528;

/// The labels of one pixel: dx in [x0, x0 + nx), dy in [y0, y0 + ny), stored dy-major in
/// rows of stride() labels.
struct LabelBox {
  int32 x0 = 0, y0 = 0, nx = 0, ny = 0;
  int32 stride() const { return (nx + kLabelQuantum - 1) / kLabelQuantum * kLabelQuantum; }
  int64 size() const { return int64(stride()) * ny; }  ///< stored labels, phantoms included
  bool operator==(LabelBox const&) const = default;
};

/// The label boxes of a cols x rows image and where each pixel's labels start.
struct RaggedVolume {
  int32 cols = 0, rows = 0;
  ZeroedBuffer<LabelBox> box;   ///< per pixel, row-major
  ZeroedBuffer<int64> offset;   ///< per pixel, plus the total at the end
  int64 labels() const { return offset.empty() ? 0 : offset.back(); }
  LabelBox const& at(int32 x, int32 y) const { return box[std::size_t(y) * cols + x]; }
  int64 start(int32 x, int32 y) const { return offset[std::size_t(y) * cols + x]; }
  /// Fills offset from box.
  void finish();
};

struct AggregateParams {
  int paths = 8;        ///< 8 or 4
  bool mgm = false;     ///< each path step averages two neighbours (Facciolo et al.)
  uint16 p1 = 10, p2 = 120;
  float p2_gradient_scale = 0;  ///< P2 / (1 + scale |I(p) - I(q)|) (at least P1); 0 = constant
};

/// The largest value a path cost may take: every per-path cost is below cost_max + p2, so
/// eight of them sum below 65536 when cost_max + p2 < kMaxPathCost.
inline constexpr int kMaxPathCost = 8000;

/// Sums the path costs of every label into sum (one uint16 per label, zero on entry). The
/// paths are scanned in two groups (forward: top-down, left to right; backward: the
/// reverse); with threads >= 2 the groups run at once, the backward one into `scratch`
/// (labels() values, zero on entry, may be null for one thread). Integer sums: the result does not
/// depend on the thread count. intensity (same size, may be empty) drives the adaptive P2.
void aggregate_costs(RaggedVolume const& volume, uint8 const* cost, ImageView<float> const& intensity,
                     AggregateParams const& params, int threads, uint16* sum, uint16* scratch);

/// cost[i] = popcount(code ^ right[i]) for i < n (the census Hamming distances of one pixel).
void census_cost_run(uint64 code, uint64 const* right, int32 n, uint8* cost);

}  // namespace vw::stereo::detail

#endif  // VW_STEREO_DETAIL_SEMIGLOBALAGGREGATE_H
