// Core under concurrent load (also run under ThreadSanitizer): many threads logging through
// vw_out while sharing one cache, parallel_for over cached values, caches destroyed while
// their handles are in use, and a progress bar fed from many threads.
//
// What the cache guarantees, and so what is asserted here:
//  (1) cache.size() <= max_size() at every observation (every entry here is below the limit);
//  (2) once all threads are done, the bytes of values alive are exactly cache.size(): nothing
//      leaks and nothing is counted twice;
//  (3) while threads run, alive bytes may exceed the limit only by what the threads hold
//      outside the cache. Each thread holds at most the value it is using (<= largest) and
//      the values its last insertion evicted, which it frees right after unlocking
//      (< 2 * largest), so peak alive <= max + 3 * threads * largest.
#include <vw/Core/Cache.h>
#include <vw/Core/Log.h>
#include <vw/Core/Progress.h>
#include <vw/Core/ThreadPool.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <latch>
#include <memory>
#include <random>
#include <set>
#include <sstream>
#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

namespace {

// Bytes of generated values currently alive, and the most ever alive at once.
struct LiveBytes {
  std::atomic<long> live{0};
  std::atomic<long> peak{0};
  void add(long n) {
    long const now = live.fetch_add(n) + n;
    long seen = peak.load();
    while (now > seen && !peak.compare_exchange_weak(seen, now)) {
    }
  }
};

struct Payload {
  Payload(int i, std::size_t n, LiveBytes* t)
      : id(i), bytes(n, static_cast<unsigned char>(i & 0xff)), tracker(t) {}
  ~Payload() { tracker->live.fetch_sub(static_cast<long>(bytes.size())); }
  Payload(Payload const&) = delete;
  Payload& operator=(Payload const&) = delete;

  unsigned long checksum() const {
    unsigned long sum = 0;
    for (unsigned char b : bytes) sum += b;
    return sum;
  }

