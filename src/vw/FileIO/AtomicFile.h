// Atomic file writing for the drivers: the data goes to a temporary file in the destination
// folder, which replaces the destination only once it is complete. A failed or abandoned
// write leaves no partial file behind.
#ifndef VW_FILEIO_ATOMICFILE_H
#define VW_FILEIO_ATOMICFILE_H

#include <cstdio>
#include <string>

namespace vw {

class AtomicFileWriter {
public:
  /// Creates the temporary file; `kind` names the format in messages ("PNG"). IOErr if the
  /// folder cannot take a new file.
  AtomicFileWriter(std::string destination, std::string kind);
  /// Removes the temporary unless commit() succeeded.
  ~AtomicFileWriter();
  AtomicFileWriter(AtomicFileWriter const&) = delete;
  AtomicFileWriter& operator=(AtomicFileWriter const&) = delete;

  /// Where to write; owned by this object (commit() closes it).
  std::FILE* file() const { return m_file; }
  /// The temporary file's path, for libraries that write by name or by descriptor (the
  /// descriptor, fileno(file()), is open for reading and writing).
  std::string const& temporary_path() const { return m_temporary; }

  /// Flushes and closes the file, gives it the permissions a new file would get (0666 less
  /// the umask), and renames it over the destination. IOErr naming the destination on error.
  void commit();
  /// Throws IOErr "Error writing <kind> file "<destination>": <reason>", removing the temporary.
  [[noreturn]] void fail(std::string const& reason);

private:
  void discard() noexcept;

  std::string m_destination, m_kind, m_temporary;
  std::FILE* m_file = nullptr;
  bool m_committed = false;
};

} // namespace vw

#endif // VW_FILEIO_ATOMICFILE_H
