// Detect + describe with FastDoGDetector (GradientHistogramDescriptor attached) next to
// OpenCV's cv::SIFT::create() detectAndCompute, both on opencv-doc's graf1.png and graf3.png
// (one benchmark iteration = both images), at 1 and 2 threads; and the same followed by the
// matching of the two sets (ours brute force or KD-tree, SIFT's cv::BFMatcher). The agreement check is the
// number of points: ours within 10 % of SIFT's, per image (the comparison is for the same
// number of points). Printed after the runs: the ratio table, and where our time goes (the
// scale space, the extrema with their localization and orientations, the descriptors).
//
// Also a 10000 x 10000 image (graf1 mirrored into a 13 x 16 mosaic; VW_BENCH_BIG_SIZE sets
// another side, VW_BENCH_SKIP_BIG skips it), each run once at 2 threads in a process of its
// own (this program re-run with --big-child=...), so that its peak resident memory
// (getrusage of the child) is its own: ours (tiled internally, FastDoGParams::tile_size);
// SIFT on the whole image under an 8 GB address-space limit (its upsampled octave alone is
// 20000^2 floats per plane, 19 GB in all: it fails there); SIFT on the same 2048 px tiles
// as ours, one after another.
#include <vw/Core/Settings.h>
#include <vw/InterestPoint/FastDoG.h>
#include <vw/InterestPoint/Matcher.h>

#include <BenchRatio.h>
#include <benchmark/benchmark.h>

#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace {
using namespace vw;

struct Inputs {
  cv::Mat g1, g3;
  ImageView<float> v1, v3;
};
Inputs& in() {
  static Inputs i;
  return i;
}

ImageView<float> to_vw(cv::Mat const& gray8) {
  ImageView<float> im(gray8.cols, gray8.rows);
  for (int y = 0; y < gray8.rows; ++y)
    for (int x = 0; x < gray8.cols; ++x) im(x, y) = gray8.at<uchar>(y, x) / 255.f;
  return im;
}

void set_threads(int t) {
  vw_settings().set_default_num_threads(t);
  cv::setNumThreads(t);
}

ip::FastDoGParams params(int threads) {
  ip::FastDoGParams p;
  p.num_threads = threads;
  return p;
}

void ours(benchmark::State& state, int threads) {
  set_threads(threads);
  ip::FastDoGDetector det(params(threads));
  std::size_t n = 0;
  for (auto _ : state) {
    n = det.process_image(in().v1).size() + det.process_image(in().v3).size();
    benchmark::DoNotOptimize(n);
  }
  state.counters["points_per_image"] = double(n) / 2;
}

void sift(benchmark::State& state, int threads) {
  set_threads(threads);
  cv::Ptr<cv::SIFT> s = cv::SIFT::create();
  std::size_t n = 0;
  for (auto _ : state) {
    std::vector<cv::KeyPoint> k1, k3;
    cv::Mat d1, d3;
    s->detectAndCompute(in().g1, cv::noArray(), k1, d1);
    s->detectAndCompute(in().g3, cv::noArray(), k3, d3);
    n = k1.size() + k3.size();
    benchmark::DoNotOptimize(n);
  }
  state.counters["points_per_image"] = double(n) / 2;
}

// The whole pipeline the issue times: detect + describe both images, then match graf1's
// points in graf3's (2-NN, ratio test 0.8), by our brute-force matcher or the KD-tree; and
// SIFT's: detectAndCompute both, cv::BFMatcher knnMatch, the same ratio test.
template <bool KD> void ours_pipeline(benchmark::State& state, int threads) {
  set_threads(threads);
  ip::FastDoGDetector det(params(threads));
  std::size_t n = 0;
  for (auto _ : state) {
    std::vector<ip::InterestPoint> const p1 = det.process_image(in().v1), p3 = det.process_image(in().v3);
    std::vector<ip::InterestPoint> m1, m3;
    if constexpr (KD) ip::InterestPointMatcher<>(0.8)(p1, p3, m1, m3);
    else ip::InterestPointMatcherSimple<>(0.8)(p1, p3, m1, m3);
    n = m1.size();
    benchmark::DoNotOptimize(n);
  }
  state.counters["matches"] = double(n);
}

