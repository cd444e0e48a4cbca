// Pixel memory for ImageView: aligned, shared, and on huge pages when large (a fresh 4 KiB
// page costs ~12 us to touch on this kind of VM; a 2 MiB page far less per byte).
#ifndef VW_IMAGE_IMAGEBUFFER_H
#define VW_IMAGE_IMAGEBUFFER_H

#include <cstddef>
#include <memory>

namespace vw::detail {

/// Zero-filled memory of `bytes` bytes, 64-byte aligned (2 MiB aligned, with
/// MADV_HUGEPAGE, from 4 MiB up). Throws vw::ArgumentErr for an absurd size and
/// std::bad_alloc when the system has no memory left.
std::shared_ptr<void> allocate_zeroed_pixels(std::size_t bytes);

/// The largest buffer allocate_zeroed_pixels accepts (guards against sizes read from a
/// lying file header): 1 TiB.
inline constexpr std::size_t max_image_buffer_bytes = std::size_t(1) << 40;

} // namespace vw::detail

#endif // VW_IMAGE_IMAGEBUFFER_H
