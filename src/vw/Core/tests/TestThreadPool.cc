// Tests of <vw/Core/ThreadPool.h>: futures, exceptions, wait_all, and parallel_for's
// coverage, ordering, nesting, errors, progress and abort.
#include <vw/Core/ThreadPool.h>
#include <vw/Core/Exception.h>
#include <vw/Core/Progress.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <map>
#include <memory>
#include <mutex>
#include <numeric>
#include <thread>
#include <vector>

namespace {

TEST(ThreadPool, SubmitReturnsResults) {
  vw::ThreadPool pool(3);
  EXPECT_EQ(pool.size(), 3);
  std::vector<std::future<int>> results;
  for (int i = 0; i < 100; ++i) results.push_back(pool.submit([i] { return i * i; }));
  int sum = 0;
  for (auto& f : results) sum += f.get();
  EXPECT_EQ(sum, 328350);  // sum of squares 0..99
}

TEST(ThreadPool, AtLeastOneWorker) {
  vw::ThreadPool pool(0);
  EXPECT_EQ(pool.size(), 1);
  EXPECT_EQ(pool.submit([] { return 5; }).get(), 5);
}

TEST(ThreadPool, MoveOnlyTasks) {
  vw::ThreadPool pool(2);
  auto value = std::make_unique<int>(17);
  auto f = pool.submit([v = std::move(value)] { return *v + 1; });
  EXPECT_EQ(f.get(), 18);
}

TEST(ThreadPool, ExceptionsReachTheFuture) {
  vw::ThreadPool pool(2);
  auto f = pool.submit([]() -> int { vw::vw_throw(vw::IOErr() << "disk on fire"); });
  auto ok = pool.submit([] { return 1; });
  try {
    f.get();
    FAIL() << "no exception";
  } catch (vw::IOErr const& e) {
    EXPECT_STREQ(e.what(), "disk on fire");
  }
  EXPECT_EQ(ok.get(), 1);  // the worker survived
}

TEST(ThreadPool, WaitAllWaitsForEverything) {
  vw::ThreadPool pool(2);
  std::atomic<int> done{0};
  for (int i = 0; i < 50; ++i)
    (void)pool.submit([&] {
      vw::Thread::sleep_ms(1);
      ++done;
    });
  pool.wait_all();
  EXPECT_EQ(done, 50);
  EXPECT_EQ(pool.pending(), 0u);
  pool.wait_all();  // idle: returns at once
}

TEST(ThreadPool, WaitAllFromOwnTaskIsRefused) {
  vw::ThreadPool pool(1);
  auto f = pool.submit([&] {
    EXPECT_TRUE(pool.is_worker_thread());
    pool.wait_all();
  });
  EXPECT_THROW(f.get(), vw::LogicErr);
  EXPECT_FALSE(pool.is_worker_thread());
}

TEST(ThreadPool, DestructorRunsQueuedTasks) {
  std::atomic<int> done{0};
  {
    vw::ThreadPool pool(1);
    for (int i = 0; i < 20; ++i)
      (void)pool.submit([&] {
        vw::Thread::sleep_ms(1);
        ++done;
      });
  }
  EXPECT_EQ(done, 20);
}

// ---- parallel_for -------------------------------------------------------------------------

TEST(ParallelFor, CoversEveryIndexExactlyOnce) {
  for (std::size_t count : {0u, 1u, 2u, 3u, 7u, 64u, 1000u}) {
    for (int threads : {0, 1, 2, 3, 8}) {
      std::vector<std::atomic<int>> hits(count);
      vw::parallel_for(count, [&](std::size_t i) { hits[i].fetch_add(1); }, threads);
      for (std::size_t i = 0; i < count; ++i)
        ASSERT_EQ(hits[i].load(), 1) << "count " << count << " threads " << threads << " i " << i;
    }
  }
}

TEST(ParallelFor, OneThreadRunsInlineInOrder) {
  std::vector<std::size_t> order;
  auto const caller = std::this_thread::get_id();
  bool all_on_caller = true;
  vw::parallel_for(10, [&](std::size_t i) {
    order.push_back(i);
    all_on_caller = all_on_caller && std::this_thread::get_id() == caller;
  }, 1);
  std::vector<std::size_t> expected(10);
  std::iota(expected.begin(), expected.end(), 0);
  EXPECT_EQ(order, expected);
  EXPECT_TRUE(all_on_caller);
}

TEST(ParallelFor, EachThreadSeesIncreasingIndices) {
  std::mutex mutex;
  std::map<std::thread::id, std::vector<std::size_t>> seen;
  vw::parallel_for(500, [&](std::size_t i) {
    std::scoped_lock lock(mutex);
    seen[std::this_thread::get_id()].push_back(i);
  }, 4);
  std::size_t total = 0;
  for (auto const& [id, indices] : seen) {
    EXPECT_TRUE(std::is_sorted(indices.begin(), indices.end()));
    total += indices.size();
  }
  EXPECT_EQ(total, 500u);
}

TEST(ParallelFor, NestedCallsComplete) {
  std::atomic<long> sum{0};
  vw::parallel_for(16, [&](std::size_t i) {
    vw::parallel_for(50, [&](std::size_t j) {
      vw::parallel_for(3, [&](std::size_t k) { sum += static_cast<long>(i * 10000 + j * 10 + k); }, 0);
    }, 0);
  }, 0);
  // sum over i<16, j<50, k<3 of (i*10000 + j*10 + k)
  long expected = 0;
  for (long i = 0; i < 16; ++i)
    for (long j = 0; j < 50; ++j)
      for (long k = 0; k < 3; ++k) expected += i * 10000 + j * 10 + k;
  EXPECT_EQ(sum, expected);
}

TEST(ParallelFor, InsidePoolTasksOfTheDefaultPool) {
  // Every worker of the shared pool runs a parallel_for at once; none may wait for helpers
  // stuck behind it in the queue.
  vw::ThreadPool& pool = vw::default_thread_pool();
  std::vector<std::future<long>> results;
  for (int t = 0; t < pool.size() * 2; ++t)
    results.push_back(pool.submit([] {
      std::atomic<long> s{0};
      vw::parallel_for(100, [&](std::size_t i) { s += static_cast<long>(i); }, 8);
      return s.load();
    }));
  for (auto& f : results) EXPECT_EQ(f.get(), 4950);
}

TEST(ParallelFor, SerialErrorStopsAtTheFirstThrow) {
  std::vector<std::size_t> ran;
  try {
    vw::parallel_for(100, [&](std::size_t i) {
      ran.push_back(i);
      if (i == 3) vw::vw_throw(vw::ArgumentErr() << "bad index " << i);
      if (i == 7) vw::vw_throw(vw::IOErr() << "never reached");
    }, 1);
    FAIL() << "no exception";
  } catch (vw::ArgumentErr const& e) {
    EXPECT_STREQ(e.what(), "bad index 3");
  }
  EXPECT_EQ(ran, (std::vector<std::size_t>{0, 1, 2, 3}));
}

TEST(ParallelFor, ParallelErrorIsRethrownAndSkipsTheRest) {
  // Index 10 throws. Later indices wait until it has (the thread holding index 10 may be
  // descheduled for a while on a busy machine), then take 1 ms each, so the rest of the 2000
  // can only all run if the library kept handing out work after the error.
  std::atomic<int> ran{0};
  std::atomic<int> running{0};
  std::atomic<bool> thrown{false};
  EXPECT_THROW(vw::parallel_for(2000, [&](std::size_t i) {
    ++running;
    ++ran;
    if (i == 10) {
      --running;
      thrown = true;
      vw::vw_throw(vw::MathErr() << "singular");
    }
    if (i > 10) {
      for (int spin = 0; !thrown && spin < 5000; ++spin) vw::Thread::sleep_ms(1);
      vw::Thread::sleep_ms(1);
    }
    --running;
  }, 4), vw::MathErr);
  EXPECT_EQ(running.load(), 0);  // every body had returned before the rethrow
  EXPECT_LT(ran.load(), 2000);
}

// Records what a progress callback was told.
class RecordingProgress : public vw::ProgressCallback {
public:
  void report_progress(double fraction) const override {
    ProgressCallback::report_progress(fraction);
    std::scoped_lock lock(m_mutex);
    m_values.push_back(fraction);
  }
  void report_aborted(std::string why) const override {
    std::scoped_lock lock(m_mutex);
    ++m_aborted;
    m_why = why;
  }
  void report_finished() const override {
    std::scoped_lock lock(m_mutex);
    ++m_finished;
  }
  std::vector<double> values() const {
    std::scoped_lock lock(m_mutex);
    return m_values;
  }
  int aborted() const { return m_aborted; }
  int finished() const { return m_finished; }

private:
  mutable std::mutex m_mutex;
  mutable std::vector<double> m_values;
  mutable int m_aborted = 0, m_finished = 0;
  mutable std::string m_why;
};

TEST(ParallelFor, ReportsNonDecreasingProgress) {
  for (int threads : {1, 4}) {
    RecordingProgress progress;
    std::atomic<int> ran{0};
    vw::parallel_for(200, [&](std::size_t) { ++ran; }, progress, threads);
    EXPECT_EQ(ran, 200);
    std::vector<double> values = progress.values();
    ASSERT_FALSE(values.empty());
    EXPECT_TRUE(std::is_sorted(values.begin(), values.end()));
    EXPECT_DOUBLE_EQ(values.back(), 1.0);
    EXPECT_DOUBLE_EQ(progress.progress(), 1.0);
    EXPECT_EQ(progress.finished(), 1);
    EXPECT_EQ(progress.aborted(), 0);
    if (threads == 1) {
      ASSERT_EQ(values.size(), 200u);  // 1/200, 2/200, ..., 199/200, then 1
      EXPECT_DOUBLE_EQ(values[0], 1.0 / 200);
      EXPECT_DOUBLE_EQ(values[99], 100.0 / 200);
    }
  }
}

TEST(ParallelFor, AbortStopsAndThrows) {
  RecordingProgress progress;
  std::vector<std::size_t> ran;
  EXPECT_THROW(vw::parallel_for(100, [&](std::size_t i) {
    ran.push_back(i);
    if (i == 10) progress.request_abort();
  }, progress, 1), vw::Aborted);
  EXPECT_EQ(ran.size(), 11u);
  EXPECT_EQ(progress.aborted(), 1);
  EXPECT_EQ(progress.finished(), 0);
}

TEST(ParallelFor, AbortRequestedBeforeStartRunsNothing) {
  RecordingProgress progress;
  progress.request_abort();
  std::atomic<int> ran{0};
  EXPECT_THROW(vw::parallel_for(50, [&](std::size_t) { ++ran; }, progress, 4), vw::Aborted);
  EXPECT_EQ(ran, 0);
}

TEST(ParallelFor, AbortWithManyThreadsSkipsTheRest) {
  RecordingProgress progress;
  std::atomic<int> ran{0};
  // As with errors: later indices wait for the abort request, then take 1 ms each.
  EXPECT_THROW(vw::parallel_for(2000, [&](std::size_t i) {
    ++ran;
    if (i == 100) progress.request_abort();
    if (i > 100) {
      for (int spin = 0; !progress.abort_requested() && spin < 5000; ++spin) vw::Thread::sleep_ms(1);
      vw::Thread::sleep_ms(1);
    }
  }, progress, 4), vw::Aborted);
  EXPECT_LT(ran.load(), 2000);
  EXPECT_GE(ran.load(), 101);
}

} // namespace
