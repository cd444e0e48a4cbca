// Image math on 4096x4096 float32 images, in one process, at 1 and 2 threads:
//   a  background += 0.1f * (source - background)       (in place)
//   b  abs(a - b) * 0.5f + min(a, b) * c                  (into a reused destination)
//   c  sqrt(exp(a)) + sin(b)                              (compute bound: thread scaling)
//   d  RGB<uint8> -> gray with weighted_rgb_to_gray vs cv::cvtColor (when Manipulation.h is there)
//   e  crop / transpose / flip views: free to build; rasterizing a 256x256 crop costs
//      256x256 pixels
// each next to the same expression as a hand-fused loop over 64-byte aligned raw arrays (the
// ceiling; threaded in the same 16-row bands on the same pool) and OpenCV composed from its
// per-operation functions (and cv::addWeighted for a, a single call). Steady state: inputs and
// destinations are allocated once; "cold" runs allocate the destination (and OpenCV its
// temporaries) in every iteration. The table at the end gives the ratios of the median times
// (--benchmark_repetitions=5) and of the fastest repetitions.
// Before timing, each expression's result is compared with its peers' (one step of a on
// copies), or all benchmarks of that letter fail: a, b within 1e-6 (values in [1, 4); the
// peers round in float or double, one or two ulps), c within 2e-6 against the fused loop
// (vw's exp, sin, sqrt are within two ulps of std::), d within 1 grey level (OpenCV's
// fixed-point weights round differently). e has no peer.
#include <vw/Core/ThreadPool.h>
#include <vw/Image/Algorithms.h>
#include <vw/Image/ImageMath.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/Rasterize.h>
#if __has_include(<vw/Image/Manipulation.h>)
#include <vw/Image/Manipulation.h>
#define VW_BENCH_HAVE_MANIPULATION 1
#endif

#include "BenchImage.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <new>
#include <random>
#include <string>
#include <vector>

namespace {
using namespace vw;

constexpr int32 kSize = 4096;
constexpr std::size_t kPixels = std::size_t(kSize) * kSize;
constexpr int32 kBandRows = 16;  // the rasterizer's default tile: 64K pixels

struct AlignedFree {
  void operator()(float* p) const { ::operator delete(p, std::align_val_t(64)); }
};
using RawArray = std::unique_ptr<float[], AlignedFree>;
RawArray raw_array() {
  return RawArray(static_cast<float*>(::operator new(kPixels * sizeof(float), std::align_val_t(64))));
}

// The same numbers as vw images, raw arrays and OpenCV matrices. Values in [1, 2): no
// denormals however long the IIR runs, no overflow in exp.
struct Inputs {
  ImageView<float> a, b, c, src, bg, dst;
  RawArray ra = raw_array(), rb = raw_array(), rc = raw_array(), rsrc = raw_array(),
           rbg = raw_array(), rdst = raw_array();
#if VW_BENCH_HAVE_OPENCV
  cv::Mat ma, mb, mc, msrc, mbg, mdst, t1, t2;
#endif
  Inputs()
      : a(kSize, kSize), b(kSize, kSize), c(kSize, kSize), src(kSize, kSize), bg(kSize, kSize),
        dst(kSize, kSize) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(1.0f, 2.0f);
    ImageView<float>* im[] = {&a, &b, &c, &src, &bg};
    float* raw[] = {ra.get(), rb.get(), rc.get(), rsrc.get(), rbg.get()};
    for (int k = 0; k < 5; ++k) {
      for (std::size_t i = 0; i < kPixels; ++i) raw[k][i] = u(rng);
      std::memcpy(im[k]->data(), raw[k], kPixels * sizeof(float));
    }
    std::fill_n(rdst.get(), kPixels, 0.0f);
    std::fill(dst.begin(), dst.end(), 0.0f);  // first touch outside the timings
#if VW_BENCH_HAVE_OPENCV
    cv::Mat* mats[] = {&ma, &mb, &mc, &msrc, &mbg};
    for (int k = 0; k < 5; ++k) cv::Mat(kSize, kSize, CV_32F, raw[k]).copyTo(*mats[k]);
    mdst = cv::Mat::zeros(kSize, kSize, CV_32F);
    t1 = cv::Mat::zeros(kSize, kSize, CV_32F);
    t2 = cv::Mat::zeros(kSize, kSize, CV_32F);
#endif
  }
};
Inputs& inputs() {
  static Inputs in;
  return in;
}

