// correlate [options] --left L --right R (or correlate L R): the dense disparity map from the
// left image to the right one (guide §13.2, chapter 12). Writes <prefix>-D.tif, a float32
// three-channel TIFF (dx, dy, valid) computed and written tile by tile, and the guide's two
// previews <prefix>-x_disparity.png and <prefix>-y_disparity.png. With <left stem>__<right
// stem>.match beside the inputs, the right image is first aligned to the left one by a
// RANSAC homography (written as <prefix>-aligned_right.tif) and the disparities are mapped
// back to the original right image.
#include "ToolCommon.h"

#include <vw/Core/Exception.h>
#include <vw/Core/Log.h>
#include <vw/Core/Progress.h>
#include <vw/Core/Settings.h>
#include <vw/FileIO/DiskImageView.h>
#include <vw/FileIO/ReadWrite.h>
#include <vw/Image/ImageViewRef.h>
#include <vw/Image/MaskViews.h>
#include <vw/Image/PerPixelViews.h>
#include <vw/Image/Transform.h>
#include <vw/Image/TransformFunctors.h>
#include <vw/InterestPoint/InterestData.h>
#include <vw/Math/Geometry.h>
#include <vw/Math/RANSAC.h>
#include <vw/Stereo/Correlate.h>
#include <vw/Stereo/CorrelatorView.h>
#include <vw/Stereo/DisparityMap.h>
#include <vw/Stereo/SemiGlobalMatcher.h>
#include <vw/Stereo/SubpixelView.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace po = boost::program_options;
using namespace vw;

namespace {

using Disparity = PixelMask<Vector2f>;
using Gray = PixelGray<float>;

struct CorrelateSettings {
  std::string left, right, prefix = "disparity", algorithm = "block";
  double slog = 1, log = 0;
  int xoffset = 0, yoffset = 0, xrange = 5, yrange = 5, xkernel = 5, ykernel = 5;
  double lrthresh = 1, csthresh = 1;
  int cost_blur = 1, correlator_type = 0, subpixel_mode = -1, threads = 0;
  bool hsubpix = false, vsubpix = false, affine_subpix = false, reference = false, pyramid = false;
  bool bitimage = false, nonbitimage = false;
  double max_memory_mb = 0;

