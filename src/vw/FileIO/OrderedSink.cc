// ordered_sink over parallel_for. parallel_for hands out indices in increasing order, so when
// band k waits for its slot, band k - slots has started, and the bands before it can all
// finish: the wait always ends. Whoever finishes the band the consumer is waiting for becomes
// the consumer and drains every band ready after it; the others go back to producing.
#include <vw/FileIO/OrderedSink.h>

#include <vw/Core/Exception.h>
#include <vw/Core/Progress.h>
#include <vw/Core/Thread.h>
#include <vw/Core/ThreadPool.h>

#include <algorithm>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <vector>

namespace vw {

std::size_t ordered_sink_slots(int num_threads) {
  int const n = num_threads > 0 ? num_threads : Thread::default_num_threads();
  return std::size_t(std::max(1, n)) * 2;
}

void ordered_sink(std::size_t count, std::size_t slots, std::function<void(std::size_t, std::size_t)> const& produce,
                  std::function<void(std::size_t, std::size_t)> const& consume, OrderedSinkOptions const& options) {
  if (slots == 0) vw_throw(ArgumentErr() << "ordered_sink: no slots");
  ProgressCallback const* progress = options.progress;
  std::mutex mutex;
  std::condition_variable slot_free;
  std::vector<char> ready(count, 0);
  std::size_t next = 0;       // the band to consume next
  bool consuming = false;     // a thread is in the drain loop
  bool stopped = false;       // a call threw, or an abort was asked for: start nothing more
  bool aborted = false;
  std::exception_ptr error;

  auto stop = [&](std::exception_ptr e) {
    std::lock_guard lock(mutex);
    if (!error && e) error = e;
    stopped = true;
    slot_free.notify_all();
  };

  auto body = [&](std::size_t k) {
    {
      std::unique_lock lock(mutex);
      if (!stopped && progress && progress->abort_requested()) {
        aborted = stopped = true;
        slot_free.notify_all();
      }
      slot_free.wait(lock, [&] { return stopped || k < next + slots; });
      if (stopped) return;
    }
    try {
      produce(k, k % slots);
    } catch (...) {
      stop(std::current_exception());
      return;
    }
    std::unique_lock lock(mutex);
    ready[k] = 1;
    if (consuming) return;  // the consumer will reach band k
    consuming = true;
    while (!stopped && next < count && ready[next]) {
      std::size_t const b = next;
      lock.unlock();
      try {
        consume(b, b % slots);
      } catch (...) {
        lock.lock();
        consuming = false;
        lock.unlock();
        stop(std::current_exception());
        return;
      }
      if (progress) progress->report_progress(double(b + 1) / double(count));
      lock.lock();
      ++next;
      slot_free.notify_all();
    }
    consuming = false;
  };
  parallel_for(count, body, options.num_threads);
  if (error) std::rethrow_exception(error);
  if (aborted || next < count) {
    if (progress) progress->report_aborted();
    vw_throw(Aborted() << "Writing aborted after " << next << " of " << count << " bands");
  }
  if (progress) progress->report_finished();
}

} // namespace vw