using vw::bench::set_threads;

// Runs body(first, count) over bands of whole rows, on the same pool the rasterizer uses.
template <class F> void in_bands(int threads, F body) {
  std::size_t const bands = std::size_t(kSize / kBandRows);
  parallel_for(bands, [&](std::size_t t) {
    body(t * kBandRows * std::size_t(kSize), std::size_t(kBandRows) * kSize);
  }, threads);
}

// The hand-fused loops: the same expressions over raw arrays.
void fused_iir(float* __restrict bg, float const* __restrict src, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) bg[i] += 0.1f * (src[i] - bg[i]);
}
void fused_mix(float* __restrict out, float const* __restrict a, float const* __restrict b,
               float const* __restrict c, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i)
    out[i] = std::abs(a[i] - b[i]) * 0.5f + std::min(a[i], b[i]) * c[i];
}
void fused_transcendental(float* __restrict out, float const* __restrict a,
                          float const* __restrict b, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) out[i] = std::sqrt(std::exp(a[i])) + std::sin(b[i]);
}

void finish(benchmark::State& state, std::size_t arrays) {
  state.SetBytesProcessed(int64_t(state.iterations()) * int64_t(arrays * kPixels * sizeof(float)));
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(kPixels));
}

// ---- a: in-place IIR background ----------------------------------------------------------
void a_vw(benchmark::State& s, int threads) {
  auto& in = inputs();
  set_threads(threads);
  for (auto _ : s) {
    in.bg += 0.1f * (in.src - in.bg);
    benchmark::ClobberMemory();
  }
  finish(s, 3);
}
void a_raw(benchmark::State& s, int threads) {
  auto& in = inputs();
  for (auto _ : s) {
    in_bands(threads, [&](std::size_t off, std::size_t n) { fused_iir(in.rbg.get() + off, in.rsrc.get() + off, n); });
    benchmark::ClobberMemory();
  }
  finish(s, 3);
}
#if VW_BENCH_HAVE_OPENCV
void a_cv_composed(benchmark::State& s, int threads) {
  auto& in = inputs();
  set_threads(threads);
  for (auto _ : s) {
    cv::subtract(in.msrc, in.mbg, in.t1);
    cv::scaleAdd(in.t1, 0.1, in.mbg, in.mbg);
    benchmark::ClobberMemory();
  }
  finish(s, 3);
}
void a_cv_addweighted(benchmark::State& s, int threads) {
  auto& in = inputs();
  set_threads(threads);
  for (auto _ : s) {
    cv::addWeighted(in.msrc, 0.1, in.mbg, 0.9, 0.0, in.mbg);
    benchmark::ClobberMemory();
  }
  finish(s, 3);
}
#endif

