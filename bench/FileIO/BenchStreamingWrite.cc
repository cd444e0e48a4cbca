// Streaming PNG and JPEG writes: a lazy 30000x30000 RGB expression (a generated pattern,
// scaled and offset in float) written by write_image, which hands the encoder bands of rows
// in order (ordered_sink) instead of rasterizing the 2.7 GB image first. Reports the time and
// the process's peak resident memory (goal: under 512 MB). Run one case per process so the
// peak is its own, e.g.
//   /usr/bin/time -v bench_fileio_streaming --benchmark_filter=PNG
//   bench_fileio_streaming [--size=N] [--dir=PATH] [benchmark flags]
// WholeImage/* is the path before streaming (rasterize all, then encode), for the time ratio
// at a size that fits in memory: --size=6000 --benchmark_repetitions=5.
#include <vw/Core/Settings.h>
#include <vw/FileIO/ReadWrite.h>
#include <vw/Image/ImageMath.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/PixelTypes.h>

#include <BenchRatio.h>
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <sys/resource.h>

namespace {
namespace fs = std::filesystem;

int32_t g_size = 30000;
fs::path g_dir = "/tmp/vw_bench_streaming";

// A lazy RGB float image computed per pixel on demand: nothing is stored.
struct Pattern : vw::ImageViewBase<Pattern> {
  using pixel_type = vw::PixelRGB<float>;
  using result_type = pixel_type;
  using prerasterize_type = Pattern;
  int32_t w, h;
  Pattern(int32_t w_, int32_t h_) : w(w_), h(h_) {}
  int32_t cols() const { return w; }
  int32_t rows() const { return h; }
  int32_t planes() const { return 1; }
  static pixel_type at(int32_t x, int32_t y) {
    return pixel_type(float((x + y) & 255) / 255.f, float((x >> 4) & 255) / 255.f, float((y >> 3) & 255) / 255.f);
  }
  pixel_type operator()(int32_t x, int32_t y, int32_t = 0) const { return at(x, y); }
  struct Row {
    int32_t y;
    pixel_type operator[](int32_t x) const { return at(x, y); }
  };
  Row row(int32_t y, int32_t = 0) const { return Row{y}; }
  prerasterize_type prerasterize(vw::BBox2i const&) const { return *this; }
  template <class DestT> void rasterize(DestT const& dest, vw::BBox2i const& bbox) const {
    vw::rasterize(*this, dest, bbox);
  }
  vw::MemoryReads reads_memory(vw::MemoryLayout const&) const { return vw::MemoryReads::none; }
};

double peak_rss_mb() {
  struct rusage ru {};
  ::getrusage(RUSAGE_SELF, &ru);
  return double(ru.ru_maxrss) / 1024.0;
}

void write_case(benchmark::State& s, char const* ext) {
  vw::ImageWriteOptions o;
  o.compression_level = 1;  // zlib's fastest: the encoder, one thread, is the bottleneck
  o.jpeg_quality = 90;
  std::string const out = (g_dir / (std::string("stream") + ext)).string();
  Pattern const p(g_size, g_size);
  for (auto _ : s) {
    auto const t0 = std::chrono::steady_clock::now();
    vw::write_image(out, 0.5f * p + vw::PixelRGB<float>(0.25f, 0.25f, 0.25f), o);
    s.SetIterationTime(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  s.counters["peak_rss_MB"] = peak_rss_mb();
  s.counters["image_MB"] = 3.0 * g_size * double(g_size) / 1e6;
  s.counters["out_MB"] = double(fs::file_size(out)) / 1e6;
  fs::remove(out);
}

// What write_image did before it streamed into PNG and JPEG: the whole expression
// rasterized into memory (in parallel), then encoded in one write. The baseline of the ratio.
void whole_image_case(benchmark::State& s, char const* ext) {
  vw::ImageWriteOptions o;
  o.compression_level = 1;
  o.jpeg_quality = 90;
  std::string const out = (g_dir / (std::string("whole") + ext)).string();
  Pattern const p(g_size, g_size);
  for (auto _ : s) {
    auto const t0 = std::chrono::steady_clock::now();
    vw::ImageView<vw::PixelRGB<float>> image(g_size, g_size);
    vw::rasterize(0.5f * p + vw::PixelRGB<float>(0.25f, 0.25f, 0.25f), image);
    vw::write_image(out, image, o);
    s.SetIterationTime(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  s.counters["peak_rss_MB"] = peak_rss_mb();
  fs::remove(out);
}

} // namespace

int main(int argc, char** argv) {
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    std::string const a = argv[i];
    if (a.rfind("--size=", 0) == 0) g_size = std::atoi(a.c_str() + 7);
    else if (a.rfind("--dir=", 0) == 0) g_dir = a.substr(6);
    else args.push_back(argv[i]);
  }
  auto prepare = [] {
    fs::create_directories(g_dir);
    vw::vw_settings().set_default_num_threads(2);
    benchmark::RegisterBenchmark("StreamingWrite/PNG", write_case, ".png")
        ->Iterations(1)->UseManualTime()->Unit(benchmark::kSecond);
    benchmark::RegisterBenchmark("StreamingWrite/JPEG", write_case, ".jpg")
        ->Iterations(1)->UseManualTime()->Unit(benchmark::kSecond);
    for (auto [name, ext] : {std::pair{"WholeImage/PNG", ".png"}, std::pair{"WholeImage/JPEG", ".jpg"}})
      benchmark::RegisterBenchmark(name, whole_image_case, ext)->UseManualTime()->Unit(benchmark::kSecond);
  };
  // No peer and no ratios: Google Benchmark's table, with the resident memory as counters.
  return vw::bench::run_main(int(args.size()), args.data(), prepare, [](vw::bench::RatioReporter const&) {});
}
