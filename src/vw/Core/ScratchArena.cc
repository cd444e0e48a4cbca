#include <vw/Core/ScratchArena.h>

#include <atomic>
#include <cstdint>
#include <vector>

namespace vw {
namespace detail {

/// A block and its count of references: 1 for the arena while it keeps the block, 1 for the
/// borrower while it is lent out. Only the owning thread raises the count (when it is 1, so
/// no one else holds the block); any thread may lower it.
struct ScratchBlock {
  std::atomic<std::uint32_t> refs;
  std::size_t capacity;
  void* data;
};

namespace {

std::size_t round_up(std::size_t bytes) {
  std::size_t const a = scratch_alignment;
  if (bytes == 0) return a;
  if (bytes > std::size_t(-1) - a) throw std::bad_alloc();
  return (bytes + a - 1) / a * a;
}

void* allocate(std::size_t bytes) { return ::operator new(bytes, std::align_val_t(scratch_alignment)); }
void deallocate(void* p) noexcept { ::operator delete(p, std::align_val_t(scratch_alignment)); }

ScratchBlock* new_block(std::size_t capacity, std::uint32_t refs) {
  void* data = allocate(capacity);
  try {
    return new ScratchBlock{{refs}, capacity, data};
  } catch (...) {
    deallocate(data);
    throw;
  }
}

// Set (for good) once this thread's arena is destroyed: later borrows on the thread (from
// other thread_local destructors) get blocks of their own.
thread_local bool t_arena_gone = false;

class Arena {
public:
  Arena() = default;
  Arena(Arena const&) = delete;
  Arena& operator=(Arena const&) = delete;
  ~Arena() {
    t_arena_gone = true;
    for (ScratchBlock* b : m_blocks) release_scratch_block(b);  // the arena's reference
  }

  ScratchBlock* acquire(std::size_t bytes) {
    std::size_t const need = round_up(bytes);
    ScratchBlock* fit = nullptr;    // the smallest free block that holds `need`
    ScratchBlock* spare = nullptr;  // else the smallest free one, to grow
    for (ScratchBlock* b : m_blocks) {
      // Acquire: pairs with the acq_rel decrement of the last handle, which may have run on
      // another thread, so that its reads and writes of the block come before ours.
      if (b->refs.load(std::memory_order_acquire) != 1) continue;  // lent out
      if (b->capacity >= need) {
        if (!fit || b->capacity < fit->capacity) fit = b;
      } else if (!spare || b->capacity < spare->capacity) {
        spare = b;
      }
    }
    if (!fit && spare && m_bytes - spare->capacity + need <= max_retained_scratch_bytes) {
      deallocate(spare->data);
      spare->data = nullptr;
      m_bytes -= spare->capacity;
      spare->capacity = 0;
      spare->data = allocate(need);
      spare->capacity = need;
      m_bytes += need;
      ++m_allocations;
      fit = spare;
    }
    if (!fit && m_blocks.size() < max_scratch_blocks && m_bytes + need <= max_retained_scratch_bytes) {
      m_blocks.reserve(max_scratch_blocks);
      fit = new_block(need, 1);
      m_blocks.push_back(fit);
      m_bytes += need;
      ++m_allocations;
    }
    if (fit) {
      fit->refs.fetch_add(1, std::memory_order_relaxed);  // no other thread holds it
      return fit;
    }
    ++m_allocations;
    return new_block(need, 1);  // not kept: freed when the borrower returns it
  }

  ScratchArenaStats stats() const {
    ScratchArenaStats s;
    s.blocks = m_blocks.size();
    s.bytes = m_bytes;
    for (ScratchBlock const* b : m_blocks)
      if (b->refs.load(std::memory_order_acquire) != 1) ++s.borrowed;
    s.allocations = m_allocations;
    return s;
  }

private:
  std::vector<ScratchBlock*> m_blocks;
  std::size_t m_bytes = 0, m_allocations = 0;
};

Arena* this_thread_arena() {
  if (t_arena_gone) return nullptr;
  thread_local Arena arena;
  return t_arena_gone ? nullptr : &arena;
}

} // namespace

ScratchBlock* acquire_scratch_block(std::size_t bytes) {
  if (Arena* a = this_thread_arena()) return a->acquire(bytes);
  return new_block(round_up(bytes), 1);
}

void release_scratch_block(ScratchBlock* block) noexcept {
  // Release: our accesses to the block come before those of its next borrower. Acquire:
  // when this frees it, the other holder's accesses come before the free.
  if (block->refs.fetch_sub(1, std::memory_order_acq_rel) == 1) {
    deallocate(block->data);
    delete block;
  }
}

void* scratch_block_data(ScratchBlock const* block) noexcept { return block->data; }

} // namespace detail

std::shared_ptr<void> borrow_scratch(std::size_t bytes) {
  detail::ScratchBlock* b = detail::acquire_scratch_block(bytes);
  // The deleter runs if making the control block throws, so the block is never lost.
  return std::shared_ptr<void>(b->data, [b](void*) { detail::release_scratch_block(b); });
}

ScratchArenaStats scratch_arena_stats() {
  if (detail::Arena* a = detail::this_thread_arena()) return a->stats();
  return {};
}

} // namespace vw
