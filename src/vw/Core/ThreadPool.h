// A fixed set of worker threads with a task queue (the engine of the tiled rasterizer), the
// process-wide pool, and parallel_for, which spreads body(i), i in [0, count), over it.
//
//   vw::ThreadPool pool(4);
//   std::future<int> f = pool.submit([] { return 6 * 7; });
//   vw::parallel_for(tiles.size(), [&](std::size_t i) { render(tiles[i]); });
#ifndef VW_CORE_THREADPOOL_H
#define VW_CORE_THREADPOOL_H

#include <vw/Core/Thread.h>

#include <cstddef>
#include <deque>
#include <functional>
#include <future>
#include <memory>
#include <type_traits>
#include <utility>
#include <vector>

namespace vw {

class ProgressCallback;

/// Worker threads taking tasks from one FIFO queue. Thread-safe: any thread may submit.
class ThreadPool {
public:
  /// Starts max(1, num_threads) workers.
  explicit ThreadPool(int num_threads = Thread::default_num_threads());
  /// Runs every task already queued, then joins the workers.
  ~ThreadPool();
  ThreadPool(ThreadPool const&) = delete;
  ThreadPool& operator=(ThreadPool const&) = delete;

  /// Queues `f()` and returns the future of its result; an exception thrown by the task is
  /// stored in the future and rethrown by get(). Dropping the future does not cancel the task.
  template <class F>
  auto submit(F&& f) -> std::future<std::invoke_result_t<std::decay_t<F>&>> {
    using Result = std::invoke_result_t<std::decay_t<F>&>;
    std::packaged_task<Result()> task(std::forward<F>(f));
    std::future<Result> future = task.get_future();
    enqueue(std::make_unique<PackagedTask<Result>>(std::move(task)));
    return future;
  }

  /// Blocks until the queue is empty and no task is running. Tasks submitted meanwhile are
  /// waited for too. Throws vw::LogicErr when called from one of this pool's own tasks
  /// (it would wait for itself).
  void wait_all();

  /// Number of worker threads.
  int size() const noexcept { return static_cast<int>(m_workers.size()); }
  /// Tasks queued and not yet started.
  std::size_t pending() const;
  /// True when the calling thread is one of this pool's workers.
  bool is_worker_thread() const noexcept;

private:
  struct Task {
    virtual ~Task() = default;
    virtual void run() = 0;
  };
  template <class Result>
  struct PackagedTask final : Task {
    explicit PackagedTask(std::packaged_task<Result()> t) : task(std::move(t)) {}
    void run() override { task(); }
    std::packaged_task<Result()> task;
  };

  void enqueue(std::unique_ptr<Task> task);
  void worker_loop();

  mutable Mutex m_mutex;
  Condition m_work_available;  // a task was queued, or the pool is stopping
  Condition m_idle;            // the queue became empty with no task running
  std::deque<std::unique_ptr<Task>> m_queue;
  int m_running = 0;           // tasks taken from the queue and not yet finished
  bool m_stopping = false;
  std::vector<Thread> m_workers;  // last member: joined first on destruction
};

/// The process-wide pool parallel_for uses, with Thread::default_num_threads() workers
/// counted when it is first used.
ThreadPool& default_thread_pool();

namespace detail {
/// A non-owning reference to a callable taking an index (the body of parallel_for).
class IndexFunctionRef {
public:
  // Constrained so that copying an IndexFunctionRef lvalue picks the copy constructor, not
  // this one (which would make a reference to the reference).
  template <class F>
    requires(!std::is_same_v<std::remove_cv_t<F>, IndexFunctionRef>)
  explicit IndexFunctionRef(F& f) noexcept
      : m_object(static_cast<void*>(std::addressof(f))),
        m_call([](void* object, std::size_t i) { std::invoke(*static_cast<F*>(object), i); }) {}
  void operator()(std::size_t i) const { m_call(m_object, i); }

private:
  void* m_object;
  void (*m_call)(void*, std::size_t);
};

void parallel_for(std::size_t count, IndexFunctionRef body, ProgressCallback const* progress,
                  int num_threads);
} // namespace detail

/// Runs body(i) for every i in [0, count) and returns when all are done. Indices are handed
/// out in increasing order, one at a time, to the calling thread and up to num_threads - 1
/// tasks on default_thread_pool(); body must be safe to call from several threads at once.
/// num_threads == 0 means Thread::default_num_threads(); 1 runs serially on the caller.
/// Because the caller works through the indices itself and never waits for helpers that
/// have not started, a body may call parallel_for again (nesting cannot deadlock).
/// If a body throws, no further indices are started, and once the running ones return the
/// first exception is rethrown.
template <class F>
void parallel_for(std::size_t count, F&& body, int num_threads = 0) {
  detail::parallel_for(count, detail::IndexFunctionRef(body), nullptr, num_threads);
}

/// As above, reporting progress as the fraction of indices finished (report_progress from
/// whichever thread finishes one, never decreasing, then report_finished). When
/// progress.abort_requested(), no further indices start; after the running ones return,
/// report_aborted() is called and vw::Aborted is thrown (unless every index had finished).
template <class F>
void parallel_for(std::size_t count, F&& body, ProgressCallback const& progress,
                  int num_threads = 0) {
  detail::parallel_for(count, detail::IndexFunctionRef(body), &progress, num_threads);
}

} // namespace vw

#endif // VW_CORE_THREADPOOL_H