  int id;
  std::vector<unsigned char> bytes;
  LiveBytes* tracker;
};

struct PayloadGenerator {
  using value_type = Payload;
  int id;
  std::size_t bytes;
  LiveBytes* tracker;
  std::size_t size() const { return bytes; }
  std::shared_ptr<Payload> generate() const {
    tracker->add(static_cast<long>(bytes));
    return std::make_shared<Payload>(id, bytes, tracker);
  }
};

using PayloadHandle = vw::Cache::Handle<PayloadGenerator>;

unsigned long expected_checksum(PayloadGenerator const& g) {
  return static_cast<unsigned long>(g.bytes) * static_cast<unsigned long>(g.id & 0xff);
}

// 100 entries of random sizes in [1000, 8000] bytes (fixed seed): about 450 kB in all.
std::vector<PayloadGenerator> make_generators(LiveBytes* tracker) {
  std::mt19937 rng(12345);
  std::uniform_int_distribution<std::size_t> size(1000, 8000);
  std::vector<PayloadGenerator> gens;
  for (int i = 0; i < 100; ++i) gens.push_back(PayloadGenerator{i, size(rng), tracker});
  return gens;
}

std::size_t largest(std::vector<PayloadGenerator> const& gens) {
  std::size_t m = 0;
  for (auto const& g : gens) m = std::max(m, g.bytes);
  return m;
}

bool all_digits(std::string_view s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// "thread T iter I entry E sum S", exactly as the test writes it; fills t, i, e, sum.
bool parse_test_line(std::string const& line, int& t, int& i, int& e, unsigned long& sum) {
  if (std::sscanf(line.c_str(), "thread %d iter %d entry %d sum %lu", &t, &i, &e, &sum) != 4)
    return false;
  return line == "thread " + std::to_string(t) + " iter " + std::to_string(i) + " entry " +
                     std::to_string(e) + " sum " + std::to_string(sum);
}

// "Cache <verb> entry of size N".
bool is_cache_line(std::string_view line) {
  for (std::string_view verb : {"generating", "regenerating", "invalidating"}) {
    std::string const head = "Cache " + std::string(verb) + " entry of size ";
    if (line.substr(0, head.size()) == head && all_digits(line.substr(head.size()))) return true;
  }
  return false;
}

std::vector<std::string> split_lines(std::string const& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

TEST(CoreConcurrency, LoggingWhileSharingOneCache) {
  constexpr int threads = 8;
  constexpr int iterations = 400;
  constexpr std::size_t max_bytes = 60000;

  std::ostringstream text;
  auto instance = std::make_shared<vw::LogInstance>(text);
  instance->rule_set().clear();
  instance->rule_set().add_rule(vw::DebugMessage, "concurrency.test");
  instance->rule_set().add_rule(vw::DebugMessage, "cache");
  vw::system_log().add(instance);

  LiveBytes tracker;
  std::vector<PayloadGenerator> const gens = make_generators(&tracker);
  std::size_t const biggest = largest(gens);
  std::uint64_t misses = 0, evictions = 0;
  {
    vw::Cache cache(max_bytes);
    std::vector<PayloadHandle> handles;
    for (auto const& g : gens) handles.push_back(cache.insert(g));

    std::atomic<std::size_t> max_size_seen{0};
    std::atomic<int> bad_values{0};
    std::latch start(threads);
    {
      std::vector<vw::Thread> pool;
      for (int t = 0; t < threads; ++t)
        pool.emplace_back([&, t] {
          std::mt19937 rng(static_cast<unsigned>(t) + 1);
          std::uniform_int_distribution<int> pick(0, 99);
          start.arrive_and_wait();
          for (int i = 0; i < iterations; ++i) {
            int const e = pick(rng);
            unsigned long const sum = handles[e]->checksum();
            if (sum != expected_checksum(gens[e]) || handles[e]->id != e) ++bad_values;
            std::size_t const now = cache.size();
            std::size_t seen = max_size_seen.load();
            while (now > seen && !max_size_seen.compare_exchange_weak(seen, now)) {
            }
            vw::vw_out(vw::DebugMessage, "concurrency.test")
                << "thread " << t << " iter " << i << " entry " << e << " sum " << sum << "\n";
          }
        });
    }
    EXPECT_EQ(bad_values, 0);
    EXPECT_LE(max_size_seen.load(), max_bytes);                       // (1)
    EXPECT_EQ(tracker.live.load(), static_cast<long>(cache.size()));  // (2)
    EXPECT_LE(tracker.peak.load(),
              static_cast<long>(max_bytes + 3 * threads * biggest));  // (3)
    EXPECT_GT(cache.evictions(), 0u);  // the limit really was exercised
    misses = cache.misses();
    evictions = cache.evictions();
    EXPECT_EQ(cache.hits() + cache.misses(), 2u * threads * iterations);  // two accesses each
    handles.clear();
  }
  vw::system_log().remove(instance);
  EXPECT_EQ(tracker.live.load(), 0);

  // Every line whole and well-formed; every test line present exactly once.
  std::set<std::pair<int, int>> seen;
  std::size_t cache_lines = 0, other = 0;
  for (std::string const& line : split_lines(text.str())) {
    int t = -1, i = -1, e = -1;
    unsigned long sum = 0;
    if (parse_test_line(line, t, i, e, sum)) {
      ASSERT_TRUE(t >= 0 && t < threads && i >= 0 && i < iterations && e >= 0 && e < 100) << line;
      EXPECT_TRUE(seen.insert({t, i}).second) << line;
      EXPECT_EQ(sum, expected_checksum(gens[e])) << line;
    } else if (is_cache_line(line)) {
      ++cache_lines;
    } else if (line.rfind("Cache invalidating all ", 0) != 0) {
      ++other;
      ADD_FAILURE() << "malformed line: \"" << line << "\"";
    }
  }
  EXPECT_EQ(seen.size(), static_cast<std::size_t>(threads * iterations));
  EXPECT_EQ(other, 0u);
  EXPECT_EQ(cache_lines, misses + evictions);  // one line per generation, one per eviction
}

TEST(CoreConcurrency, ParallelForOverCachedValues) {
  constexpr std::size_t max_bytes = 40000;
  LiveBytes tracker;
  std::vector<PayloadGenerator> const gens = make_generators(&tracker);
  vw::Cache cache(max_bytes);
  std::vector<PayloadHandle> handles;
  for (auto const& g : gens) handles.push_back(cache.insert(g));

  std::atomic<int> bad{0};
  std::atomic<bool> over_limit{false};
  vw::parallel_for(3000, [&](std::size_t i) {
    std::size_t const e = (i * 37) % handles.size();
    if (handles[e]->checksum() != expected_checksum(gens[e])) ++bad;
    if (cache.size() > max_bytes) over_limit = true;
  }, 4);
  EXPECT_EQ(bad, 0);
  EXPECT_FALSE(over_limit);
  EXPECT_EQ(tracker.live.load(), static_cast<long>(cache.size()));
}

TEST(CoreConcurrency, CacheDestroyedWhileHandlesAreInUse) {
  LiveBytes tracker;
  std::vector<PayloadGenerator> const gens = make_generators(&tracker);
  auto cache = std::make_unique<vw::Cache>(30000);
  std::vector<PayloadHandle> handles;
  for (auto const& g : gens) handles.push_back(cache->insert(g));

  std::atomic<int> bad{0};
  std::latch start(5);
  {
    std::vector<vw::Thread> threads;
    for (int t = 0; t < 4; ++t)
      threads.emplace_back([&, t] {
        std::vector<PayloadHandle> mine = handles;  // copies, dropped at different times
        start.arrive_and_wait();
        for (int i = 0; i < 300; ++i) {
          std::size_t const e = static_cast<std::size_t>(i * (t + 3)) % mine.size();
          if (mine[e]->checksum() != expected_checksum(gens[e])) ++bad;
          if (i % 50 == 0) mine[e].invalidate();
        }
      });
    start.arrive_and_wait();
    vw::Thread::sleep_ms(2);
    cache.reset();  // while the threads are still going
  }
  EXPECT_EQ(bad, 0);
  handles.clear();
  EXPECT_EQ(tracker.live.load(), 0);
}

TEST(CoreConcurrency, InsertAndDropWhileOthersAccess) {
  LiveBytes tracker;
  std::vector<PayloadGenerator> const gens = make_generators(&tracker);
  vw::Cache cache(50000);
  std::vector<PayloadHandle> shared;
  for (int i = 0; i < 20; ++i) shared.push_back(cache.insert(gens[i]));
  std::atomic<int> bad{0};
  {
    std::vector<vw::Thread> threads;
    for (int t = 0; t < 4; ++t)
      threads.emplace_back([&, t] {
        for (int i = 0; i < 200; ++i) {
          auto const& g = gens[20 + (i * 7 + t) % 80];
          PayloadHandle temporary = cache.insert(g);  // dropped at the end of the iteration
          if (temporary->checksum() != expected_checksum(g)) ++bad;
          auto const& s = shared[(i + t) % shared.size()];
          if (s->id != (i + t) % 20) ++bad;
        }
      });
  }
  EXPECT_EQ(bad, 0);
  std::size_t valid_bytes = 0;
  for (int i = 0; i < 20; ++i)
    if (shared[i].valid()) valid_bytes += gens[i].bytes;
  EXPECT_EQ(cache.size(), valid_bytes);  // the dropped entries left; the accounting is exact
  EXPECT_EQ(tracker.live.load(), static_cast<long>(valid_bytes));
}

TEST(CoreConcurrency, ProgressBarFromManyThreads) {
  std::ostringstream out;
  vw::TerminalProgressCallback progress(out, "");
  std::atomic<long> work{0};
  vw::parallel_for(1000, [&](std::size_t i) { work += static_cast<long>(i); }, progress, 4);
  EXPECT_EQ(work, 499500);

  std::string const text = out.str();
  ASSERT_FALSE(text.empty());
  ASSERT_EQ(text.back(), '\n');
  int last = -1;
  std::size_t segments = 0;
  std::size_t pos = 0;
  while (pos < text.size()) {
    ASSERT_EQ(text[pos], '\r');
    std::size_t const next = text.find('\r', pos + 1);
    std::string const piece = text.substr(pos + 1, next == std::string::npos ? std::string::npos
                                                                             : next - pos - 1);
    // "[" stars dots "] " percent "%", and "\n" after the last one only.
    std::string_view rest = piece;
    bool const ends_line = !rest.empty() && rest.back() == '\n';
    EXPECT_EQ(ends_line, next == std::string::npos) << piece;
    if (ends_line) rest.remove_suffix(1);
    ASSERT_TRUE(rest.size() >= 45 && rest.front() == '[' && rest.substr(41, 2) == "] " &&
                rest.back() == '%') << "\"" << piece << "\"";
    std::string_view const body = rest.substr(1, 40);
    std::size_t const stars = body.find_first_not_of('*') == std::string_view::npos
                                  ? 40 : body.find_first_not_of('*');
    EXPECT_EQ(body.find_first_not_of('.', stars), std::string_view::npos) << piece;
    std::string_view const digits = rest.substr(43, rest.size() - 44);
    ASSERT_TRUE(all_digits(digits)) << piece;
    int const percent = std::stoi(std::string(digits));
    EXPECT_GT(percent, last);  // never redrawn backwards or twice
    EXPECT_EQ(stars, static_cast<std::size_t>(percent * 40 / 100));
    last = percent;
    ++segments;
    pos = next == std::string::npos ? text.size() : next;
  }
  EXPECT_EQ(last, 100);
  EXPECT_GE(segments, 2u);
}

} // namespace
