// The default exception handler and the switch between throwing and print-and-abort.
#include <vw/Core/Exception.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>

namespace vw {
namespace {

class DefaultExceptionHandler final : public ExceptionHandler {
public:
  [[noreturn]] void handle(Exception const& e) const override {
#if VW_ENABLE_EXCEPTIONS
    e.default_throw();
    std::abort();  // not reached: GCC does not see [[noreturn]] through a virtual call
#else
    std::fprintf(stderr, "Fatal error (%s): %s\n", e.name(), e.what());
    std::abort();
#endif
  }
};

DefaultExceptionHandler const g_default_handler;
std::atomic<ExceptionHandler const*> g_handler{&g_default_handler};

} // namespace

void set_exception_handler(ExceptionHandler const* handler) {
  g_handler.store(handler ? handler : &g_default_handler);
}

namespace detail {
void dispatch_exception(Exception const& e) {
  g_handler.load()->handle(e);
  // A handler must not return; if a user's does, stop rather than run on in a bad state.
  std::fprintf(stderr, "vw: exception handler returned for %s: %s\n", e.name(), e.what());
  std::abort();
}
} // namespace detail

} // namespace vw
