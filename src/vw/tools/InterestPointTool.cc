#include "InterestPointTool.h"

#include <vw/Core/Exception.h>
#include <vw/Core/Settings.h>
#include <vw/Core/ThreadPool.h>
#include <vw/FileIO/DiskImageResource.h>
#include <vw/FileIO/DiskImageView.h>
#include <vw/FileIO/ReadWrite.h>
#include <vw/Image/Manipulation.h>
#include <vw/Image/PerPixelViews.h>
#include <vw/Image/PixelMask.h>
#include <vw/Image/Rasterize.h>
#include <vw/InterestPoint/Descriptor.h>
#include <vw/InterestPoint/Detector.h>
#include <vw/InterestPoint/FastDoG.h>
#include <vw/InterestPoint/Interest.h>
#include <vw/InterestPoint/Threshold.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <mutex>

namespace po = boost::program_options;

namespace vw::tools {

void add_ipfind_options(po::options_description& options, IpFindSettings& s) {
  options.add_options()
    ("num-threads", po::value(&s.num_threads)->default_value(0),
     "Set the number of threads for interest point detection. Setting the num threads to zero "
     "causes ipfind to use the visionworkbench default number of threads.")
    ("tile-size,t", po::value(&s.tile_size)->default_value(2048),
     "Specify the tile size for processing interest points. (Useful when working with large images).")
    ("interest-operator", po::value(&s.interest_operator)->default_value("LoG"),
     "Choose an interest point metric from [LoG, Harris, FastDoG].")
    ("log-threshold", po::value(&s.log_threshold)->default_value(0.03, "0.03"),
     "Sets the threshold for the Laplacian of Gaussian interest operator.")
    ("harris-threshold", po::value(&s.harris_threshold)->default_value(1e-5, "1e-5"),
     "Sets the threshold for the Harris interest operator.")
    ("max-points", po::value(&s.max_points)->default_value(0),
     "Sets the maximum number of interest points you want returned. The most \"interesting\" "
     "points are selected (0: all).")
    ("single-scale", po::bool_switch(&s.single_scale),
     "Turn off scale-invariant interest point detection. This option only searches for interest "
     "points in the first octave of the scale space. This means faster operation at a cost of quality.")
    ("descriptor-generator", po::value(&s.descriptor_generator)->default_value("patch"),
     "Choose a descriptor generator from [patch, pca, sift, gradient].");
}

void validate(IpFindSettings const& s) {
  if (s.interest_operator != "LoG" && s.interest_operator != "Harris" && s.interest_operator != "FastDoG")
    vw_throw(ArgumentErr() << "unknown --interest-operator \"" << s.interest_operator << "\" (LoG, Harris, FastDoG)");
  if (s.descriptor_generator != "patch" && s.descriptor_generator != "pca" && s.descriptor_generator != "sift" &&
      s.descriptor_generator != "gradient")
    vw_throw(ArgumentErr() << "unknown --descriptor-generator \"" << s.descriptor_generator
                           << "\" (patch, pca, sift, gradient)");
  if (s.tile_size < 64) vw_throw(ArgumentErr() << "--tile-size must be at least 64, not " << s.tile_size);
  if (s.max_points < 0) vw_throw(ArgumentErr() << "--max-points must not be negative, not " << s.max_points);
  if (s.num_threads < 0) vw_throw(ArgumentErr() << "--num-threads must not be negative, not " << s.num_threads);
  if (!(s.log_threshold >= 0)) vw_throw(ArgumentErr() << "--log-threshold must not be negative");
  if (!(s.harris_threshold >= 0)) vw_throw(ArgumentErr() << "--harris-threshold must not be negative");
}

namespace {

using MaskedGray = PixelMask<PixelGray<float>>;

/// Maps valid values from [lo, lo + 1/scale] to [0, 1]; invalid and non-finite pixels are 0.
struct Normalize {
  float lo, scale;
  float operator()(MaskedGray const& p) const {
    float const v = p.child().v();
    return is_valid(p) && std::isfinite(v) ? (v - lo) * scale : 0.0f;
  }
};

/// An image file as gray values normalized to [0, 1] (lazy), with where it is valid.
class NormalizedImage {
public:
  NormalizedImage(std::string const& file, int tile_size) : m_masked(file) {
    auto resource = DiskImageResource::open(file);
    PixelFormatEnum const format = resource->pixel_format();
    m_has_mask = resource->has_nodata_read() || format == VW_PIXEL_GRAYA || format == VW_PIXEL_RGBA;
    find_range(tile_size);
  }
  auto view() const { return per_pixel_filter(m_masked, Normalize{m_lo, m_scale}); }
  DiskImageView<MaskedGray> const& masked() const { return m_masked; }
  bool has_mask() const { return m_has_mask; }
  bool flat() const { return m_scale == 0; }
  int32 cols() const { return m_masked.cols(); }
  int32 rows() const { return m_masked.rows(); }

private:
  // The valid finite values' range, a tile at a time (in parallel) to stay in bounded memory.
  void find_range(int tile_size) {
    BlockGrid grid(cols(), rows(), Vector2i(tile_size, tile_size));
    std::mutex lock;
    float lo = std::numeric_limits<float>::infinity(), hi = -lo;
    parallel_for(grid.size(), [&](std::size_t k) {
      ImageView<MaskedGray> tile = crop(m_masked, grid.bbox(k));
      float tlo = std::numeric_limits<float>::infinity(), thi = -tlo;
      for (int32 y = 0; y < tile.rows(); ++y)
        for (int32 x = 0; x < tile.cols(); ++x) {
          MaskedGray const& p = tile(x, y);
          float const v = p.child().v();
          if (is_valid(p) && std::isfinite(v)) tlo = std::min(tlo, v), thi = std::max(thi, v);
        }
      std::lock_guard guard(lock);
      lo = std::min(lo, tlo), hi = std::max(hi, thi);
    });
    m_lo = hi > lo ? lo : 0.0f;
    m_scale = hi > lo ? 1.0f / (hi - lo) : 0.0f;
  }

