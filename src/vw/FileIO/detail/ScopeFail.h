// ScopeFail: runs a clean-up when its scope is left by an exception, not otherwise (the
// drivers' roll-back of counters and flags, in place of catch (...) { undo; throw; }).
//
//   ++open_handles;
//   ScopeFail undo([&] { --open_handles; });
//   return open_dataset(filename);            // throws: the count goes back
#ifndef VW_FILEIO_SCOPEFAIL_H
#define VW_FILEIO_SCOPEFAIL_H

#include <exception>
#include <utility>

namespace vw::detail {

template <class F> class ScopeFail {
public:
  explicit ScopeFail(F f) : m_f(std::move(f)) {}
  ScopeFail(ScopeFail const&) = delete;
  ScopeFail& operator=(ScopeFail const&) = delete;
  ~ScopeFail() {
    if (std::uncaught_exceptions() > m_exceptions) m_f();
  }

private:
  F m_f;
  int m_exceptions = std::uncaught_exceptions();
};

} // namespace vw::detail

#endif // VW_FILEIO_SCOPEFAIL_H
