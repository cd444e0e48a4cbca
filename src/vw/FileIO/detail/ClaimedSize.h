// The one check of the image size a file's header claims, made by the PNG, JPEG, TIFF and
// OpenEXR drivers before they allocate anything for the image: each side at least 1 and at
// most INT32_MAX, and at most the driver's max_pixels. (Not against the file's size: their
// blocks may be compressed, and TIFF's may be sparse; TIFF checks each block's offset and
// size against the file, PDS its whole IMAGE object, with their own messages.)
#ifndef VW_FILEIO_CLAIMEDSIZE_H
#define VW_FILEIO_CLAIMEDSIZE_H

#include <vw/FundamentalTypes.h>

#include <cstddef>
#include <cstdio>
#include <string>

namespace vw::detail {

/// True when cols x rows is acceptable; otherwise false with the reason in why[0..n)
/// ("header declares 70000x70000 pixels (limit 2147483648)"). No C++ objects: callable
/// from the libpng / libjpeg setjmp frames.
inline bool claimed_size_ok(uint64 cols, uint64 rows, uint64 max_pixels, char* why, std::size_t n) {
  // Both sides are below 2^31 before they are multiplied, so the product cannot wrap.
  if (cols != 0 && rows != 0 && cols <= 0x7fffffffu && rows <= 0x7fffffffu && cols * rows <= max_pixels) return true;
  std::snprintf(why, n, "header declares %llux%llu pixels (limit %llu)", (unsigned long long)cols,
                (unsigned long long)rows, (unsigned long long)max_pixels);
  return false;
}

/// The same for C++ callers: "" when acceptable, else the reason.
inline std::string claimed_size_problem(uint64 cols, uint64 rows, uint64 max_pixels) {
  char why[128];
  return claimed_size_ok(cols, rows, max_pixels, why, sizeof(why)) ? std::string() : std::string(why);
}

} // namespace vw::detail

#endif // VW_FILEIO_CLAIMEDSIZE_H
