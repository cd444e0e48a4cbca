// Tests of <vw/Core/Cache.h>: LRU eviction order with known sizes, regeneration, handle
// semantics, lifetimes in either order, failing generators, resize/clear, and log lines.
#include <vw/Core/Cache.h>
#include <vw/Core/Log.h>
#include <vw/Core/Settings.h>

#include <gtest/gtest.h>

#if __has_include(<boost/shared_ptr.hpp>)
#include <boost/shared_ptr.hpp>
#define VW_TEST_HAVE_BOOST 1
#endif

#include <atomic>
#include <cstdio>
#include <fstream>
#include <latch>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace {

struct Block {
  int id;
  std::vector<char> data;
  int tag() const { return id; }
};

// How often each generator ran, shared by the test and the generator copies in the cache.
struct Counts {
  std::atomic<int> generated{0};
};

struct BlockGenerator {
  using value_type = Block;
  int id;
  std::size_t bytes;
  std::shared_ptr<Counts> counts = std::make_shared<Counts>();

  std::size_t size() const { return bytes; }
  std::shared_ptr<Block> generate() const {
    ++counts->generated;
    return std::make_shared<Block>(Block{id, std::vector<char>(bytes, static_cast<char>(id))});
  }
};

// No value_type: deduced from generate().
struct IntGenerator {
  int value;
  std::size_t size() const { return 1; }
  std::shared_ptr<int> generate() const { return std::make_shared<int>(value); }
};
static_assert(std::is_same_v<vw::Cache::Handle<IntGenerator>::value_type, int>);
static_assert(std::is_same_v<vw::Cache::Handle<BlockGenerator>::value_type, Block>);
static_assert(vw::CacheGenerator<BlockGenerator>);
static_assert(!vw::CacheGenerator<int>);
static_assert(std::is_nothrow_default_constructible_v<vw::Cache::Handle<IntGenerator>>);
static_assert(std::is_copy_constructible_v<vw::Cache::Handle<IntGenerator>>);

TEST(Cache, GeneratesLazilyOnFirstAccess) {
  vw::Cache cache(100);
  BlockGenerator gen{7, 10};
  auto h = cache.insert(gen);
  EXPECT_EQ(gen.counts->generated, 0);
  EXPECT_FALSE(h.valid());
  EXPECT_EQ(cache.size(), 0u);
  EXPECT_EQ(h->tag(), 7);
  EXPECT_EQ((*h).get().data.size(), 10u);
  auto id_of = [](Block const& block) { return block.id; };
  EXPECT_EQ(id_of(*h), 7);  // the pinned access converts to Block&
  std::shared_ptr<Block> p = h.get();
  EXPECT_EQ(p->id, 7);
  EXPECT_EQ(gen.counts->generated, 1);
  EXPECT_TRUE(h.valid());
  EXPECT_EQ(cache.size(), 10u);
  EXPECT_EQ(cache.num_valid(), 1u);
  EXPECT_EQ(cache.misses(), 1u);
  EXPECT_EQ(cache.hits(), 3u);
  EXPECT_EQ(h.generator().id, 7);
}

// A cache of 10 bytes and three generators of 4 bytes each, a and b generated (in that
// order), c not yet: generating c must evict one of the first two.
struct CacheOfThreeBlocks : ::testing::Test {
  vw::Cache cache{10};
  BlockGenerator ga{1, 4}, gb{2, 4}, gc{3, 4};
  vw::Cache::Handle<BlockGenerator> a = cache.insert(ga), b = cache.insert(gb), c = cache.insert(gc);
  CacheOfThreeBlocks() {
    a.get();
    b.get();
  }
};

