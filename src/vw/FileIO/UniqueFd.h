// UniqueFd: a POSIX file descriptor that closes itself (the drivers' RAII handle in place
// of close() calls on every error path). Public because DiskImageResourcePDS holds one.
#ifndef VW_FILEIO_UNIQUEFD_H
#define VW_FILEIO_UNIQUEFD_H

#include <utility>

#include <unistd.h>

namespace vw::detail {

class UniqueFd {
public:
  UniqueFd() = default;
  explicit UniqueFd(int fd) noexcept : m_fd(fd) {}
  UniqueFd(UniqueFd&& o) noexcept : m_fd(std::exchange(o.m_fd, -1)) {}
  UniqueFd& operator=(UniqueFd&& o) noexcept {
    if (this != &o) reset(std::exchange(o.m_fd, -1));
    return *this;
  }
  UniqueFd(UniqueFd const&) = delete;
  UniqueFd& operator=(UniqueFd const&) = delete;
  ~UniqueFd() { reset(); }

  int get() const noexcept { return m_fd; }
  explicit operator bool() const noexcept { return m_fd >= 0; }
  /// Closes the descriptor held (if any) and holds fd.
  void reset(int fd = -1) noexcept {
    if (m_fd >= 0) ::close(m_fd);
    m_fd = fd;
  }

private:
  int m_fd = -1;
};

} // namespace vw::detail

#endif // VW_FILEIO_UNIQUEFD_H
