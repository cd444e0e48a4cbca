// What ipfind and ipmatch share: ipfind's options, the detection of one image file in
// bounded memory (tiles of a DiskImageView), the file names, and the debug drawings.
#ifndef VW_TOOLS_INTERESTPOINTTOOL_H
#define VW_TOOLS_INTERESTPOINTTOOL_H

#include <vw/Core/Progress.h>
#include <vw/InterestPoint/InterestData.h>

#include <boost/program_options.hpp>

#include <string>
#include <vector>

namespace vw::tools {

/// ipfind's settings (guide table 13.7); the defaults are the guide's.
struct IpFindSettings {
  std::string interest_operator = "LoG";       ///< LoG, Harris, FastDoG
  std::string descriptor_generator = "patch";  ///< patch, pca, sift, gradient
  double log_threshold = 0.03;
  double harris_threshold = 1e-5;
  int max_points = 0;  ///< 0: all
  bool single_scale = false;
  int tile_size = 2048;
  int num_threads = 0;
};

/// Adds ipfind's options (all but -l and -d, which only ipfind has) to `options`.
void add_ipfind_options(boost::program_options::options_description& options, IpFindSettings& settings);

/// Checks the settings; ArgumentErr naming the option otherwise.
void validate(IpFindSettings const& settings);

/// The interest points of an image file with their descriptors, detected tile by tile so
/// that images larger than memory work. Values are normalized to [0, 1] by the image's own
/// range first, so 16-bit and float images detect as 8-bit ones do; no point lies on or
/// near a pixel the file marks invalid (alpha 0 or nodata). Most interesting first.
std::vector<ip::InterestPoint> find_interest_points(std::string const& image_file, IpFindSettings const& settings,
                                                    ProgressCallback const& progress);

/// Writes the points drawn as circles of their scale (red: bright blobs, cyan: dark ones)
/// on the image, reduced by a whole factor to at most 4096 pixels a side.
void write_points_image(std::string const& output, std::string const& image_file,
                        std::vector<ip::InterestPoint> const& points);
/// The two images side by side with a line per match.
void write_matches_image(std::string const& output, std::string const& image1, std::string const& image2,
                         std::vector<ip::InterestPoint> const& matched1,
                         std::vector<ip::InterestPoint> const& matched2);

} // namespace vw::tools

#endif // VW_TOOLS_INTERESTPOINTTOOL_H
