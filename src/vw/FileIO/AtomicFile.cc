// Atomic file writing (see AtomicFile.h).
#include <vw/FileIO/AtomicFile.h>
#include <vw/Core/Exception.h>

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <vector>

namespace vw {
namespace {

// The process umask, read without umask(2), which would change it for a moment under the
// other threads' feet. Linux reports it in /proc/self/status; 022 if it cannot be read.
mode_t process_umask() {
  std::FILE* status = std::fopen("/proc/self/status", "r");
  unsigned mask = 022;
  if (status) {
    char line[256];
    while (std::fgets(line, sizeof line, status))
      if (std::sscanf(line, "Umask: %o", &mask) == 1) break;
    std::fclose(status);
  }
  return static_cast<mode_t>(mask & 0777);
}

} // namespace

AtomicFileWriter::AtomicFileWriter(std::string destination, std::string kind)
    : m_destination(std::move(destination)), m_kind(std::move(kind)) {
  namespace fs = std::filesystem;
  fs::path const dest(m_destination);
  fs::path dir = dest.parent_path();
  if (dir.empty()) dir = ".";
  std::string const pattern = (dir / ("." + dest.filename().string() + ".tmpXXXXXX")).string();
  std::vector<char> name(pattern.begin(), pattern.end());
  name.push_back('\0');
  int const fd = ::mkstemp(name.data());
  if (fd < 0)
    vw_throw(IOErr() << "Unable to write " << m_kind << " file \"" << m_destination
                     << "\": cannot create a file in \"" << dir.string()
                     << "\": " << std::strerror(errno));
  m_temporary = name.data();
  m_file = ::fdopen(fd, "wb");
  if (!m_file) {
    int const error = errno;
    ::close(fd);
    ::unlink(m_temporary.c_str());
    vw_throw(IOErr() << "Unable to write " << m_kind << " file \"" << m_destination
                     << "\": " << std::strerror(error));
  }
}

AtomicFileWriter::~AtomicFileWriter() {
  if (!m_committed) discard();
}

void AtomicFileWriter::discard() noexcept {
  if (m_file) std::fclose(m_file);
  m_file = nullptr;
  if (!m_temporary.empty()) ::unlink(m_temporary.c_str());
}

void AtomicFileWriter::fail(std::string const& reason) {
  discard();
  m_committed = true;  // nothing left to clean up
  vw_throw(IOErr() << "Error writing " << m_kind << " file \"" << m_destination
                   << "\": " << reason);
}

void AtomicFileWriter::commit() {
  if (std::fflush(m_file) != 0) fail(std::strerror(errno));
  // mkstemp creates 0600; a written image should get what open(2) would have given it.
  ::fchmod(::fileno(m_file), 0666 & ~process_umask());
  std::FILE* file = m_file;
  m_file = nullptr;
  if (std::fclose(file) != 0) fail(std::strerror(errno));
  if (std::rename(m_temporary.c_str(), m_destination.c_str()) != 0)
    fail(std::string("rename failed: ") + std::strerror(errno));
  m_committed = true;
}

} // namespace vw