TEST_F(CacheOfThreeBlocks, EvictsTheLeastRecentlyUsed) {
  EXPECT_EQ(cache.size(), 8u);
  c.get();  // 12 > 10: a, the least recently used, goes
  EXPECT_FALSE(a.valid());
  EXPECT_TRUE(b.valid());
  EXPECT_TRUE(c.valid());
  EXPECT_EQ(cache.size(), 8u);
  EXPECT_EQ(cache.evictions(), 1u);

  a.get();  // regenerated; now b is the oldest
  EXPECT_EQ(ga.counts->generated, 2);
  EXPECT_FALSE(b.valid());
  EXPECT_TRUE(c.valid());
  EXPECT_TRUE(a.valid());
  EXPECT_EQ(cache.evictions(), 2u);
  EXPECT_EQ(cache.misses(), 4u);
}

TEST_F(CacheOfThreeBlocks, AccessChangesTheEvictionOrder) {
  a->tag();  // a is now more recent than b
  c.get();
  EXPECT_TRUE(a.valid());
  EXPECT_FALSE(b.valid());
  EXPECT_TRUE(c.valid());
  EXPECT_EQ(ga.counts->generated, 1);
  EXPECT_EQ(gb.counts->generated, 1);
}

TEST(Cache, EvictsSeveralToFitALargeEntry) {
  vw::Cache cache(10);
  std::vector<vw::Cache::Handle<BlockGenerator>> small;
  for (int i = 0; i < 5; ++i) small.push_back(cache.insert(BlockGenerator{i, 2}));
  for (auto& h : small) h.get();
  EXPECT_EQ(cache.size(), 10u);
  auto big = cache.insert(BlockGenerator{9, 5});
  big.get();  // 15 > 10: the three oldest (sizes 2+2+2) go, leaving 2+2+5
  EXPECT_FALSE(small[0].valid());
  EXPECT_FALSE(small[1].valid());
  EXPECT_FALSE(small[2].valid());
  EXPECT_TRUE(small[3].valid());
  EXPECT_TRUE(small[4].valid());
  EXPECT_EQ(cache.size(), 9u);
  EXPECT_EQ(cache.evictions(), 3u);
}

TEST(Cache, OversizedEntryStaysAlone) {
  vw::Cache cache(10);
  auto small = cache.insert(BlockGenerator{1, 4});
  auto huge = cache.insert(BlockGenerator{2, 15});
  small.get();
  huge.get();
  EXPECT_FALSE(small.valid());
  EXPECT_TRUE(huge.valid());
  EXPECT_EQ(cache.size(), 15u);
  small.get();  // the huge one is now least recently used
  EXPECT_FALSE(huge.valid());
  EXPECT_EQ(cache.size(), 4u);
}

TEST(Cache, PinnedValueOutlivesEviction) {
  vw::Cache cache(4);
  auto a = cache.insert(BlockGenerator{1, 4});
  auto b = cache.insert(BlockGenerator{2, 4});
  std::shared_ptr<Block> kept = a.get();
  b.get();
  EXPECT_FALSE(a.valid());
  EXPECT_EQ(kept->id, 1);  // still ours (ASan would flag a free)
  EXPECT_EQ(kept->data.size(), 4u);
}

TEST(Cache, HandlesShareTheirEntry) {
  vw::Cache cache(10);
  BlockGenerator gen{5, 3};
  auto h1 = cache.insert(gen);
  vw::Cache::Handle<BlockGenerator> h2;
  EXPECT_TRUE(h2.empty());
  EXPECT_FALSE(h2);
  EXPECT_FALSE(h2.valid());
  h2 = h1;
  EXPECT_TRUE(h1 == h2);
  h1.get();
  EXPECT_TRUE(h2.valid());
  h2->tag();
  EXPECT_EQ(gen.counts->generated, 1);

  h1.invalidate();
  EXPECT_FALSE(h2.valid());
  EXPECT_EQ(cache.size(), 0u);
  h2.get();
  EXPECT_EQ(gen.counts->generated, 2);
  EXPECT_EQ(cache.evictions(), 0u);  // invalidate() is not an eviction

  h1.reset();
  EXPECT_TRUE(h1.empty());
  EXPECT_EQ(cache.size(), 3u);  // h2 still refers to it
  h2.reset();
  EXPECT_EQ(cache.size(), 0u);  // the last handle gone: the entry left the cache
  EXPECT_EQ(cache.num_valid(), 0u);
}