// ---- b: abs(a - b) * 0.5f + min(a, b) * c ------------------------------------------------
void b_vw(benchmark::State& s, int threads) {
  auto& in = inputs();
  set_threads(threads);
  for (auto _ : s) {
    in.dst = abs(in.a - in.b) * 0.5f + min(in.a, in.b) * in.c;
    benchmark::ClobberMemory();
  }
  finish(s, 4);
}
void b_raw(benchmark::State& s, int threads) {
  auto& in = inputs();
  for (auto _ : s) {
    in_bands(threads, [&](std::size_t off, std::size_t n) {
      fused_mix(in.rdst.get() + off, in.ra.get() + off, in.rb.get() + off, in.rc.get() + off, n);
    });
    benchmark::ClobberMemory();
  }
  finish(s, 4);
}
void b_vw_cold(benchmark::State& s, int threads) {
  auto& in = inputs();
  set_threads(threads);
  for (auto _ : s) {
    ImageView<float> out = abs(in.a - in.b) * 0.5f + min(in.a, in.b) * in.c;
    benchmark::DoNotOptimize(out.data());
  }
  finish(s, 4);
}
#if VW_BENCH_HAVE_OPENCV
void cv_mix(Inputs& in, cv::Mat& t1, cv::Mat& t2, cv::Mat& dst) {
  cv::absdiff(in.ma, in.mb, t1);
  cv::min(in.ma, in.mb, t2);
  cv::multiply(t2, in.mc, t2);
  cv::scaleAdd(t1, 0.5, t2, dst);
}
void b_cv_composed(benchmark::State& s, int threads) {
  auto& in = inputs();
  set_threads(threads);
  for (auto _ : s) {
    cv_mix(in, in.t1, in.t2, in.mdst);
    benchmark::ClobberMemory();
  }
  finish(s, 4);
}
void b_cv_cold(benchmark::State& s, int threads) {
  auto& in = inputs();
  set_threads(threads);
  for (auto _ : s) {
    cv::Mat t1, t2, dst;
    cv_mix(in, t1, t2, dst);
    benchmark::DoNotOptimize(dst.data);
  }
  finish(s, 4);
}
#endif

// ---- c: compute bound ----------------------------------------------------------------
void c_vw(benchmark::State& s, int threads) {
  auto& in = inputs();
  set_threads(threads);
  for (auto _ : s) {
    in.dst = sqrt(exp(in.a)) + sin(in.b);
    benchmark::ClobberMemory();
  }
  finish(s, 3);
}
void c_raw(benchmark::State& s, int threads) {
  auto& in = inputs();
  for (auto _ : s) {
    in_bands(threads, [&](std::size_t off, std::size_t n) {
      fused_transcendental(in.rdst.get() + off, in.ra.get() + off, in.rb.get() + off, n);
    });
    benchmark::ClobberMemory();
  }
  finish(s, 3);
}

// Times out = make() into a 256x256 destination allocated once, at one thread (the e cases).
template <class PixelT, class Make> void copy_256(benchmark::State& s, Make make) {
  ImageView<PixelT> out(256, 256);
  set_threads(1);
  for (auto _ : s) {
    out = make();
    benchmark::ClobberMemory();
  }
  s.SetItemsProcessed(int64_t(s.iterations()) * 256 * 256);
}

