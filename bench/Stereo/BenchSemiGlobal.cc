// Semi-global matching on opencv-doc's Aloe pair (1282x1110, dx in [-223, 0]), 2 threads:
//   aloe/vw_sgm    semi_global_matching, default options (4 paths, 9x7 census, coarse-to-fine)
//   aloe/vw_sgm8   the same with 8 paths
//   aloe/vw_mgm    the same with MGM (4 paths)
//   aloe/cv_sgbm   cv::StereoSGBM, MODE_SGBM_3WAY, 5x5 blocks, P1 = 8*25, P2 = 32*25 (the peer)
// Before timing, each is scored against the ground truth (bad > 2 px over x >= 224, density);
// ours must stay below the 14.5 % at >= 73 % density (the agreement checks). The
// table gives time(vw) / time(cv_sgbm), median of the repetitions and fastest.
//
// Then the memory of a 10000x10000 synthetic pair with a 200-pixel range (dx in [-200, 0]),
// matched by semi_global_view through a sink that drops the tiles: the peak resident set and
// the largest cost volume of one block. Set VW_BENCH_SGM_MEMORY=0 to skip it (about a minute).
#include <vw/Image/ImageView.h>
#include <vw/Image/ImageViewBase.h>
#include <vw/Image/Rasterize.h>
#include <vw/Stereo/SemiGlobalMatcher.h>

#include "../../src/vw/Stereo/tests/AloeSupport.h"
#include "BenchRatio.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace {
using namespace vw;
using namespace vw::stereo;
using namespace vw::stereo::test;

constexpr int kThreads = 2;
BBox2i const kSearch(-(kAloeRange - 1), 0, kAloeRange - 1, 0);

struct Inputs {
  ImageView<float> left, right;
  cv::Mat cv_left, cv_right;
  ImageView<uint8> truth;
} g_in;

enum Kind { kSgm, kSgm8, kMgm };
char const* const kNames[] = {"aloe/vw_sgm", "aloe/vw_sgm8", "aloe/vw_mgm"};

SemiGlobalOptions options(int kind) {
  SemiGlobalOptions o;
  o.threads = kThreads;
  o.mgm = kind == kMgm;
  if (kind == kSgm8) o.paths = 8;
  return o;
}

cv::Ptr<cv::StereoSGBM> make_sgbm() {
  int const b = 5;
  return cv::StereoSGBM::create(0, kAloeRange, b, 8 * b * b, 32 * b * b, 1, 0, 10, 100, 1, cv::StereoSGBM::MODE_SGBM_3WAY);
}

ImageView<float> peer_disparity(cv::Mat const& d16) {
  ImageView<float> out(d16.cols, d16.rows);
  for (int y = 0; y < d16.rows; ++y)
    for (int x = 0; x < d16.cols; ++x) out(x, y) = d16.at<int16_t>(y, x) / 16.0f;
  return out;
}

void vw_sgm(benchmark::State& state, int kind) {
  SemiGlobalOptions const o = options(kind);
  for (auto _ : state) benchmark::DoNotOptimize(semi_global_matching(g_in.left, g_in.right, kSearch, o));
}

void cv_sgbm(benchmark::State& state) {
  cv::setNumThreads(kThreads);
  auto sgbm = make_sgbm();
  cv::Mat d;
  for (auto _ : state) {
    sgbm->compute(g_in.cv_left, g_in.cv_right, d);
    benchmark::DoNotOptimize(d.data);
  }
}

// ---- The memory of a large pair ----------------------------------------------------------

// A continuous random texture (bilinear value noise over two octaves), seen through a smooth
// disparity field in [-195, -5] for the right image: a lazy view of any size, nothing stored.
class TextureView : public ImageViewBase<TextureView> {
public:
  using pixel_type = float;
  using result_type = float;
  using prerasterize_type = TextureView;
  TextureView(int32 cols, int32 rows, bool right) : m_cols(cols), m_rows(rows), m_right(right) {}
  int32 cols() const { return m_cols; }
  int32 rows() const { return m_rows; }
  int32 planes() const { return 1; }
  float operator()(int32 x, int32 y, int32 = 0) const {
    double const d = -100.0 - 95.0 * std::sin(x / 800.0) * std::cos(y / 1100.0);
    double const u = m_right ? x - d : x;
    return 0.6f * noise(u, y, 1.0) + 0.4f * noise(u, y, 0.25);
  }
  TextureView prerasterize(BBox2i const&) const { return *this; }
  MemoryReads reads_memory(MemoryLayout const&) const { return MemoryReads::none; }

private:
  static float hash(int64 x, int64 y) {
    uint64 h = uint64(x) * 0x9E3779B97F4A7C15ull ^ (uint64(y) + 0x632BE59BD9B4E019ull) * 0xC2B2AE3D27D4EB4Full;
    h ^= h >> 29, h *= 0xBF58476D1CE4E5B9ull, h ^= h >> 32;
    return float(h & 0xFFFF) / 65535.0f;
  }
  static float noise(double x, double y, double f) {
    double const fx = x * f, fy = y * f;
    int64 const ix = int64(std::floor(fx)), iy = int64(std::floor(fy));
    float const ax = float(fx - ix), ay = float(fy - iy);
    float const top = hash(ix, iy) * (1 - ax) + hash(ix + 1, iy) * ax;
    float const bottom = hash(ix, iy + 1) * (1 - ax) + hash(ix + 1, iy + 1) * ax;
    return top * (1 - ay) + bottom * ay;
  }
  int32 m_cols, m_rows;
  bool m_right;
};

