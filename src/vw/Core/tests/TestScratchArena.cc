// Tests of <vw/Core/ScratchArena.h>: the per-thread scratch arena and its one rule (borrowed
// memory is lent to no one else until its last handle goes, on any thread).
#include <vw/Core/ScratchArena.h>
#include <vw/Core/ThreadPool.h>

#include <gtest/gtest.h>

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <cstring>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace {
using namespace vw;

bool disjoint(void const* a, std::size_t na, void const* b, std::size_t nb) {
  auto const x = reinterpret_cast<std::uintptr_t>(a), y = reinterpret_cast<std::uintptr_t>(b);
  return x + na <= y || y + nb <= x;
}

TEST(ScratchArena, ArraysAreAlignedAndReusedOnceReturned) {
  float* first = nullptr;
  {
    ScratchArray<float> a(1000);
    ASSERT_EQ(a.size(), 1000u);
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(a.data()) % scratch_alignment, 0u);
    for (std::size_t i = 0; i < a.size(); ++i) a[i] = float(i);  // all of it is writable
    EXPECT_EQ(a[999], 999.0f);
    first = a.data();
  }
  std::size_t const allocations = scratch_arena_stats().allocations;
  for (int round = 0; round < 10; ++round) {
    ScratchArray<float> b(1000);
    EXPECT_EQ(b.data(), first) << "the returned block is lent again";
  }
  ScratchArray<float> smaller(10);
  EXPECT_EQ(smaller.data(), first) << "a smaller borrow fits the free block";
  EXPECT_EQ(scratch_arena_stats().allocations, allocations);
}

TEST(ScratchArena, NestedBorrowsGetTheirOwnMemory) {
  // A view's rasterize holding scratch that calls a child's rasterize, which borrows too.
  ScratchArray<double> outer(4096);
  std::memset(outer.data(), 0x11, outer.size() * sizeof(double));
  void const* outer_data = outer.data();
  std::size_t allocations = 0;
  for (int round = 0; round < 5; ++round) {
    ScratchArray<double> inner(4096);
    ScratchArray<unsigned char> innermost(100);
    EXPECT_TRUE(disjoint(outer.data(), 4096 * sizeof(double), inner.data(), 4096 * sizeof(double)));
    EXPECT_TRUE(disjoint(inner.data(), 4096 * sizeof(double), innermost.data(), 100));
    EXPECT_TRUE(disjoint(outer.data(), 4096 * sizeof(double), innermost.data(), 100));
    std::memset(inner.data(), 0x22, inner.size() * sizeof(double));
    std::memset(innermost.data(), 0x33, innermost.size());
    if (round == 0) allocations = scratch_arena_stats().allocations;
    // After the first round, nested borrows reuse their blocks: nothing new is allocated.
    EXPECT_EQ(scratch_arena_stats().allocations, allocations) << round;
  }
  EXPECT_EQ(outer.data(), outer_data);
  unsigned char const* bytes = reinterpret_cast<unsigned char const*>(outer.data());
  for (std::size_t i = 0; i < 4096 * sizeof(double); ++i) ASSERT_EQ(bytes[i], 0x11) << "inner borrows wrote the outer's";
}

TEST(ScratchArena, SharedMemoryIsLentAgainOnlyAfterTheLastCopyGoes) {
  std::shared_ptr<void> a = borrow_scratch(5000);
  std::shared_ptr<void> copy = a;
  void* const data = a.get();
  a.reset();
  {
    std::shared_ptr<void> b = borrow_scratch(5000);
    EXPECT_NE(b.get(), data) << "a copy still holds the block";
    EXPECT_TRUE(disjoint(b.get(), 5000, data, 5000));
  }
  copy.reset();
  std::shared_ptr<void> c = borrow_scratch(5000);
  std::shared_ptr<void> d = borrow_scratch(5000);
  EXPECT_TRUE(c.get() == data || d.get() == data) << "the freed block is lent again";
}

TEST(ScratchArena, ResizeKeepsTheBlockWhenItFitsAndArraysMove) {
  ScratchArray<int> a(100);
  int* const p = a.data();
  a.resize(50);
  EXPECT_EQ(a.data(), p);
  EXPECT_EQ(a.size(), 50u);
  ScratchArray<int> b = std::move(a);
  EXPECT_EQ(b.data(), p);
  EXPECT_EQ(a.data(), nullptr);
  EXPECT_EQ(a.size(), 0u);
  b.resize(100);  // within the capacity borrowed
  EXPECT_EQ(b.data(), p);
  b.reset();
  EXPECT_EQ(b.size(), 0u);
  ScratchArray<int> empty(0);
  EXPECT_EQ(empty.data(), nullptr);
}

