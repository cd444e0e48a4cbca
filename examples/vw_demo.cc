// The demo that `scripts/setup.sh demo` runs: a tour of what the library does so far, with
// timings. It grows with every module. Its one optional argument is the folder of real
// images (default: the one scripts/setup.sh fills).
#include <vw/Camera.h>
#include <vw/Core.h>
#include <vw/FileIO.h>
#include <vw/Image.h>
#include <vw/InterestPoint.h>
#include <vw/Math.h>
#include <vw/Math/Geometry.h>
#include <vw/Math/RANSAC.h>
#include <vw/Stereo.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// A cache generator standing for an expensive block of data (later: an image tile read
// from disk). Generating it costs a computation; the cache keeps at most a few in memory.
struct BlockGenerator {
  using value_type = std::vector<double>;
  int index;
  std::size_t size() const { return 1 << 20; }  // bytes
  std::shared_ptr<value_type> generate() const {
    auto block = std::make_shared<value_type>(size() / sizeof(double));
    for (std::size_t i = 0; i < block->size(); ++i) (*block)[i] = std::sin(index + i * 1e-3);
    return block;
  }
};

void demo_settings() {
  vw::vw_out() << "Vision Workbench " << VW_VERSION_STRING << " demo\n";
  vw::vw_out() << "  settings from " << vw::vw_settings().config_file()
               << ": threads = " << vw::Thread::default_num_threads()
               << ", system cache = " << vw::vw_settings().system_cache_size() / (1 << 20)
               << " MB\n";
}

void demo_math() {
  auto start = Clock::now();
  // Fit a plane z = a x + b y + c to noisy samples by least squares (LAPACK underneath).
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.01);
  int const n = 2000;
  vw::Matrix<double> A(n, 3);
  vw::Vector<double> z(n);
  for (int i = 0; i < n; ++i) {
    double x = (i % 50) * 0.1, y = (i / 50) * 0.1;
    A(i, 0) = x; A(i, 1) = y; A(i, 2) = 1;
    z(i) = 0.5 * x - 2.0 * y + 3.0 + noise(rng);
  }
  vw::Vector<double> plane = vw::math::least_squares(A, z);
  vw::Vector<double> singular_values;
  vw::math::svd(A, singular_values);

  // Rotate a vector and check the rotation is orthonormal.
  double const t = 0.3;
  vw::Matrix3x3 R;
  R(0, 0) = std::cos(t); R(0, 1) = -std::sin(t); R(1, 0) = std::sin(t); R(1, 1) = std::cos(t);
  R(2, 2) = 1;
  vw::Vector3 v(1, 2, 3);
  vw::Vector3 rotated = R * v;
  vw::Matrix3x3 identity;
  identity.set_identity();
  vw::vw_out() << "Math (" << std::fixed << std::setprecision(2) << ms_since(start) << " ms)\n"
               << std::setprecision(4)
               << "  least-squares plane through " << n << " noisy points: " << plane
               << " (true [3](0.5,-2,3))\n"
               << "  singular values of the design matrix: " << singular_values << "\n"
               << "  R * " << v << " = " << rotated << ", |R v| - |v| = "
               << vw::math::norm_2(rotated) - vw::math::norm_2(v)
               << ", |R^T R - I| = " << vw::math::norm_frobenius(vw::math::transpose(R) * R - identity)
               << "\n";
}

void demo_parallel() {
  std::size_t const count = 64;
  std::vector<double> partial(count);
  auto start = Clock::now();
  vw::TerminalProgressCallback progress("console", "  parallel_for: ");
  vw::parallel_for(count, [&](std::size_t i) {
    double s = 0;
    for (int k = 0; k < 400000; ++k) s += std::sqrt(double(i * 400000 + k));
    partial[i] = s;
  }, progress);
  double total = 0;
  for (double p : partial) total += p;
  vw::vw_out() << "Threads: " << count << " tasks on " << vw::Thread::default_num_threads()
               << " threads in " << std::fixed << std::setprecision(1) << ms_since(start)
               << " ms, sum of square roots = " << std::setprecision(6) << std::scientific
               << total << std::defaultfloat << "\n";
}

