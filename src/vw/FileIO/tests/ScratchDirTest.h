// ScratchDirTest: the fixture of the FileIO tests, a fresh folder per test (named after the
// test and the process, so parallel runs do not meet), removed afterwards.
#ifndef VW_FILEIO_TESTS_SCRATCHDIRTEST_H
#define VW_FILEIO_TESTS_SCRATCHDIRTEST_H

#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <filesystem>
#include <string>

#include <unistd.h>

class ScratchDirTest : public ::testing::Test {
public:
  /// `prefix` names the suite's folders in the temporary directory: "vw_<prefix>_<test>_<pid>".
  explicit ScratchDirTest(std::string prefix) : m_prefix(std::move(prefix)) {}
  void SetUp() override {
    auto const* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir = std::filesystem::temp_directory_path() /
          ("vw_" + m_prefix + "_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
  }
  void TearDown() override { std::filesystem::remove_all(dir); }
  std::string path(std::string const& name) const { return (dir / name).string(); }
  /// How many files the folder holds (atomic writes must leave no temporaries behind).
  int entries() const {
    int n = 0;
    for (auto const& e : std::filesystem::directory_iterator(dir)) (void)e, ++n;
    return n;
  }
  std::filesystem::path dir;

private:
  std::string m_prefix;
};

/// A ScratchDirTest of a fixed prefix, for a suite that needs nothing more:
/// `using PNGTest = NamedScratchDirTest<"png">;`
template <std::size_t N> struct ScratchPrefix {
  char text[N];
  constexpr ScratchPrefix(char const (&s)[N]) { std::copy_n(s, N, text); }
};
template <ScratchPrefix Prefix> class NamedScratchDirTest : public ScratchDirTest {
protected:
  NamedScratchDirTest() : ScratchDirTest(Prefix.text) {}
};

#endif // VW_FILEIO_TESTS_SCRATCHDIRTEST_H
