// Reading and writing a 4096x4096 RGB uint8 image as PNG, JPEG and TIFF, through vw
// (read_image into ImageView<PixelRGB<uint8>>, DiskImageResource::create + write_image) next
// to cv::imread / cv::imwrite (BGR: OpenCV swaps the channels inside its codecs), with the same
// codec settings on both sides:
//   PNG   zlib level 1, Z_DEFAULT_STRATEGY, libpng's default adaptive filters (what OpenCV 4.x
//         does once IMWRITE_PNG_COMPRESSION is given; STRATEGY set to DEFAULT explicitly too)
//   JPEG  quality 95, libjpeg defaults otherwise (4:2:0, baseline, no optimized Huffman)
//   TIFF  uncompressed (IMWRITE_TIFF_COMPRESSION 1) and deflate (8, zlib's default level)
// The image is a photograph from the test data (aloeL.jpg, 1282x1110) tiled with mirroring to
// 4096x4096 at its own resolution, so the codecs see real detail; without the test data, a
// smooth pattern plus noise. The files read are written once by OpenCV (vw when OpenCV is
// missing), so both readers decode the same bytes, from the page cache. Every read makes a
// fresh destination, as cv::imread does. The table at the end: ratio = time(vw) / time(peer)
// (lower is better; the goal is <= 1.05), of the medians and of the fastest repetitions. vw
// runs at its default thread count (TIFF strips are decoded and encoded in parallel) and, for
// TIFF, also at one thread ("vw_1t"), as OpenCV's codecs run.
#include <vw/Core/Settings.h>
#include <vw/FileIO/DiskImageResource.h>
#include <vw/FileIO/ReadWrite.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/PixelTypes.h>
#if __has_include(<vw/FileIO/DiskImageResourceTIFF.h>)
#define VW_BENCH_HAVE_TIFF 1
#endif

#if VW_BENCH_HAVE_OPENCV
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#endif
#include <BenchRatio.h>
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <unistd.h>

