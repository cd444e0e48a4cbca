// Threads of the Vision Workbench: vw::Thread (an RAII std::thread that joins when it goes
// away), the default thread count, small thread ids for log lines, and lock aliases.
#ifndef VW_CORE_THREAD_H
#define VW_CORE_THREAD_H

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <shared_mutex>
#include <thread>
#include <type_traits>
#include <utility>

namespace vw {

using Mutex = std::mutex;
using RecursiveMutex = std::recursive_mutex;
using SharedMutex = std::shared_mutex;
using Condition = std::condition_variable;

/// A thread of execution that is always joined: the destructor (and move assignment) wait
/// for the running callable to return. Non-copyable, movable; default-constructed or
/// moved-from objects own no thread.
class Thread {
public:
  Thread() noexcept = default;

  /// Starts a thread running `std::invoke(f, args...)` on decayed copies of the arguments.
  /// An exception escaping the callable terminates the program, as with std::thread.
  template <class F, class... Args>
    requires(!std::is_same_v<std::remove_cvref_t<F>, Thread>)
  explicit Thread(F&& f, Args&&... args)
      : m_thread(std::forward<F>(f), std::forward<Args>(args)...) {}

  ~Thread() { join(); }

  Thread(Thread const&) = delete;
  Thread& operator=(Thread const&) = delete;
  Thread(Thread&& other) noexcept = default;
  /// Joins the thread this object owned, then takes over `other`'s.
  Thread& operator=(Thread&& other) noexcept;

  /// Waits for the callable to return. Does nothing if there is no thread (or already joined).
  void join();
  bool joinable() const noexcept { return m_thread.joinable(); }

  /// Threads the rasterizer and tools use by default: the `default_num_threads` setting
  /// (see <vw/Core/Settings.h>), or the number of cores when it is not set. Always >= 1.
  static int default_num_threads();

  /// A small number naming the calling thread: 0 for the first thread that asks (usually
  /// main), then 1, 2, ... in order of first use. Stable for the thread's life.
  static std::uint64_t id();

  /// Lets other threads run.
  static void yield() noexcept { std::this_thread::yield(); }
  /// Sleeps the calling thread for at least `milliseconds` (nothing when <= 0).
  static void sleep_ms(long milliseconds);

private:
  std::thread m_thread;
};

} // namespace vw

#endif // VW_CORE_THREAD_H
