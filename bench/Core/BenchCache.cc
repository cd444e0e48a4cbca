// Times Cache accesses: a hit (the common case in tiled rasterization), a miss that
// regenerates and evicts each time, and hits from two threads on one cache (lock contention).
#include <vw/Core/Cache.h>

#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

namespace {

struct BufferGenerator {
  using value_type = std::vector<float>;
  std::size_t count;
  std::size_t size() const { return count * sizeof(float); }
  std::shared_ptr<std::vector<float>> generate() const {
    return std::make_shared<std::vector<float>>(count, 1.0f);
  }
};

void BM_CacheHit(benchmark::State& state) {
  vw::Cache cache(1 << 20);
  auto handle = cache.insert(BufferGenerator{256});
  handle.get();
  for (auto _ : state) benchmark::DoNotOptimize(handle->size());
}

void BM_CacheMissAndEvict(benchmark::State& state) {
  vw::Cache cache(256 * sizeof(float));  // room for one buffer: each access evicts the other
  auto a = cache.insert(BufferGenerator{256});
  auto b = cache.insert(BufferGenerator{256});
  for (auto _ : state) {
    benchmark::DoNotOptimize(a->size());
    benchmark::DoNotOptimize(b->size());
  }
  state.SetItemsProcessed(state.iterations() * 2);
}

// One cache shared by the benchmark's threads, each hitting its own entry.
vw::Cache g_shared_cache(1 << 20);

void BM_CacheHitShared(benchmark::State& state) {
  auto handle = g_shared_cache.insert(BufferGenerator{256});
  handle.get();
  for (auto _ : state) benchmark::DoNotOptimize(handle->size());
}

BENCHMARK(BM_CacheHit);
BENCHMARK(BM_CacheMissAndEvict);
BENCHMARK(BM_CacheHitShared)->Threads(1)->Threads(2)->UseRealTime();

} // namespace

BENCHMARK_MAIN();
