# Benchmarks of Core's thread pool, parallel_for and cache. OpenMP's `parallel for` is the
# peer parallel_for is timed against (when the compiler has it).
find_package(OpenMP COMPONENTS CXX)

vw_add_benchmark(bench_core_threads BenchThreadPool.cc LIBRARIES vwCore)
if(OpenMP_CXX_FOUND)
  target_link_libraries(bench_core_threads PRIVATE OpenMP::OpenMP_CXX)
  target_compile_definitions(bench_core_threads PRIVATE VW_BENCH_HAVE_OPENMP=1)
endif()

vw_add_benchmark(bench_core_cache BenchCache.cc LIBRARIES vwCore)
