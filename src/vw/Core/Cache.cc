// The cache's shared state (LRU list, byte count, counters) and the generate-once access
// protocol. Values are released and log lines written only after the cache's lock is let
// go, so neither a value's destructor nor the log can re-enter the cache under its lock.
#include <vw/Core/Cache.h>
#include <vw/Core/Log.h>
#include <vw/Core/Settings.h>

#include <atomic>
#include <vector>

namespace vw {
namespace detail {

namespace {
// A value taken out of the cache, to be freed (and logged) once the lock is released.
struct Released {
  std::shared_ptr<void> value;
  std::size_t size;
};

void log_invalidated(std::vector<Released> const& released) {
  for (Released const& r : released)
    vw_out(DebugMessage, "cache") << "Cache invalidating entry of size " << r.size << "\n";
}
} // namespace

struct CacheCore {
  explicit CacheCore(std::size_t max) : max_size(max) {}

  mutable Mutex mutex;  // guards everything below and the entries' guarded fields
  std::size_t max_size;
  std::size_t size = 0;   // sum of m_size over valid entries
  std::size_t count = 0;  // number of valid entries
  CacheEntryBase* front = nullptr;  // most recently used
  CacheEntryBase* back = nullptr;   // least recently used
  std::uint64_t hits = 0, misses = 0, evictions = 0;

  void link_front(CacheEntryBase* e) noexcept {
    e->m_prev = nullptr;
    e->m_next = front;
    if (front) front->m_prev = e;
    front = e;
    if (!back) back = e;
  }

  void unlink(CacheEntryBase* e) noexcept {
    (e->m_prev ? e->m_prev->m_next : front) = e->m_next;
    (e->m_next ? e->m_next->m_prev : back) = e->m_prev;
    e->m_prev = e->m_next = nullptr;
  }

  void touch(CacheEntryBase* e) noexcept {
    if (front == e) return;
    unlink(e);
    link_front(e);
  }

  // Makes a valid entry invalid; the caller frees the value after unlocking.
  Released take(CacheEntryBase* e) noexcept {
    unlink(e);
    size -= e->m_size;
    --count;
    return {std::move(e->m_value), e->m_size};
  }

  // Invalidates least recently used entries until within the limit. `keep` (the entry just
  // generated, at the front) is never taken, so an entry larger than the limit stays alone.
  void evict(CacheEntryBase const* keep, std::vector<Released>& out) {
    while (size > max_size && back && back != keep) {
      out.push_back(take(back));
      ++evictions;
    }
  }
};

CacheEntryBase::CacheEntryBase(std::shared_ptr<CacheCore> core) noexcept
    : m_core(std::move(core)) {}

CacheEntryBase::~CacheEntryBase() {
  std::shared_ptr<void> value;  // freed after the lock is released
  std::scoped_lock lock(m_core->mutex);
  if (m_value) value = m_core->take(this).value;
}

bool CacheEntryBase::valid() const {
  std::scoped_lock lock(m_core->mutex);
  return m_value != nullptr;
}

void CacheEntryBase::invalidate() {
  std::vector<Released> released;
  {
    std::scoped_lock lock(m_core->mutex);
    if (m_value) released.push_back(m_core->take(this));
  }
  log_invalidated(released);
}

std::shared_ptr<void> CacheEntryBase::acquire(Produce produce) {
  CacheCore& core = *m_core;
  {
    std::scoped_lock lock(core.mutex);
    if (m_value) {
      ++core.hits;
      core.touch(this);
      return m_value;
    }
  }

  // Invalid: generate it, unless another thread does so first while we wait.
  std::unique_lock generate_lock(m_generate_mutex);
  bool regenerating = false;
  {
    std::scoped_lock lock(core.mutex);
    if (m_value) {
      ++core.hits;
      core.touch(this);
      return m_value;
    }
    ++core.misses;
    regenerating = m_generated_before;
  }

  Generated generated = produce(*this);  // may throw; the entry then stays invalid
  std::shared_ptr<void> result = generated.value;
  std::vector<Released> evicted;
  {
    std::scoped_lock lock(core.mutex);
    m_value = std::move(generated.value);
    m_size = generated.size;
    m_generated_before = true;
    core.link_front(this);
    core.size += m_size;
    ++core.count;
    core.evict(this, evicted);
  }
  generate_lock.unlock();

  vw_out(DebugMessage, "cache") << (regenerating ? "Cache regenerating entry of size "
                                                 : "Cache generating entry of size ")
                                << generated.size << "\n";
  log_invalidated(evicted);
  return result;  // `evicted` values are freed here, with no lock held
}

} // namespace detail

Cache::Cache(std::size_t max_size) : m_core(std::make_shared<detail::CacheCore>(max_size)) {}

Cache::~Cache() { clear(); }

void Cache::resize(std::size_t max_size) {
  std::vector<detail::Released> evicted;
  {
    std::scoped_lock lock(m_core->mutex);
    m_core->max_size = max_size;
    m_core->evict(nullptr, evicted);
  }
  detail::log_invalidated(evicted);
}

std::size_t Cache::max_size() const {
  std::scoped_lock lock(m_core->mutex);
  return m_core->max_size;
}

std::size_t Cache::size() const {
  std::scoped_lock lock(m_core->mutex);
  return m_core->size;
}

std::size_t Cache::num_valid() const {
  std::scoped_lock lock(m_core->mutex);
  return m_core->count;
}

void Cache::clear() {
  std::vector<detail::Released> released;
  std::size_t bytes = 0;
  {
    std::scoped_lock lock(m_core->mutex);
    bytes = m_core->size;
    released.reserve(m_core->count);
    while (m_core->back) released.push_back(m_core->take(m_core->back));
  }
  if (!released.empty())
    vw_out(DebugMessage, "cache") << "Cache invalidating all " << released.size()
                                  << " entries, total size " << bytes << "\n";
}

std::uint64_t Cache::hits() const {
  std::scoped_lock lock(m_core->mutex);
  return m_core->hits;
}

std::uint64_t Cache::misses() const {
  std::scoped_lock lock(m_core->mutex);
  return m_core->misses;
}

std::uint64_t Cache::evictions() const {
  std::scoped_lock lock(m_core->mutex);
  return m_core->evictions;
}

void Cache::reset_counters() {
  std::scoped_lock lock(m_core->mutex);
  m_core->hits = m_core->misses = m_core->evictions = 0;
}

Cache& vw_system_cache() {
  static Cache cache(vw_settings().system_cache_size());
  // Follow later changes of the setting (program or configuration file). The setting is
  // cheap to read; the cache's lock is taken only when it changed.
  static std::atomic<std::size_t> applied{cache.max_size()};
  std::size_t const wanted = vw_settings().system_cache_size();
  if (applied.exchange(wanted, std::memory_order_relaxed) != wanted) cache.resize(wanted);
  return cache;
}

} // namespace vw
