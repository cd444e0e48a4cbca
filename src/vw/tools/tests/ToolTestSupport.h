// What the tools' tests share: each test gets a fresh folder (named after the test and the
// process, removed afterwards) and runs a tool there as a user would, through the shell,
// collecting its exit status, stdout and stderr.
#ifndef VW_TOOLS_TESTS_TOOLTESTSUPPORT_H
#define VW_TOOLS_TESTS_TOOLTESTSUPPORT_H

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <sys/wait.h>
#include <unistd.h>

namespace vw::test {

struct ToolRun {
  int status;
  std::string out, err;
};

/// The whole file ("" when it cannot be read).
inline std::string slurp(std::filesystem::path const& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

class ToolTest : public ::testing::Test {
protected:
  void SetUp() override {
    ::testing::TestInfo const* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir = std::filesystem::temp_directory_path() /
          ("vw_tools_" + std::string(info->test_suite_name()) + "_" + info->name() + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
  }
  void TearDown() override { std::filesystem::remove_all(dir); }
  std::string path(std::string const& name) const { return (dir / name).string(); }

  /// Runs `program args` in the test's folder (tools that write into the current folder
  /// write there), its output in out.txt and err.txt of the folder.
  ToolRun run(std::string const& program, std::string const& args) const {
    std::string const cmd = "cd '" + dir.string() + "' && " + program + " " + args + " > out.txt 2> err.txt";
    int const rc = std::system(cmd.c_str());
    return ToolRun{WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, slurp(dir / "out.txt"), slurp(dir / "err.txt")};
  }

  std::filesystem::path dir;
};

} // namespace vw::test

#endif // VW_TOOLS_TESTS_TOOLTESTSUPPORT_H