TEST(ScratchArena, BorrowsBeyondTheLimitsAreNotKept) {
  ScratchArenaStats const before = scratch_arena_stats();
  {
    ScratchArray<unsigned char> huge(max_retained_scratch_bytes + 1);
    huge[0] = 1;
    huge[huge.size() - 1] = 2;
    EXPECT_EQ(scratch_arena_stats().blocks, before.blocks);
  }
  EXPECT_LE(scratch_arena_stats().bytes, max_retained_scratch_bytes);
  // More live borrows than the arena keeps: the extra ones are the borrowers' own.
  std::vector<ScratchArray<char>> many;
  for (std::size_t i = 0; i < max_scratch_blocks + 4; ++i) many.emplace_back(64);
  ScratchArenaStats const now = scratch_arena_stats();
  EXPECT_LE(now.blocks, max_scratch_blocks);
  EXPECT_EQ(now.borrowed, now.blocks) << "every kept block is lent out";
  many.clear();
  EXPECT_EQ(scratch_arena_stats().borrowed, 0u);
}

TEST(ScratchArena, MemoryOutlivesTheThreadThatBorrowedIt) {
  std::shared_ptr<void> kept;
  std::thread t([&] {
    kept = borrow_scratch(1 << 16);
    std::memset(kept.get(), 0x5a, 1 << 16);
  });
  t.join();
  // The thread's arena is gone; the block lives on with its last handle (and is freed by it:
  // the ASan build checks for the leak).
  auto const* bytes = static_cast<unsigned char const*>(kept.get());
  EXPECT_EQ(bytes[0], 0x5a);
  EXPECT_EQ(bytes[(1 << 16) - 1], 0x5a);
  kept.reset();
}

TEST(ScratchArena, WorkerThreadsKeepTheirArenaBetweenTasks) {
  ThreadPool pool(1);
  void* first = pool.submit([] { return ScratchArray<float>(777).data(); }).get();
  void* second = pool.submit([] { return ScratchArray<float>(777).data(); }).get();
  EXPECT_EQ(first, second) << "a later task on the same worker gets the block again";
}

// The memory ordering of handing a block back on another thread. Thread A borrows a block,
// fills it, and hands its only handle to thread B, which checks it, overwrites it and lets
// go. A then borrows again, gets the same block and writes it. Those writes race with B's
// accesses unless B's release of the block happens-before A's next borrow: under
// ThreadSanitizer (the tsan preset) this test fails if that ordering is missing. The arena
// uses an acquire load and an acq_rel decrement, no stand-alone fences, so TSan checks the
// very code the release build runs.
TEST(ScratchArenaConcurrency, ReleaseOnAnotherThreadIsOrderedBeforeTheNextBorrow) {
  constexpr std::size_t kBytes = 1 << 14;
  constexpr int kRounds = 200;
  std::mutex m;
  std::condition_variable cv;
  std::shared_ptr<void> slot;  // the handle in transit from A to B
  bool done = false;
  std::atomic<int> b_errors{0};
  std::thread b([&] {
    for (;;) {
      std::shared_ptr<void> mine;
      {
        std::unique_lock lock(m);
        cv.wait(lock, [&] { return slot || done; });
        if (!slot) return;
        mine = std::move(slot);
      }
      auto* bytes = static_cast<unsigned char*>(mine.get());
      unsigned char const want = bytes[0];
      for (std::size_t i = 0; i < kBytes; ++i)
        if (bytes[i] != want) b_errors.fetch_add(1, std::memory_order_relaxed);
      std::memset(bytes, 0xee, kBytes);
      mine.reset();  // handed back to A's arena from this thread
    }
  });
  void* seen = nullptr;
  int same_block = 0;
  for (int r = 0; r < kRounds; ++r) {
    // Wait until B has let go of the last block: plain borrowing would also work, but then
    // A could get another block and the test would exercise nothing.
    while (scratch_arena_stats().borrowed != 0) std::this_thread::yield();
    std::shared_ptr<void> block = borrow_scratch(kBytes);
    if (block.get() == seen) ++same_block;
    seen = block.get();
    std::memset(block.get(), r & 0x7f, kBytes);
    {
      std::lock_guard lock(m);
      slot = std::move(block);
    }
    cv.notify_one();
  }
  {
    std::lock_guard lock(m);
    done = true;
  }
  cv.notify_one();
  b.join();
  EXPECT_EQ(b_errors.load(), 0);
  EXPECT_GE(same_block, kRounds - 1) << "A gets back the block B released";
}

TEST(ScratchArenaConcurrency, EveryThreadHasItsOwnArena) {
  constexpr int kThreads = 4;
  std::vector<std::thread> threads;
  std::vector<void*> blocks(kThreads, nullptr);
  std::atomic<int> ready{0};
  std::atomic<bool> failed{false};
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([&, t] {
      ScratchArray<std::uint32_t> a(4096);
      for (std::size_t i = 0; i < a.size(); ++i) a[i] = std::uint32_t(t);
      blocks[std::size_t(t)] = a.data();
      ready.fetch_add(1);
      while (ready.load() < kThreads) std::this_thread::yield();  // all alive at once
      for (std::size_t i = 0; i < a.size(); ++i)
        if (a[i] != std::uint32_t(t)) failed = true;
    });
  for (auto& th : threads) th.join();
  EXPECT_FALSE(failed.load());
  for (int i = 0; i < kThreads; ++i)
    for (int j = i + 1; j < kThreads; ++j)
      EXPECT_TRUE(disjoint(blocks[i], 4096 * 4, blocks[j], 4096 * 4));
}

} // namespace
