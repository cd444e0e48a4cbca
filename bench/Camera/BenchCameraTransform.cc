// camera_transform by the models' non-throwing row maps against the same work done the way
// it was before them: the single-point API with exceptions caught per pixel (the reference
// functor CatchingTransform below, the old detail::map_pixel of CameraTransform.h). Both
// rasterize the same lazy transform (bilinear, zero edge) on one thread into memory.
//   cahvor_to_cahv/seen        a 512x512 navcam-like CAHVOR to its linearized CAHV: every
//                              pixel has a projection (the cost is the Newton inversion)
//   cahvor_to_cahv/half_unseen the CAHVOR to a wide CAHV turned 75 degrees: about half the
//                              output's rays are behind the CAHVOR, where the reference throws
//   linescan_to_pinhole/seen   a 512x512 linescan (LinescanModel's Brent time solve, a
//                              straight flight) to a frame camera at its mid-line position
//   linescan_to_pinhole/tilted the frame camera tilted 69 degrees with a wider field: rays
//                              above the horizon are behind the sensor, others never in its
//                              plane within the search range
// Each case first checks that both give the same pixels (exactly: the same arithmetic) and
// fails with SkipWithError if not. Printed: time(row maps) / time(exceptions), medians of the
// repetitions (run with --benchmark_repetitions=5) and fastest, and each case's fraction of
// no-projection pixels.
#include <vw/Camera/CAHVModel.h>
#include <vw/Camera/CAHVORModel.h>
#include <vw/Camera/CameraTransform.h>
#include <vw/Camera/LinescanModel.h>
#include <vw/Camera/PinholeModel.h>
#include <vw/Core/Settings.h>
#include <vw/Image/ImageView.h>

#include <BenchRatio.h>
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

