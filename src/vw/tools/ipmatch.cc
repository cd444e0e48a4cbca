// ipmatch [options] <file1> <file2> [more files...]: matches the interest points of every
// pair of images, keeps the matches a RANSAC fit agrees with, and writes them to
// <stem1>__<stem2>.match in the current directory (guide §13.8); -d also draws them,
// <stem1>__<stem2>.png. An image without its <stem>.vwip gets one made with ipfind's
// defaults. A pair whose fit fails gets one line on stderr; the other pairs still run.
#include "InterestPointTool.h"
#include "ToolCommon.h"

#include <vw/Core/Exception.h>
#include <vw/Core/Log.h>
#include <vw/Core/Progress.h>
#include <vw/InterestPoint/InterestData.h>
#include <vw/InterestPoint/Matcher.h>
#include <vw/Math/Geometry.h>
#include <vw/Math/RANSAC.h>

#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

namespace po = boost::program_options;
using namespace vw;

namespace {

struct MatchSettings {
  double matcher_threshold = 0.8;
  bool non_kdtree = false;
  std::string ransac_constraint = "similarity";
  double inlier_threshold = 10;
  bool debug_image = false;
};

/// The points of one input: its .vwip (made with ipfind's defaults when missing), or the
/// input itself when it is a .vwip file.
std::vector<ip::InterestPoint> load_points(std::string const& file) {
  std::filesystem::path const path(file);
  if (path.extension() == ".vwip") return ip::read_binary_ip_file(file);
  std::string const vwip = tools::path_stem(file) + ".vwip";
  if (std::filesystem::exists(vwip)) return ip::read_binary_ip_file(vwip);
  vw_out(InfoMessage, "console") << vwip << " not found: finding the interest points with ipfind's defaults\n";
  TerminalProgressCallback bar("console", "Finding interest points in " + tools::file_stem(file) + ": ");
  std::vector<ip::InterestPoint> points = tools::find_interest_points(file, tools::IpFindSettings(), bar);
  ip::write_binary_ip_file(vwip, points);
  return points;
}

template <class FitT>
std::vector<int> ransac_inliers(FitT const& fit, std::vector<ip::InterestPoint> const& m1,
                                std::vector<ip::InterestPoint> const& m2, double threshold) {
  std::vector<Vector3> const p1 = ip::iplist_to_vectorlist(m1), p2 = ip::iplist_to_vectorlist(m2);
  math::RandomSampleConsensus<FitT, math::InterestPointErrorMetric> ransac(fit, math::InterestPointErrorMetric(), threshold);
  Matrix<double> const H = ransac(p1, p2);
  vw_out(DebugMessage, "console") << "fitted transform " << H << "\n";
  return ransac.inlier_indices(H, p1, p2);
}

/// Matches two point sets, then keeps the matches the RANSAC fit agrees with.
void match_pair(std::string const& file1, std::vector<ip::InterestPoint> const& ip1, std::string const& file2,
                std::vector<ip::InterestPoint> const& ip2, MatchSettings const& s) {
  std::vector<ip::InterestPoint> m1, m2;
  TerminalProgressCallback bar("console", "Matching " + tools::file_stem(file1) + " and " + tools::file_stem(file2) + ": ");
  if (s.non_kdtree) {
    ip::InterestPointMatcherSimple<ip::L2NormMetric, ip::NullConstraint> matcher(s.matcher_threshold);
    matcher(ip1, ip2, m1, m2, false, bar);
  } else {
    ip::InterestPointMatcher<ip::L2NormMetric, ip::NullConstraint> matcher(s.matcher_threshold);
    matcher(ip1, ip2, m1, m2, false, bar);
  }
  ip::remove_duplicates(m1, m2);
  vw_out(InfoMessage, "console") << tools::file_stem(file1) << " - " << tools::file_stem(file2) << ": "
                                 << m1.size() << " putative matches\n";
  if (s.ransac_constraint != "none") {
    std::vector<int> inliers = s.ransac_constraint == "homography"
                                   ? ransac_inliers(math::HomographyFittingFunctor(), m1, m2, s.inlier_threshold)
                               : s.ransac_constraint == "affine"
                                   ? ransac_inliers(math::AffineFittingFunctor(), m1, m2, s.inlier_threshold)
                                   : ransac_inliers(math::SimilarityFittingFunctor(), m1, m2, s.inlier_threshold);
    std::vector<ip::InterestPoint> k1, k2;
    for (int i : inliers) k1.push_back(m1[std::size_t(i)]), k2.push_back(m2[std::size_t(i)]);
    m1.swap(k1), m2.swap(k2);
    vw_out(InfoMessage, "console") << "  " << m1.size() << " inliers of the " << s.ransac_constraint << " fit\n";
  }
  std::string const name = tools::file_stem(file1) + "__" + tools::file_stem(file2);
  ip::write_binary_match_file(name + ".match", m1, m2);
  if (s.debug_image) tools::write_matches_image(name + ".png", file1, file2, m1, m2);
}

int ipmatch(int argc, char** argv) {
  tools::ToolOptions tool("ipmatch", "ipmatch [options] <file1> <file2> [more files...]",
                          "Matches the interest points of every pair of images and writes <stem1>__<stem2>.match\n"
                          "in the current directory.");
  MatchSettings s;
  std::vector<std::string> files;
  tool.options.add_options()
    ("matcher-threshold,t", po::value(&s.matcher_threshold)->default_value(0.8, "0.8"),
     "Threshold for the interest point matcher.")
    ("non-kdtree", po::bool_switch(&s.non_kdtree),
     "Use an implementation of the interest matcher that is not reliant on a KDTree algorithm.")
    ("ransac-constraint,r", po::value(&s.ransac_constraint)->default_value("similarity"),
     "RANSAC constraint type. Choose one of: [similarity, affine, homography, or none].")
    ("inlier-threshold,i", po::value(&s.inlier_threshold)->default_value(10, "10"),
     "RANSAC inlier threshold. Increase the number to allow more matches through that might agree with RANSAC.")
    ("debug-image,d", po::bool_switch(&s.debug_image),
     "Write out debug images. This will highlight all the matches found between two image.");
  tool.hidden.add_options()("input-file", po::value(&files), "input files");
  tool.positional.add("input-file", -1);
  po::variables_map vm;
  if (!tools::parse_options(tool, argc, argv, vm)) return 0;
  if (files.size() < 2) vw_throw(ArgumentErr() << "need at least two files to match (see ipmatch --help)");
  if (!(s.matcher_threshold > 0 && s.matcher_threshold <= 1))
    vw_throw(ArgumentErr() << "--matcher-threshold must be in (0, 1], not " << s.matcher_threshold);
  if (!(s.inlier_threshold > 0)) vw_throw(ArgumentErr() << "--inlier-threshold must be positive, not " << s.inlier_threshold);
  if (s.ransac_constraint != "similarity" && s.ransac_constraint != "affine" &&
      s.ransac_constraint != "homography" && s.ransac_constraint != "none")
    vw_throw(ArgumentErr() << "unknown --ransac-constraint \"" << s.ransac_constraint
                           << "\" (similarity, affine, homography, none)");

  std::vector<std::vector<ip::InterestPoint>> points;
  for (std::string const& file : files) points.push_back(load_points(file));
  int failed = 0;
  for (std::size_t i = 0; i < files.size(); ++i)
    for (std::size_t j = i + 1; j < files.size(); ++j) {
      try {
        match_pair(files[i], points[i], files[j], points[j], s);
      } catch (math::RANSACErr const& e) {
        std::cerr << "ipmatch: " << files[i] << " and " << files[j] << ": no match file: " << e.what() << std::endl;
        ++failed;
      }
    }
  return failed ? 1 : 0;
}

} // namespace

int main(int argc, char** argv) {
  return tools::run_tool("ipmatch", [&] { return ipmatch(argc, argv); });
}