double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;
}

void memory_report() {
  char const* skip = std::getenv("VW_BENCH_SGM_MEMORY");
  if (skip && std::string(skip) == "0") return;
  int32 const n = 10000;
  double const before = peak_rss_mb();
  SemiGlobalOptions o;
  o.threads = kThreads;
  auto const view = semi_global_view(TextureView(n, n, false), TextureView(n, n, true), BBox2i(-200, 0, 200, 0), o);
  long valid = 0, total = 0;
  auto const t0 = std::chrono::steady_clock::now();
  RasterizeOptions ro;
  ro.num_threads = kThreads;
  ro.tile_size = Vector2i(1024, 1024);
  std::mutex m;
  rasterize_to_sink(view, [&](ImageView<PixelMask<Vector2f>> const& tile, BBox2i const&) {
    long v = 0;
    for (int32 y = 0; y < tile.rows(); ++y)
      for (int32 x = 0; x < tile.cols(); ++x) v += tile(x, y).valid();
    std::lock_guard<std::mutex> lock(m);
    valid += v, total += long(tile.cols()) * tile.rows();
  }, ro);
  double const secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  double const full = double(n) * n * 208 * 5 / (1024.0 * 1024.0);  // whole range, 208 stored labels, 5 B each
  std::printf("\nmemory, %dx%d synthetic pair, dx in [-200, 0], semi_global_view (blocks %d + %d margin), %d threads:\n"
              "  peak resident set %.0f MB (%.0f MB before), largest block cost volume and buffers %.0f MB,\n"
              "  density %.1f %%, %.1f s; the whole-range volume of the whole image would be %.0f MB\n",
              n, n, o.block_size, o.block_margin, kThreads, peak_rss_mb(), before,
              view.peak_block_bytes() / (1024.0 * 1024.0), 100.0 * valid / std::max(1L, total), secs, full);
}

bool prepare() {
  memory_report();
  if (!aloe_available()) {
    std::printf("opencv-doc's Aloe pair is not in %s\n", aloe_dir().string().c_str());
    return false;
  }
  AloePair const aloe = load_aloe();
  int32 const c = aloe.left.cols(), r = aloe.left.rows();
  g_in.left.set_size(c, r), g_in.right.set_size(c, r);
  g_in.cv_left.create(r, c, CV_8U), g_in.cv_right.create(r, c, CV_8U);
  for (int32 y = 0; y < r; ++y)
    for (int32 x = 0; x < c; ++x) {
      g_in.left(x, y) = aloe.left(x, y).v(), g_in.right(x, y) = aloe.right(x, y).v();
      g_in.cv_left.at<uint8>(y, x) = uint8(std::lround(std::clamp(aloe.left(x, y).v(), 0.0f, 1.0f) * 255));
      g_in.cv_right.at<uint8>(y, x) = uint8(std::lround(std::clamp(aloe.right(x, y).v(), 0.0f, 1.0f) * 255));
    }
  g_in.truth = aloe.truth;
  std::printf("Aloe, bad > 2 px and density over x >= %d with ground truth:\n", kAloeRange);
  for (int kind : {kSgm, kSgm8, kMgm}) {
    DisparityScore const s =
        score_against_truth(semi_global_matching(g_in.left, g_in.right, kSearch, options(kind)), g_in.truth, kAloeRange);
    std::string const name = kNames[kind];
    std::printf("  %-14s bad %5.2f %%, density %5.2f %%\n", name.c_str(), 100 * s.bad, 100 * s.density);
    vw::bench::record_agreement(name + ": bad > 2 px (%)", 100 * s.bad, 14.5);
    vw::bench::record_agreement(name + ": 73 - density (%)", 73 - 100 * s.density, 0);
  }
  cv::setNumThreads(kThreads);
  cv::Mat d;
  make_sgbm()->compute(g_in.cv_left, g_in.cv_right, d);
  DisparityScore const p = score_peer_against_truth(peer_disparity(d), g_in.truth, kAloeRange);
  std::printf("  %-14s bad %5.2f %%, density %5.2f %%\n", "aloe/cv_sgbm", 100 * p.bad, 100 * p.density);
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  using vw::bench::checked;
  for (int kind : {kSgm, kSgm8, kMgm})
    vw::bench::register_threaded(kNames[kind], kThreads, [kind](benchmark::State& s, int) {
      checked(std::string(kNames[kind]) + ": bad > 2 px (%)", vw_sgm)(s, kind);
    });
  vw::bench::register_threaded("aloe/cv_sgbm", kThreads, [](benchmark::State& s, int) { cv_sgbm(s); });
  return vw::bench::run_main(argc, argv, prepare, [](vw::bench::RatioReporter const& rep) {
    std::printf("\n%-36s %9s %9s %8s %8s   %s\n", "ratio = time(vw) / time(cv_sgbm)", "vw_ms", "cv_ms", "median",
                "fastest", "goal");
    std::string const peer = vw::bench::threads_name("aloe/cv_sgbm", kThreads);
    for (char const* what : kNames) {
      std::string const name = vw::bench::threads_name(what, kThreads);
      if (auto const r = rep.ratio(name, peer); r.ok())
        std::printf("%-36s %9.1f %9.1f %8.3f %8.3f   %s\n", name.c_str(), r.num, r.den, r.median, r.fastest, "<= 1.0");
    }
  });
}