namespace {
using namespace vw;
using namespace vw::camera;

// The reference: what camera_transform computed per pixel before the row maps.
template <class Src, class Dst> struct CatchingTransform : TransformBase<CatchingTransform<Src, Dst>> {
  Src src;
  Dst dst;
  CatchingTransform(Src const& s, Dst const& d) : src(s), dst(d) {}
  Vector2 reverse(Vector2 const& p) const {
    try {
      return src.point_to_pixel(dst.camera_center(p) + dst.pixel_to_vector(p));
    } catch (PointToPixelErr const&) {
    } catch (PixelToRayErr const&) {
    }
    double const nan = std::numeric_limits<double>::quiet_NaN();
    return Vector2(nan, nan);
  }
};

// A straight, level flight 1 unit above the ground along +y, 1 unit per image, looking down;
// the generic time solve of LinescanModel (no closed form).
LinescanSensor scan_sensor() {
  LinescanSensor s;
  s.lines = 512;
  s.samples = 512;
  s.line_period = 1.0 / 512;
  s.focal_length = 512;
  s.principal_sample = 255.5;
  return s;
}
class StraightScanner final : public LinescanModel {
public:
  StraightScanner() : LinescanModel(scan_sensor()) {}
  std::string type() const override { return "StraightScanner"; }
  Vector3 camera_center_at_time(double t) const override { return Vector3(0, -0.5 + t, 1); }
  Quat camera_pose_at_time(double) const override { return Quat(Matrix3x3(1, 0, 0, 0, -1, 0, 0, 0, -1)); }
};

ImageView<float> pattern(int32 cols, int32 rows) {
  ImageView<float> im(cols, rows);
  for (int32 y = 0; y < rows; ++y)
    for (int32 x = 0; x < cols; ++x) im(x, y) = float(100 + 80 * std::sin(x * 0.02) * std::cos(y * 0.015));
  return im;
}

CAHVORModel navcam() {
  Quat const q = Quat::from_axis_angle(Vector3(-0.2, 0.9, 0.4), 1.1);
  CAHVModel const c(1.0, Vector2(1 / 618.0, 1 / 618.0), 255.5, 255.5, Vector3(2.5, -1, 1.2),
                    q.rotate(Vector3(0, 0, 1)), q.rotate(Vector3(1, 0, 0)), q.rotate(Vector3(0, 1, 0)));
  return CAHVORModel(c.C, c.A, c.H, c.V, q.rotate(normalize(Vector3(0.006, -0.004, 1))), Vector3(0, -0.1, 0.02));
}

CAHVModel turned_cahv(CAHVORModel const& cam) {
  CAHVModel const c = cam.cahv();
  Quat const turn = Quat::from_axis_angle(c.vprime(), 1.31);  // 75 degrees about the rows' axis
  Vector3 const a = turn.rotate(normalize(c.A)), h = turn.rotate(c.hprime()), v = turn.rotate(c.vprime());
  return CAHVModel(1.0, Vector2(1 / 250.0, 1 / 250.0), 255.5, 255.5, c.C, a, h, v);
}

PinholeModel frame_camera(double tilt, double f) {
  Quat const down(Matrix3x3(1, 0, 0, 0, -1, 0, 0, 0, -1));
  return PinholeModel(Vector3(0, 0, 1), (down * Quat::from_axis_angle(Vector3(0, 1, 0), tilt)).rotation_matrix(),
                      f, f, 255.5, 255.5);
}

// One case: the transform both ways, rasterized into `out`.
struct Case {
  std::string name;
  std::function<void(ImageView<float>&)> rows, catching;
  double unseen = 0;  // fraction of no-projection pixels
  bool same = false;
  double max_diff = 0;
};

template <class Src, class Dst> Case make_case(std::string name, ImageView<float> const& image, Src src, Dst dst) {
  Case c;
  c.name = name;
  c.rows = [=](ImageView<float>& out) { out = camera_transform(image, src, dst); };
  c.catching = [=](ImageView<float>& out) {
    out = transform(image, CatchingTransform<Src, Dst>(src, dst), ZeroEdgeExtension(), BilinearInterpolation());
  };
  ImageView<float> a, b;
  c.rows(a);
  c.catching(b);
  CameraTransform<Src, Dst> const ctx(src, dst);
  long unseen = 0;
  c.same = a.cols() == b.cols() && a.rows() == b.rows();
  for (int32 y = 0; c.same && y < a.rows(); ++y)
    for (int32 x = 0; x < a.cols(); ++x) {
      c.max_diff = std::max(c.max_diff, double(std::abs(a(x, y) - b(x, y))));
      unseen += std::isnan(ctx.reverse(Vector2(x, y))[0]);
    }
  c.same = c.same && c.max_diff == 0;
  c.unseen = double(unseen) / (double(a.cols()) * a.rows());
  return c;
}

std::vector<Case>& cases() {
  static std::vector<Case> all = [] {
    std::vector<Case> v;
    ImageView<float> const image = pattern(512, 512);
    CAHVORModel const cahvor = navcam();
    v.push_back(make_case("cahvor_to_cahv/seen", image, cahvor, linearize_camera(cahvor, 512, 512)));
    v.push_back(make_case("cahvor_to_cahv/half_unseen", image, cahvor, turned_cahv(cahvor)));
    v.push_back(make_case("linescan_to_pinhole/seen", image, StraightScanner(), frame_camera(0, 512)));
    v.push_back(make_case("linescan_to_pinhole/tilted", image, StraightScanner(), frame_camera(1.2, 250)));
    return v;
  }();
  return all;
}

void run(benchmark::State& state, Case const& c, bool rows) {
  // Exact equality is the tolerance: both sides evaluate the same model arithmetic.
  if (!c.same) {
    state.SkipWithError(("row maps and exceptions disagree: max difference " + std::to_string(c.max_diff)).c_str());
    return;
  }
  ImageView<float> out;
  for (auto _ : state) {
    (rows ? c.rows : c.catching)(out);
    benchmark::DoNotOptimize(out.data());
  }
}

} // namespace

int main(int argc, char** argv) {
  vw_settings().set_default_num_threads(1);
  for (Case const& c : cases())
    for (bool rows : {true, false})
      vw::bench::register_timed(c.name + (rows ? "/row_maps" : "/exceptions"),
                                [&c, rows](benchmark::State& s) { run(s, c, rows); });
  return vw::bench::run_main(argc, argv, [] {}, [](vw::bench::RatioReporter const& rep) {
    std::printf("\n%-30s %8s %10s %10s %8s %8s %6s\n", "ratio = row maps / exceptions", "unseen",
                "rows_ms", "except_ms", "median", "fastest", "same");
    for (Case const& c : cases())
      if (auto const r = rep.ratio(c.name + "/row_maps", c.name + "/exceptions"); r.ok())
        std::printf("%-30s %7.1f%% %10.1f %10.1f %8.3f %8.3f %6s\n", c.name.c_str(), 100 * c.unseen, r.num, r.den,
                    r.median, r.fastest, c.same ? "yes" : "NO");
  });
}