namespace {
using namespace vw;
namespace fs = std::filesystem;
using RGB8 = PixelRGB<uint8>;

constexpr int32 kSize = 4096;
constexpr int kPngLevel = 1;
constexpr int kJpegQuality = 95;

fs::path const& work_dir() {
  static fs::path const dir = [] {
    fs::path d = fs::temp_directory_path() / ("vw_bench_fileio_" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
  }();
  return dir;
}
std::string file(std::string const& name) { return (work_dir() / name).string(); }

// Mirrored tiling: x in [0, 2n) maps to x or 2n-1-x, so tiles meet without seams.
int32 mirror(int32 x, int32 n) {
  int32 const m = x % (2 * n);
  return m < n ? m : 2 * n - 1 - m;
}

ImageView<RGB8> make_image() {
  ImageView<RGB8> out(kSize, kSize);
  std::string const photo = std::string(VW_TEST_DATA_DIR) + "/opencv/aloeL.jpg";
  if (fs::exists(photo)) {
    ImageView<RGB8> src;
    read_image(src, photo);
    for (int32 y = 0; y < kSize; ++y)
      for (int32 x = 0; x < kSize; ++x) out(x, y) = src(mirror(x, src.cols()), mirror(y, src.rows()));
    std::printf("image: %s tiled with mirroring to %dx%d\n", photo.c_str(), kSize, kSize);
    return out;
  }
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 4.0);
  for (int32 y = 0; y < kSize; ++y)
    for (int32 x = 0; x < kSize; ++x) {
      double const u = x / double(kSize), v = y / double(kSize);
      double const c[3] = {128 + 100 * std::sin(9 * u + 4 * v), 128 + 90 * std::cos(7 * v - 3 * u),
                           128 + 80 * std::sin(5 * (u + v))};
      uint8 ch[3];
      for (int k = 0; k < 3; ++k) ch[k] = uint8(std::clamp(c[k] + noise(rng), 0.0, 255.0));
      out(x, y) = RGB8(ch[0], ch[1], ch[2]);
    }
  std::printf("image: %s missing; a generated %dx%d pattern plus noise\n", photo.c_str(), kSize, kSize);
  return out;
}

ImageView<RGB8> const& image() {
  static ImageView<RGB8> const im = make_image();
  return im;
}

#if VW_BENCH_HAVE_OPENCV
cv::Mat const& image_bgr() {
  static cv::Mat const m = [] {
    cv::Mat bgr(kSize, kSize, CV_8UC3);
    ImageView<RGB8> const& im = image();
    for (int32 y = 0; y < kSize; ++y) {
      auto* row = bgr.ptr<unsigned char>(y);
      for (int32 x = 0; x < kSize; ++x) {
        row[3 * x + 0] = im(x, y)[2];
        row[3 * x + 1] = im(x, y)[1];
        row[3 * x + 2] = im(x, y)[0];
      }
    }
    return bgr;
  }();
  return m;
}
#endif

// One codec configuration, as each side spells it.
struct Codec {
  std::string name;  // benchmark name prefix
  std::string ext;
  ImageWriteOptions vw_options;
  std::vector<int> cv_params;
};

std::vector<Codec> codecs() {
  std::vector<Codec> c;
  ImageWriteOptions png;
  png.compression_level = kPngLevel;
  c.push_back({"png", ".png", png, {}});
  ImageWriteOptions jpeg;
  jpeg.jpeg_quality = kJpegQuality;
  c.push_back({"jpeg", ".jpg", jpeg, {}});
#if VW_BENCH_HAVE_OPENCV
  c[0].cv_params = {cv::IMWRITE_PNG_COMPRESSION, kPngLevel, cv::IMWRITE_PNG_STRATEGY,
                    cv::IMWRITE_PNG_STRATEGY_DEFAULT};
  c[1].cv_params = {cv::IMWRITE_JPEG_QUALITY, kJpegQuality};
#endif
#if VW_BENCH_HAVE_TIFF
  ImageWriteOptions none;
  none.compression = "none";
  ImageWriteOptions deflate;
  deflate.compression = "deflate";
  // OpenCV writes strips of 8 KB rounded down to whole rows (here one 12 KB row); vw strips
  // of 256 rows by default. "_rows1" gives vw OpenCV's layout: deflate on one-row strips
  // searches a smaller window, faster and compressing less.
  ImageWriteOptions deflate_rows1 = deflate;
  deflate_rows1.block_size = Vector2i(kSize, 1);
  c.push_back({"tiff_none", ".tif", none, {}});
  c.push_back({"tiff_deflate", ".tif", deflate, {}});
  c.push_back({"tiff_deflate_rows1", ".tif", deflate_rows1, {}});
#if VW_BENCH_HAVE_OPENCV
  c[2].cv_params = {cv::IMWRITE_TIFF_COMPRESSION, 1};
  c[3].cv_params = {cv::IMWRITE_TIFF_COMPRESSION, 8};
  c[4].cv_params = {cv::IMWRITE_TIFF_COMPRESSION, 8};
#endif
#endif
  return c;
}

void vw_write(Codec const& c, std::string const& path) {
  ImageView<RGB8> const& im = image();
  ImageFormat f;
  f.cols = im.cols();
  f.rows = im.rows();
  f.pixel_format = VW_PIXEL_RGB;
  f.channel_type = VW_CHANNEL_UINT8;
  auto resource = DiskImageResource::create(path, f, c.vw_options);
  write_image(*resource, im);
}

// The file both readers decode.
std::string const& input_file(Codec const& c) {
  static std::map<std::string, std::string> files;
  auto [it, added] = files.try_emplace(c.name, file("input_" + c.name + c.ext));
  if (added) {
#if VW_BENCH_HAVE_OPENCV
    cv::imwrite(it->second, image_bgr(), c.cv_params);
#else
    vw_write(c, it->second);
#endif
  }
  return it->second;
}

void finish(benchmark::State& s) {
  s.SetItemsProcessed(int64_t(s.iterations()) * int64_t(kSize) * kSize);
}

void read_vw(benchmark::State& s, Codec const& c) {
  std::string const& path = input_file(c);
  for (auto _ : s) {
    ImageView<RGB8> im;
    read_image(im, path);
    benchmark::DoNotOptimize(im.data());
  }
  finish(s);
}
void write_vw(benchmark::State& s, Codec const& c) {
  std::string const path = file("vw_" + c.name + c.ext);
  for (auto _ : s) vw_write(c, path);
  s.counters["MB"] = double(fs::file_size(path)) / 1e6;
  finish(s);
}
#if VW_BENCH_HAVE_OPENCV
void read_cv(benchmark::State& s, Codec const& c) {
  std::string const& path = input_file(c);
  for (auto _ : s) {
    cv::Mat m = cv::imread(path, cv::IMREAD_COLOR);
    if (m.empty()) s.SkipWithError("cv::imread failed");
    benchmark::DoNotOptimize(m.data);
  }
  finish(s);
}
void write_cv(benchmark::State& s, Codec const& c) {
  std::string const path = file("cv_" + c.name + c.ext);
  for (auto _ : s)
    if (!cv::imwrite(path, image_bgr(), c.cv_params)) s.SkipWithError("cv::imwrite failed");
  s.counters["MB"] = double(fs::file_size(path)) / 1e6;
  finish(s);
}
#endif

// The agreement checks, before timing (each benchmark of "<codec>_<op>" fails when its check
// does): a read through vw must give OpenCV's pixels exactly (the same file, the same
// libjpeg / libpng / libtiff decoders; without OpenCV, the source for the lossless codecs);
// a file vw writes must read back as the source exactly (lossless), or for JPEG within 2
// grey levels of what OpenCV's file (same quality, same libjpeg) decodes to: the two
// encoders may round the colour conversion and the chroma downsampling differently.
double max_rgb_diff(ImageView<RGB8> const& a, ImageView<RGB8> const& b) {
  if (a.cols() != b.cols() || a.rows() != b.rows()) return 255;
  double worst = 0;
  for (int32 y = 0; y < a.rows(); ++y)
    for (int32 x = 0; x < a.cols(); ++x)
      for (int ch = 0; ch < 3; ++ch) worst = std::max(worst, std::abs(double(a(x, y)[ch]) - double(b(x, y)[ch])));
  return worst;
}
#if VW_BENCH_HAVE_OPENCV
ImageView<RGB8> from_bgr(cv::Mat const& m) {
  ImageView<RGB8> im(m.cols, m.rows);
  for (int32 y = 0; y < m.rows; ++y)
    for (int32 x = 0; x < m.cols; ++x) {
      auto const* p = m.ptr<unsigned char>(y) + 3 * x;
      im(x, y) = RGB8(p[2], p[1], p[0]);
    }
  return im;
}
#endif

void check_against_opencv(std::vector<Codec> const& cs) {
  for (Codec const& c : cs) {
    bool const lossless = c.name != "jpeg";
    ImageView<RGB8> im;
    read_image(im, input_file(c));
#if VW_BENCH_HAVE_OPENCV
    vw::bench::record_agreement(c.name + "_read vs cv::imread", max_rgb_diff(im, from_bgr(cv::imread(input_file(c), cv::IMREAD_COLOR))), 0);
#else
    vw::bench::record_agreement(c.name + "_read vs cv::imread", lossless ? max_rgb_diff(im, image()) : 0, 0);
#endif
    std::string const ours = file("check_vw_" + c.name + c.ext);
    vw_write(c, ours);
    ImageView<RGB8> back;
    read_image(back, ours);
    double diff = lossless ? max_rgb_diff(back, image()) : 0;
#if VW_BENCH_HAVE_OPENCV
    if (!lossless) {
      std::string const theirs = file("check_cv_" + c.name + c.ext);
      cv::imwrite(theirs, image_bgr(), c.cv_params);
      diff = max_rgb_diff(back, from_bgr(cv::imread(theirs, cv::IMREAD_COLOR)));
    }
#endif
    vw::bench::record_agreement(c.name + "_write vs cv::imwrite", diff, lossless ? 0 : 2);
  }
}

} // namespace