  BBox2i search() const { return BBox2i(xoffset - xrange, yoffset - yrange, 2 * xrange, 2 * yrange); }
  /// The sub-pixel mode the options ask for: --subpixel-mode, else --affine-subpix (2),
  /// else --hsubpix/--vsubpix (1), else none.
  int subpixel() const {
    if (subpixel_mode >= 0) return subpixel_mode;
    if (affine_subpix) return 2;
    return hsubpix || vsubpix ? 1 : 0;
  }
};

void validate(CorrelateSettings const& s) {
  if (s.left.empty() || s.right.empty())
    vw_throw(ArgumentErr() << "need a left and a right image (--left L --right R, or two positional files)");
  if (s.xrange < 0 || s.yrange < 0)
    vw_throw(ArgumentErr() << "the search range is empty: --xrange and --yrange must be at least 0 (got "
                           << s.xrange << ", " << s.yrange << ")");
  if (s.xkernel < 1 || s.ykernel < 1)
    vw_throw(ArgumentErr() << "--xkernel and --ykernel must be positive (got " << s.xkernel << ", " << s.ykernel << ")");
  if (s.slog < 0 || s.log < 0) vw_throw(ArgumentErr() << "--slog and --log take a sigma of at least 0");
  if (s.cost_blur < 1) vw_throw(ArgumentErr() << "--cost-blur must be at least 1, not " << s.cost_blur);
  stereo::check_correlator_type("--correlator-type", s.correlator_type);
  if (s.algorithm != "block" && s.algorithm != "sgm" && s.algorithm != "mgm")
    vw_throw(ArgumentErr() << "unknown --stereo-algorithm \"" << s.algorithm << "\" (block, sgm, mgm)");
  if (s.subpixel_mode < -1 || s.subpixel_mode > 3)
    vw_throw(ArgumentErr() << "--subpixel-mode must be 0, 1, 2 or 3, not " << s.subpixel_mode);
  if (s.reference && s.pyramid) vw_throw(ArgumentErr() << "--reference and --pyramid exclude each other");
  if (s.bitimage && s.nonbitimage) vw_throw(ArgumentErr() << "--bitimage and --nonbitimage exclude each other");
  if (s.threads < 0) vw_throw(ArgumentErr() << "--threads must be at least 0, not " << s.threads);
  if (s.max_memory_mb < 0) vw_throw(ArgumentErr() << "--max-memory-mb must be at least 0, not " << s.max_memory_mb);
}

/// A uint8 mask (255 valid) of where the image holds data: edge_mask's validity.
template <class V> auto valid_mask(V const& view) {
  return per_pixel_filter(edge_mask(view), [](auto const& p) { return uint8(p.valid() ? 255 : 0); });
}

/// Runs body with the preprocessing filter the options choose: --log > 0 replaces SLoG;
/// both 0 is no filter.
template <class F> auto with_filter(CorrelateSettings const& s, F&& body) {
  if (s.log > 0) return body(stereo::LogStereoPreprocessingFilter(s.log));
  if (s.slog > 0) return body(stereo::SlogStereoPreprocessingFilter(s.slog));
  return body(stereo::NullStereoPreprocessingFilter());
}

/// The integer disparity (and its sub-pixel refinement) of left -> right, lazily.
ImageViewRef<Disparity> disparity_view(CorrelateSettings const& s, ImageViewRef<Gray> const& left,
                                       ImageViewRef<Gray> const& right) {
  ImageViewRef<uint8> const lmask = valid_mask(left), rmask = valid_mask(right);
  return with_filter(s, [&](auto filter) -> ImageViewRef<Disparity> {
    using Filter = decltype(filter);
    ImageViewRef<Disparity> integer;
    if (s.algorithm == "block") {
      stereo::CorrelatorView<Gray, uint8, Filter> view(left, right, lmask, rmask, filter);
      view.set_algorithm(s.reference ? stereo::CorrelatorAlgorithm::REFERENCE
                         : s.pyramid ? stereo::CorrelatorAlgorithm::PYRAMID
                                     : stereo::CorrelatorAlgorithm::OPTIMIZED);
      view.set_search_range(s.search());
      view.set_kernel_size(Vector2i(s.xkernel, s.ykernel));
      view.set_correlator_options(s.cost_blur, CorrelatorType(s.correlator_type));
      view.set_cross_corr_threshold(float(s.lrthresh));
      view.set_corr_score_threshold(float(s.csthresh));
      if (s.bitimage || s.nonbitimage) view.set_bit_image(s.bitimage ? stereo::BitImageMode::On : stereo::BitImageMode::Off);
      integer = view;
    } else {
      stereo::SemiGlobalOptions options;
      options.mgm = s.algorithm == "mgm";
      options.lr_threshold = s.lrthresh < 0 ? -1 : int(std::lround(s.lrthresh));
      if (s.max_memory_mb > 0) options.max_memory_mb = s.max_memory_mb;
      integer = stereo::semi_global_view(left, right, lmask, rmask, s.search(), options);
    }
    int const mode = s.subpixel();
    if (mode == 0) return integer;
    bool const h = mode != 1 || s.hsubpix || !s.vsubpix, v = mode != 1 || s.vsubpix || !s.hsubpix;
    // SLoG's 0/1 images have no sub-pixel slope to fit: refine on the LoG of the same sigma.
    if constexpr (Filter::is_binary)
      return stereo::SubpixelView<stereo::LogStereoPreprocessingFilter>(integer, left, right, s.xkernel, s.ykernel, h,
                                                                        v, mode, stereo::LogStereoPreprocessingFilter(filter.sigma));
    else
      return stereo::SubpixelView<Filter>(integer, left, right, s.xkernel, s.ykernel, h, v, mode, filter);
  });
}

/// The homography taking the right image onto the left one, from the match file: a RANSAC
/// fit with the original tool's 30-pixel inlier threshold.
Matrix3x3 alignment_from_matches(std::string const& match_file) {
  std::vector<ip::InterestPoint> in_left, in_right;
  ip::read_binary_match_file(match_file, in_left, in_right);
  if (in_left.size() < 4)
    vw_throw(ArgumentErr() << match_file << ": " << in_left.size() << " matches, too few to align the images (4 or more)");
  std::vector<Vector3> const l = ip::iplist_to_vectorlist(in_left), r = ip::iplist_to_vectorlist(in_right);
  math::RandomSampleConsensus<math::HomographyFittingFunctor, math::InterestPointErrorMetric> ransac(
      math::HomographyFittingFunctor(), math::InterestPointErrorMetric(), 30.0);
  Matrix3x3 const H = ransac(r, l);
  vw_out(InfoMessage, "console") << "aligning the right image by the homography of " << match_file << " ("
                                 << ransac.inlier_indices(H, r, l).size() << " of " << l.size() << " matches agree)\n";
  return H;
}

/// A preview of one disparity component: its range over the valid pixels mapped to [0, 1],
/// invalid pixels black.
void write_preview(std::string const& file, std::string const& disparity_file, int component, BBox2 const& range) {
  DiskImageView<Disparity> const d(disparity_file);
  double const lo = range.min()[component], span = std::max(range.max()[component] - lo, 1e-9);
  auto preview = per_pixel_filter(d, [=](Disparity const& p) {
    if (!p.valid()) return PixelGray<uint8>(0);
    double const t = std::clamp((p.child()[component] - lo) / span, 0.0, 1.0);
    return PixelGray<uint8>(uint8(std::lround(1 + 254 * t)));
  });
  write_image(file, preview);
}

/// Removes the files of a run that failed, so that it leaves nothing behind.
struct OutputFiles {
  std::vector<std::string> written;
  bool done = false;
  ~OutputFiles() {
    if (done) return;
    for (std::string const& f : written) std::filesystem::remove(f);
  }
};

int correlate(int argc, char** argv) {
  tools::ToolOptions tool("correlate", "correlate [options] --left <left> --right <right>  (or: correlate <left> <right>)",
                          "Computes the disparity map from the left image to the right one and writes\n"
                          "<prefix>-D.tif (dx, dy, valid) with two previews.");
  CorrelateSettings s;
  std::vector<std::string> positional;
  tool.options.add_options()
    ("left", po::value(&s.left), "Explicitly specify the 'left' input file")
    ("right", po::value(&s.right), "Explicitly specify the 'right' input file")
    ("output-prefix,o", po::value(&s.prefix)->default_value("disparity"), "Prefix of the output files")
    ("slog", po::value(&s.slog)->default_value(1, "1"), "Apply SLoG filter with the given sigma, or 0 to disable")
    ("log", po::value(&s.log)->default_value(0, "0"), "Apply LoG filter with the given sigma, or 0 to disable")
    ("xoffset", po::value(&s.xoffset)->default_value(0), "Overall horizontal offset between images")
    ("yoffset", po::value(&s.yoffset)->default_value(0), "Overall vertical offset between images")
    ("xrange", po::value(&s.xrange)->default_value(5), "Allowed range of horizontal disparity")
    ("yrange", po::value(&s.yrange)->default_value(5), "Allowed range of vertical disparity")
    ("xkernel", po::value(&s.xkernel)->default_value(5), "Horizontal correlation kernel size")
    ("ykernel", po::value(&s.ykernel)->default_value(5), "Vertical correlation kernel size")
    ("lrthresh", po::value(&s.lrthresh)->default_value(1, "1"), "Left/right correspondence threshold")
    ("csthresh", po::value(&s.csthresh)->default_value(1, "1"),
     "Correlation score rejection threshold (1.0 is Off <--> 2.0 is Aggressive outlier rejection")
    ("cost-blur", po::value(&s.cost_blur)->default_value(1), "Kernel size for blurring the cost image")
    ("correlator-type", po::value(&s.correlator_type)->default_value(0),
     "0 - Abs diff; 1 - Sq Diff; 2 - NormXCorr; 3 - census; 4 - ternary census")
    ("hsubpix", po::bool_switch(&s.hsubpix), "Enable horizontal sub-pixel correlation")
    ("vsubpix", po::bool_switch(&s.vsubpix), "Enable vertical sub-pixel correlation")
    ("affine-subpix", po::bool_switch(&s.affine_subpix),
     "Enable affine adaptive sub-pixel correlation (slower, but more accurate)")
    ("subpixel-mode", po::value(&s.subpixel_mode)->default_value(-1, "from the flags"),
     "0 none, 1 parabola, 2 Bayes-EM affine, 3 affine with outlier mixture")
    ("reference", po::bool_switch(&s.reference), "Use the slower, simpler reference correlator")
    ("pyramid", po::bool_switch(&s.pyramid), "Use the pyramid based correlator")
    ("bitimage", po::bool_switch(&s.bitimage), "Force the use of the optimized bit-image correlator")
    ("nonbitimage", po::bool_switch(&s.nonbitimage), "Force the use of the slower, non bit-image optimized correlator")
    ("stereo-algorithm", po::value(&s.algorithm)->default_value("block"),
     "block (the guide's correlators), sgm (semi-global matching) or mgm (more-global matching)")
    ("threads", po::value(&s.threads)->default_value(0), "Threads to use (0: the library's default)")
    ("max-memory-mb", po::value(&s.max_memory_mb)->default_value(0, "0"),
     "Memory cap of the semi-global matchers' cost volumes, in MB (0: the library's default)");
  tool.hidden.add_options()("input-file", po::value(&positional), "left and right images");
  tool.positional.add("input-file", -1);
  po::variables_map vm;
  if (!tools::parse_options(tool, argc, argv, vm)) return 0;
  for (std::string const& file : positional) {
    std::string& slot = s.left.empty() ? s.left : s.right;
    if (!slot.empty()) vw_throw(ArgumentErr() << "too many input files: \"" << file << "\" (one left, one right)");
    slot = file;
  }
  validate(s);
  if (s.threads > 0) vw_settings().set_default_num_threads(s.threads);

  DiskImageView<Gray> const left(s.left), right_file(s.right);
  if (left.cols() != right_file.cols() || left.rows() != right_file.rows())
    vw_throw(ArgumentErr() << "the images differ in size: " << s.left << " is " << left.cols() << "x" << left.rows()
                           << ", " << s.right << " is " << right_file.cols() << "x" << right_file.rows());
  OutputFiles outputs;
  // A prefix such as run/out writes into run/, made if missing (as the Ames Stereo Pipeline does).
  std::filesystem::path const out_dir = std::filesystem::path(s.prefix).parent_path();
  if (!out_dir.empty()) std::filesystem::create_directories(out_dir);
  ImageViewRef<Gray> right = right_file;
  std::optional<Matrix3x3> alignment;
  std::string const match_file = tools::path_stem(s.left) + "__" + tools::file_stem(s.right) + ".match";
  if (std::filesystem::exists(match_file)) {
    alignment = alignment_from_matches(match_file);
    std::string const aligned = s.prefix + "-aligned_right.tif";
    write_image(aligned, transform(right_file, HomographyTransform(*alignment)));
    outputs.written.push_back(aligned);
    right = DiskImageView<Gray>(aligned);
  }

  ImageViewRef<Disparity> disparity = disparity_view(s, left, right);
  if (alignment) disparity = stereo::transform_disparities(disparity, HomographyTransform(*alignment));

  std::string const d_file = s.prefix + "-D.tif";
  ImageWriteOptions tiled;
  tiled.tiled = true;
  tiled.block_size = Vector2i(256, 256);
  TerminalProgressCallback bar("console", "Correlating: ");
  write_image(d_file, disparity, tiled, bar);
  outputs.written.push_back(d_file);

  BBox2 range = stereo::get_disparity_range(DiskImageView<Disparity>(d_file));
  if (range.empty()) {
    vw_out(WarningMessage, "console") << "no pixel of " << s.left << " found a match\n";
    range = BBox2(s.search());
  }
  vw_out(InfoMessage, "console") << "disparity range: " << range << "\n";
  for (int component : {0, 1}) {
    std::string const preview = s.prefix + (component == 0 ? "-x_disparity.png" : "-y_disparity.png");
    write_preview(preview, d_file, component, range);
    outputs.written.push_back(preview);
  }
  outputs.done = true;
  return 0;
}

} // namespace

int main(int argc, char** argv) {
  return tools::run_tool("correlate", [&] { return correlate(argc, argv); });
}