TEST(Cache, EmptyHandleAccessThrows) {
  vw::Cache::Handle<IntGenerator> h;
  EXPECT_THROW(h.get(), vw::NullPtrErr);
  EXPECT_THROW((void)*h, vw::NullPtrErr);
  h.invalidate();  // harmless
}

TEST(Cache, HandlesOutliveTheCache) {
  BlockGenerator gen{3, 4};
  vw::Cache::Handle<BlockGenerator> h;
  {
    vw::Cache cache(10);
    h = cache.insert(gen);
    EXPECT_EQ(h->tag(), 3);
  }  // the cache's destructor invalidates everything
  EXPECT_FALSE(h.valid());
  EXPECT_EQ(h->tag(), 3);  // still works: regenerated
  EXPECT_EQ(gen.counts->generated, 2);
  EXPECT_TRUE(h.valid());
  h.reset();
}

TEST(Cache, CacheOutlivesHandles) {
  vw::Cache cache(100);
  {
    auto a = cache.insert(BlockGenerator{1, 10});
    auto b = cache.insert(BlockGenerator{2, 20});
    a.get();
    b.get();
    EXPECT_EQ(cache.size(), 30u);
  }
  EXPECT_EQ(cache.size(), 0u);
  EXPECT_EQ(cache.num_valid(), 0u);
}

TEST(Cache, ThrowingGeneratorLeavesTheEntryInvalidAndRetries) {
  struct Flaky {
    std::shared_ptr<std::atomic<int>> calls = std::make_shared<std::atomic<int>>(0);
    std::size_t size() const { return 2; }
    std::shared_ptr<std::string> generate() const {
      if (++*calls == 1) vw::vw_throw(vw::IOErr() << "cannot read block");
      return std::make_shared<std::string>("block");
    }
  };
  vw::Cache cache(10);
  Flaky gen;
  auto h = cache.insert(gen);
  try {
    h.get();
    FAIL() << "no exception";
  } catch (vw::IOErr const& e) {
    EXPECT_STREQ(e.what(), "cannot read block");
  }
  EXPECT_FALSE(h.valid());
  EXPECT_EQ(cache.size(), 0u);
  EXPECT_EQ(cache.misses(), 1u);
  EXPECT_EQ(*h.get(), "block");  // retried
  EXPECT_TRUE(h.valid());
  EXPECT_EQ(*gen.calls, 2);
  EXPECT_EQ(cache.size(), 2u);
}

TEST(Cache, NullFromGenerateIsAnError) {
  struct Null {
    std::size_t size() const { return 1; }
    std::shared_ptr<int> generate() const { return nullptr; }
  };
  vw::Cache cache(10);
  auto h = cache.insert(Null{});
  EXPECT_THROW(h.get(), vw::NullPtrErr);
  EXPECT_FALSE(h.valid());
}

TEST(Cache, ResizeAndClear) {
  vw::Cache cache(100);
  EXPECT_EQ(cache.max_size(), 100u);
  std::vector<vw::Cache::Handle<BlockGenerator>> hs;
  for (int i = 0; i < 5; ++i) hs.push_back(cache.insert(BlockGenerator{i, 10}));
  for (auto& h : hs) h.get();
  EXPECT_EQ(cache.size(), 50u);
  cache.resize(25);  // keeps the two most recent
  EXPECT_EQ(cache.max_size(), 25u);
  EXPECT_EQ(cache.size(), 20u);
  EXPECT_FALSE(hs[2].valid());
  EXPECT_TRUE(hs[3].valid());
  EXPECT_TRUE(hs[4].valid());
  cache.clear();
  EXPECT_EQ(cache.size(), 0u);
  for (auto& h : hs) EXPECT_FALSE(h.valid());
  cache.reset_counters();
  EXPECT_EQ(cache.hits() + cache.misses() + cache.evictions(), 0u);
}

