// What every benchmark program here shares: a reporter that prints Google Benchmark's usual
// console output and keeps the real time of each benchmark by name, so the program can
// print its ratio table (ours against the peer's) after the runs, and the "min" statistic
// (the fastest repetition, the steadier figure on a loaded machine: contention only adds).
#ifndef VW_BENCH_BENCHRATIO_H
#define VW_BENCH_BENCHRATIO_H

#include <benchmark/benchmark.h>

#include <algorithm>
#include <map>
#include <string>
#include <vector>

namespace vw::bench {

/// The name of a benchmark run at a thread count: "base/2t".
inline std::string threads_name(char const* base, int threads) {
  return std::string(base) + "/" + std::to_string(threads) + "t";
}

/// The fastest of the repetitions; register with ->ComputeStatistics("min", fastest_run).
inline double fastest_run(std::vector<double> const& v) {
  return v.empty() ? 0.0 : *std::min_element(v.begin(), v.end());
}

/// Registers fn(state, threads) as "name/<threads>t": real time, in milliseconds, with the
/// "min" statistic. Returns the benchmark for further settings.
template <class Fn> benchmark::internal::Benchmark* register_threaded(char const* name, int threads, Fn fn) {
  return benchmark::RegisterBenchmark(threads_name(name, threads).c_str(),
                                      [fn, threads](benchmark::State& s) { fn(s, threads); })
      ->UseRealTime()
      ->Unit(benchmark::kMillisecond)
      ->ComputeStatistics("min", fastest_run);
}

/// Keeps per benchmark name (arguments included; iterations and real_time left out) the
/// median real time when repetitions are on, else the single run's, and the fastest one's.
class RatioReporter : public benchmark::ConsoleReporter {
public:
  void ReportRuns(std::vector<Run> const& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (Run const& r : runs) {
      std::string const name = key(r.run_name.str());
      if (r.run_type == Run::RT_Aggregate && r.aggregate_name == "median")
        m_median[name] = r.GetAdjustedRealTime();
      else if (r.run_type == Run::RT_Aggregate && r.aggregate_name == "min")
        m_min[name] = r.GetAdjustedRealTime();
      else if (r.run_type == Run::RT_Iteration)
        m_single[name] = r.GetAdjustedRealTime();
    }
  }
  /// Median (or single-run) real time of `name`, in the benchmark's unit; 0 if it did not run.
  double time(std::string const& name) const {
    if (auto it = m_median.find(name); it != m_median.end()) return it->second;
    if (auto it = m_single.find(name); it != m_single.end()) return it->second;
    return 0;
  }
  /// The fastest repetition's real time, or time(name) without repetitions.
  double min_time(std::string const& name) const {
    if (auto it = m_min.find(name); it != m_min.end()) return it->second;
    return time(name);
  }

private:
  // "x/2/iterations:3/real_time" -> "x/2": the options that do not name what ran.
  static std::string key(std::string name) {
    for (std::string const option : {"/iterations:", "/real_time"}) {
      auto const at = name.find(option);
      if (at == std::string::npos) continue;
      auto const end = name.find('/', at + 1);
      name.erase(at, end == std::string::npos ? std::string::npos : end - at);
    }
    return name;
  }

  std::map<std::string, double> m_median, m_min, m_single;
};

} // namespace vw::bench

#endif // VW_BENCH_BENCHRATIO_H