void sift_pipeline(benchmark::State& state, int threads) {
  set_threads(threads);
  cv::Ptr<cv::SIFT> s = cv::SIFT::create();
  std::size_t n = 0;
  for (auto _ : state) {
    std::vector<cv::KeyPoint> k1, k3;
    cv::Mat d1, d3;
    s->detectAndCompute(in().g1, cv::noArray(), k1, d1);
    s->detectAndCompute(in().g3, cv::noArray(), k3, d3);
    std::vector<std::vector<cv::DMatch>> knn;
    cv::BFMatcher(cv::NORM_L2).knnMatch(d1, d3, knn, 2);
    n = std::size_t(std::count_if(knn.begin(), knn.end(), [](auto const& m) {
      return m.size() == 2 && m[0].distance < 0.8f * m[1].distance;
    }));
    benchmark::DoNotOptimize(n);
  }
  state.counters["matches"] = double(n);
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Per-stage times of ours on graf1 + graf3 at `threads`, medians of 5.
void stages(int threads) {
  set_threads(threads);
  ip::FastDoGParams p = params(threads);
  std::vector<double> build, extrema, full;
  for (int rep = 0; rep < 5; ++rep) {
    double b = 0, e = 0, f = 0;
    for (ImageView<float> const* im : {&in().v1, &in().v3}) {
      auto t0 = std::chrono::steady_clock::now();
      ip::DoGScaleSpace const space(*im, p.space, true, threads);
      b += seconds_since(t0);
      p.describe = false;
      t0 = std::chrono::steady_clock::now();
      benchmark::DoNotOptimize(ip::FastDoGDetector(p).detect(space));
      e += seconds_since(t0);
      p = params(threads);
      t0 = std::chrono::steady_clock::now();
      benchmark::DoNotOptimize(ip::FastDoGDetector(p).detect(space));
      f += seconds_since(t0);
    }
    build.push_back(b), extrema.push_back(e), full.push_back(f);
  }
  auto med = [](std::vector<double> v) { std::sort(v.begin(), v.end()); return 1e3 * v[v.size() / 2]; };
  std::printf("ours at %dt, ms (median of 5, both images): scale space %.1f, extrema + localization + "
              "orientations %.1f, descriptors %.1f\n", threads, med(build), med(extrema), med(full) - med(extrema));
}

cv::Mat mosaic(cv::Mat const& tile, int size) {
  cv::Mat out(size, size, CV_8U);
  for (int y = 0; y < size; ++y) {
    int const ty = y / tile.rows, yy = ty % 2 ? tile.rows - 1 - y % tile.rows : y % tile.rows;
    for (int x = 0; x < size; ++x) {
      int const tx = x / tile.cols, xx = tx % 2 ? tile.cols - 1 - x % tile.cols : x % tile.cols;
      out.at<uchar>(y, x) = tile.at<uchar>(yy, xx);
    }
  }
  return out;
}

constexpr int kTile = 2048, kMargin = 96;

int big_size() { return std::getenv("VW_BENCH_BIG_SIZE") ? std::atoi(std::getenv("VW_BENCH_BIG_SIZE")) : 10000; }

// One measurement of the big image (in a process of its own, run_big_child). Returns the
// number of points, -1 when out of memory.
long big_run(std::string const& which) {
  cv::Mat const big = mosaic(in().g1, big_size());
  set_threads(2);
  if (which == "ours") {
    ImageView<float> const v = to_vw(big);
    return long(ip::FastDoGDetector(params(2)).process_image(v).size());
  }
  if (which == "sift") {
    rlimit lim{8L << 30, 8L << 30};
    setrlimit(RLIMIT_AS, &lim);
    try {
      std::vector<cv::KeyPoint> k;
      cv::Mat d;
      cv::SIFT::create()->detectAndCompute(big, cv::noArray(), k, d);
      return long(k.size());
    } catch (std::exception const&) {  // cv::Exception or std::bad_alloc at the limit
      return -1L;
    }
  }
  // Keeps every kept point and descriptor, as ours returns them.
  cv::Ptr<cv::SIFT> s = cv::SIFT::create();
  int const side = big.cols;
  std::vector<cv::KeyPoint> all;
  cv::Mat all_desc;
  for (int ty = 0; ty < side; ty += kTile)
    for (int tx = 0; tx < side; tx += kTile) {
      int const x0 = std::max(0, tx - kMargin), y0 = std::max(0, ty - kMargin);
      int const x1 = std::min(side, tx + kTile + kMargin), y1 = std::min(side, ty + kTile + kMargin);
      std::vector<cv::KeyPoint> k;
      cv::Mat d;
      s->detectAndCompute(big(cv::Rect(x0, y0, x1 - x0, y1 - y0)), cv::noArray(), k, d);
      for (std::size_t i = 0; i < k.size(); ++i) {
        float const x = k[i].pt.x + float(x0), y = k[i].pt.y + float(y0);
        if (x >= float(tx) && x < float(std::min(side, tx + kTile)) && y >= float(ty) &&
            y < float(std::min(side, ty + kTile))) {
          all.push_back(k[i]);
          all_desc.push_back(d.row(int(i)));
        }
      }
    }
  return long(all.size());
}

// The child's side (--big-child=<which>): load graf1, run, print "what, time, points".
int run_big_child(std::string const& which) {
  in().g1 = cv::imread(std::string(VW_TEST_DATA_DIR) + "/opencv/graf1.png", cv::IMREAD_GRAYSCALE);
  if (in().g1.empty()) return 1;
  char const* what = which == "ours" ? "ours (FastDoG, 2048 px tiles)"
                     : which == "sift" ? "SIFT whole image, 8 GB address limit"
                                       : "SIFT on the same 2048 px tiles";
  auto const t0 = std::chrono::steady_clock::now();
  long const n = big_run(which);
  if (n < 0) std::printf("  %-40s %8.2f s  out of memory", what, seconds_since(t0));
  else std::printf("  %-40s %8.2f s  %9ld points", what, seconds_since(t0), n);
  std::fflush(stdout);
  return 0;
}

char const* g_self = "/proc/self/exe";

// Runs this program again as `--big-child=<which>` (a fresh process: a plain fork of this
// one, whose thread pools are running, can leave a lock held in the child) and prints the
// child's peak resident memory after its line.
void in_child(char const* which) {
  std::fflush(stdout);
  std::string const self = std::filesystem::read_symlink(g_self).string();
  pid_t const pid = fork();
  if (pid == 0) {
    std::string const arg = std::string("--big-child=") + which;
    execl(self.c_str(), self.c_str(), arg.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  rusage ru{};
  wait4(pid, &status, 0, &ru);
  std::printf("  peak RSS %7.0f MB%s\n", double(ru.ru_maxrss) / 1024,
              WIFEXITED(status) && WEXITSTATUS(status) == 0 ? "" : "  (failed)");
}

void big_image() {
  std::printf("\n%d x %d (graf1 mosaic), 2 threads, one run each in a process of its own:\n", big_size(),
              big_size());
  for (char const* which : {"ours", "sift", "sift-tiles"}) in_child(which);
}

bool prepare() {
  std::string const dir = std::string(VW_TEST_DATA_DIR) + "/opencv/";
  in().g1 = cv::imread(dir + "graf1.png", cv::IMREAD_GRAYSCALE);
  in().g3 = cv::imread(dir + "graf3.png", cv::IMREAD_GRAYSCALE);
  if (in().g1.empty() || in().g3.empty()) {
    std::fprintf(stderr, "graf1.png / graf3.png not found in %s\n", dir.c_str());
    return false;
  }
  in().v1 = to_vw(in().g1);
  in().v3 = to_vw(in().g3);
  set_threads(2);
  ip::FastDoGDetector det(params(2));
  cv::Ptr<cv::SIFT> s = cv::SIFT::create();
  double worst = 0;
  for (auto [v, g] : {std::pair{&in().v1, &in().g1}, std::pair{&in().v3, &in().g3}}) {
    std::vector<cv::KeyPoint> k;
    s->detect(*g, k);
    std::size_t const n = det.process_image(*v).size();
    std::printf("points: ours %zu, SIFT %zu\n", n, k.size());
    worst = std::max(worst, std::abs(double(n) / double(k.size()) - 1));
  }
  vw::bench::record_agreement("detect", worst, 0.10);
  stages(1);
  stages(2);
  if (!std::getenv("VW_BENCH_SKIP_BIG")) big_image();
  return true;
}

} // namespace

int main(int argc, char** argv) {
  if (argc == 2 && std::string(argv[1]).rfind("--big-child=", 0) == 0) return run_big_child(argv[1] + 12);
  for (int t : {1, 2}) {
    vw::bench::register_threaded("detect/vw", t, vw::bench::checked("detect", ours));
    vw::bench::register_threaded("detect/cv", t, vw::bench::checked("detect", sift));
    vw::bench::register_threaded("pipeline/vw_brute", t, vw::bench::checked("detect", ours_pipeline<false>));
    vw::bench::register_threaded("pipeline/vw_kdtree", t, vw::bench::checked("detect", ours_pipeline<true>));
    vw::bench::register_threaded("pipeline/cv", t, vw::bench::checked("detect", sift_pipeline));
  }
  return vw::bench::run_main(argc, argv, prepare, [](vw::bench::RatioReporter const& rep) {
    std::printf("\n%-36s %9s %9s %8s %8s   %s\n", "ratio = time(vw) / time(SIFT)", "vw_ms", "cv_ms", "median",
                "fastest", "goal");
    for (int t : {1, 2}) {
      std::string const label = "detect+describe graf1+graf3/" + std::to_string(t) + "t";
      if (auto const r = rep.ratio(vw::bench::threads_name("detect/vw", t), vw::bench::threads_name("detect/cv", t)); r.ok())
        std::printf("%-36s %9.2f %9.2f %8.3f %8.3f   <= 1.0\n", label.c_str(), r.num, r.den, r.median, r.fastest);
      for (char const* matcher : {"vw_brute", "vw_kdtree"}) {
        std::string const name = std::string("pipeline/") + matcher;
        std::string const row = "+ match (" + std::string(matcher + 3) + ")/" + std::to_string(t) + "t";
        if (auto const r = rep.ratio(vw::bench::threads_name(name.c_str(), t), vw::bench::threads_name("pipeline/cv", t)); r.ok())
          std::printf("%-36s %9.2f %9.2f %8.3f %8.3f   <= 1.0\n", row.c_str(), r.num, r.den, r.median, r.fastest);
      }
    }
  });
}