TEST(Cache, GeneratorMayUseTheCache) {
  vw::Cache cache(10);
  auto inner = cache.insert(IntGenerator{20});
  struct Outer {
    vw::Cache::Handle<IntGenerator> inner;
    std::size_t size() const { return 1; }
    std::shared_ptr<int> generate() const { return std::make_shared<int>(*inner.get() + 1); }
  };
  auto outer = cache.insert(Outer{inner});
  EXPECT_EQ(*outer.get(), 21);
  EXPECT_TRUE(inner.valid());
  EXPECT_EQ(cache.size(), 2u);
}

TEST(Cache, SameInvalidEntryIsGeneratedOnce) {
  struct Slow {
    std::shared_ptr<std::atomic<int>> calls = std::make_shared<std::atomic<int>>(0);
    std::size_t size() const { return 1; }
    std::shared_ptr<int> generate() const {
      ++*calls;
      vw::Thread::sleep_ms(50);
      return std::make_shared<int>(99);
    }
  };
  vw::Cache cache(10);
  Slow gen;
  auto h = cache.insert(gen);
  std::latch start(4);
  std::atomic<int> sum{0};
  {
    std::vector<vw::Thread> threads;
    for (int t = 0; t < 4; ++t)
      threads.emplace_back([&] {
        start.arrive_and_wait();
        sum += *h.get();
      });
  }
  EXPECT_EQ(*gen.calls, 1);
  EXPECT_EQ(sum, 4 * 99);
  EXPECT_EQ(cache.misses(), 1u);
  EXPECT_EQ(cache.hits(), 3u);
}

TEST(Cache, LogsInvalidationAndRegeneration) {
  std::ostringstream text;
  auto instance = std::make_shared<vw::LogInstance>(text);
  instance->rule_set().clear();
  instance->rule_set().add_rule(vw::DebugMessage, "cache");
  vw::system_log().add(instance);
  {
    vw::Cache cache(4);
    auto a = cache.insert(BlockGenerator{1, 4});
    auto b = cache.insert(BlockGenerator{2, 3});
    a.get();
    b.get();  // evicts a
    a.get();  // regenerates a, evicts b
    cache.clear();
    a.get();
  }  // handles go before the cache: entries leave without invalidation lines
  vw::system_log().remove(instance);
  EXPECT_EQ(text.str(),
            "Cache generating entry of size 4\n"
            "Cache generating entry of size 3\n"
            "Cache invalidating entry of size 4\n"
            "Cache regenerating entry of size 4\n"
            "Cache invalidating entry of size 3\n"
            "Cache invalidating all 1 entries, total size 4\n"
            "Cache regenerating entry of size 4\n");
}

TEST(Cache, SystemCacheFollowsSettings) {
  EXPECT_EQ(&vw::vw_system_cache(), &vw::system_cache());
  EXPECT_EQ(vw::system_cache().max_size(), vw::vw_settings().system_cache_size());
  auto h = vw::system_cache().insert(IntGenerator{4});
  EXPECT_EQ(*h.get(), 4);

  vw::vw_settings().set_system_cache_size(12345);
  EXPECT_EQ(vw::system_cache().max_size(), 12345u);
  vw::vw_settings().set_system_cache_size(0);  // back to the file's value or the default
  EXPECT_EQ(vw::system_cache().max_size(), vw::vw_settings().system_cache_size());
}

} // namespace