  DiskImageView<MaskedGray> m_masked;
  bool m_has_mask = false;
  float m_lo = 0, m_scale = 0;
};

/// Runs a detector that is parallel within an image on one tile at a time: running tiles at
/// once as well gains no speed and holds a scale space per tile (FastDoG's is about 1 GB for
/// a 2048 px tile, its octave 0 being upsampled).
class OneTileAtATime : public ip::InterestPointDetector<float> {
public:
  explicit OneTileAtATime(ip::InterestPointDetector<float>& detector) : m_detector(detector) {}
  std::vector<ip::InterestPoint> process_image(ImageView<float> const& image) override {
    return m_detector.process_image(image);
  }
  int tile_margin() const override { return m_detector.tile_margin(); }
  bool concurrent() const override { return false; }

private:
  ip::InterestPointDetector<float>& m_detector;
};

/// The points of the image, with descriptors when the detector makes them itself.
std::vector<ip::InterestPoint> detect(NormalizedImage const& image, IpFindSettings const& s,
                                      ProgressCallback const& progress) {
  unsigned const tile = unsigned(s.tile_size);
  if (s.interest_operator == "FastDoG") {
    ip::FastDoGParams params;
    params.describe = s.descriptor_generator == "gradient";
    params.tile_size = std::numeric_limits<int>::max();  // interest_points does the tiling
    if (s.single_scale) params.space.max_octaves = 1;
    ip::FastDoGDetector detector(params);
    OneTileAtATime serial(detector);
    return ip::interest_points(image.view(), &serial, tile, progress);
  }
  int const octaves = s.single_scale ? 1 : 3;
  ip::InterestThreshold<float> threshold(float(s.interest_operator == "LoG" ? s.log_threshold : s.harris_threshold));
  if (s.interest_operator == "Harris") {
    ip::HarrisInterest<float> harris;
    ip::ScaledInterestPointDetector<float> detector(&harris, &threshold, 5, octaves);
    return ip::interest_points(image.view(), &detector, tile, progress);
  }
  ip::LoGInterest<float> log;
  ip::ScaledInterestPointDetector<float> detector(&log, &threshold, 5, octaves);
  return ip::interest_points(image.view(), &detector, tile, progress);
}

/// The points whose support touches no invalid pixel, checked tile by tile.
std::vector<ip::InterestPoint> drop_points_near_invalid(std::vector<ip::InterestPoint> points,
                                                        NormalizedImage const& image, int tile_size) {
  if (!image.has_mask() || points.empty()) return points;
  auto radius = [](ip::InterestPoint const& p) { return int32(std::ceil(2 * p.scale)) + 1; };
  BlockGrid grid(image.cols(), image.rows(), Vector2i(tile_size, tile_size));
  std::vector<std::vector<std::size_t>> in_tile(grid.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    int32 const x = std::clamp(points[i].ix, 0, image.cols() - 1), y = std::clamp(points[i].iy, 0, image.rows() - 1);
    in_tile[grid.index(grid.block_col(x), grid.block_row(y))].push_back(i);
  }
  std::vector<char> keep(points.size(), 1);
  parallel_for(grid.size(), [&](std::size_t k) {
    if (in_tile[k].empty()) return;
    int32 margin = 0;
    for (std::size_t i : in_tile[k]) margin = std::max(margin, radius(points[i]));
    BBox2i box = grid.bbox(k);
    box.expand(margin);
    box.crop(BBox2i(0, 0, image.cols(), image.rows()));
    ImageView<MaskedGray> tile = crop(image.masked(), box);
    for (std::size_t i : in_tile[k]) {
      int32 const r = radius(points[i]);
      int32 const cx = points[i].ix - box.min().x(), cy = points[i].iy - box.min().y();
      for (int32 y = std::max(0, cy - r); y <= std::min(tile.rows() - 1, cy + r) && keep[i]; ++y)
        for (int32 x = std::max(0, cx - r); x <= std::min(tile.cols() - 1, cx + r); ++x)
          if (!is_valid(tile(x, y))) { keep[i] = 0; break; }
    }
  });
  std::vector<ip::InterestPoint> kept;
  for (std::size_t i = 0; i < points.size(); ++i)
    if (keep[i]) kept.push_back(std::move(points[i]));
  return kept;
}

/// Describes the points tile by tile: each tile is read with a margin that holds the support
/// of its points' descriptors, so the result is the same as on the whole image.
/// `support` is the radius the generator reads around a point, in units of its scale.
template <class GeneratorT>
void describe_in_tiles(std::vector<ip::InterestPoint>& points, NormalizedImage const& image, int tile_size,
                       GeneratorT const& generator, double support, ProgressCallback const& progress) {
  BlockGrid grid(image.cols(), image.rows(), Vector2i(tile_size, tile_size));
  std::vector<std::vector<std::size_t>> in_tile(grid.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    int32 const x = std::clamp(points[i].ix, 0, image.cols() - 1), y = std::clamp(points[i].iy, 0, image.rows() - 1);
    in_tile[grid.index(grid.block_col(x), grid.block_row(y))].push_back(i);
  }
  auto normalized = image.view();
  parallel_for(grid.size(), [&](std::size_t k) {
    if (in_tile[k].empty()) return;
    float max_scale = 0;
    for (std::size_t i : in_tile[k]) max_scale = std::max(max_scale, points[i].scale);
    BBox2i box = grid.bbox(k);
    box.expand(int32(std::ceil(support * max_scale)) + 2);
    box.crop(BBox2i(0, 0, image.cols(), image.rows()));
    ImageView<float> tile = crop(normalized, box);
    std::vector<ip::InterestPoint> local;
    local.reserve(in_tile[k].size());
    for (std::size_t i : in_tile[k]) {
      ip::InterestPoint p = points[i];
      p.x -= float(box.min().x()), p.y -= float(box.min().y());
      p.ix -= box.min().x(), p.iy -= box.min().y();
      local.push_back(p);
    }
    ip::generate_descriptors(local, tile, generator);
    for (std::size_t j = 0; j < local.size(); ++j) points[in_tile[k][j]].descriptor = std::move(local[j].descriptor);
  }, progress);
}

/// Gives the points their descriptors (unless the detector did).
void describe(std::vector<ip::InterestPoint>& points, NormalizedImage const& image, IpFindSettings const& s,
              ProgressCallback const& progress) {
  // The radius each generator reads, in scales: the patch's 41 x 41 grid, rotated; the
  // gradient histograms' 4 x 4 cells of 3 scales, rotated, plus the gradients' pixel.
  double const patch_support = 20 * M_SQRT2, sift_support = 6 * M_SQRT2 + 1;
  if (s.descriptor_generator == "patch") {
    describe_in_tiles(points, image, s.tile_size, ip::PatchDescriptor<float>(), patch_support, progress);
  } else if (s.descriptor_generator == "pca") {
    describe_in_tiles(points, image, s.tile_size, ip::PCADescriptor<float>(), patch_support, progress);
  } else if (s.descriptor_generator == "sift") {
    describe_in_tiles(points, image, s.tile_size, ip::SIFT_Descriptor<float>(), sift_support, progress);
  } else if (s.interest_operator != "FastDoG") {  // "gradient" from another detector's points
    describe_in_tiles(points, image, s.tile_size, ip::GradientHistogramDescriptor(), sift_support, progress);
  }
}

// ---- Debug drawings ---------------------------------------------------------------------

using RGB8 = PixelRGB<uint8>;
constexpr int32 debug_max_side = 4096;

/// The whole factor that brings the larger side to at most debug_max_side.
int32 reduction(int32 cols, int32 rows) {
  return std::max<int32>(1, (std::max(cols, rows) + debug_max_side - 1) / debug_max_side);
}

/// The image reduced by `factor`, as 8-bit RGB gray, pasted at column `x0` of `canvas`.
void paste_reduced(ImageView<RGB8>& canvas, int32 x0, NormalizedImage const& image, int32 factor) {
  ImageView<float> small = subsample(image.view(), factor);
  for (int32 y = 0; y < small.rows(); ++y)
    for (int32 x = 0; x < small.cols(); ++x) {
      uint8 const v = uint8(std::clamp(small(x, y), 0.0f, 1.0f) * 255.0f + 0.5f);
      canvas(x0 + x, y) = RGB8(v, v, v);
    }
}

void plot(ImageView<RGB8>& canvas, int32 x, int32 y, RGB8 color) {
  if (x >= 0 && y >= 0 && x < canvas.cols() && y < canvas.rows()) canvas(x, y) = color;
}

void draw_circle(ImageView<RGB8>& canvas, double cx, double cy, double r, RGB8 color) {
  int const steps = std::max(16, int(8 * r));
  for (int k = 0; k < steps; ++k) {
    double const a = 2 * M_PI * k / steps;
    plot(canvas, int32(std::lround(cx + r * std::cos(a))), int32(std::lround(cy + r * std::sin(a))), color);
  }
}

void draw_line(ImageView<RGB8>& canvas, double x0, double y0, double x1, double y1, RGB8 color) {
  int const steps = int(std::max(std::abs(x1 - x0), std::abs(y1 - y0))) + 1;
  for (int k = 0; k <= steps; ++k) {
    double const t = double(k) / steps;
    plot(canvas, int32(std::lround(x0 + t * (x1 - x0))), int32(std::lround(y0 + t * (y1 - y0))), color);
  }
}

} // namespace

void write_points_image(std::string const& output, std::string const& image_file,
                        std::vector<ip::InterestPoint> const& points) {
  NormalizedImage image(image_file, 2048);
  int32 const f = reduction(image.cols(), image.rows());
  ImageView<RGB8> canvas((image.cols() + f - 1) / f, (image.rows() + f - 1) / f);
  paste_reduced(canvas, 0, image, f);
  for (ip::InterestPoint const& p : points)
    draw_circle(canvas, p.x / f, p.y / f, std::max(1.0, 2.0 * p.scale / f),
                p.polarity ? RGB8(255, 0, 0) : RGB8(0, 255, 255));
  write_image(output, canvas);
}

void write_matches_image(std::string const& output, std::string const& image1, std::string const& image2,
                         std::vector<ip::InterestPoint> const& matched1,
                         std::vector<ip::InterestPoint> const& matched2) {
  NormalizedImage a(image1, 2048), b(image2, 2048);
  int32 const f = reduction(a.cols() + b.cols(), std::max(a.rows(), b.rows()));
  int32 const wa = (a.cols() + f - 1) / f;
  ImageView<RGB8> canvas(wa + (b.cols() + f - 1) / f, (std::max(a.rows(), b.rows()) + f - 1) / f);
  paste_reduced(canvas, 0, a, f);
  paste_reduced(canvas, wa, b, f);
  static RGB8 const palette[] = {{255, 0, 0}, {0, 255, 0}, {0, 128, 255}, {255, 255, 0}, {255, 0, 255}, {0, 255, 255}};
  for (std::size_t k = 0; k < matched1.size() && k < matched2.size(); ++k) {
    RGB8 const c = palette[k % std::size(palette)];
    double const x1 = matched1[k].x / f, y1 = matched1[k].y / f, x2 = wa + matched2[k].x / f, y2 = matched2[k].y / f;
    draw_circle(canvas, x1, y1, 3, c);
    draw_circle(canvas, x2, y2, 3, c);
    draw_line(canvas, x1, y1, x2, y2, c);
  }
  write_image(output, canvas);
}

std::vector<ip::InterestPoint> find_interest_points(std::string const& image_file, IpFindSettings const& s,
                                                    ProgressCallback const& progress) {
  validate(s);
  if (s.num_threads > 0) vw_settings().set_default_num_threads(s.num_threads);
  NormalizedImage image(image_file, s.tile_size);
  if (image.flat()) return {};  // a constant image has no features

  SubProgressCallback detect_progress(progress, 0.0, 0.7), describe_progress(progress, 0.7, 1.0);
  std::vector<ip::InterestPoint> points = detect(image, s, detect_progress);
  points = drop_points_near_invalid(std::move(points), image, s.tile_size);
  std::stable_sort(points.begin(), points.end());  // most interesting first
  if (s.max_points > 0 && points.size() > std::size_t(s.max_points)) points.resize(std::size_t(s.max_points));
  describe(points, image, s, describe_progress);
  progress.report_finished();
  return points;
}

} // namespace vw::tools
