// PinholeModel throughput next to OpenCV, on 100000 points in front of a 640x480 camera with
// opencv-doc's left-camera calibration (f 535.9, c (342.3, 235.6), k1 k2 p1 p2 k3) and a pose:
//   point_to_pixel  none / Tsai: PinholeModel::point_to_pixel on the concrete type vs
//                   cv::projectPoints with the same pose, camera matrix and coefficients;
//                   also through CameraModel& (a virtual call per point) and, for Tsai, the
//                   generic route (ideal projection, then a virtual LensDistortion call) that
//                   the model's built-in Tsai fast path avoids;
//                   Brown-Conrady (its distortion is an iteration; OpenCV has no such model,
//                   so the ratio is against cv::projectPoints with Tsai, the nearest peer).
//   pixel_to_vector none / Tsai vs cv::undistortPoints (OpenCV's default 5 fixed-point
//                   iterations; ours iterates Newton to 1e-13 normalized).
//   undistort       a 1280x960 float32 image with the same lens (camera matrix doubled),
//                   one thread: camera_transform(image, distorted, ideal) rasterized vs
//                   cv::undistort, and vs cv::initUndistortRectifyMap + cv::remap; and the
//                   source positions alone: ideal.pixel_to_vector then distorted.point_to_pixel
//                   per pixel into float maps, and map_pixel_row a row at a time, vs
//                   cv::initUndistortRectifyMap (CV_32FC1).
// Printed: points/s (pixels/s) and the ratio time(vw) / time(OpenCV), medians of 5
// repetitions and fastest.
// Before timing, each pair is checked (vw::bench::record_agreement) and its benchmarks fail
// when ours and OpenCV's differ by more than:
//   point_to_pixel     1e-9 px: the same closed form in double (rounding is ~1e-12 px)
//   pixel_to_vector    none 1e-9 px; Tsai 0.05 px in the image (the normalized difference
//                      times f): OpenCV stops after 5 fixed-point iterations, which leaves
//                      up to a few hundredths of a pixel at this lens' corners
//   undistort          interior (16 px margin) 1.0 grey level: OpenCV rounds source positions
//                      to 1/32 px, on a texture with up to ~20 levels per pixel
//   undistort map      0.001 px: OpenCV's float maps round to ~1e-4 px
// Brown-Conrady has no OpenCV counterpart: its ratio is a cost against Tsai, not checked.
#include <vw/Camera/CameraTransform.h>
#include <vw/Camera/PinholeModel.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/Rasterize.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <BenchRatio.h>
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <string>
#include <vector>

namespace {
using namespace vw;
using namespace vw::camera;

constexpr int kPoints = 100000;

struct Inputs {
  cv::Mat K, dist5, no_dist, rvec, tvec;  // no_dist: empty, no distortion
  PinholeModel ideal, tsai, brown;
  std::vector<Vector3> points;
  std::vector<cv::Point3d> cv_points;
  std::vector<Vector2> pixels;  // the distorted pixels of the points (Tsai)
  std::vector<cv::Point2d> cv_pixels;
  std::vector<Vector2> out;
  std::vector<Vector3> out3;
  std::vector<cv::Point2d> cv_out;
  // The undistortion inputs: a textured 1280x960 picture, the lens at twice the resolution.
  PinholeModel big_distorted, big_ideal;
  ImageView<float> image, undistorted;
  cv::Mat K2, cv_image, cv_undistorted, map_x, map_y;

