// AtomicFileWriter: the unnamed (O_TMPFILE) temporary and the named fallback, replacing an
// existing file, abandoned writes, and a writer killed with SIGKILL in the middle of a write
// (directly and through the PNG and TIFF drivers), which must leave the folder as it was.
#include <vw/FileIO.h>
#include <vw/FileIO/detail/AtomicFile.h>
#include <vw/Core/Exception.h>

#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <thread>

#include <poll.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "ScratchDirTest.h"

using namespace vw;
namespace fs = std::filesystem;

namespace {

std::string slurp(std::string const& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}
void spit(std::string const& file, std::string const& text) { std::ofstream(file, std::ios::binary) << text; }

void put(AtomicFileWriter& w, std::string const& text) {
  ASSERT_EQ(std::fwrite(text.data(), 1, text.size(), w.file()), text.size());
}

mode_t current_umask() {
  mode_t const m = ::umask(022);
  ::umask(m);
  return m;
}

class AtomicFileTest : public ScratchDirTest {
public:
  AtomicFileTest() : ScratchDirTest("atomicfile") {}
  void TearDown() override {
    AtomicFileWriter::set_unnamed_allowed(true);
    ScratchDirTest::TearDown();
  }
  // Skips the test where the filesystem of the scratch folder has no O_TMPFILE.
  bool unnamed_supported() {
    AtomicFileWriter probe(path("probe"), "test");
    return probe.unnamed();
  }
};

// Whether process `pid` has a descriptor open on a file of `dir`, named or not.
bool has_file_open_in(pid_t pid, fs::path const& dir) {
  std::error_code ec;
  for (auto const& e : fs::directory_iterator("/proc/" + std::to_string(pid) + "/fd", ec)) {
    std::string const target = fs::read_symlink(e.path(), ec).string();
    if (!ec && target.rfind(dir.string() + "/", 0) == 0) return true;
  }
  return false;
}

// The kill tests' one setup: runs work() in a forked child (work never returns), waits
// until ready(child) holds (at most 60 s), kills the child with SIGKILL and reaps it.
// Returns the child's wait status.
template <class Work, class Ready> int run_and_kill(Work&& work, Ready&& ready) {
  std::fflush(nullptr);
  pid_t const child = ::fork();
  if (child < 0) return -1;
  if (child == 0) {
    work();
    ::_exit(0);  // not reached
  }
  auto const deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!ready(child) && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  return status;
}

} // namespace

