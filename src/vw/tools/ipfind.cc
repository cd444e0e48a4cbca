// ipfind [options] <image files>...: finds the interest points of each image and writes
// them, with their descriptors, to <stem>.vwip beside it (guide §13.7); -l also writes the
// Lowe ASCII <stem>.key and -d a drawing of the points, <stem>_debug.png. Images are read
// tile by tile, so they may be larger than memory.
#include "InterestPointTool.h"
#include "ToolCommon.h"

#include <vw/Core/Exception.h>
#include <vw/Core/Log.h>
#include <vw/Core/Progress.h>

#include <iostream>
#include <string>
#include <vector>

namespace po = boost::program_options;
using namespace vw;

namespace {

int ipfind(int argc, char** argv) {
  tools::ToolOptions tool("ipfind", "ipfind [options] <image files>...",
                          "Finds the interest points of each image and writes them to <stem>.vwip beside it.");
  tools::IpFindSettings settings;
  bool lowe = false, debug_image = false;
  std::vector<std::string> files;
  tools::add_ipfind_options(tool.options, settings);
  tool.options.add_options()
    ("lowe,l", po::bool_switch(&lowe),
     "Save the interest points in an ASCII data format that is compatible with the Lowe-SIFT toolchain.")
    ("debug-image,d", po::bool_switch(&debug_image),
     "Write out debug images. This will highlight the found interest points.");
  tool.hidden.add_options()("input-file", po::value(&files), "image files");
  tool.positional.add("input-file", -1);
  po::variables_map vm;
  if (!tools::parse_options(tool, argc, argv, vm)) return 0;
  if (files.empty()) vw_throw(ArgumentErr() << "no image files given (see ipfind --help)");
  tools::validate(settings);

  int failed = 0;
  for (std::string const& file : files) {
    try {
      TerminalProgressCallback bar("console", "Finding interest points in " + tools::file_stem(file) + ": ");
      std::vector<ip::InterestPoint> points = tools::find_interest_points(file, settings, bar);
      std::string const stem = tools::path_stem(file);
      ip::write_binary_ip_file(stem + ".vwip", points);
      if (lowe) ip::write_lowe_ascii_ip_file(stem + ".key", points);
      if (debug_image) tools::write_points_image(stem + "_debug.png", file, points);
      vw_out(InfoMessage, "console") << file << ": " << points.size() << " interest points -> " << stem << ".vwip\n";
    } catch (ArgumentErr const&) {
      throw;
    } catch (std::exception const& e) {
      std::cerr << "ipfind: error: " << e.what() << std::endl;
      ++failed;
    }
  }
  return failed ? 1 : 0;
}

} // namespace

int main(int argc, char** argv) {
  return tools::run_tool("ipfind", [&] { return ipfind(argc, argv); });
}