void demo_cache() {
  vw::Cache cache(4 << 20);  // room for four 1 MB blocks
  std::vector<vw::Cache::Handle<BlockGenerator>> blocks;
  for (int i = 0; i < 8; ++i) blocks.push_back(cache.insert(BlockGenerator{i}));
  auto start = Clock::now();
  double checksum = 0;
  for (int pass = 0; pass < 3; ++pass)
    for (int i : {0, 1, 2, 3, 0, 1, 2, 3, 4, 5, 0, 1}) {
      std::shared_ptr<std::vector<double>> block = blocks[i].get();  // one access
      checksum += block->front() + block->back();
    }
  vw::vw_out() << "Cache: 36 accesses to 8 blocks of 1 MB through a 4 MB cache in "
               << std::fixed << std::setprecision(2) << ms_since(start) << " ms: "
               << cache.hits() << " hits, " << cache.misses() << " generations, "
               << cache.evictions() << " evictions, " << cache.size() / (1 << 20)
               << " MB held (checksum " << std::setprecision(3) << checksum << ")\n";
}

// A generated 4096x4096 colour image, then one
// lazy pipeline rasterized once: crop, rotate, image math, gray conversion, threshold.
void demo_images() {
  using vw::int32;
  int32 const n = 4096;
  auto start = Clock::now();
  vw::ImageView<vw::PixelRGB<float>> image(n, n);
  vw::parallel_for(std::size_t(n), [&](std::size_t y) {
    for (int32 x = 0; x < n; ++x)
      image(x, int32(y)) = vw::PixelRGB<float>(0.5f + 0.5f * std::sin(x * 0.01f),
                                               0.5f + 0.5f * std::cos(int32(y) * 0.013f),
                                               float(x + int32(y)) / float(2 * n));
  });
  double const make_ms = ms_since(start);

  start = Clock::now();
  vw::ImageView<vw::PixelRGB<float>> background(n, n);
  for (int frame = 0; frame < 4; ++frame) background += 0.25f * (image - background);
  double const iir_ms = ms_since(start);

  start = Clock::now();
  auto pipeline = vw::threshold(
      vw::weighted_rgb_to_gray(vw::rotate_90_cw(vw::crop(abs(image - background) * 4.0f, 512, 512, 2048, 1024))),
      0.25f);
  double const build_us = ms_since(start) * 1000;
  start = Clock::now();
  vw::ImageView<vw::PixelGray<float>> mask = pipeline;
  double const raster_ms = ms_since(start);
  std::size_t on = 0;
  for (auto const& p : mask) on += p.v() > 0;
  start = Clock::now();
  vw::write_image("vw_demo_mask.png", vw::channel_cast_rescale<vw::uint8>(mask));
  vw::write_image("vw_demo_input.png",
                  vw::channel_cast_rescale<vw::uint8>(vw::subsample(image, 4)));
  double const write_ms = ms_since(start);

  vw::vw_out() << "Images: made a " << n << "x" << n << " RGB float image in " << std::fixed
               << std::setprecision(1) << make_ms << " ms; 4 in-place IIR background updates "
               << "(background += 0.25 * (image - background)) in " << iir_ms << " ms\n"
               << "  threshold(gray(rotate_90_cw(crop(|image - background| * 4)))) built in "
               << build_us << " us, rasterized (" << mask.cols() << "x" << mask.rows()
               << ") in " << raster_ms << " ms: " << on << " pixels above 0.25\n"
               << "  wrote vw_demo_mask.png and vw_demo_input.png (1024x1024) in " << write_ms
               << " ms\n";
}

// A real photograph from a Debian package (scripts/setup.sh fetches them): read lazily
// through DiskImageView, a lazy expression streamed block by block into a tiled,
// deflate-compressed TIFF, read back and checked, then converted file to file into a PNG.
void demo_files(std::string const& data_dir) {
  std::string const photo = data_dir + "/opencv/fruits.jpg";
  if (!std::filesystem::exists(photo)) {
    vw::vw_out() << "Files: skipped, no photograph at " << photo << " (scripts/setup.sh fetches it)\n";
    return;
  }
  auto start = Clock::now();
  vw::DiskImageView<vw::PixelRGB<float>> input(photo);
  auto const expression = 0.5f * input + 0.25f;
  vw::ImageWriteOptions tiled_deflate;
  tiled_deflate.tiled = true;
  tiled_deflate.block_size = vw::Vector2i(64, 64);
  tiled_deflate.compression = "deflate";
  vw::write_image("vw_demo_photo.tif", vw::channel_cast_rescale<vw::uint8>(expression), tiled_deflate);
  double const write_ms = ms_since(start);

  start = Clock::now();
  vw::DiskImageView<vw::PixelRGB<float>> written("vw_demo_photo.tif");
  vw::ImageView<vw::PixelRGB<float>> expected = expression;
  float worst = 0;
  for (vw::int32 y = 0; y < written.rows(); ++y)
    for (vw::int32 x = 0; x < written.cols(); ++x)
      for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(written(x, y)[c] - expected(x, y)[c]));
  double const check_ms = ms_since(start);

  start = Clock::now();
  auto tif = vw::DiskImageResource::open("vw_demo_photo.tif");
  auto png = vw::DiskImageResource::create("vw_demo_photo.png", tif->format());
  vw::copy_resource(*png, *tif);
  double const copy_ms = ms_since(start);

  vw::vw_out() << "Files: " << photo << " (" << input.cols() << "x" << input.rows() << " JPEG)\n"
               << "  0.5 * image + 0.25 streamed into vw_demo_photo.tif (tiled 64x64, deflate, "
               << tif->native_block_size().x() << "x" << tif->native_block_size().y() << " blocks) in "
               << std::fixed << std::setprecision(1) << write_ms << " ms\n"
               << "  read back through DiskImageView in " << check_ms << " ms: largest difference "
               << std::setprecision(4) << worst << " (uint8 rounding is 0.002)\n"
               << "  converted to vw_demo_photo.png with copy_resource in " << std::setprecision(1)
               << copy_ms << " ms\n";
}

