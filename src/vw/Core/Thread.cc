// Thread joining, thread ids and the default thread count.
#include <vw/Core/Thread.h>
#include <vw/Core/Settings.h>

#include <atomic>
#include <chrono>

namespace vw {

Thread& Thread::operator=(Thread&& other) noexcept {
  if (this != &other) {
    join();
    m_thread = std::move(other.m_thread);
  }
  return *this;
}

void Thread::join() {
  // A thread cannot join itself (std::thread would throw from a destructor); when its own
  // callable destroys or reassigns the Thread, let it finish detached instead.
  if (!m_thread.joinable()) return;
  if (m_thread.get_id() == std::this_thread::get_id()) {
    m_thread.detach();
    return;
  }
  m_thread.join();
}

int Thread::default_num_threads() { return vw_settings().default_num_threads(); }

std::uint64_t Thread::id() {
  static std::atomic<std::uint64_t> next_id{0};
  thread_local std::uint64_t const my_id = next_id.fetch_add(1);
  return my_id;
}

void Thread::sleep_ms(long milliseconds) {
  if (milliseconds > 0) std::this_thread::sleep_for(std::chrono::milliseconds(milliseconds));
}

} // namespace vw