namespace {

// A shared pointer that is not std::shared_ptr (as boost::shared_ptr is not): one owner
// count, copyable, element_type and get(). Counts how many values it has destroyed.
template <class T>
class OtherShared {
public:
  using element_type = T;
  OtherShared() = default;
  OtherShared(T* p, std::atomic<int>* destroyed) : m_p(p), m_count(new int(1)), m_destroyed(destroyed) {}
  OtherShared(OtherShared const& o) : m_p(o.m_p), m_count(o.m_count), m_destroyed(o.m_destroyed) {
    if (m_count) ++*m_count;
  }
  OtherShared& operator=(OtherShared const&) = delete;
  ~OtherShared() {
    if (m_count && --*m_count == 0) {
      delete m_p;
      delete m_count;
      ++*m_destroyed;
    }
  }
  T* get() const { return m_p; }

private:
  T* m_p = nullptr;
  int* m_count = nullptr;
  std::atomic<int>* m_destroyed = nullptr;
};

struct OtherSharedGenerator {
  int value;
  std::atomic<int>* destroyed;
  std::size_t size() const { return 1; }
  OtherShared<int> generate() const { return OtherShared<int>(new int(value), destroyed); }
};
static_assert(vw::CacheGenerator<OtherSharedGenerator>);
static_assert(std::is_same_v<vw::Cache::Handle<OtherSharedGenerator>::value_type, int>);

TEST(Cache, ForeignSharedPointerGeneratorsLiveAsLongAsTheirValue) {
  std::atomic<int> destroyed{0};
  vw::Cache cache(1);
  auto a = cache.insert(OtherSharedGenerator{7, &destroyed});
  auto b = cache.insert(OtherSharedGenerator{8, &destroyed});
  EXPECT_EQ(*a.get(), 7);
  EXPECT_EQ(destroyed, 0);
  std::shared_ptr<int> kept = b.get();  // evicts a: its foreign pointer lets go of the value
  EXPECT_EQ(destroyed, 1);
  EXPECT_FALSE(a.valid());
  EXPECT_EQ(*a.get(), 7);  // regenerated; evicts b, whose value `kept` still holds
  EXPECT_EQ(destroyed, 1);
  EXPECT_EQ(*kept, 8);
  kept.reset();
  EXPECT_EQ(destroyed, 2);
  cache.clear();
  EXPECT_EQ(destroyed, 3);
}

#ifdef VW_TEST_HAVE_BOOST
// §6.2.1's example: a cache of open files whose generator returns boost::shared_ptr.
class FileHandleGenerator {
  std::string m_filename;
  std::atomic<int>* m_closed;

public:
  typedef std::ifstream value_type;
  FileHandleGenerator(std::string filename, std::atomic<int>* closed)
      : m_filename(std::move(filename)), m_closed(closed) {}
  size_t size() const { return 1; }
  boost::shared_ptr<value_type> generate() const {
    std::atomic<int>* const closed = m_closed;
    return boost::shared_ptr<value_type>(new std::ifstream(m_filename), [closed](std::ifstream* f) {
      delete f;
      ++*closed;
    });
  }
};

TEST(Cache, BoostSharedPtrGeneratorsAsInTheGuide) {
  std::vector<std::string> names;
  for (int i = 0; i < 3; ++i) {
    names.push_back(testing::TempDir() + "/vw_cache_file" + std::to_string(i) + ".txt");
    std::ofstream(names.back()) << "line of file " << i << "\n";
  }
  std::atomic<int> closed{0};
  vw::Cache filehandle_cache(2);  // at most two open files
  std::vector<vw::Cache::Handle<FileHandleGenerator>> files;
  for (auto const& name : names) files.push_back(filehandle_cache.insert(FileHandleGenerator(name, &closed)));

  auto const first_line = [](vw::Cache::Handle<FileHandleGenerator> const& h) {
    std::shared_ptr<std::ifstream> f = h.get();
    f->clear();
    f->seekg(0);
    std::string line;
    std::getline(*f, line);
    return line;
  };
  EXPECT_EQ(first_line(files[0]), "line of file 0");
  EXPECT_EQ(first_line(files[1]), "line of file 1");
  EXPECT_EQ(closed, 0);
  EXPECT_EQ(first_line(files[2]), "line of file 2");  // closes file 0
  EXPECT_EQ(closed, 1);
  EXPECT_FALSE(files[0].valid());
  EXPECT_EQ(first_line(files[0]), "line of file 0");  // reopened; closes file 1
  EXPECT_EQ(closed, 2);
  EXPECT_EQ(filehandle_cache.num_valid(), 2u);
  files.clear();
  EXPECT_EQ(closed, 4);  // every handle gone: the open files close
  for (auto const& name : names) std::remove(name.c_str());
}
#endif

} // namespace
