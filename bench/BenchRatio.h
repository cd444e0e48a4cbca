// What every benchmark program here shares: a reporter that prints Google Benchmark's usual
// console output and keeps the real time of each benchmark by name, so the program can
// print its ratio table (ours against the peer's) after the runs, and the "min" statistic
// (the fastest repetition, the steadier figure on a loaded machine: contention only adds).
// And the agreement checks: a program compares its results with the peer's once, before
// timing (record_agreement, with a tolerance it states), and each timed benchmark of that
// pair starts with `if (!agrees(state, key)) return;`, which fails it with SkipWithError
// when the two disagree. A failed benchmark has no time, so its ratio is not printed, and
// the program's exit status (agreement_exit_status) says so. run_main is the part of main
// every program shares: command line, preparation, the timed runs, the table, the status.
#ifndef VW_BENCH_BENCHRATIO_H
#define VW_BENCH_BENCHRATIO_H

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <type_traits>
#include <utility>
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

/// Registers fn (a benchmark body) as `name`: real time, in `unit`, with the "min" statistic.
/// Returns the benchmark for further settings.
template <class Fn>
benchmark::internal::Benchmark* register_timed(std::string const& name, Fn fn,
                                               benchmark::TimeUnit unit = benchmark::kMillisecond) {
  return benchmark::RegisterBenchmark(name.c_str(), fn)->UseRealTime()->Unit(unit)->ComputeStatistics("min", fastest_run);
}

/// Registers fn(state, threads) as "name/<threads>t" with register_timed (milliseconds).
template <class Fn> benchmark::internal::Benchmark* register_threaded(char const* name, int threads, Fn fn) {
  return register_timed(threads_name(name, threads), [fn, threads](benchmark::State& s) { fn(s, threads); });
}

/// A benchmark's group, the part of its name before the first '/': "conv5/vw" -> "conv5".
inline std::string group_of(std::string const& name) { return name.substr(0, name.find('/')); }

/// Forward declaration: agrees() is below, with the agreement table.
inline bool agrees(benchmark::State& state, std::string const& key);

/// The body fn(state, args...) run only when the agreement check `key` passed; an empty key
/// checks nothing.
template <class Fn> auto checked(std::string key, Fn fn) {
  return [key = std::move(key), fn](benchmark::State& s, auto... args) {
    if (!key.empty() && !agrees(s, key)) return;
    fn(s, args...);
  };
}

/// The outcome of one comparison with the peer: the largest absolute difference found and the
/// tolerance it must not exceed (NaN never agrees).
struct Agreement {
  double max_diff = 0;
  double tolerance = 0;
  bool ok() const { return max_diff <= tolerance; }
};

inline std::map<std::string, Agreement>& agreement_table() {
  static std::map<std::string, Agreement> table;
  return table;
}

/// max over i < n of |ours(i) - theirs(i)| (NaN if any difference is NaN).
template <class Ours, class Theirs> double max_abs_difference(long n, Ours const& ours, Theirs const& theirs) {
  double worst = 0;
  for (long i = 0; i < n; ++i) {
    double const d = std::abs(double(ours(i)) - double(theirs(i)));
    if (!(d <= worst)) worst = d;  // keeps a NaN
  }
  return worst;
}

/// Records (and prints) the comparison `key`: ours and the peer's differ by at most
/// max_diff, allowed `tolerance`.
inline Agreement const& record_agreement(std::string const& key, double max_diff, double tolerance) {
  Agreement const a{max_diff, tolerance};
  std::printf("check %-44s max difference %-10.4g tolerance %-10.4g %s\n", key.c_str(), max_diff,
              tolerance, a.ok() ? "ok" : "FAILED");
  return agreement_table()[key] = a;
}

/// True when the comparison `key` was recorded and agrees; otherwise fails the benchmark
/// with SkipWithError naming it (run it before the timing loop, and return when false).
inline bool agrees(benchmark::State& state, std::string const& key) {
  auto const it = agreement_table().find(key);
  if (it == agreement_table().end()) {
    state.SkipWithError(("no agreement check recorded for " + key).c_str());
    return false;
  }
  if (it->second.ok()) return true;
  char buf[256];
  std::snprintf(buf, sizeof buf, "%s: ours and the peer's differ by %g, more than the tolerance %g",
                key.c_str(), it->second.max_diff, it->second.tolerance);
  state.SkipWithError(buf);
  return false;
}

/// 0 when every recorded comparison agrees, else 1 (for main's return).
inline int agreement_exit_status() {
  for (auto const& [key, a] : agreement_table())
    if (!a.ok()) return 1;
  return 0;
}

/// Keeps per benchmark name (arguments included; iterations and real_time left out) the
/// median real time when repetitions are on, else the single run's, and the fastest one's.
class RatioReporter : public benchmark::ConsoleReporter {
public:
  void ReportRuns(std::vector<Run> const& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (Run const& r : runs) {
      if (r.error_occurred) continue;  // failed (e.g. its agreement check): no time, no ratio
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

  /// num's time against den's: both times, and num / den of the medians and of the fastest.
  struct Ratio {
    double num = 0, den = 0, median = 0, fastest = 0;
    bool ok() const { return num != 0 && den != 0; }  // false when either did not run
  };
  Ratio ratio(std::string const& num, std::string const& den) const {
    Ratio r{time(num), time(den)};
    if (r.ok()) r.median = r.num / r.den, r.fastest = min_time(num) / min_time(den);
    return r;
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

/// The rest of every program's main, after it has registered its benchmarks: parses the
/// command line, runs prepare() (inputs and agreement checks, before any timing; a prepare
/// that returns false ends the program with 1), times the benchmarks through a RatioReporter
/// and hands it to table() to print the ratios. Returns main's status: 1 for an unknown
/// argument, else agreement_exit_status().
template <class Prepare, class Table> int run_main(int argc, char** argv, Prepare prepare, Table table) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  if constexpr (std::is_same_v<decltype(prepare()), bool>) {
    if (!prepare()) return 1;
  } else {
    prepare();
  }
  RatioReporter rep;
  benchmark::RunSpecifiedBenchmarks(&rep);
  benchmark::Shutdown();
  table(rep);
  return agreement_exit_status();
}

} // namespace vw::bench

#endif // VW_BENCH_BENCHRATIO_H
