// Block matching on Aloe (opencv-doc, 1282×1110, dx ∈ [−223, 0]), 2 threads:
//   block/vw_census  OptimizedCorrelator, 3×3 census codes, 15×15 kernel, corr-score threshold
//                    1.05, no left/right check (like StereoBM: one pass and a uniqueness test)
//   block/vw_slog    the same search on SLoG images (the bit-image path), 15×15, LR check 1 px
//   block/cv_bm      cv::StereoBM, numDisparities 224, blockSize 9 (the peer, its defaults otherwise)
// Before timing, each result is scored against the ground truth (bad > 2 px over pixels with
// truth and x ≥ 224, density); the table gives time(vw) / time(cv_bm).
#include <vw/Stereo/OptimizedCorrelator.h>
#include <vw/Stereo/tests/AloeSupport.h>

#include "BenchRatio.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include <cstdio>
#include <memory>

namespace {
using namespace vw;
using namespace vw::stereo;
using namespace vw::stereo::test;

constexpr int kThreads = 2;

struct Inputs {
  AloePair aloe;
  ImageView<float> left, right;    // gray [0, 255]
  ImageView<float> sleft, sright;  // SLoG
  cv::Mat cvl, cvr;
};
Inputs* g_in = nullptr;

OptimizedCorrelator census_correlator() {
  OptimizedCorrelator c(BBox2i(-(kAloeRange - 1), 0, kAloeRange - 1, 0), 15, -1.0f, 1.05f, 1, CENSUS_CORRELATOR);
  c.set_threads(kThreads);
  return c;
}
OptimizedCorrelator slog_correlator() {
  OptimizedCorrelator c(BBox2i(-(kAloeRange - 1), 0, kAloeRange - 1, 0), 15, 1.0f, 1.0f, 1, ABS_DIFF_CORRELATOR);
  c.set_threads(kThreads);
  return c;
}
cv::Ptr<cv::StereoBM> stereo_bm() { return cv::StereoBM::create(kAloeRange, 9); }

cv::Mat to_mat(ImageView<float> const& image) {
  cv::Mat m(image.rows(), image.cols(), CV_8U);
  for (int y = 0; y < image.rows(); ++y)
    for (int x = 0; x < image.cols(); ++x) m.at<uint8_t>(y, x) = uint8_t(std::lround(image(x, y)));
  return m;
}

bool prepare() {
  if (!aloe_available()) {
    std::printf("Aloe (testdata/opencv/aloe*.{jpg,png}) not found\n");
    return false;
  }
  g_in = new Inputs;
  g_in->aloe = load_aloe();
  g_in->left = vw::stereo::detail::gray_float(g_in->aloe.left);
  g_in->right = vw::stereo::detail::gray_float(g_in->aloe.right);
  for (ImageView<float>* im : {&g_in->left, &g_in->right})
    for (int y = 0; y < im->rows(); ++y)
      for (int x = 0; x < im->cols(); ++x) (*im)(x, y) = std::round((*im)(x, y) * 255.0f);
  g_in->sleft = SlogStereoPreprocessingFilter(1.5)(g_in->left);
  g_in->sright = SlogStereoPreprocessingFilter(1.5)(g_in->right);
  g_in->cvl = to_mat(g_in->left);
  g_in->cvr = to_mat(g_in->right);
  cv::setNumThreads(kThreads);

  auto report = [](char const* name, DisparityScore const& s) {
    std::printf("%-16s bad>2px %5.1f %%   density %5.1f %%\n", name, 100 * s.bad, 100 * s.density);
  };
  report("vw_census", score_against_truth(census_correlator().correlate(g_in->left, g_in->right, nullptr, nullptr),
                                          g_in->aloe.truth, kAloeRange));
  report("vw_slog", score_against_truth(slog_correlator().correlate(g_in->sleft, g_in->sright, nullptr, nullptr),
                                        g_in->aloe.truth, kAloeRange));
  cv::Mat disp;
  stereo_bm()->compute(g_in->cvl, g_in->cvr, disp);
  ImageView<float> bm(disp.cols, disp.rows);
  for (int y = 0; y < disp.rows; ++y)
    for (int x = 0; x < disp.cols; ++x) bm(x, y) = float(disp.at<int16_t>(y, x)) / 16.0f;
  report("cv_bm", score_peer_against_truth(bm, g_in->aloe.truth, kAloeRange));
  return true;
}

void vw_census(benchmark::State& state) {
  OptimizedCorrelator const c = census_correlator();
  for (auto _ : state) benchmark::DoNotOptimize(c.correlate(g_in->left, g_in->right, nullptr, nullptr));
}
void vw_slog(benchmark::State& state) {
  OptimizedCorrelator const c = slog_correlator();
  for (auto _ : state) benchmark::DoNotOptimize(c.correlate(g_in->sleft, g_in->sright, nullptr, nullptr));
}
void cv_bm(benchmark::State& state) {
  cv::Ptr<cv::StereoBM> const bm = stereo_bm();
  cv::Mat disp;
  for (auto _ : state) {
    bm->compute(g_in->cvl, g_in->cvr, disp);
    benchmark::DoNotOptimize(disp.data);
  }
}
}  // namespace

int main(int argc, char** argv) {
  vw::bench::register_timed("block/vw_census", vw_census);
  vw::bench::register_timed("block/vw_slog", vw_slog);
  vw::bench::register_timed("block/cv_bm", cv_bm);
  return vw::bench::run_main(argc, argv, prepare, [](vw::bench::RatioReporter const& rep) {
    std::printf("\n%-36s %9s %9s %8s %8s\n", "ratio = time(vw) / time(cv_bm)", "vw_ms", "cv_ms", "median", "fastest");
    for (char const* name : {"block/vw_census", "block/vw_slog"})
      if (auto const r = rep.ratio(name, "block/cv_bm"); r.ok())
        std::printf("%-36s %9.1f %9.1f %8.2f %8.2f\n", name, r.num, r.den, r.median, r.fastest);
  });
}
