// Fixed-size vector and matrix kernels (3x3 * vector, 3x3 * 3x3, cross, dot, normalize),
// each timed over the same 4096 random inputs with vw::Math and with Eigen in one process.
// After the runs it prints the ratio vw / Eigen of each pair: of the median real times when
// repeated (--benchmark_repetitions=5), and of the fastest repetitions, which is the steadier
// figure on a loaded machine (contention only ever adds time). Before timing, each op's
// results in both libraries are compared on all inputs: they must agree within 1e-14 (the
// inputs are in [-1, 1]; the libraries may sum in another order, a few ulps), or that op's
// two benchmarks fail.
#include <vw/Math/Matrix.h>
#include <vw/Math/Vector.h>

#include <Eigen/Dense>
#include <BenchRatio.h>
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <new>
#include <random>
#include <string>
#include <vector>

namespace {

// Every array starts on a 64-byte boundary, so neither library gets luckier cache-line
// splits than the other from where malloc happened to put its data.
template <class T> struct Aligned64 {
  using value_type = T;
  Aligned64() = default;
  template <class U> Aligned64(Aligned64<U> const&) noexcept {}
  T* allocate(std::size_t n) {
    return static_cast<T*>(::operator new(n * sizeof(T), std::align_val_t(64)));
  }
  void deallocate(T* p, std::size_t) noexcept { ::operator delete(p, std::align_val_t(64)); }
  friend bool operator==(Aligned64, Aligned64) { return true; }
};
template <class T> using Array = std::vector<T, Aligned64<T>>;

constexpr std::size_t kCount = 4096;

// The same numbers in both libraries' types.
struct Inputs {
  Array<vw::Matrix3x3> vm, vm2;
  Array<vw::Vector3> vv, vv2;
  Array<Eigen::Matrix3d> em, em2;
  Array<Eigen::Vector3d> ev, ev2;
  Inputs() {
    std::mt19937 rng(42);
    std::uniform_real_distribution<double> u(-1, 1);
    for (std::size_t n = 0; n < kCount; ++n) {
      vw::Matrix3x3 a, b;
      Eigen::Matrix3d ea, eb;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
          ea(i, j) = a(i, j) = u(rng);
          eb(i, j) = b(i, j) = u(rng);
        }
      vm.push_back(a), vm2.push_back(b), em.push_back(ea), em2.push_back(eb);
      vw::Vector3 x(u(rng), u(rng), u(rng)), y(u(rng), u(rng), u(rng));
      vv.push_back(x), vv2.push_back(y);
      ev.emplace_back(x(0), x(1), x(2)), ev2.emplace_back(y(0), y(1), y(2));
    }
  }
};
Inputs const& inputs() {
  static Inputs in;
  return in;
}

// Runs `op(i)` for every input index once per benchmark iteration.
template <class Out, class Op> void run(benchmark::State& state, Array<Out>& out, Op op) {
  out.resize(kCount);
  for (auto _ : state) {
    for (std::size_t i = 0; i < kCount; ++i) out[i] = op(i);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * kCount);
}

void vw_mat_vec(benchmark::State& s) {
  auto const& in = inputs();
  Array<vw::Vector3> out;
  run(s, out, [&](std::size_t i) { return in.vm[i] * in.vv[i]; });
}
void eigen_mat_vec(benchmark::State& s) {
  auto const& in = inputs();
  Array<Eigen::Vector3d> out;
  run(s, out, [&](std::size_t i) -> Eigen::Vector3d { return in.em[i] * in.ev[i]; });
}
void vw_mat_mat(benchmark::State& s) {
  auto const& in = inputs();
  Array<vw::Matrix3x3> out;
  run(s, out, [&](std::size_t i) { return in.vm[i] * in.vm2[i]; });
}
void eigen_mat_mat(benchmark::State& s) {
  auto const& in = inputs();
  Array<Eigen::Matrix3d> out;
  run(s, out, [&](std::size_t i) -> Eigen::Matrix3d { return in.em[i] * in.em2[i]; });
}
void vw_cross(benchmark::State& s) {
  auto const& in = inputs();
  Array<vw::Vector3> out;
  run(s, out, [&](std::size_t i) { return vw::cross_prod(in.vv[i], in.vv2[i]); });
}
void eigen_cross(benchmark::State& s) {
  auto const& in = inputs();
  Array<Eigen::Vector3d> out;
  run(s, out, [&](std::size_t i) -> Eigen::Vector3d { return in.ev[i].cross(in.ev2[i]); });
}
void vw_dot(benchmark::State& s) {
  auto const& in = inputs();
  Array<double> out;
  run(s, out, [&](std::size_t i) { return vw::dot_prod(in.vv[i], in.vv2[i]); });
}
void eigen_dot(benchmark::State& s) {
  auto const& in = inputs();
  Array<double> out;
  run(s, out, [&](std::size_t i) { return in.ev[i].dot(in.ev2[i]); });
}
void vw_normalize(benchmark::State& s) {
  auto const& in = inputs();
  Array<vw::Vector3> out;
  run(s, out, [&](std::size_t i) { return vw::normalize(in.vv[i]); });
}
void eigen_normalize(benchmark::State& s) {
  auto const& in = inputs();
  Array<Eigen::Vector3d> out;
  run(s, out, [&](std::size_t i) -> Eigen::Vector3d { return in.ev[i].normalized(); });
}