// ---- d: RGB<uint8> -> gray ------------------------------------------------------------
#if VW_BENCH_HAVE_MANIPULATION
struct RgbInputs {
  ImageView<PixelRGB<uint8>> rgb{kSize, kSize};
  ImageView<PixelGray<uint8>> gray{kSize, kSize};
#if VW_BENCH_HAVE_OPENCV
  cv::Mat mrgb, mgray;
#endif
  RgbInputs() {
    std::mt19937 rng(3);
    for (auto& p : rgb) p = PixelRGB<uint8>(uint8(rng()), uint8(rng()), uint8(rng()));
    for (auto& g : gray) g = PixelGray<uint8>(0);
#if VW_BENCH_HAVE_OPENCV
    cv::Mat(kSize, kSize, CV_8UC3, rgb.data()).copyTo(mrgb);
    mgray = cv::Mat::zeros(kSize, kSize, CV_8U);
#endif
  }
};
RgbInputs& rgb_inputs() {
  static RgbInputs in;
  return in;
}
void d_vw(benchmark::State& s, int threads) {
  auto& in = rgb_inputs();
  set_threads(threads);
  for (auto _ : s) {
    in.gray = weighted_rgb_to_gray(in.rgb);
    benchmark::ClobberMemory();
  }
  s.SetBytesProcessed(int64_t(s.iterations()) * int64_t(kPixels * 4));
}
#if VW_BENCH_HAVE_OPENCV
void d_cv(benchmark::State& s, int threads) {
  auto& in = rgb_inputs();
  set_threads(threads);
  for (auto _ : s) {
    cv::cvtColor(in.mrgb, in.mgray, cv::COLOR_RGB2GRAY);
    benchmark::ClobberMemory();
  }
  s.SetBytesProcessed(int64_t(s.iterations()) * int64_t(kPixels * 4));
}
#endif
void e_manip_views(benchmark::State& s, int) {
  auto& in = rgb_inputs();
  for (auto _ : s) {
    auto v = select_channel(flip_vertical(transpose(crop(in.rgb, 1000, 2000, 256, 256))), 1);
    benchmark::DoNotOptimize(v);
  }
}
void e_manip_crop_256(benchmark::State& s, int) {
  copy_256<float>(s, [&in = inputs()] { return crop(in.a, 1000, 2000, 256, 256); });
}
void e_manip_channel_crop_256(benchmark::State& s, int) {
  copy_256<uint8>(s, [&in = rgb_inputs()] { return select_channel(crop(in.rgb, 1000, 2000, 256, 256), 1); });
}
#endif

// ---- e: views over memory cost nothing until rasterized --------------------------------
StridedView<float> crop_of(ImageView<float> const& im, int32 x, int32 y, int32 w, int32 h) {
  return StridedView<float>(im.buffer(), &im(x, y), w, h, 1, 1, im.rstride(), im.pstride());
}
StridedView<float> transpose_of(StridedView<float> const& v) {
  return StridedView<float>(v.owner(), v.data(), v.rows(), v.cols(), v.planes(), v.rstride(),
                            v.cstride(), v.pstride());
}
StridedView<float> flip_of(StridedView<float> const& v) {  // flip_vertical
  return StridedView<float>(v.owner(), &v(0, v.rows() - 1), v.cols(), v.rows(), v.planes(),
                            v.cstride(), -v.rstride(), v.pstride());
}
void e_build_views(benchmark::State& s, int) {
  auto& in = inputs();
  for (auto _ : s) {
    auto v = flip_of(transpose_of(crop_of(in.a, 1000, 2000, 256, 256)));
    benchmark::DoNotOptimize(v);
  }
}
void e_crop_256(benchmark::State& s, int) {
  copy_256<float>(s, [&in = inputs()] { return crop_of(in.a, 1000, 2000, 256, 256); });
}
void e_transposed_crop_256(benchmark::State& s, int) {
  copy_256<float>(s, [&in = inputs()] { return flip_of(transpose_of(crop_of(in.a, 1000, 2000, 256, 256))); });
}
void e_math_on_crop_256(benchmark::State& s, int) {
  copy_256<float>(s, [&in = inputs()] { return crop_of(in.a, 1000, 2000, 256, 256) * 2.0f + crop_of(in.b, 0, 0, 256, 256); });
}
void e_full_copy(benchmark::State& s, int) {
  auto& in = inputs();
  set_threads(1);
  for (auto _ : s) {
    in.dst = StridedView<float>(in.a);
    benchmark::ClobberMemory();
  }
  s.SetItemsProcessed(int64_t(s.iterations()) * int64_t(kPixels));
}


using BenchFn = void (*)(benchmark::State&, int);

