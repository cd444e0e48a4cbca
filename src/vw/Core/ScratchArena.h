// The per-thread scratch arena: memory a computation borrows for the length of one tile (a
// prerasterize buffer, a filter's line buffers, an FFT work array, a file block) and gives
// back, so that tile after tile reuses the same memory instead of allocating, and touching
// fresh pages, each time.
//
//   ScratchArray<float> line(n);                  // n floats, returned at the end of the scope
//   std::shared_ptr<void> m = borrow_scratch(bytes);   // shared: returned when the last copy goes
//
// The rule (docs/how-it-works.md, "Scratch memory"):
// - Memory is borrowed from the calling thread's arena and held by a handle (a ScratchArray,
//   or the shared_ptr of borrow_scratch and every copy of it, such as an ImageView made on it).
// - While any handle to a block lives, the block is handed to no other borrower, on this
//   thread or another. So nested use is safe: a view's rasterize that holds scratch and calls
//   a child's rasterize, which borrows too, gets memory of its own.
// - When the last handle goes (on any thread), the block returns to the arena of the thread
//   that borrowed it, and a later borrow on that thread may get it again. Its contents are
//   then unspecified: a borrower writes what it reads. A worker thread of the pool keeps its
//   arena from one task to the next, so a task may get a block an earlier task used, never a
//   guarantee about what is in it.
// - A thread keeps at most max_scratch_blocks blocks and max_retained_scratch_bytes in all;
//   beyond that a borrow gets memory of its own, freed when it is returned. The arena's
//   blocks are freed when the thread exits (a block still borrowed then is freed by its last
//   handle).
// - Handing a block back on another thread is ordered by an acquire load and an acq_rel
//   decrement of the block's count (no stand-alone fence, so ThreadSanitizer checks the very
//   ordering the release build runs).
//
// Only scratch belongs here. Per-thread state that is not borrowed memory stays thread_local
// where it is: the log's per-thread stream state (Log.cc), thread ids (Thread.cc), the pool's
// "am I a worker" pointer (ThreadPool.cc), AtomicFile's random generator, and TIFFWriter's
// libdeflate compressor (an object configured per level, kept for the thread's life).
#ifndef VW_CORE_SCRATCHARENA_H
#define VW_CORE_SCRATCHARENA_H

#include <cstddef>
#include <memory>
#include <new>
#include <type_traits>
#include <utility>

namespace vw {

/// Blocks a thread's arena keeps for reuse, and the bytes they may hold in all.
inline constexpr std::size_t max_scratch_blocks = 16;
inline constexpr std::size_t max_retained_scratch_bytes = std::size_t(64) << 20;
/// Alignment of every scratch block.
inline constexpr std::size_t scratch_alignment = 64;

namespace detail {
struct ScratchBlock;
/// A block of at least `bytes` bytes from the calling thread's arena, borrowed once.
ScratchBlock* acquire_scratch_block(std::size_t bytes);
/// Gives a block back (from any thread); frees it when its arena no longer keeps it.
void release_scratch_block(ScratchBlock* block) noexcept;
/// The memory of a block.
void* scratch_block_data(ScratchBlock const* block) noexcept;
} // namespace detail

/// At least `bytes` bytes (scratch_alignment-aligned, contents unspecified) from the calling
/// thread's arena, held until the last copy of the returned pointer goes.
std::shared_ptr<void> borrow_scratch(std::size_t bytes);

/// Statistics of the calling thread's arena (for tests and benchmarks).
struct ScratchArenaStats {
  std::size_t blocks = 0;         ///< blocks kept
  std::size_t bytes = 0;          ///< their capacity in all
  std::size_t borrowed = 0;       ///< of them, lent out now
  std::size_t allocations = 0;    ///< blocks allocated on this thread since it started
};
ScratchArenaStats scratch_arena_stats();

/// n uninitialized values of a trivially copyable T borrowed from the calling thread's arena,
/// returned when this goes out of scope. Movable, not copyable.
template <class T> class ScratchArray {
  static_assert(std::is_trivially_copyable_v<T> && std::is_trivially_destructible_v<T>,
                "scratch holds plain values only");
  static_assert(alignof(T) <= scratch_alignment, "scratch blocks are 64-byte aligned");

public:
  ScratchArray() = default;
  explicit ScratchArray(std::size_t n) { resize(n); }
  ScratchArray(ScratchArray&& o) noexcept
      : m_block(std::exchange(o.m_block, nullptr)), m_data(std::exchange(o.m_data, nullptr)),
        m_size(std::exchange(o.m_size, 0)), m_capacity(std::exchange(o.m_capacity, 0)) {}
  ScratchArray& operator=(ScratchArray&& o) noexcept {
    if (this != &o) {
      reset();
      m_block = std::exchange(o.m_block, nullptr);
      m_data = std::exchange(o.m_data, nullptr);
      m_size = std::exchange(o.m_size, 0);
      m_capacity = std::exchange(o.m_capacity, 0);
    }
    return *this;
  }
  ~ScratchArray() { reset(); }

  /// n values; the old ones are not kept when the block has to change.
  void resize(std::size_t n) {
    if (n <= m_capacity && m_block) {
      m_size = n;
      return;
    }
    reset();
    if (n == 0) return;
    if (n > (std::size_t(-1) >> 1) / sizeof(T)) throw std::bad_alloc();
    m_block = detail::acquire_scratch_block(n * sizeof(T));
    m_data = static_cast<T*>(detail::scratch_block_data(m_block));
    m_size = m_capacity = n;
  }
  /// Gives the memory back now.
  void reset() noexcept {
    if (m_block) detail::release_scratch_block(m_block);
    m_block = nullptr;
    m_data = nullptr;
    m_size = m_capacity = 0;
  }

  T* data() const { return m_data; }
  std::size_t size() const { return m_size; }
  T& operator[](std::size_t i) const { return m_data[i]; }
  T* begin() const { return m_data; }
  T* end() const { return m_data + m_size; }

private:
  detail::ScratchBlock* m_block = nullptr;
  T* m_data = nullptr;
  std::size_t m_size = 0, m_capacity = 0;
};

} // namespace vw

#endif // VW_CORE_SCRATCHARENA_H
