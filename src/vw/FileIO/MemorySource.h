// MemorySource: the bytes of an image file held in memory, with a name that messages and
// the choice of driver (by its extension) use in place of a file name. The PNG, JPEG, TIFF,
// OpenEXR and PDS drivers (and ExifData) read from one exactly as from a file, with the same
// checks and the same exceptions; nothing is written to disk. (PDS: an attached label only;
// an unlabelled .img is never handed to GDAL from memory.)
//
//   MemorySource src(bytes, "upload.png");
//   auto res = DiskImageResource::open(src);        // a DiskImageResourcePNG over the bytes
//   read_image(image, *res);
#ifndef VW_FILEIO_MEMORYSOURCE_H
#define VW_FILEIO_MEMORYSOURCE_H

#include <cstddef>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace vw {

/// A stdio stream that closes itself.
struct FileCloser {
  void operator()(std::FILE* fp) const noexcept {
    if (fp) std::fclose(fp);
  }
};
using FilePtr = std::unique_ptr<std::FILE, FileCloser>;

class MemorySource {
public:
  /// Owns the bytes (copies of the source share them).
  MemorySource(std::vector<unsigned char> bytes, std::string name);
  /// Borrows size bytes at data, which must outlive this source and every resource opened
  /// from it (a fuzz target's input, a mapped file).
  MemorySource(void const* data, std::size_t size, std::string name);

  unsigned char const* data() const { return m_data; }
  std::size_t size() const { return m_size; }
  std::string const& name() const { return m_name; }

  /// A read-only stdio stream over the bytes (fmemopen); IOErr naming the source if none
  /// can be made. `kind` names the format in the message ("PNG").
  FilePtr open_stream(char const* kind) const;

private:
  std::shared_ptr<std::vector<unsigned char> const> m_owned;
  unsigned char const* m_data = nullptr;
  std::size_t m_size = 0;
  std::string m_name;
};

/// Where a driver reads from: a file by name, or a MemorySource (whose name() is then the
/// name in messages).
struct InputSource {
  std::string const& name;
  MemorySource const* memory = nullptr;
  /// fopen(name) or the memory's stream; IOErr "Unable to open <kind> file "<name>": why".
  FilePtr open(char const* kind) const;
};

} // namespace vw

#endif // VW_FILEIO_MEMORYSOURCE_H