// The agreement checks, recorded under the letter of the benchmarks they guard.
void check_against_peers() {
  using vw::bench::max_abs_difference;
  using vw::bench::record_agreement;
  auto& in = inputs();
  set_threads(2);
  long const n = long(kPixels);
  auto raw_vs = [&](ImageView<float> const& ours, float const* theirs) {
    return max_abs_difference(n, [&](long i) { return ours.data()[i]; }, [&](long i) { return theirs[i]; });
  };
  double a = 0, b = 0, c = 0;
  {  // a: one step, on copies
    ImageView<float> bg = copy(in.bg);
    bg += 0.1f * (in.src - bg);
    RawArray rbg = raw_array();
    std::memcpy(rbg.get(), in.rbg.get(), kPixels * sizeof(float));
    fused_iir(rbg.get(), in.rsrc.get(), kPixels);
    a = raw_vs(bg, rbg.get());
#if VW_BENCH_HAVE_OPENCV
    cv::Mat m1 = in.mbg.clone(), m2 = in.mbg.clone(), t;
    cv::subtract(in.msrc, m1, t);
    cv::scaleAdd(t, 0.1, m1, m1);
    cv::addWeighted(in.msrc, 0.1, m2, 0.9, 0.0, m2);
    a = std::max({a, raw_vs(bg, m1.ptr<float>()), raw_vs(bg, m2.ptr<float>())});
#endif
  }
  {
    ImageView<float> const ours = abs(in.a - in.b) * 0.5f + min(in.a, in.b) * in.c;
    RawArray out = raw_array();
    fused_mix(out.get(), in.ra.get(), in.rb.get(), in.rc.get(), kPixels);
    b = raw_vs(ours, out.get());
#if VW_BENCH_HAVE_OPENCV
    cv::Mat t1, t2, dst;
    cv_mix(in, t1, t2, dst);
    b = std::max(b, raw_vs(ours, dst.ptr<float>()));
#endif
    ImageView<float> const ours_c = sqrt(exp(in.a)) + sin(in.b);
    fused_transcendental(out.get(), in.ra.get(), in.rb.get(), kPixels);
    c = raw_vs(ours_c, out.get());
  }
  record_agreement("a", a, 1e-6);
  record_agreement("b", b, 1e-6);
  record_agreement("c", c, 2e-6);
#if VW_BENCH_HAVE_MANIPULATION && VW_BENCH_HAVE_OPENCV
  auto& rgb = rgb_inputs();
  ImageView<PixelGray<uint8>> const gray = weighted_rgb_to_gray(rgb.rgb);
  cv::Mat mgray;
  cv::cvtColor(rgb.mrgb, mgray, cv::COLOR_RGB2GRAY);
  uint8 const* t = mgray.ptr<uint8>();
  record_agreement("d", max_abs_difference(n, [&](long i) { return gray.data()[i].v(); }, [&](long i) { return t[i]; }), 1.0);
#endif
}

} // namespace