  Inputs() {
    K = (cv::Mat_<double>(3, 3) << 535.91573396163199, 0, 342.28315473308373, 0,
         535.91573396163199, 235.57082909788173, 0, 0, 1);
    dist5 = (cv::Mat_<double>(5, 1) << -0.26637260909660682, -0.038588898922304653,
             0.0017831947042852964, -0.00028122100441115472, 0.23839153080878486);
    rvec = (cv::Mat_<double>(3, 1) << 0.16866673097722978, 0.27567195383689680, 0.013463666677617407);
    tvec = (cv::Mat_<double>(3, 1) << -0.075217911266918208, -0.10895943925991841, 0.39970206949907272);
    cv::Mat r_cv;
    cv::Rodrigues(rvec, r_cv);
    Matrix3x3 r;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) r(i, j) = r_cv.at<double>(j, i);
    Vector3 const c = -(r * Vector3(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2)));
    Vector<double> k(5);
    for (int i = 0; i < 5; ++i) k(i) = dist5.at<double>(i);
    auto make = [&](LensDistortion const& d, double pitch) {
      return PinholeModel(c, r, K.at<double>(0, 0), K.at<double>(1, 1), K.at<double>(0, 2),
                          K.at<double>(1, 2), Vector3(1, 0, 0), Vector3(0, 1, 0),
                          Vector3(0, 0, 1), d, pitch);
    };
    ideal = make(NullLensDistortion(), 1);
    tsai = make(TsaiLensDistortion(k), 1);
    Vector<double> bc(8);
    double const bcv[8] = {0.002, -0.001, -2e-3 * 1e0, 4e-5, -1e-7, 3e-4, -2e-6, 0.7};
    for (int i = 0; i < 8; ++i) bc(i) = bcv[i];
    brown = make(BrownConradyDistortion(bc), 0.01);
    // Points on the rays of random pixels of the image, at random depths.
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(0, 639), v(0, 479), t(0.2, 5);
    for (int i = 0; i < kPoints; ++i) {
      Vector2 const p(u(rng), v(rng));
      Vector3 const x = tsai.camera_center() + tsai.pixel_to_vector(p) * t(rng);
      points.push_back(x);
      cv_points.emplace_back(x(0), x(1), x(2));
      pixels.push_back(p);
      cv_pixels.emplace_back(p(0), p(1));
    }
    out.resize(kPoints);
    out3.resize(kPoints);

    K2 = K * 2;
    K2.at<double>(2, 2) = 1;
    Matrix3x3 identity;
    identity.set_identity();
    big_distorted = PinholeModel(Vector3(), identity, K2.at<double>(0, 0), K2.at<double>(1, 1),
                                 K2.at<double>(0, 2), K2.at<double>(1, 2), Vector3(1, 0, 0),
                                 Vector3(0, 1, 0), Vector3(0, 0, 1), TsaiLensDistortion(k));
    big_ideal = big_distorted;
    big_ideal.set_lens_distortion(NullLensDistortion());
    image = ImageView<float>(kCols, kRows);
    undistorted = ImageView<float>(kCols, kRows);
    cv_image = cv::Mat(kRows, kCols, CV_32F);
    map_x = cv::Mat(kRows, kCols, CV_32F);
    map_y = cv::Mat(kRows, kCols, CV_32F);
    std::uniform_real_distribution<float> noise(0, 16);
    for (int y = 0; y < kRows; ++y)
      for (int x = 0; x < kCols; ++x)
        cv_image.at<float>(y, x) = image(x, y) =
            float(110 + 80 * std::sin(x * 0.05) * std::cos(y * 0.037)) + noise(rng);
  }
  static constexpr int kCols = 1280, kRows = 960;
};

Inputs& inputs() {
  static Inputs in;
  return in;
}

// The agreement check of each pair of benchmarks (recorded in check_against_opencv).
constexpr char kP2pNone[] = "point_to_pixel none vs projectPoints (px)";
constexpr char kP2pTsai[] = "point_to_pixel Tsai vs projectPoints (px)";
constexpr char kP2vNone[] = "pixel_to_vector none vs undistortPoints (px)";
constexpr char kP2vTsai[] = "pixel_to_vector Tsai vs undistortPoints (px)";
constexpr char kUndistort[] = "undistort vs cv::undistort (grey levels)";
constexpr char kUndistortRemap[] = "undistort vs maps + remap (grey levels)";
constexpr char kMap[] = "undistort map vs initUndistortRectifyMap (px)";