// The chessboard photograph of opencv-doc with the calibration its package ships
// (examples/data/left_intrinsics.yml, 640x480): the lens distortion removed by resampling to
// the best-fit distortion-free camera; then a Bayer mosaic of a colour photo demosaiced, and
// the exposure data of a camera JPEG.
void demo_camera(std::string const& data_dir) {
  using namespace vw::camera;
  std::string const board = data_dir + "/opencv/left01.jpg";
  if (!std::filesystem::exists(board)) {
    vw::vw_out() << "Camera: skipped, no photograph at " << board << " (scripts/setup.sh fetches it)\n";
    return;
  }
  vw::Vector<double> k(5);
  double const coefficients[5] = {-0.26637260909660682, -0.038588898922304653, 0.0017831947042852964,
                                  -0.00028122100441115472, 0.23839153080878486};
  for (int i = 0; i < 5; ++i) k(i) = coefficients[i];
  vw::Matrix3x3 identity;
  identity.set_identity();
  PinholeModel const lens(vw::Vector3(), identity, 535.91573396163199, 535.91573396163199,
                          342.28315473308373, 235.57082909788173, vw::Vector3(1, 0, 0),
                          vw::Vector3(0, 1, 0), vw::Vector3(0, 0, 1), TsaiLensDistortion(k));
  vw::ImageView<vw::PixelGray<float>> photo;
  vw::read_image(photo, board);
  auto start = Clock::now();
  double residual = 0;
  PinholeModel const ideal = linearize_camera(lens, photo.cols(), photo.rows(), &residual);
  vw::ImageView<vw::PixelGray<float>> undistorted =
      camera_transform(photo, lens, ideal, vw::ConstantEdgeExtension(), vw::BicubicInterpolation());
  double const undistort_ms = ms_since(start);
  vw::write_image("vw_demo_undistorted.png", vw::channel_cast_rescale<vw::uint8>(vw::clamp(undistorted, 0.0f, 1.0f)));
  CAHVModel const cahv(ideal);
  vw::vw_out() << "Camera: " << board << " (" << photo.cols() << "x" << photo.rows() << ") undistorted in "
               << std::fixed << std::setprecision(1) << undistort_ms << " ms into vw_demo_undistorted.png\n"
               << "  best-fit distortion-free camera: f = " << ideal.focal_length()(0) << " px (lens "
               << lens.focal_length()(0) << "), centre (" << ideal.point_offset()(0) << ", "
               << ideal.point_offset()(1) << "), largest fit residual " << residual << " px\n"
               << "  as a CAHV model: hs = " << cahv.hs() << ", hc = " << cahv.hc() << "\n";

  std::string const colour = data_dir + "/opencv/fruits.jpg";
  if (std::filesystem::exists(colour)) {
    vw::ImageView<vw::PixelRGB<vw::uint8>> rgb;
    vw::read_image(rgb, colour);
    vw::ImageView<vw::uint8> mosaic(rgb.cols(), rgb.rows());  // RGGB: what a raw sensor records
    for (vw::int32 y = 0; y < rgb.rows(); ++y)
      for (vw::int32 x = 0; x < rgb.cols(); ++x)
        mosaic(x, y) = rgb(x, y)[(y % 2) + (x % 2)];
    start = Clock::now();
    vw::ImageView<vw::PixelRGB<vw::uint8>> demosaiced = inverse_bayer_filter(mosaic, BayerPattern::RGGB);
    double const bayer_ms = ms_since(start);
    double squared = 0;
    for (vw::int32 y = 0; y < rgb.rows(); ++y)
      for (vw::int32 x = 0; x < rgb.cols(); ++x)
        for (int c = 0; c < 3; ++c) {
          double const d = double(demosaiced(x, y)[c]) - double(rgb(x, y)[c]);
          squared += d * d;
        }
    double const psnr = 10 * std::log10(255.0 * 255.0 / (squared / (3.0 * rgb.cols() * rgb.rows())));
    vw::vw_out() << "  " << colour << " mosaiced (RGGB) and demosaiced in " << std::fixed << std::setprecision(1)
                 << bayer_ms << " ms: PSNR " << psnr << " dB against the original\n";
  }

  std::string const camera_jpeg = data_dir + "/opencv/board.jpg";
  ExifView exif;
  if (std::filesystem::exists(camera_jpeg) && exif.load_exif(camera_jpeg)) {
    vw::vw_out() << "  EXIF of " << camera_jpeg << ": " << exif.get_make() << " " << exif.get_model();
    try {
      vw::vw_out() << std::fixed << ", f/" << std::setprecision(1) << exif.get_f_number() << ", 1/"
                   << std::setprecision(0) << 1 / exif.get_exposure_time() << " s, ISO "
                   << exif.get_iso() << ", APEX brightness " << std::setprecision(2)
                   << exif.get_brightness_value();
    } catch (vw::NotFoundErr const& e) {
      vw::vw_out() << " (" << e.what() << ")";
    }
    vw::vw_out() << "\n";
  }
}

