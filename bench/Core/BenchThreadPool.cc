// Times parallel_for's dispatch against OpenMP and a serial loop, over items of a few
// microseconds (about a small tile's work), and a ThreadPool submit/get round trip. After
// timing, parallel_for's and OpenMP's outputs must equal the serial loop's exactly (the same
// function of each index), or the benchmark fails (SkipWithError).
#include <vw/Core/ThreadPool.h>

#include <benchmark/benchmark.h>

#include <cmath>
#include <string>
#include <vector>

namespace {

constexpr int kThreads = 2;
constexpr int kWorkPerItem = 512;

// A few microseconds of arithmetic the compiler cannot drop.
double item_work(std::size_t i) {
  double s = 0;
  for (int k = 0; k < kWorkPerItem; ++k) s += std::sqrt(static_cast<double>(i * kWorkPerItem + k));
  return s;
}

// Fails `state` unless `out` holds item_work(i) at every i (bit for bit).
void check_items(benchmark::State& state, std::vector<double> const& out) {
  for (std::size_t i = 0; i < out.size(); ++i)
    if (out[i] != item_work(i)) {
      state.SkipWithError(("item " + std::to_string(i) + " differs from the serial loop's").c_str());
      return;
    }
}

void BM_SerialLoop(benchmark::State& state) {
  std::size_t const n = static_cast<std::size_t>(state.range(0));
  std::vector<double> out(n);
  for (auto _ : state) {
    for (std::size_t i = 0; i < n; ++i) out[i] = item_work(i);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(n));
}

void BM_ParallelFor(benchmark::State& state) {
  std::size_t const n = static_cast<std::size_t>(state.range(0));
  std::vector<double> out(n);
  vw::default_thread_pool();  // start the workers outside the timing
  for (auto _ : state) {
    vw::parallel_for(n, [&](std::size_t i) { out[i] = item_work(i); }, kThreads);
    benchmark::DoNotOptimize(out.data());
  }
  check_items(state, out);
  state.SetItemsProcessed(state.iterations() * static_cast<long>(n));
}

#ifdef VW_BENCH_HAVE_OPENMP
void BM_OpenMPFor(benchmark::State& state) {
  long const n = state.range(0);
  std::vector<double> out(static_cast<std::size_t>(n));
  for (auto _ : state) {
    // dynamic,1: the same one-index-at-a-time hand-out as parallel_for.
#pragma omp parallel for schedule(dynamic, 1) num_threads(kThreads)
    for (long i = 0; i < n; ++i) out[static_cast<std::size_t>(i)] = item_work(static_cast<std::size_t>(i));
    benchmark::DoNotOptimize(out.data());
  }
  check_items(state, out);
  state.SetItemsProcessed(state.iterations() * n);
}
BENCHMARK(BM_OpenMPFor)->Arg(16)->Arg(256)->Arg(4096)->UseRealTime();
#endif

void BM_SubmitAndGet(benchmark::State& state) {
  vw::ThreadPool pool(1);
  for (auto _ : state) benchmark::DoNotOptimize(pool.submit([] { return 1; }).get());
}

BENCHMARK(BM_SerialLoop)->Arg(16)->Arg(256)->Arg(4096);
BENCHMARK(BM_ParallelFor)->Arg(16)->Arg(256)->Arg(4096)->UseRealTime();
BENCHMARK(BM_SubmitAndGet)->UseRealTime();

} // namespace

BENCHMARK_MAIN();