template <class Cam> void project_vw(benchmark::State& state, Cam const& cam) {
  Inputs& in = inputs();
  for (auto _ : state) {
    for (int i = 0; i < kPoints; ++i) in.out[i] = cam.point_to_pixel(in.points[i]);
    benchmark::DoNotOptimize(in.out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * kPoints);
}

void project_vw_generic_tsai(benchmark::State& state) {
  Inputs& in = inputs();
  LensDistortion const& d = in.tsai.lens_distortion();
  for (auto _ : state) {
    for (int i = 0; i < kPoints; ++i)
      in.out[i] = d.distorted_coordinates(in.tsai, in.ideal.point_to_pixel(in.points[i]));
    benchmark::DoNotOptimize(in.out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * kPoints);
}

void project_cv(benchmark::State& state, bool distorted) {
  Inputs& in = inputs();
  for (auto _ : state) {
    cv::projectPoints(in.cv_points, in.rvec, in.tvec, in.K, distorted ? in.dist5 : in.no_dist,
                      in.cv_out);
    benchmark::DoNotOptimize(in.cv_out.data());
  }
  state.SetItemsProcessed(state.iterations() * kPoints);
}

template <class Cam> void back_project_vw(benchmark::State& state, Cam const& cam) {
  Inputs& in = inputs();
  for (auto _ : state) {
    for (int i = 0; i < kPoints; ++i) in.out3[i] = cam.pixel_to_vector(in.pixels[i]);
    benchmark::DoNotOptimize(in.out3.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * kPoints);
}

void back_project_cv(benchmark::State& state, bool distorted) {
  Inputs& in = inputs();
  for (auto _ : state) {
    cv::undistortPoints(in.cv_pixels, in.cv_out, in.K, distorted ? in.dist5 : in.no_dist);
    benchmark::DoNotOptimize(in.cv_out.data());
  }
  state.SetItemsProcessed(state.iterations() * kPoints);
}

void undistort_vw(benchmark::State& state) {
  Inputs& in = inputs();
  RasterizeOptions opt;
  opt.num_threads = 1;
  auto view = camera_transform(in.image, in.big_distorted, in.big_ideal, ZeroEdgeExtension(),
                               BilinearInterpolation());
  for (auto _ : state) {
    rasterize(view, in.undistorted, opt);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * Inputs::kCols * Inputs::kRows);
}

void undistort_map_vw(benchmark::State& state) {
  Inputs& in = inputs();
  for (auto _ : state) {
    for (int y = 0; y < Inputs::kRows; ++y) {
      float* mx = in.map_x.ptr<float>(y);
      float* my = in.map_y.ptr<float>(y);
      for (int x = 0; x < Inputs::kCols; ++x) {
        Vector2 const pix(x, y);
        Vector2 const src = in.big_distorted.point_to_pixel(in.big_ideal.camera_center(pix) +
                                                            in.big_ideal.pixel_to_vector(pix));
        mx[x] = float(src(0));
        my[x] = float(src(1));
      }
    }
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * Inputs::kCols * Inputs::kRows);
}

void undistort_map_vw_rows(benchmark::State& state) {
  Inputs& in = inputs();
  std::vector<double> sx(Inputs::kCols), sy(Inputs::kCols);
  for (auto _ : state) {
    for (int y = 0; y < Inputs::kRows; ++y) {
      map_pixel_row(in.big_ideal, in.big_distorted, 0, y, Inputs::kCols, sx.data(), sy.data());
      float* mx = in.map_x.ptr<float>(y);
      float* my = in.map_y.ptr<float>(y);
      for (int x = 0; x < Inputs::kCols; ++x) {
        mx[x] = float(sx[x]);
        my[x] = float(sy[x]);
      }
    }
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * Inputs::kCols * Inputs::kRows);
}

void undistort_map_cv(benchmark::State& state) {
  Inputs& in = inputs();
  cv::setNumThreads(1);
  for (auto _ : state) {
    cv::initUndistortRectifyMap(in.K2, in.dist5, cv::noArray(), in.K2, in.cv_image.size(),
                                CV_32FC1, in.map_x, in.map_y);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * Inputs::kCols * Inputs::kRows);
}

void undistort_cv(benchmark::State& state, bool via_maps) {
  Inputs& in = inputs();
  cv::setNumThreads(1);
  for (auto _ : state) {
    if (via_maps) {
      cv::initUndistortRectifyMap(in.K2, in.dist5, cv::noArray(), in.K2, in.cv_image.size(),
                                  CV_32FC1, in.map_x, in.map_y);
      cv::remap(in.cv_image, in.cv_undistorted, in.map_x, in.map_y, cv::INTER_LINEAR,
                cv::BORDER_CONSTANT, cv::Scalar(0));
    } else {
      cv::undistort(in.cv_image, in.cv_undistorted, in.K2, in.dist5, in.K2);
    }
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * Inputs::kCols * Inputs::kRows);
}

// Runs each pair once and records how far ours and OpenCV's results are apart.
void check_against_opencv() {
  using vw::bench::max_abs_difference;
  using vw::bench::record_agreement;
  Inputs& in = inputs();
  std::vector<cv::Point2d> cv_px;
  long const n = kPoints;
  for (bool distorted : {false, true}) {
    PinholeModel const& cam = distorted ? in.tsai : in.ideal;
    cv::projectPoints(in.cv_points, in.rvec, in.tvec, in.K, distorted ? in.dist5 : in.no_dist, cv_px);
    for (int i = 0; i < kPoints; ++i) in.out[i] = cam.point_to_pixel(in.points[i]);
    double const d = std::max(max_abs_difference(n, [&](long i) { return in.out[i](0); }, [&](long i) { return cv_px[i].x; }),
                              max_abs_difference(n, [&](long i) { return in.out[i](1); }, [&](long i) { return cv_px[i].y; }));
    record_agreement(distorted ? kP2pTsai : kP2pNone, d, 1e-9);
    // Back projection: OpenCV gives normalized camera coordinates; ours is a world direction,
    // taken to the ideal camera's normalized coordinates by its projection.
    cv::undistortPoints(in.cv_pixels, cv_px, in.K, distorted ? in.dist5 : in.no_dist);
    double worst = 0;
    for (int i = 0; i < kPoints; ++i) {
      Vector3 const dir = cam.pixel_to_vector(in.pixels[i]);
      Vector2 const nrm = in.ideal.pixel_to_normalized(in.ideal.point_to_pixel(in.ideal.camera_center() + dir));
      worst = std::max({worst, std::abs(nrm(0) - cv_px[i].x) * in.K.at<double>(0, 0),
                        std::abs(nrm(1) - cv_px[i].y) * in.K.at<double>(1, 1)});
    }
    record_agreement(distorted ? kP2vTsai : kP2vNone, worst, distorted ? 0.05 : 1e-9);
  }
  // The image: the interior, away from the zero border where the two round differently.
  {
    RasterizeOptions opt;
    opt.num_threads = 1;
    rasterize(camera_transform(in.image, in.big_distorted, in.big_ideal, ZeroEdgeExtension(),
                                        BilinearInterpolation()),
                       in.undistorted, opt);
    auto interior = [&](cv::Mat const& theirs) {
      double worst = 0;
      for (int y = 16; y < Inputs::kRows - 16; ++y)
        for (int x = 16; x < Inputs::kCols - 16; ++x)
          worst = std::max(worst, double(std::abs(in.undistorted(x, y) - theirs.at<float>(y, x))));
      return worst;
    };
    cv::setNumThreads(1);
    cv::undistort(in.cv_image, in.cv_undistorted, in.K2, in.dist5, in.K2);
    record_agreement(kUndistort, interior(in.cv_undistorted), 1.0);
    cv::initUndistortRectifyMap(in.K2, in.dist5, cv::noArray(), in.K2, in.cv_image.size(), CV_32FC1,
                                in.map_x, in.map_y);
    cv::Mat remapped;
    cv::remap(in.cv_image, remapped, in.map_x, in.map_y, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0));
    record_agreement(kUndistortRemap, interior(remapped), 1.0);
  }
  // The map: OpenCV's (computed above) against ours, interior.
  {
    std::vector<double> sx(Inputs::kCols), sy(Inputs::kCols);
    double worst = 0;
    for (int y = 0; y < Inputs::kRows; ++y) {
      map_pixel_row(in.big_ideal, in.big_distorted, 0, y, Inputs::kCols, sx.data(), sy.data());
      for (int x = 0; x < Inputs::kCols; ++x)
        worst = std::max({worst, std::abs(sx[x] - in.map_x.at<float>(y, x)), std::abs(sy[x] - in.map_y.at<float>(y, x))});
    }
    record_agreement(kMap, worst, 1e-3);
  }
}

} // namespace

int main(int argc, char** argv) {
  Inputs& in = inputs();
  CameraModel const& tsai_base = in.tsai;
  CameraModel const& ideal_base = in.ideal;
  struct Entry {
    char const* name;
    std::function<void(benchmark::State&)> fn;
    char const* check;  // its agreement check, or null (no OpenCV counterpart)
  };
  std::vector<Entry> const entries = {
      {"p2p_none/vw", [&](benchmark::State& s) { project_vw(s, in.ideal); }, kP2pNone},
      {"p2p_none/vw_virtual", [&](benchmark::State& s) { project_vw(s, ideal_base); }, kP2pNone},
      {"p2p_none/cv_projectPoints", [](benchmark::State& s) { project_cv(s, false); }, kP2pNone},
      {"p2p_tsai/vw", [&](benchmark::State& s) { project_vw(s, in.tsai); }, kP2pTsai},
      {"p2p_tsai/vw_virtual", [&](benchmark::State& s) { project_vw(s, tsai_base); }, kP2pTsai},
      {"p2p_tsai/vw_generic_distortion", project_vw_generic_tsai, kP2pTsai},
      {"p2p_tsai/cv_projectPoints", [](benchmark::State& s) { project_cv(s, true); }, kP2pTsai},
      {"p2p_brown/vw", [&](benchmark::State& s) { project_vw(s, in.brown); }, nullptr},
      {"p2v_none/vw", [&](benchmark::State& s) { back_project_vw(s, in.ideal); }, kP2vNone},
      {"p2v_none/cv_undistortPoints", [](benchmark::State& s) { back_project_cv(s, false); }, kP2vNone},
      {"p2v_tsai/vw", [&](benchmark::State& s) { back_project_vw(s, in.tsai); }, kP2vTsai},
      {"p2v_tsai/cv_undistortPoints", [](benchmark::State& s) { back_project_cv(s, true); }, kP2vTsai},
      {"undistort/vw_camera_transform", undistort_vw, kUndistort},
      {"undistort/cv_undistort", [](benchmark::State& s) { undistort_cv(s, false); }, kUndistort},
      {"undistort/cv_maps_and_remap", [](benchmark::State& s) { undistort_cv(s, true); }, kUndistortRemap},
      {"undistort_map/vw_models", undistort_map_vw, kMap},
      {"undistort_map/vw_map_pixel_row", undistort_map_vw_rows, kMap},
      {"undistort_map/cv_initUndistortRectifyMap", undistort_map_cv, kMap},
  };
  check_against_opencv();
  for (auto const& e : entries)
    vw::bench::register_timed(e.name, vw::bench::checked(e.check ? e.check : "", e.fn), benchmark::kMicrosecond);
  return vw::bench::run_main(argc, argv, [] {}, [](vw::bench::RatioReporter const& rep) {
    std::printf("\n%-34s %12s %12s %8s %8s\n", "ratio = time(vw) / time(OpenCV)", "vw Mpts/s",
                "cv Mpts/s", "median", "fastest");
    struct Row {
      char const *what, *vw, *cv;
    };
    Row const rows[] = {
        {"point_to_pixel, no distortion", "p2p_none/vw", "p2p_none/cv_projectPoints"},
        {"  through CameraModel&", "p2p_none/vw_virtual", "p2p_none/cv_projectPoints"},
        {"point_to_pixel, Tsai", "p2p_tsai/vw", "p2p_tsai/cv_projectPoints"},
        {"  through CameraModel&", "p2p_tsai/vw_virtual", "p2p_tsai/cv_projectPoints"},
        {"  generic virtual distortion", "p2p_tsai/vw_generic_distortion", "p2p_tsai/cv_projectPoints"},
        {"point_to_pixel, Brown-Conrady*", "p2p_brown/vw", "p2p_tsai/cv_projectPoints"},
        {"pixel_to_vector, no distortion", "p2v_none/vw", "p2v_none/cv_undistortPoints"},
        {"pixel_to_vector, Tsai", "p2v_tsai/vw", "p2v_tsai/cv_undistortPoints"},
        {"undistort 1280x960 (Mpixels/s)", "undistort/vw_camera_transform", "undistort/cv_undistort"},
        {"  vs maps + remap", "undistort/vw_camera_transform", "undistort/cv_maps_and_remap"},
        {"undistort map only (Mpixels/s)", "undistort_map/vw_models", "undistort_map/cv_initUndistortRectifyMap"},
        {"  by map_pixel_row", "undistort_map/vw_map_pixel_row", "undistort_map/cv_initUndistortRectifyMap"},
    };
    for (Row const& row : rows) {
      auto const r = rep.ratio(row.vw, row.cv);
      if (!r.ok()) continue;
      // times are in microseconds per kPoints points (or per image)
      double const n = std::string(row.vw).starts_with("undistort") ? double(Inputs::kCols) * Inputs::kRows : kPoints;
      std::printf("%-34s %12.1f %12.1f %8.3f %8.3f\n", row.what, n / r.num, n / r.den, r.median, r.fastest);
    }
    std::printf("* OpenCV has no Brown-Conrady model: against cv::projectPoints with Tsai.\n");
  });
}
