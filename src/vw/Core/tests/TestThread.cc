// Tests of <vw/Core/Thread.h>: RAII joining, moves, ids, sleeping.
#include <vw/Core/Thread.h>

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <set>
#include <type_traits>
#include <vector>

namespace {

static_assert(!std::is_copy_constructible_v<vw::Thread>);
static_assert(!std::is_copy_assignable_v<vw::Thread>);
static_assert(std::is_nothrow_move_constructible_v<vw::Thread>);
static_assert(std::is_nothrow_move_assignable_v<vw::Thread>);

TEST(Thread, DestructorJoins) {
  std::atomic<bool> done{false};
  {
    vw::Thread t([&] {
      vw::Thread::sleep_ms(30);
      done = true;
    });
    EXPECT_TRUE(t.joinable());
  }
  EXPECT_TRUE(done);
}

TEST(Thread, PassesArguments) {
  int result = 0;
  {
    vw::Thread t([](int a, int b, int* out) { *out = a * b; }, 6, 7, &result);
  }
  EXPECT_EQ(result, 42);
}

TEST(Thread, DefaultAndMovedFromOwnNothing) {
  vw::Thread empty;
  EXPECT_FALSE(empty.joinable());
  empty.join();  // no-op

  std::atomic<int> runs{0};
  vw::Thread a([&] { ++runs; });
  vw::Thread b(std::move(a));
  EXPECT_FALSE(a.joinable());
  EXPECT_TRUE(b.joinable());
  b.join();
  EXPECT_FALSE(b.joinable());
  EXPECT_EQ(runs, 1);
}

TEST(Thread, MoveAssignmentJoinsTheOldThread) {
  std::atomic<bool> first_done{false};
  std::atomic<bool> second_done{false};
  vw::Thread t([&] {
    vw::Thread::sleep_ms(30);
    first_done = true;
  });
  t = vw::Thread([&] { second_done = true; });
  EXPECT_TRUE(first_done);  // joined by the assignment
  t.join();
  EXPECT_TRUE(second_done);
}

TEST(Thread, VectorOfThreadsAllJoin) {
  std::atomic<int> sum{0};
  {
    std::vector<vw::Thread> threads;
    for (int i = 1; i <= 8; ++i) threads.emplace_back([&sum, i] { sum += i; });
  }
  EXPECT_EQ(sum, 36);
}

TEST(Thread, IdsAreStableAndDistinct) {
  std::uint64_t const mine = vw::Thread::id();
  EXPECT_EQ(vw::Thread::id(), mine);
  std::vector<std::uint64_t> ids(4);
  {
    std::vector<vw::Thread> threads;
    for (std::size_t i = 0; i < ids.size(); ++i)
      threads.emplace_back([&ids, i] { ids[i] = vw::Thread::id(); });
  }
  std::set<std::uint64_t> distinct(ids.begin(), ids.end());
  distinct.insert(mine);
  EXPECT_EQ(distinct.size(), 5u);
}

TEST(Thread, SleepAndYield) {
  auto const start = std::chrono::steady_clock::now();
  vw::Thread::sleep_ms(20);
  auto const elapsed = std::chrono::steady_clock::now() - start;
  EXPECT_GE(elapsed, std::chrono::milliseconds(20));
  vw::Thread::sleep_ms(0);
  vw::Thread::sleep_ms(-5);
  vw::Thread::yield();
}

TEST(Thread, DefaultNumThreadsIsPositive) { EXPECT_GE(vw::Thread::default_num_threads(), 1); }

} // namespace