/// The 3x3 matrix of an OpenCV FileStorage XML file (the nine numbers of its <data>).
vw::Matrix<double> read_opencv_matrix(std::string const& file) {
  std::ifstream in(file);
  std::string const text((std::istreambuf_iterator<char>(in)), {});
  std::size_t const at = text.find("<data>");
  if (at == std::string::npos) vw_throw(vw::IOErr() << file << ": no <data> element");
  std::istringstream numbers(text.substr(at + 6));
  vw::Matrix<double> H(3, 3);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (!(numbers >> H(i, j))) vw_throw(vw::IOErr() << file << ": fewer than 9 numbers in <data>");
  return H;
}

// Aligns two photographs of a wall from 40 degrees apart (opencv-doc's graf1 and graf3):
// points and descriptors, matches, a RANSAC homography, and its error against the true one.
void demo_interest_points(std::string const& data_dir) {
  using namespace vw::ip;
  std::string const file1 = data_dir + "/opencv/graf1.png", file2 = data_dir + "/opencv/graf3.png",
                    truth_file = data_dir + "/opencv/H1to3p.xml";
  if (!std::filesystem::exists(file1) || !std::filesystem::exists(truth_file)) {
    vw::vw_out() << "Interest points: skipped, no graf images in " << data_dir << "/opencv\n";
    return;
  }
  vw::ImageView<vw::PixelGray<float>> gray1, gray2;
  vw::read_image(gray1, file1);
  vw::read_image(gray2, file2);
  vw::ImageView<float> image1 = vw::pixel_cast<float>(gray1), image2 = vw::pixel_cast<float>(gray2);

  auto start = Clock::now();
  FastDoGDetector detector;
  std::vector<InterestPoint> points1 = detector.process_image(image1), points2 = detector.process_image(image2);
  double const detect_ms = ms_since(start);
  start = Clock::now();
  std::vector<InterestPoint> matched1, matched2;
  InterestPointMatcherSimple<L2NormMetric, NullConstraint> matcher(0.8);  // brute force: 7x the KD-tree in 128-d
  matcher(points1, points2, matched1, matched2);
  remove_duplicates(matched1, matched2);
  double const match_ms = ms_since(start);
  start = Clock::now();
  std::vector<vw::Vector3> const p1 = iplist_to_vectorlist(matched1), p2 = iplist_to_vectorlist(matched2);
  vw::math::RandomSampleConsensus<vw::math::HomographyFittingFunctor, vw::math::InterestPointErrorMetric> ransac(
      vw::math::HomographyFittingFunctor(), vw::math::InterestPointErrorMetric(), 3.0);
  vw::Matrix<double> const H = ransac(p1, p2);
  std::size_t const inliers = ransac.inlier_indices(H, p1, p2).size();
  double const ransac_ms = ms_since(start);

  vw::Matrix<double> const truth = read_opencv_matrix(truth_file);
  double sum = 0;
  int n = 0;
  for (vw::int32 y = 0; y < image1.rows(); y += 4)
    for (vw::int32 x = 0; x < image1.cols(); x += 4) {
      vw::Vector3 const p(x, y, 1), a = H * p, b = truth * p;
      sum += std::hypot(a[0] / a[2] - b[0] / b[2], a[1] / a[2] - b[1] / b[2]);
      ++n;
    }
  vw::vw_out() << "Interest points: " << file1 << " -> " << file2 << "\n"
               << "  " << points1.size() << " and " << points2.size() << " points with descriptors in "
               << std::fixed << std::setprecision(1) << detect_ms << " ms, " << matched1.size()
               << " matches in " << match_ms << " ms, RANSAC homography with " << inliers
               << " inliers in " << ransac_ms << " ms\n"
               << "  mean distance to the true homography over the image: " << std::setprecision(2)
               << sum / n << " px\n";
}

