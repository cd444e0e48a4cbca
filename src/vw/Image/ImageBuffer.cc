// Allocation of ImageView pixel memory (see ImageBuffer.h).
#include <vw/Image/ImageBuffer.h>
#include <vw/Core/Exception.h>

#include <sys/mman.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <new>

namespace vw::detail {
namespace {

constexpr std::size_t kHugePage = std::size_t(2) << 20;
constexpr std::size_t kMapThreshold = std::size_t(4) << 20;

std::shared_ptr<void> map_huge(std::size_t bytes) {
  // Over-map by one huge page so the start can be aligned to 2 MiB; the kernel hands out
  // zero-filled pages, so no clearing pass is needed.
  std::size_t const length = bytes + kHugePage;
  void* raw = ::mmap(nullptr, length, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (raw == MAP_FAILED) throw std::bad_alloc();
  auto const base = reinterpret_cast<std::uintptr_t>(raw);
  auto const aligned = (base + kHugePage - 1) & ~(kHugePage - 1);
  void* start = reinterpret_cast<void*>(aligned);
  ::madvise(start, bytes, MADV_HUGEPAGE);  // advisory: ignore failure
  return std::shared_ptr<void>(start, [raw, length](void*) { ::munmap(raw, length); });
}

} // namespace

std::shared_ptr<void> allocate_zeroed_pixels(std::size_t bytes) {
  if (bytes > max_image_buffer_bytes)
    vw_throw(ArgumentErr() << "Image buffer of " << bytes << " bytes requested (limit "
                           << max_image_buffer_bytes << ")");
  if (bytes >= kMapThreshold) return map_huge(bytes);
  std::size_t const rounded = (bytes + 63) / 64 * 64;
  void* p = std::aligned_alloc(64, rounded == 0 ? 64 : rounded);
  if (!p) throw std::bad_alloc();
  std::memset(p, 0, rounded);
  return std::shared_ptr<void>(p, [](void* q) { std::free(q); });
}

} // namespace vw::detail
