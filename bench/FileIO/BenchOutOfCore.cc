// Out of core: a generated 30000x30000 RGB uint8 TIFF (uncompressed strips, 2.7 GB) converted
// to a tiled (256x256) deflate TIFF
//   copy    write_image(out, DiskImageView<PixelRGB<uint8>>(in), options)
//           vs vips: new_from_file(in, sequential).write_to_file(out[tile,compression=deflate])
//   linear  write_image(out, channel_cast<uint8>(0.5f * DiskImageView(in) + 0.25f), options)
//           vs vips: in.linear(0.5, 0.25, uchar).write_to_file(...)
// Output of linear is uint8 on both sides (vips linear --uchar; without it vips writes float,
// four times the bytes), both with the same rounding. The outputs are compared on their
// top-left 4096x4096 after each vips case: they must be equal (tolerance 0 pixels: the same
// arithmetic and lossless files), or the vips case fails (SkipWithError) and its ratio is not
// printed. Deflate at
// level 6 with the horizontal predictor on both sides (what vw's TIFF writer uses for
// integer samples), 2 threads each (vw_settings().set_default_num_threads(2),
// vips_concurrency_set(2)), the vw system cache set to 256 MB.
//
// Each run is a forked child, so its peak resident memory (ru_maxrss from wait4) is its own;
// the child reports the time of the conversion alone (not its start-up) through a pipe, used
// as the benchmark's manual time. Goals: vw peak RSS <= 512 MB, time(vw) / time(vips) <= 1.2.
//
//   bench_fileio_out_of_core [--size=N] [--dir=PATH] [--keep] [benchmark flags]
// N defaults to 30000 (--size=20000 when the disk is short); PATH to /tmp/vw_bench_ooc. The
// input is generated once (a photograph from the test data tiled with mirroring, else a
// pattern plus noise) and reused by later runs when --keep left it there. Repetitions
// default to 3 (--benchmark_repetitions overrides); the table gives medians and fastest.
#include <vw/Core/Settings.h>
#include <vw/FileIO/DiskImageResource.h>
#include <vw/FileIO/ReadWrite.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/PixelTypes.h>
#if __has_include(<vw/FileIO/DiskImageView.h>) && __has_include(<vw/FileIO/DiskImageResourceTIFF.h>)
#include <vw/FileIO/DiskImageView.h>
#include <vw/Image/ImageMath.h>
#include <vw/Image/Manipulation.h>
#define VW_BENCH_HAVE_STREAMING 1
#endif

#if VW_BENCH_HAVE_VIPS
#include <vips/vips8>
#endif
#include <tiffio.h>

#include <BenchRatio.h>
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

