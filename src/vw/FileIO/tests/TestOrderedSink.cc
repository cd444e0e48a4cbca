// ordered_sink (bands produced in parallel, consumed strictly in order, a bounded number in
// flight) and the streaming writes built on it: write_image of a lazy view into PNG and JPEG
// gives the bytes the whole-image write gives, a failure mid-image leaves no file, and the
// memory held is a few bands, not the image.
#include <vw/FileIO.h>
#include <vw/FileIO/DiskImageResourceJPEG.h>
#include <vw/FileIO/DiskImageResourcePNG.h>
#include <vw/FileIO/OrderedSink.h>
#include <vw/Image/ImageMath.h>
#include <vw/Core/Exception.h>
#include <vw/Core/Progress.h>

#include <gtest/gtest.h>

#include "ScratchDirTest.h"

#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

using namespace vw;
namespace fs = std::filesystem;

namespace {

// A lazy RGB image of any size, computed per pixel on demand (nothing stored); with
// fail_row >= 0, computing that row throws.
struct Pattern : ImageViewBase<Pattern> {
  using pixel_type = PixelRGB<uint8>;
  using result_type = pixel_type;
  using prerasterize_type = Pattern;
  int32 w = 0, h = 0, fail_row = -1;
  Pattern(int32 w_, int32 h_, int32 fail = -1) : w(w_), h(h_), fail_row(fail) {}
  int32 cols() const { return w; }
  int32 rows() const { return h; }
  int32 planes() const { return 1; }
  static pixel_type at(int32 x, int32 y) {
    return pixel_type(uint8(x * 3 + y), uint8((x ^ y) * 7), uint8((x * y) >> 4));
  }
  pixel_type operator()(int32 x, int32 y, int32 = 0) const { return at(x, y); }
  struct Row {
    int32 y;
    pixel_type operator[](int32 x) const { return at(x, y); }
  };
  Row row(int32 y, int32 = 0) const {
    if (y == fail_row) vw_throw(LogicErr() << "row " << y << " cannot be computed");
    return Row{y};
  }
  prerasterize_type prerasterize(BBox2i const&) const { return *this; }
  template <class DestT> void rasterize(DestT const& dest, BBox2i const& bbox) const {
    vw::rasterize(*this, dest, bbox);
  }
  MemoryReads reads_memory(MemoryLayout const&) const { return MemoryReads::none; }
};

std::vector<char> file_bytes(std::string const& file) {
  std::ifstream in(file, std::ios::binary);
  return std::vector<char>((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

using OrderedSinkTest = NamedScratchDirTest<"sink">;

// Resident memory: the current size and the peak since reset_peak() (Linux /proc).
long status_kb(char const* key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(key, 0) == 0) return std::stol(line.substr(std::string(key).size()));
  return -1;
}
bool reset_peak() {
  std::ofstream out("/proc/self/clear_refs");
  out << "5";
  out.flush();
  return bool(out);
}

} // namespace

TEST(OrderedSink, ConsumesInOrderWithBoundedBandsInFlight) {
  std::size_t const count = 200, slots = 4;
  std::vector<std::size_t> order;
  std::vector<int> slot_band(slots, -1);
  std::atomic<int> in_flight{0}, most{0};
  std::mutex m;
  ordered_sink(
      count, slots,
      [&](std::size_t k, std::size_t s) {
        int const now = ++in_flight;
        int seen = most.load();
        while (now > seen && !most.compare_exchange_weak(seen, now)) {}
        if (k % 7 == 0) std::this_thread::sleep_for(std::chrono::microseconds(300));  // out of order finishes
        std::lock_guard lock(m);
        EXPECT_EQ(s, k % slots);
        // The slot's previous band (k - slots) was consumed before band k was started.
        EXPECT_EQ(slot_band[s], k >= slots ? int(k - slots) : -1);
        slot_band[s] = int(k);
      },
      [&](std::size_t k, std::size_t s) {
        --in_flight;
        std::lock_guard lock(m);
        EXPECT_EQ(slot_band[s], int(k));
        order.push_back(k);
      },
      OrderedSinkOptions{4, nullptr});
  ASSERT_EQ(order.size(), count);
  for (std::size_t i = 0; i < count; ++i) EXPECT_EQ(order[i], i);
  EXPECT_LE(most.load(), int(slots));
}

TEST(OrderedSink, ExceptionsStopAndPropagate) {
  for (bool in_consume : {false, true}) {
    std::atomic<std::size_t> consumed{0}, last{0};
    EXPECT_THROW(ordered_sink(
                     100, 3,
                     [&](std::size_t k, std::size_t) {
                       if (!in_consume && k == 40) vw_throw(IOErr() << "band 40");
                     },
                     [&](std::size_t k, std::size_t) {
                       if (in_consume && k == 40) vw_throw(IOErr() << "band 40");
                       ++consumed;
                       last = k;
                     },
                     OrderedSinkOptions{3, nullptr}),
                 IOErr);
    EXPECT_EQ(consumed.load(), 40u);  // bands 0..39, and nothing after the failure
    EXPECT_EQ(last.load(), 39u);
  }
}

TEST(OrderedSink, AbortStopsWithAborted) {
  ProgressCallback progress;
  std::atomic<std::size_t> consumed{0};
  EXPECT_THROW(ordered_sink(
                   1000, 4, [](std::size_t, std::size_t) {},
                   [&](std::size_t k, std::size_t) {
                     ++consumed;
                     if (k == 10) progress.request_abort();
                   },
                   OrderedSinkOptions{2, &progress}),
               Aborted);
  EXPECT_LT(consumed.load(), 1000u);
}

TEST_F(OrderedSinkTest, StreamedPNGAndJPEGAreTheBytesOfTheWholeImageWrite) {
  Pattern const lazy(301, 517);  // bands of 64 rows and a short last one
  ImageView<PixelRGB<uint8>> whole(lazy.cols(), lazy.rows());
  for (int32 y = 0; y < lazy.rows(); ++y)
    for (int32 x = 0; x < lazy.cols(); ++x) whole(x, y) = Pattern::at(x, y);
  for (std::string ext : {".png", ".jpg"}) {
    write_image(path("whole" + ext), whole);      // one write() of the image in memory
    for (int threads : {1, 3}) {
      RasterizeOptions o;
      o.num_threads = threads;
      write_image(path("lazy" + ext), lazy, ImageWriteOptions{}, o);  // bands, in order
      EXPECT_EQ(file_bytes(path("lazy" + ext)), file_bytes(path("whole" + ext))) << ext << " " << threads;
    }
    // And a gray float expression through the conversion path.
    ImageView<float> gray(97, 203);
    for (int32 y = 0; y < gray.rows(); ++y)
      for (int32 x = 0; x < gray.cols(); ++x) gray(x, y) = float((x * y) % 251) / 250.f;
    write_image(path("gw" + ext), gray);
    write_image(path("gl" + ext), gray * 1.0f);
    EXPECT_EQ(file_bytes(path("gl" + ext)), file_bytes(path("gw" + ext))) << ext;
  }
  ImageView<PixelRGB<uint8>> back;
  read_image(back, path("lazy.png"));
  ASSERT_EQ(back.cols(), 301);
  EXPECT_EQ(back(300, 516), Pattern::at(300, 516));
}

TEST_F(OrderedSinkTest, DiskImageViewStreamsIntoPNGAndJPEG) {
  ImageWriteOptions tiled;
  tiled.tiled = true;
  tiled.block_size = Vector2i(64, 64);
  write_image(path("in.tif"), Pattern(250, 300), tiled);
  ImageView<PixelRGB<uint8>> in_memory;
  read_image(in_memory, path("in.tif"));
  DiskImageView<PixelRGB<uint8>> const view(path("in.tif"));
  for (std::string ext : {".png", ".jpg"}) {
    write_image(path("mem" + ext), in_memory);
    write_image(path("view" + ext), view);
    EXPECT_EQ(file_bytes(path("view" + ext)), file_bytes(path("mem" + ext))) << ext;
  }
}

TEST_F(OrderedSinkTest, AFailureMidImageLeavesNoFile) {
  for (std::string ext : {".png", ".jpg"}) {
    std::string const out = path("fail" + ext);
    EXPECT_THROW(write_image(out, Pattern(200, 1000, 700)), LogicErr);
    EXPECT_FALSE(fs::exists(out)) << ext;
    EXPECT_EQ(entries(), 0) << ext;  // no temporary left either
    // A write that was abandoned before its last band leaves no file either.
    {
      auto res = DiskImageResource::create(out, ImageFormat{8, 8, 1, VW_PIXEL_RGB, VW_CHANNEL_UINT8});
      ASSERT_TRUE(res->sequential_writes());
      std::vector<unsigned char> rows(8 * 4 * 3);
      res->write(ImageBuffer::contiguous(rows.data(), ImageFormat{8, 4, 1, VW_PIXEL_RGB, VW_CHANNEL_UINT8}),
                 BBox2i(0, 0, 8, 4));
      // Out of order: refused.
      EXPECT_THROW(res->write(ImageBuffer::contiguous(rows.data(), ImageFormat{8, 2, 1, VW_PIXEL_RGB, VW_CHANNEL_UINT8}),
                              BBox2i(0, 6, 8, 2)),
                   ArgumentErr);
    }
    EXPECT_EQ(entries(), 0) << ext;
  }
}

TEST_F(OrderedSinkTest, ProgressHearsTheBands) {
  struct Count : ProgressCallback {
    mutable std::atomic<int> reports{0};
    mutable std::atomic<bool> finished{false};
    void report_progress(double) const override { ++reports; }
    void report_finished() const override { finished = true; }
  } progress;
  write_image(path("p.png"), Pattern(50, 64 * 5), ImageWriteOptions{}, progress);
  EXPECT_EQ(progress.reports.load(), 5);
  EXPECT_TRUE(progress.finished.load());
}

// The peak resident memory while writing a 48 MB lazy RGB image stays a small part of it
// (the whole-image path would hold all 48 MB).
TEST_F(OrderedSinkTest, StreamingHoldsBandsNotTheImage) {
  if (!reset_peak()) GTEST_SKIP() << "no /proc/self/clear_refs";
  Pattern const lazy(4096, 4096);
  long const image_kb = 4096L * 4096 * 3 / 1024;
  for (std::string ext : {".png", ".jpg"}) {
    ImageWriteOptions w;
    w.compression_level = 1;
    w.jpeg_quality = 80;
    RasterizeOptions o;
    o.num_threads = 2;
    write_image(path("warm" + ext), Pattern(4096, 256), w, o);  // libraries and pools warmed up
    ASSERT_TRUE(reset_peak());
    long const before = status_kb("VmRSS:");
    write_image(path("big" + ext), lazy, w, o);
    long const growth = status_kb("VmHWM:") - before;
    std::printf("%s: peak resident growth %ld kB writing a %ld kB image\n", ext.c_str(), growth, image_kb);
    EXPECT_LT(growth, image_kb / 4) << ext << ": peak grew by " << growth << " kB for a " << image_kb << " kB image";
    EXPECT_GT(fs::file_size(path("big" + ext)), 1000u);
  }
}