int main(int argc, char** argv) {
  struct Entry { char const* name; BenchFn fn; bool threaded; bool cold; };
  std::vector<Entry> const entries = {
      {"a/vw", a_vw, true, false},
      {"a/raw", a_raw, true, false},
#if VW_BENCH_HAVE_OPENCV
      {"a/cv_composed", a_cv_composed, true, false},
      {"a/cv_addWeighted", a_cv_addweighted, true, false},
#endif
      {"b/vw", b_vw, true, false},
      {"b/raw", b_raw, true, false},
#if VW_BENCH_HAVE_OPENCV
      {"b/cv_composed", b_cv_composed, true, false},
#endif
      {"b/vw_cold", b_vw_cold, true, true},
#if VW_BENCH_HAVE_OPENCV
      {"b/cv_cold", b_cv_cold, true, true},
#endif
      {"c/vw", c_vw, true, false},
      {"c/raw", c_raw, true, false},
#if VW_BENCH_HAVE_MANIPULATION
      {"d/vw", d_vw, true, false},
#if VW_BENCH_HAVE_OPENCV
      {"d/cv_cvtColor", d_cv, true, false},
#endif
      {"e/manip_select_flip_transpose_crop_views", e_manip_views, false, false},
      {"e/manip_crop_256", e_manip_crop_256, false, false},
      {"e/manip_select_channel_crop_256", e_manip_channel_crop_256, false, false},
#endif
      {"e/build_views", e_build_views, false, false},
      {"e/crop_256", e_crop_256, false, false},
      {"e/flip_transpose_crop_256", e_transposed_crop_256, false, false},
      {"e/math_on_crops_256", e_math_on_crop_256, false, false},
      {"e/full_copy_4096", e_full_copy, false, false},
  };
  for (auto const& e : entries)
    for (int threads : {1, 2}) {
      if (!e.threaded && threads == 2) continue;
      std::string const key = e.name[0] == 'e' ? "" : std::string(1, e.name[0]);  // e has no peer
      auto* b = vw::bench::register_threaded(e.name, threads, vw::bench::checked(key, e.fn));
      if (e.cold) b->Iterations(3);
      if (e.name[0] == 'e') b->Unit(benchmark::kMicrosecond);
    }
  auto prepare = [] {
    inputs();  // allocate and fill before any timing
    check_against_peers();
  };
  return vw::bench::run_main(argc, argv, prepare, [](vw::bench::RatioReporter const& rep) {
    auto line = [&](char const* what, std::string const& x, std::string const& y, char const* goal) {
      if (auto const r = rep.ratio(y, x); r.ok())  // peer / vw
        std::printf("%-44s %9.3f %9.3f %8.3f %8.3f   %s\n", what, r.den, r.num, r.median, r.fastest, goal);
    };
    std::printf("\n%-44s %9s %9s %8s %8s   %s\n", "ratio = time(peer) / time(vw)", "vw_ms", "peer_ms",
                "median", "fastest", "goal");
    // (Names built with snprintf: GCC 12 warns falsely (-Wrestrict) on "/" + std::to_string(t).)
    for (int t : {1, 2}) {
      auto at = [t](char const* name) {  // "a/vw" -> "a/vw/1t"
        char b[64];
        std::snprintf(b, sizeof b, "%s/%dt", name, t);
        return std::string(b);
      };
      auto tagged = [t](char const* what) {  // "a vw vs raw fused" -> "a vw vs raw fused (1t)"
        char b[96];
        std::snprintf(b, sizeof b, "%s (%dt)", what, t);
        return std::string(b);
      };
      line(tagged("a vw vs raw fused").c_str(), at("a/vw"), at("a/raw"), ">= 0.9");
      line(tagged("a vw vs cv subtract+scaleAdd").c_str(), at("a/vw"), at("a/cv_composed"), ">= 2");
      line(tagged("a vw vs cv addWeighted").c_str(), at("a/vw"), at("a/cv_addWeighted"), "");
      line(tagged("b vw vs raw fused").c_str(), at("b/vw"), at("b/raw"), ">= 0.9");
      line(tagged("b vw vs cv composed").c_str(), at("b/vw"), at("b/cv_composed"), ">= 2");
      line(tagged("b cold: vw vs cv composed").c_str(), at("b/vw_cold"), at("b/cv_cold"), "");
      line(tagged("c vw vs raw fused").c_str(), at("c/vw"), at("c/raw"), "");
      line(tagged("d vw weighted_rgb_to_gray vs cv cvtColor").c_str(), at("d/vw"), at("d/cv_cvtColor"), ">= 1.0");
    }
    line("c vw thread speed-up: 1t time / 2t time", "c/vw/2t", "c/vw/1t", ">= 1.7");
    line("c raw thread speed-up: 1t time / 2t time", "c/raw/2t", "c/raw/1t", "");
    double const crop = rep.time("e/crop_256/1t"), full = rep.time("e/full_copy_4096/1t");
    if (crop > 0 && full > 0)
      std::printf("e 256x256 crop / full 4096x4096 copy: %.5f (pixel ratio %.5f); building "
                  "crop+transpose+flip views: %.1f ns\n",
                  crop / full, 1.0 / 256, rep.time("e/build_views/1t") * 1000.0);
  });
}
