// The worker loop of ThreadPool, the process-wide pool, and the shared-counter parallel_for.
#include <vw/Core/ThreadPool.h>
#include <vw/Core/Exception.h>
#include <vw/Core/Progress.h>

#include <algorithm>
#include <atomic>
#include <exception>

namespace vw {

namespace {
// The pool whose worker the calling thread is, if any (lets wait_all refuse to self-wait).
thread_local ThreadPool const* t_worker_of = nullptr;
} // namespace

ThreadPool::ThreadPool(int num_threads) {
  int const n = std::max(1, num_threads);
  m_workers.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) m_workers.emplace_back([this] { worker_loop(); });
}

ThreadPool::~ThreadPool() {
  {
    std::scoped_lock lock(m_mutex);
    m_stopping = true;
  }
  m_work_available.notify_all();
  m_workers.clear();  // each Thread joins; workers leave only once the queue is empty
}

void ThreadPool::enqueue(std::unique_ptr<Task> task) {
  {
    std::scoped_lock lock(m_mutex);
    m_queue.push_back(std::move(task));
  }
  m_work_available.notify_one();
}

void ThreadPool::worker_loop() {
  t_worker_of = this;
  std::unique_lock lock(m_mutex);
  for (;;) {
    m_work_available.wait(lock, [this] { return m_stopping || !m_queue.empty(); });
    if (m_queue.empty()) return;  // stopping, and nothing left to run
    std::unique_ptr<Task> task = std::move(m_queue.front());
    m_queue.pop_front();
    ++m_running;
    lock.unlock();
    task->run();    // a packaged_task: exceptions land in its future
    task.reset();   // destroy the callable's captures outside the lock too
    lock.lock();
    --m_running;
    if (m_running == 0 && m_queue.empty()) m_idle.notify_all();
  }
}

void ThreadPool::wait_all() {
  if (is_worker_thread())
    vw_throw(LogicErr() << "ThreadPool::wait_all called from one of the pool's own tasks");
  std::unique_lock lock(m_mutex);
  m_idle.wait(lock, [this] { return m_running == 0 && m_queue.empty(); });
}

std::size_t ThreadPool::pending() const {
  std::scoped_lock lock(m_mutex);
  return m_queue.size();
}

bool ThreadPool::is_worker_thread() const noexcept { return t_worker_of == this; }

ThreadPool& default_thread_pool() {
  static ThreadPool pool(Thread::default_num_threads());
  return pool;
}

namespace detail {
namespace {

// What the caller and its helpers share. Helpers hold it by shared_ptr because one may
// start after parallel_for has returned; such a late helper finds `closed` and does nothing,
// never touching `body`, which lives on the caller's stack.
struct ParallelFor {
  ParallelFor(std::size_t n, IndexFunctionRef b, ProgressCallback const* p)
      : count(n), body(b), progress(p) {}

  std::size_t const count;
  IndexFunctionRef const body;
  ProgressCallback const* const progress;

  std::atomic<std::size_t> next{0};      // the serial step: the next index to hand out
  std::atomic<std::size_t> finished{0};  // indices whose body returned normally
  std::atomic<bool> stop{false};         // an error or an abort: hand out nothing more

  Mutex mutex;           // guards the three below
  Condition helpers_done;
  int active_helpers = 0;
  bool closed = false;   // the caller is done handing out work; late helpers must leave
  std::exception_ptr error;

  Mutex report_mutex;    // keeps reported progress in order
  std::size_t reported = 0;

  void work() {
    while (!stop.load(std::memory_order_relaxed)) {
      if (progress && progress->abort_requested()) {
        stop.store(true);
        return;
      }
      std::size_t const i = next.fetch_add(1, std::memory_order_relaxed);
      if (i >= count) return;
      try {
        body(i);
      } catch (...) {
        std::scoped_lock lock(mutex);
        if (!error) error = std::current_exception();
        stop.store(true);
        return;
      }
      finished.fetch_add(1, std::memory_order_acq_rel);
      if (progress) report();
    }
  }

  // Reports from whichever thread gets the lock; others skip, since the holder (or the
  // caller's final report) reports a value at least as large.
  void report() {
    std::unique_lock lock(report_mutex, std::try_to_lock);
    if (!lock.owns_lock()) return;
    std::size_t const now = finished.load(std::memory_order_acquire);
    if (now <= reported || now >= count) return;  // 100% comes with report_finished
    reported = now;
    progress->report_progress(static_cast<double>(now) / static_cast<double>(count));
  }

  void help() {
    {
      std::scoped_lock lock(mutex);
      if (closed) return;
      ++active_helpers;
    }
    work();
    std::scoped_lock lock(mutex);
    if (--active_helpers == 0) helpers_done.notify_all();
  }
};

} // namespace

void parallel_for(std::size_t count, IndexFunctionRef body, ProgressCallback const* progress,
                  int num_threads) {
  if (num_threads <= 0) num_threads = Thread::default_num_threads();
  auto state = std::make_shared<ParallelFor>(count, body, progress);

  // Helpers beyond the pool's size could only start once others finished: pointless.
  std::size_t const wanted =
      count == 0 ? 0 : std::min<std::size_t>(static_cast<std::size_t>(num_threads), count) - 1;
  if (wanted > 0) {
    ThreadPool& pool = default_thread_pool();
    std::size_t const helpers = std::min<std::size_t>(wanted, static_cast<std::size_t>(pool.size()));
    for (std::size_t h = 0; h < helpers; ++h) (void)pool.submit([state] { state->help(); });
  }

  state->work();
  {
    std::unique_lock lock(state->mutex);
    state->closed = true;
    state->helpers_done.wait(lock, [&] { return state->active_helpers == 0; });
  }

  if (state->error) std::rethrow_exception(state->error);
  if (state->finished.load() < count) {
    // Nothing failed, so indices were skipped only because an abort was requested.
    progress->report_aborted("aborted by request");
    vw_throw(Aborted() << "parallel_for aborted after " << state->finished.load() << " of "
                       << count << " items");
  }
  if (progress) {
    progress->report_progress(1.0);
    progress->report_finished();
  }
}

} // namespace detail
} // namespace vw
