// What every command-line tool shares: --help in the option-table style of the user guide,
// --quiet / --verbose governing the console log and the progress bars, and one clear line
// on stderr with a non-zero exit status when anything fails.
#ifndef VW_TOOLS_TOOLCOMMON_H
#define VW_TOOLS_TOOLCOMMON_H

#include <boost/program_options.hpp>

#include <functional>
#include <string>

namespace vw::tools {

/// The tool's options plus -q/--quiet, -v/--verbose and --help. `usage` is the synopsis
/// line ("vwconvert [options] <source> <destination>").
struct ToolOptions {
  ToolOptions(std::string tool_name, std::string usage, std::string description);
  boost::program_options::options_description options;
  boost::program_options::positional_options_description positional;
  boost::program_options::options_description hidden;  // the positional ones
  std::string name, usage, description;
  bool quiet = false, verbose = false;
};

/// Parses argv into vm. --help prints the table and returns false (exit 0 follows);
/// bad options throw vw::ArgumentErr. Sets the console log level from --quiet/--verbose.
bool parse_options(ToolOptions& tool, int argc, char** argv, boost::program_options::variables_map& vm);

/// "dir/name.ext" -> "dir/name"; "dir/name" stays.
std::string path_stem(std::string const& path);
/// "dir/name.ext" -> "name".
std::string file_stem(std::string const& path);

/// Runs body, turning any exception into "<tool>: error: <message>" on stderr and exit
/// status 1 (2 for bad arguments); returns body's status otherwise.
int run_tool(std::string const& tool_name, std::function<int()> const& body);

} // namespace vw::tools

#endif // VW_TOOLS_TOOLCOMMON_H