namespace {
namespace fs = std::filesystem;

int32_t g_size = 30000;
fs::path g_dir = "/tmp/vw_bench_ooc";
bool g_keep = false;
constexpr std::size_t kCacheBytes = std::size_t(256) << 20;
constexpr int kThreads = 2;
constexpr int kTile = 256;
constexpr int kDeflateLevel = 6;

std::string input_path() { return (g_dir / ("input_" + std::to_string(g_size) + ".tif")).string(); }
std::string output_path(std::string const& who) { return (g_dir / ("out_" + who + ".tif")).string(); }

struct ChildResult {
  bool ok = false;
  double seconds = 0;
  double peak_rss_mb = 0;
  std::string message;
};

// Runs body() in a forked child; body returns its timed seconds or throws. The child's own
// peak RSS comes from wait4, its time and any error message through a pipe.
ChildResult in_child(std::function<double()> const& body) {
  int fds[2];
  if (::pipe(fds) != 0) return {false, 0, 0, "pipe failed"};
  std::fflush(nullptr);
  pid_t const pid = ::fork();
  if (pid < 0) return {false, 0, 0, "fork failed"};
  if (pid == 0) {
    ::close(fds[0]);
    char msg[512] = {0};
    double seconds = -1;
    try {
      seconds = body();
    } catch (std::exception const& e) {
      std::snprintf(msg, sizeof(msg), "%s", e.what());
    }
    (void)!::write(fds[1], &seconds, sizeof(seconds));
    (void)!::write(fds[1], msg, sizeof(msg));
    ::close(fds[1]);
    std::fflush(nullptr);
    ::_exit(seconds >= 0 ? 0 : 1);
  }
  ::close(fds[1]);
  ChildResult r;
  double seconds = -1;
  char msg[512] = {0};
  bool const got = ::read(fds[0], &seconds, sizeof(seconds)) == sizeof(seconds);
  if (got) (void)!::read(fds[0], msg, sizeof(msg));
  ::close(fds[0]);
  int status = 0;
  struct rusage ru {};
  ::wait4(pid, &status, 0, &ru);
  r.peak_rss_mb = double(ru.ru_maxrss) / 1024.0;  // kilobytes on Linux
  r.ok = got && seconds >= 0 && WIFEXITED(status) && WEXITSTATUS(status) == 0;
  r.seconds = seconds;
  r.message = got ? msg : "child died";
  return r;
}

double seconds_of(std::function<void()> const& work) {
  auto const t0 = std::chrono::steady_clock::now();
  work();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

int32_t mirror(int32_t x, int32_t n) {
  int32_t const m = x % (2 * n);
  return m < n ? m : 2 * n - 1 - m;
}

// Writes the input with libtiff: RGB uint8, uncompressed strips of 64 rows. Rows come from a
// photograph of the test data tiled with mirroring, or from a pattern plus noise.
void generate_input(std::string const& path) {
  std::vector<unsigned char> photo;
  int32_t pw = 0, ph = 0;
  std::string const jpeg = std::string(VW_TEST_DATA_DIR) + "/opencv/aloeL.jpg";
  if (fs::exists(jpeg)) {
    vw::ImageView<vw::PixelRGB<vw::uint8>> im;
    vw::read_image(im, jpeg);
    pw = im.cols();
    ph = im.rows();
    photo.resize(std::size_t(pw) * ph * 3);
    std::memcpy(photo.data(), im.data(), photo.size());
  }
  std::string const tmp = path + ".partial";
  TIFF* tif = TIFFOpen(tmp.c_str(), "w");
  if (!tif) throw std::runtime_error("cannot create " + tmp);
  uint32_t const n = uint32_t(g_size);
  TIFFSetField(tif, TIFFTAG_IMAGEWIDTH, n);
  TIFFSetField(tif, TIFFTAG_IMAGELENGTH, n);
  TIFFSetField(tif, TIFFTAG_SAMPLESPERPIXEL, 3);
  TIFFSetField(tif, TIFFTAG_BITSPERSAMPLE, 8);
  TIFFSetField(tif, TIFFTAG_PHOTOMETRIC, PHOTOMETRIC_RGB);
  TIFFSetField(tif, TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG);
  TIFFSetField(tif, TIFFTAG_COMPRESSION, COMPRESSION_NONE);
  TIFFSetField(tif, TIFFTAG_ROWSPERSTRIP, 64);
  std::vector<unsigned char> row(std::size_t(n) * 3);
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 4.0);
  for (uint32_t y = 0; y < n; ++y) {
    if (!photo.empty()) {
      unsigned char const* src = photo.data() + std::size_t(mirror(int32_t(y), ph)) * pw * 3;
      for (uint32_t x = 0; x < n; ++x) std::memcpy(&row[3 * x], src + 3 * std::size_t(mirror(int32_t(x), pw)), 3);
    } else {
      for (uint32_t x = 0; x < n; ++x) {
        double const u = x / double(n) * 40, v = y / double(n) * 40;
        double const c[3] = {128 + 100 * std::sin(u + 0.5 * v), 128 + 90 * std::cos(v - 0.3 * u),
                             128 + 80 * std::sin(0.7 * (u + v))};
        for (int k = 0; k < 3; ++k) row[3 * x + k] = (unsigned char)std::clamp(c[k] + noise(rng), 0.0, 255.0);
      }
    }
    if (TIFFWriteScanline(tif, row.data(), y, 0) < 0) {
      TIFFClose(tif);
      throw std::runtime_error("writing " + tmp + " failed");
    }
  }
  TIFFClose(tif);
  fs::rename(tmp, path);
}

#if VW_BENCH_HAVE_STREAMING
vw::ImageWriteOptions tiled_deflate() {
  vw::ImageWriteOptions o;
  o.compression = "deflate";
  o.compression_level = kDeflateLevel;
  o.tiled = true;
  o.block_size = vw::Vector2i(kTile, kTile);
  return o;
}
double vw_copy() {
  vw::vw_settings().set_system_cache_size(kCacheBytes);
  vw::vw_settings().set_default_num_threads(kThreads);
  std::string const out = output_path("vw_copy");
  return seconds_of([&] {
    vw::DiskImageView<vw::PixelRGB<vw::uint8>> in(input_path());
    vw::write_image(out, in, tiled_deflate());
  });
}
double vw_linear() {
  vw::vw_settings().set_system_cache_size(kCacheBytes);
  vw::vw_settings().set_default_num_threads(kThreads);
  std::string const out = output_path("vw_linear");
  return seconds_of([&] {
    vw::DiskImageView<vw::PixelRGB<vw::uint8>> in(input_path());
    // 0.5 v + 0.25 lies in [0.25, 127.75]: the cast truncates, as vips' uchar output does.
    vw::write_image(out, vw::channel_cast<vw::uint8>(0.5f * in + 0.25f), tiled_deflate());
  });
}
#endif

#if VW_BENCH_HAVE_VIPS
std::string vips_target(std::string const& path) {
  return path + "[tile,tile-width=" + std::to_string(kTile) + ",tile-height=" + std::to_string(kTile) +
         ",compression=deflate,predictor=horizontal,level=" + std::to_string(kDeflateLevel) + "]";
}
void vips_start() {
  if (VIPS_INIT("bench_fileio_out_of_core")) throw std::runtime_error("vips_init failed");
  vips_concurrency_set(kThreads);
}
vips::VImage vips_input() {
  return vips::VImage::new_from_file(input_path().c_str(),
                                     vips::VImage::option()->set("access", VIPS_ACCESS_SEQUENTIAL));
}
double vips_copy() {
  vips_start();
  std::string const out = output_path("vips_copy");
  return seconds_of([&] { vips_input().write_to_file(vips_target(out).c_str()); });
}
double vips_linear() {
  vips_start();
  std::string const out = output_path("vips_linear");
  return seconds_of([&] {
    vips_input().linear(0.5, 0.25, vips::VImage::option()->set("uchar", true)).write_to_file(vips_target(out).c_str());
  });
}
#endif

std::map<std::string, double> g_peak_rss;  // the largest peak over the repetitions, MB

double compare_outputs(std::string const& a, std::string const& b);

void run(benchmark::State& s, std::string const& name, double (*body)()) {
  for (auto _ : s) {
    ChildResult const r = in_child(body);
    if (!r.ok) {
      s.SkipWithError(("child failed: " + r.message).c_str());
      break;
    }
    s.SetIterationTime(r.seconds);
    s.counters["peak_rss_MB"] = r.peak_rss_mb;
    g_peak_rss[name] = std::max(g_peak_rss[name], r.peak_rss_mb);
  }
  std::error_code ec;
  s.counters["out_MB"] = double(fs::file_size(output_path(name), ec)) / 1e6;
  s.SetItemsProcessed(int64_t(s.iterations()) * int64_t(g_size) * g_size);
  // The peer ran after ours: their outputs must be the same pixels.
  if (name.rfind("vips_", 0) == 0 && fs::exists(output_path("vw_" + name.substr(5)), ec)) {
    std::string const ours = "vw_" + name.substr(5), key = ours + " vs " + name + " (pixels)";
    vw::bench::record_agreement(key, compare_outputs(ours, name), 0);
    vw::bench::agrees(s, key);
  }
}

// The number of pixels where the two sides' outputs of a case differ, on their top-left
// 4096x4096 (the tiles there); NaN when they cannot be compared.
double compare_outputs(std::string const& a, std::string const& b) {
#if VW_BENCH_HAVE_VIPS
  ChildResult const r = in_child([&] {
    vips_start();
    int const n = std::min(4096, g_size);
    auto x = vips::VImage::new_from_file(output_path(a).c_str()).crop(0, 0, n, n);
    auto y = vips::VImage::new_from_file(output_path(b).c_str()).crop(0, 0, n, n);
    return (x != y).bandor().avg() / 255.0 * n * n;  // 255 where they differ
  });
  if (!r.ok) std::printf("check %s vs %s: %s\n", a.c_str(), b.c_str(), r.message.c_str());
  return r.ok ? r.seconds : std::nan("");
#else
  (void)a;
  (void)b;
  return std::nan("");
#endif
}

} // namespace

