// For the fuzz targets: the input bytes opened in memory (MemorySource) by the image drivers
// (PNG, JPEG, TIFF, OpenEXR, PDS), and for the readers that take only a file name (the
// camera model files) saved as a file with their extension, one file per process, removed
// at exit.
#ifndef VW_FUZZ_FUZZINPUTFILE_H
#define VW_FUZZ_FUZZINPUTFILE_H

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <vw/FileIO/DiskImageResource.h>
#include <string>

#include <unistd.h>

namespace vw::fuzz {

/// Writes data to "<tmp>/vw_fuzz_<pid><extension>" and returns that name (aborts if the
/// file cannot be written: that is the harness failing, not the code under test).
inline std::string const& write_input_file(uint8_t const* data, std::size_t size, char const* extension) {
  static std::string const name =
      (std::filesystem::temp_directory_path() / ("vw_fuzz_" + std::to_string(::getpid()) + extension)).string();
  struct RemoveAtExit {
    ~RemoveAtExit() { std::remove(name.c_str()); }
  };
  static RemoveAtExit cleanup;
  std::FILE* fp = std::fopen(name.c_str(), "wb");
  if (!fp) std::abort();
  if (size && std::fwrite(data, 1, size, fp) != size) std::abort();
  if (std::fclose(fp) != 0) std::abort();
  return name;
}

/// The input as a resource of the driver for extension, from memory (no file).
inline DiskImageResourcePtr open_input(uint8_t const* data, std::size_t size, std::string const& extension) {
  return DiskImageResource::open(MemorySource(data, size, "fuzz_input" + extension));
}

} // namespace vw::fuzz

#endif // VW_FUZZ_FUZZINPUTFILE_H
