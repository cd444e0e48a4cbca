#include "ToolCommon.h"

#include <vw/Core/Exception.h>
#include <vw/Core/Log.h>

#include <exception>
#include <filesystem>
#include <iostream>

namespace po = boost::program_options;

namespace vw::tools {

ToolOptions::ToolOptions(std::string tool_name, std::string usage_line, std::string what)
    : options("Options"), name(std::move(tool_name)), usage(std::move(usage_line)),
      description(std::move(what)) {
  options.add_options()
    ("quiet,q", po::bool_switch(&quiet), "Quiet output: errors only, no progress bar")
    ("verbose,v", po::bool_switch(&verbose), "Verbose output")
    ("help", "Display this help message");
}

bool parse_options(ToolOptions& tool, int argc, char** argv, po::variables_map& vm) {
  po::options_description all;
  all.add(tool.options).add(tool.hidden);
  try {
    po::store(po::command_line_parser(argc, argv).options(all).positional(tool.positional).run(), vm);
    po::notify(vm);
  } catch (po::error const& e) {
    vw_throw(ArgumentErr() << e.what() << " (see " << tool.name << " --help)");
  }
  if (vm.count("help")) {
    std::cout << "Usage: " << tool.usage << "\n" << tool.description << "\n\n" << tool.options << "\n";
    return false;
  }
  if (tool.quiet && tool.verbose) vw_throw(ArgumentErr() << "--quiet and --verbose exclude each other");
  LogRuleSet& rules = system_log().console_log().rule_set();
  rules.clear();
  rules.add_rule(tool.quiet ? int(ErrorMessage) : tool.verbose ? int(DebugMessage) : int(InfoMessage), "*");
  return true;
}

std::string path_stem(std::string const& path) {
  std::filesystem::path p(path);
  return (p.parent_path() / p.stem()).string();
}

std::string file_stem(std::string const& path) { return std::filesystem::path(path).stem().string(); }

int run_tool(std::string const& tool_name, std::function<int()> const& body) {
  try {
    return body();
  } catch (ArgumentErr const& e) {
    std::cerr << tool_name << ": error: " << e.what() << std::endl;
    return 2;
  } catch (std::exception const& e) {
    std::cerr << tool_name << ": error: " << e.what() << std::endl;
    return 1;
  }
}

} // namespace vw::tools