TEST_F(AtomicFileTest, UnnamedTemporaryHasNoNameUntilCommit) {
  if (!unnamed_supported()) GTEST_SKIP() << "no O_TMPFILE on " << dir;
  AtomicFileWriter w(path("out.bin"), "test");
  EXPECT_TRUE(w.unnamed());
  EXPECT_EQ(w.temporary_path(), "");
  put(w, "new contents");
  EXPECT_EQ(entries(), 0);
  w.commit();
  EXPECT_EQ(entries(), 1);
  EXPECT_EQ(slurp(path("out.bin")), "new contents");
  struct stat st{};
  ASSERT_EQ(::stat(path("out.bin").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0666 & ~current_umask());
}

TEST_F(AtomicFileTest, UnnamedTemporaryReplacesAnExistingFile) {
  if (!unnamed_supported()) GTEST_SKIP() << "no O_TMPFILE on " << dir;
  spit(path("out.bin"), "old");
  {
    AtomicFileWriter w(path("out.bin"), "test");
    put(w, "replacement");
    EXPECT_EQ(slurp(path("out.bin")), "old");
    w.commit();
  }
  EXPECT_EQ(slurp(path("out.bin")), "replacement");
  EXPECT_EQ(entries(), 1);  // the intermediate name is gone
}

TEST_F(AtomicFileTest, AbandonedOrFailedWritesLeaveTheFolderAsItWas) {
  for (bool unnamed : {true, false}) {
    AtomicFileWriter::set_unnamed_allowed(unnamed);
    spit(path("out.bin"), "old");
    {
      AtomicFileWriter w(path("out.bin"), "test");
      put(w, "partial");
    }
    EXPECT_EQ(entries(), 1);
    EXPECT_EQ(slurp(path("out.bin")), "old");
    AtomicFileWriter w(path("out.bin"), "test");
    try {
      w.fail("disk on fire");
    } catch (IOErr const& e) {
      EXPECT_NE(std::string(e.what()).find("disk on fire"), std::string::npos);
    }
    EXPECT_EQ(entries(), 1);
  }
}

TEST_F(AtomicFileTest, NamedFallbackWhenUnnamedIsOffOrAPathIsNeeded) {
  for (bool by_name : {false, true}) {
    AtomicFileWriter::set_unnamed_allowed(by_name);  // by_name alone must force a name
    spit(path("out.bin"), "old");
    AtomicFileWriter w(path("out.bin"), "test",
                       by_name ? AtomicFileWriter::Temporary::by_name
                               : AtomicFileWriter::Temporary::unnamed_if_possible);
    EXPECT_FALSE(w.unnamed());
    ASSERT_NE(w.temporary_path(), "");
    EXPECT_EQ(fs::path(w.temporary_path()).parent_path(), dir);
    EXPECT_EQ(fs::path(w.temporary_path()).filename().string().rfind(".out.bin.tmp", 0), 0u);
    put(w, "named");
    EXPECT_EQ(entries(), 2);
    w.commit();
    EXPECT_EQ(entries(), 1);
    EXPECT_EQ(slurp(path("out.bin")), "named");
    struct stat st{};
    ASSERT_EQ(::stat(path("out.bin").c_str(), &st), 0);
    EXPECT_EQ(st.st_mode & 0777, 0666 & ~current_umask());
  }
}

TEST_F(AtomicFileTest, MissingFolderIsIOErrNamingTheDestination) {
  for (bool unnamed : {true, false}) {
    AtomicFileWriter::set_unnamed_allowed(unnamed);
    std::string const dest = path("no/such/folder/out.png");
    try {
      AtomicFileWriter w(dest, "PNG");
      FAIL() << "no exception";
    } catch (IOErr const& e) {
      EXPECT_NE(std::string(e.what()).find(dest), std::string::npos) << e.what();
    }
  }
}

// The case: `kill -9` during a write left ".out.png.tmpXXXXXX" in the folder.
TEST_F(AtomicFileTest, WriterKilledMidWriteLeavesNoFileAndTheOldTargetIntact) {
  if (!unnamed_supported()) GTEST_SKIP() << "no O_TMPFILE on " << dir;
  spit(path("out.bin"), "old");
  int ready[2];
  ASSERT_EQ(::pipe(ready), 0);
  int const status = run_and_kill(
      [&] {
        AtomicFileWriter w(path("out.bin"), "test");
        std::string const block(1 << 20, 'x');
        std::fwrite(block.data(), 1, block.size(), w.file());
        std::fflush(w.file());
        char c = 1;
        (void)!::write(ready[1], &c, 1);
        for (;;) ::pause();
      },
      [&](pid_t) {
        pollfd p{ready[0], POLLIN, 0};
        return ::poll(&p, 1, 0) == 1;  // the child wrote its megabyte
      });
  ::close(ready[0]);
  ::close(ready[1]);
  EXPECT_TRUE(WIFSIGNALED(status));
  EXPECT_EQ(entries(), 1);
  EXPECT_EQ(slurp(path("out.bin")), "old");
}

// The same through the drivers' own writing: a child writes a large image and is killed as
// soon as it has a file of the folder open.
TEST_F(AtomicFileTest, DriverWriteKilledMidWriteLeavesNoFile) {
  if (!unnamed_supported()) GTEST_SKIP() << "no O_TMPFILE on " << dir;
  ImageView<PixelRGB<uint8>> noise(1500, 1500);
  std::mt19937 rng(3);
  for (int y = 0; y < noise.rows(); ++y)
    for (int x = 0; x < noise.cols(); ++x) noise(x, y) = PixelRGB<uint8>(uint8(rng()), uint8(rng()), uint8(rng()));
  for (std::string const name : {"out.png", "out.tif", "out.exr", "out.jpg"}) {
    spit(path(name), "old");
    int const status = run_and_kill([&] { for (;;) write_image(path(name), noise); },  // killed before long
                                    [&](pid_t child) { return has_file_open_in(child, dir); });
    EXPECT_TRUE(WIFSIGNALED(status)) << name;
    EXPECT_EQ(entries(), 1) << name;
    for (auto const& e : fs::directory_iterator(dir))
      EXPECT_EQ(e.path().filename(), name) << "stray file after killing a " << name << " write";
    fs::remove(path(name));
  }
}