int main(int argc, char** argv) {
  std::vector<Codec> const cs = codecs();
  using Fn = void (*)(benchmark::State&, Codec const&);
  // vw at the default thread count (TIFF blocks are decoded / encoded in parallel) and, for
  // TIFF, at one thread as OpenCV; threads 0 = the default (the core count).
  struct Side { char const* name; Fn read; Fn write; int threads; bool tiff_only; };
  std::vector<Side> sides = {{"vw", read_vw, write_vw, 0, false}, {"vw_1t", read_vw, write_vw, 1, true}};
#if VW_BENCH_HAVE_OPENCV
  sides.push_back({"opencv", read_cv, write_cv, 0, false});
#endif
  for (Codec const& c : cs)
    for (char const* op : {"read", "write"})
      for (Side const& side : sides) {
        if (side.tiff_only && c.ext != ".tif") continue;
        Fn fn = std::string(op) == "read" ? side.read : side.write;
        std::string const name = c.name + "_" + op + "/" + side.name;
        int const threads = side.threads;
        std::string const key = c.name + "_" + op + (std::string(op) == "read" ? " vs cv::imread" : " vs cv::imwrite");
        vw::bench::register_timed(name, vw::bench::checked(key, [fn, &c, threads](benchmark::State& s) {
          vw_settings().set_default_num_threads(threads);
          fn(s, c);
        }));
      }
  auto prepare = [&cs] {
    image();
    for (Codec const& c : cs) input_file(c);  // written before any timing
    check_against_opencv(cs);
  };
  return vw::bench::run_main(argc, argv, prepare, [&cs](vw::bench::RatioReporter const& rep) {
    std::printf("\n%-32s %9s %9s %8s %8s   %s\n", "ratio = vw / opencv", "vw_ms", "cv_ms", "median",
                "fastest", "goal");
    for (Codec const& c : cs)
      for (char const* op : {"read", "write"})
        for (char const* side : {"vw", "vw_1t"}) {
          std::string const base = c.name + "_" + op;
          std::string const ours = base + "/" + side;
          if (auto const r = rep.ratio(ours, base + "/opencv"); r.ok())
            std::printf("%-32s %9.1f %9.1f %8.3f %8.3f   <= 1.05\n", ours.c_str(), r.num, r.den, r.median, r.fastest);
        }
#if !VW_BENCH_HAVE_TIFF
    std::printf("(no TIFF driver in this build: the TIFF cases were left out)\n");
#endif
    std::error_code ec;
    if (std::getenv("VW_BENCH_KEEP")) std::printf("files kept in %s\n", work_dir().c_str());
    else fs::remove_all(work_dir(), ec);
  });
}