// A disparity map of opencv-doc's Aloe pair by semi-global matching, scored against its
// ground truth (aloeGT.png: the left image's disparity in pixels, 0 unknown), with a
// coloured preview: blue far, red near, black where no match was kept.
void demo_stereo(std::string const& data_dir) {
  std::string const dir = data_dir + "/opencv/";
  if (!std::filesystem::exists(dir + "aloeL.jpg") || !std::filesystem::exists(dir + "aloeGT.png")) {
    vw::vw_out() << "Stereo: skipped, no Aloe pair in " << dir << "\n";
    return;
  }
  vw::ImageView<vw::PixelGray<float>> left, right;
  vw::ImageView<vw::uint8> truth;
  vw::read_image(left, dir + "aloeL.jpg");
  vw::read_image(right, dir + "aloeR.jpg");
  vw::read_image(truth, dir + "aloeGT.png");
  int const range = 224;  // dx in [-223, 0]: the right image sees each point further left
  auto start = Clock::now();
  vw::ImageView<vw::PixelMask<vw::Vector2f>> const disparity = vw::stereo::semi_global_matching(
      vw::pixel_cast<float>(left), vw::pixel_cast<float>(right), vw::BBox2i(-(range - 1), 0, range - 1, 0));
  double const ms = ms_since(start);

  long scored = 0, valid = 0, bad = 0;
  vw::ImageView<vw::PixelRGB<vw::uint8>> preview(disparity.cols(), disparity.rows());
  for (vw::int32 y = 0; y < disparity.rows(); ++y)
    for (vw::int32 x = 0; x < disparity.cols(); ++x) {
      vw::PixelMask<vw::Vector2f> const d = disparity(x, y);
      if (d.valid()) {
        double const t = std::clamp(-d.child().x() / double(range - 1), 0.0, 1.0);
        preview(x, y) = vw::PixelRGB<vw::uint8>(vw::uint8(255 * t), vw::uint8(255 * (1 - std::abs(2 * t - 1))),
                                                vw::uint8(255 * (1 - t)));
      }
      if (x < range || truth(x, y) == 0) continue;  // scored where the whole range is in view
      ++scored;
      if (!d.valid()) continue;
      ++valid;
      if (std::abs(-d.child().x() - truth(x, y)) > 2) ++bad;
    }
  vw::write_image("vw_demo_aloe_disparity.png", preview);
  vw::vw_out() << "Stereo: Aloe " << disparity.cols() << "x" << disparity.rows() << ", " << range
               << " disparities, semi-global matching in " << std::fixed << std::setprecision(0) << ms << " ms\n"
               << "  against the ground truth: " << std::setprecision(1) << 100.0 * bad / std::max(valid, 1L)
               << " % of the matches off by more than 2 px, " << 100.0 * valid / std::max(scored, 1L)
               << " % of the pixels matched (vw_demo_aloe_disparity.png)\n";
}

} // namespace

int main(int argc, char** argv) {
  try {
    auto start = Clock::now();
    demo_settings();
    demo_math();
    demo_parallel();
    demo_cache();
    demo_images();
    std::string const data_dir = argc > 1 ? argv[1] : VW_EXAMPLE_DATA_DIR;
    demo_files(data_dir);
    demo_camera(data_dir);
    demo_interest_points(data_dir);
    demo_stereo(data_dir);
    vw::vw_out() << "Done in " << std::fixed << std::setprecision(1) << ms_since(start)
                 << " ms\n";
  } catch (vw::Exception const& e) {
    std::cerr << "vw_demo: " << e.name() << ": " << e.what() << "\n";
    return 1;
  }
  return 0;
}