// The largest difference between the two libraries' results of each op, over all inputs.
void check_against_eigen() {
  auto const& in = inputs();
  double worst[5] = {0, 0, 0, 0, 0};
  auto grow = [](double& w, double d) { w = std::max(w, std::abs(d)); };
  for (std::size_t n = 0; n < kCount; ++n) {
    vw::Vector3 const mv = in.vm[n] * in.vv[n], cr = vw::cross_prod(in.vv[n], in.vv2[n]), nz = vw::normalize(in.vv[n]);
    Eigen::Vector3d const emv = in.em[n] * in.ev[n], ecr = in.ev[n].cross(in.ev2[n]), enz = in.ev[n].normalized();
    vw::Matrix3x3 const mm = in.vm[n] * in.vm2[n];
    Eigen::Matrix3d const emm = in.em[n] * in.em2[n];
    for (int i = 0; i < 3; ++i) {
      grow(worst[0], mv(i) - emv(i));
      grow(worst[2], cr(i) - ecr(i));
      grow(worst[4], nz(i) - enz(i));
      for (int j = 0; j < 3; ++j) grow(worst[1], mm(i, j) - emm(i, j));
    }
    grow(worst[3], vw::dot_prod(in.vv[n], in.vv2[n]) - in.ev[n].dot(in.ev2[n]));
  }
  char const* ops[] = {"mat3_vec", "mat3_mat3", "cross", "dot", "normalize"};
  for (int k = 0; k < 5; ++k) vw::bench::record_agreement(std::string(ops[k]) + " vw vs Eigen", worst[k], 1e-14);
}

} // namespace

int main(int argc, char** argv) {
  char const* ops[] = {"mat3_vec", "mat3_mat3", "cross", "dot", "normalize"};
  void (*vw_fns[])(benchmark::State&) = {vw_mat_vec, vw_mat_mat, vw_cross, vw_dot, vw_normalize};
  void (*eigen_fns[])(benchmark::State&) = {eigen_mat_vec, eigen_mat_mat, eigen_cross, eigen_dot,
                                            eigen_normalize};
  check_against_eigen();
  for (int k = 0; k < 5; ++k) {
    std::string const key = std::string(ops[k]) + " vw vs Eigen";
    for (bool ours : {true, false})
      benchmark::RegisterBenchmark((std::string(ours ? "vw/" : "eigen/") + ops[k]).c_str(),
                                   vw::bench::checked(key, ours ? vw_fns[k] : eigen_fns[k]))
          ->ComputeStatistics("min", vw::bench::fastest_run);  // CPU time, in ns: not register_timed
  }
  return vw::bench::run_main(argc, argv, [] {}, [&ops](vw::bench::RatioReporter const& rep) {
    std::printf("\n%-10s %12s %12s %7s %12s %12s %9s   (ns per %zu operations)\n", "op",
                "vw_ns", "eigen_ns", "ratio", "vw_min_ns", "eigen_min_ns", "min_ratio", kCount);
    for (char const* op : ops) {
      const std::string vn = std::string("vw/") + op, en = std::string("eigen/") + op;
      if (auto const r = rep.ratio(vn, en); r.ok())
        std::printf("%-10s %12.1f %12.1f %7.3f %12.1f %12.1f %9.3f\n", op, r.num, r.den, r.median,
                    rep.min_time(vn), rep.min_time(en), r.fastest);
    }
  });
}