int main(int argc, char** argv) {
  std::vector<char*> args;
  bool reps_given = false;
  for (int i = 0; i < argc; ++i) {
    std::string const a = argv[i];
    if (a.rfind("--size=", 0) == 0) g_size = std::atoi(a.c_str() + 7);
    else if (a.rfind("--dir=", 0) == 0) g_dir = a.substr(6);
    else if (a == "--keep") g_keep = true;
    else {
      reps_given = reps_given || a.rfind("--benchmark_repetitions", 0) == 0;
      args.push_back(argv[i]);
    }
  }
  static char reps[] = "--benchmark_repetitions=3";
  if (!reps_given) args.push_back(reps);
  // Before the timings: the input file (generated once, in a child) and the cases there are.
  auto prepare = []() -> bool {
    fs::create_directories(g_dir);
    double const input_gb = 3.0 * g_size * double(g_size) / 1e9;
    double const free_gb = double(fs::space(g_dir).available) / 1e9;
    std::printf("%dx%d RGB uint8 input: %.2f GB in %s (%.1f GB free)\n", g_size, g_size, input_gb,
                g_dir.c_str(), free_gb);
    if (!fs::exists(input_path())) {
      if (free_gb < 3 * input_gb) {
        std::printf("not enough free disk for the input and two outputs: try --size=20000\n");
        return false;
      }
      ChildResult const g = in_child([] { return seconds_of([] { generate_input(input_path()); }); });
      if (!g.ok) {
        std::printf("generating the input failed: %s\n", g.message.c_str());
        return false;
      }
      std::printf("generated %s in %.1f s\n", input_path().c_str(), g.seconds);
    }

    struct Case { char const* name; double (*body)(); };
    std::vector<Case> cases;
#if VW_BENCH_HAVE_STREAMING
    cases.push_back({"vw_copy", vw_copy});
#endif
#if VW_BENCH_HAVE_VIPS
    cases.push_back({"vips_copy", vips_copy});
#endif
#if VW_BENCH_HAVE_STREAMING
    cases.push_back({"vw_linear", vw_linear});
#endif
#if VW_BENCH_HAVE_VIPS
    cases.push_back({"vips_linear", vips_linear});
#endif
#if !VW_BENCH_HAVE_STREAMING
    std::printf("(no DiskImageView / TIFF driver in this build: the vw cases were left out)\n");
#endif
    for (Case const& c : cases) {
      std::string const name = c.name;
      benchmark::RegisterBenchmark(name.c_str(), [name, body = c.body](benchmark::State& s) { run(s, name, body); })
          ->Iterations(1)
          ->UseManualTime()  // (not register_timed: manual time, not real time)
          ->Unit(benchmark::kSecond)
          ->ComputeStatistics("min", vw::bench::fastest_run);
    }
    return true;
  };
  return vw::bench::run_main(int(args.size()), args.data(), prepare, [](vw::bench::RatioReporter const& rep) {
    std::printf("\n%-26s %8s %8s %8s %8s %10s %10s   %s\n", "ratio = vw / vips", "vw_s", "vips_s",
                "median", "fastest", "vw_RSS_MB", "vips_RSS", "goal");
    for (std::string const op : {"copy", "linear"}) {
      std::string const v = "vw_" + op + "/manual_time", p = "vips_" + op + "/manual_time";
      auto const r = rep.ratio(v, p);
      if (!r.ok()) continue;  // not run, or failed (its agreement check included)
      std::printf("%-26s %8.2f %8.2f %8.3f %8.3f %10.0f %10.0f   time <= 1.2, vw RSS <= 512\n",
                  op.c_str(), r.num, r.den, r.median, r.fastest, g_peak_rss["vw_" + op], g_peak_rss["vips_" + op]);
    }
    std::error_code ec;
    for (char const* who : {"vw_copy", "vips_copy", "vw_linear", "vips_linear"}) fs::remove(output_path(who), ec);
    if (!g_keep) fs::remove(input_path(), ec);
  });
}
