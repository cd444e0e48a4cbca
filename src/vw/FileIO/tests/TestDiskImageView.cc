// DiskImageView, streaming write_image, read_resource and copy_resource, against an
// in-memory tiled driver registered for ".tiles" (the registry's extension point) that
// counts what it is asked to read and write, and against PNG files.
#include <vw/FileIO.h>
#include <vw/FileIO/DiskImageView.h>
#include <vw/Core/Exception.h>
#include <vw/Core/Progress.h>
#include <vw/Image/ImageMath.h>
#include <vw/Image/Manipulation.h>

#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <unistd.h>

using namespace vw;

namespace {

/// Pixels kept in memory, one RGB uint8 image per name, stored in blocks of `block`.
struct Stored {
  ImageView<PixelRGB<uint8>> pixels;
  Vector2i block;
};

struct Store {
  std::mutex mutex;
  std::map<std::string, Stored> files;
  std::atomic<int> reads{0}, writes{0}, flushes{0}, writers_inside{0}, max_writers_inside{0};
  std::set<std::pair<int32, int32>> written;  // block origins
  BBox2i fail_on;                             // a write of this block throws
  void reset() {
    reads = writes = flushes = writers_inside = max_writers_inside = 0;
    written.clear();
    fail_on = BBox2i();
  }
};

Store& store() {
  static Store s;
  return s;
}

Vector2i g_create_block(16, 16);

/// A driver whose file is an entry of store(); written files appear only at flush().
class TiledMemoryResource : public DiskImageResource {
public:
  explicit TiledMemoryResource(std::string const& name) : DiskImageResource(name) {
    std::lock_guard lock(store().mutex);
    auto it = store().files.find(name);
    if (it == store().files.end()) vw_throw(IOErr() << "\"" << name << "\": no such file");
    m_pixels = it->second.pixels;
    m_block = it->second.block;
    set_format();
  }
  TiledMemoryResource(std::string const& name, ImageFormat const& f)
      : DiskImageResource(name), m_pixels(f.cols, f.rows), m_block(g_create_block) {
    set_format();
  }

  Vector2i native_block_size() const override { return m_block; }
  Vector2i block_write_size() const override { return m_block; }

  void read(ImageBuffer const& dst, BBox2i const& bbox) const override {
    ++store().reads;
    auto src = crop(m_pixels, bbox);
    convert(dst, image_buffer_of(src), true);
  }
  void write(ImageBuffer const& src, BBox2i const& bbox) override {
    int const inside = ++store().writers_inside;
    int seen = store().max_writers_inside;
    while (inside > seen && !store().max_writers_inside.compare_exchange_weak(seen, inside)) {}
    ++store().writes;
    {
      std::lock_guard lock(store().mutex);
      store().written.insert({bbox.min().x(), bbox.min().y()});
    }
    bool const fail = bbox == store().fail_on;
    if (!fail) {
      auto dst = crop(m_pixels, bbox);
      convert(image_buffer_of(dst), src, true);
    }
    --store().writers_inside;
    if (fail) vw_throw(IOErr() << "\"" << filename() << "\": simulated write failure");
  }
  void flush() override {
    ++store().flushes;
    std::lock_guard lock(store().mutex);
    store().files[filename()] = Stored{m_pixels, m_block};
  }

  static std::unique_ptr<DiskImageResource> open(std::string const& name) {
    return std::make_unique<TiledMemoryResource>(name);
  }
  static std::unique_ptr<DiskImageResource> create(std::string const& name, ImageFormat const& f,
                                                   ImageWriteOptions const&) {
    return std::make_unique<TiledMemoryResource>(name, f);
  }

private:
  void set_format() {
    m_format.cols = m_pixels.cols();
    m_format.rows = m_pixels.rows();
    m_format.planes = 1;
    m_format.pixel_format = VW_PIXEL_RGB;
    m_format.channel_type = VW_CHANNEL_UINT8;
  }
  ImageView<PixelRGB<uint8>> m_pixels;
  Vector2i m_block;
};

ImageView<PixelRGB<uint8>> pattern(int32 cols, int32 rows) {
  ImageView<PixelRGB<uint8>> img(cols, rows);
  for (int32 y = 0; y < rows; ++y)
    for (int32 x = 0; x < cols; ++x)
      img(x, y) = PixelRGB<uint8>(uint8(x * 7 + y), uint8(y * 3), uint8((x ^ y) & 0xff));
  return img;
}

class DiskImageViewTest : public ::testing::Test {
protected:
  void SetUp() override {
    DiskImageResource::register_file_type(".tiles", &TiledMemoryResource::open, &TiledMemoryResource::create);
    store().reset();
    g_create_block = Vector2i(16, 16);
    std::lock_guard lock(store().mutex);
    store().files.clear();
    store().files["in.tiles"] = Stored{pattern(50, 37), Vector2i(16, 8)};
  }
  static int blocks(int32 cols, int32 rows, Vector2i b) {
    return ((cols + b.x() - 1) / b.x()) * ((rows + b.y() - 1) / b.y());
  }
  static ImageView<PixelRGB<uint8>> stored(std::string const& name) {
    std::lock_guard lock(store().mutex);
    return store().files.at(name).pixels;
  }
};

template <class A, class B> void expect_same(A const& a, B const& b) {
  ASSERT_EQ(a.cols(), b.cols());
  ASSERT_EQ(a.rows(), b.rows());
  for (int32 y = 0; y < a.rows(); ++y)
    for (int32 x = 0; x < a.cols(); ++x) ASSERT_EQ(a(x, y), b(x, y)) << "at " << x << "," << y;
}

TEST_F(DiskImageViewTest, ReadsNothingUntilRasterizedThenOnlyTheBlocksNeeded) {
  Cache cache(1 << 20);
  DiskImageView<PixelRGB<uint8>> view("in.tiles", cache);
  EXPECT_EQ(view.cols(), 50);
  EXPECT_EQ(view.rows(), 37);
  EXPECT_EQ(view.block_size(), Vector2i(16, 8));
  EXPECT_EQ(store().reads, 0);
  ImageView<PixelRGB<uint8>> part = crop(view, BBox2i(17, 9, 10, 5));  // inside block (1, 1)
  EXPECT_EQ(store().reads, 1);
  expect_same(part, crop(pattern(50, 37), BBox2i(17, 9, 10, 5)));
  part = crop(view, BBox2i(17, 9, 10, 5));
  EXPECT_EQ(store().reads, 1) << "the second read must come from the cache";
  ImageView<PixelRGB<uint8>> all = view;
  EXPECT_EQ(store().reads, blocks(50, 37, Vector2i(16, 8)));
  expect_same(all, pattern(50, 37));
}

TEST_F(DiskImageViewTest, EvictedBlocksAreReadAgainWithTheSameValues) {
  Cache tiny(2 * 16 * 8 * 3);  // room for two blocks
  DiskImageView<PixelRGB<uint8>> view("in.tiles", tiny);
  ImageView<PixelRGB<uint8>> first = view;
  ImageView<PixelRGB<uint8>> second = view;
  EXPECT_GT(store().reads, blocks(50, 37, Vector2i(16, 8)));
  expect_same(first, pattern(50, 37));
  expect_same(second, pattern(50, 37));
}

TEST_F(DiskImageViewTest, ConvertsToTheViewPixelType) {
  DiskImageView<PixelGray<float>> gray("in.tiles");
  auto const ref = pattern(50, 37);
  PixelRGB<uint8> const p = ref(20, 30);
  float const expected = (0.299f * p.r() + 0.587f * p.g() + 0.114f * p.b()) / 255.0f;
  EXPECT_NEAR(gray(20, 30).v(), expected, 1e-3f);
}

TEST_F(DiskImageViewTest, WriteImageStreamsEveryBlockOnceAndOneAtATime) {
  DiskImageView<PixelRGB<uint8>> view("in.tiles");
  ProgressCallback progress;
  write_image("out.tiles", view, ImageWriteOptions{}, progress);
  EXPECT_EQ(store().writes, blocks(50, 37, g_create_block));
  EXPECT_EQ(int(store().written.size()), blocks(50, 37, g_create_block));
  EXPECT_EQ(store().max_writers_inside, 1);
  EXPECT_EQ(store().flushes, 1);
  EXPECT_DOUBLE_EQ(progress.progress(), 1.0);
  expect_same(stored("out.tiles"), pattern(50, 37));
}

TEST_F(DiskImageViewTest, LazyExpressionOfADiskImageViewStreamsToAFile) {
  DiskImageView<PixelRGB<float>> view("in.tiles");
  write_image("out.tiles", 0.5f * view + 0.25f, ImageWriteOptions{});
  auto const out = stored("out.tiles");
  auto const in = pattern(50, 37);
  for (int32 y = 0; y < 37; ++y)
    for (int32 x = 0; x < 50; ++x)
      for (int c = 0; c < 3; ++c) {
        float const v = 0.5f * (in(x, y)[c] / 255.0f) + 0.25f;
        ASSERT_NEAR(out(x, y)[c], v * 255.0f, 0.5001f) << x << "," << y;
      }
}

TEST_F(DiskImageViewTest, AFailedBlockWriteStopsTheWriteAndNothingIsFlushed) {
  store().fail_on = BBox2i(16, 16, 16, 16);
  DiskImageView<PixelRGB<uint8>> view("in.tiles");
  EXPECT_THROW(write_image("out.tiles", view), IOErr);
  EXPECT_EQ(store().flushes, 0);
  std::lock_guard lock(store().mutex);
  EXPECT_EQ(store().files.count("out.tiles"), 0u);
}

TEST_F(DiskImageViewTest, WriteImageIntoAResourceOfAnotherSizeIsAnArgumentError) {
  ImageFormat f;
  f.cols = 10;
  f.rows = 10;
  f.pixel_format = VW_PIXEL_RGB;
  f.channel_type = VW_CHANNEL_UINT8;
  auto res = DiskImageResource::create("small.tiles", f);
  EXPECT_THROW(write_image(*res, pattern(11, 10)), ArgumentErr);
}

TEST_F(DiskImageViewTest, ReadImageReadsEachNativeBlockOnce) {
  ImageView<PixelRGB<uint8>> img;
  read_image(img, "in.tiles");
  EXPECT_EQ(store().reads, blocks(50, 37, Vector2i(16, 8)));
  expect_same(img, pattern(50, 37));
}

TEST_F(DiskImageViewTest, CopyResourceConvertsInBandsOfDestinationBlocks) {
  g_create_block = Vector2i(32, 12);  // not aligned with the source's 16x8 blocks
  auto src = DiskImageResource::open("in.tiles");
  auto dst = DiskImageResource::create("copy.tiles", src->format());
  ProgressCallback progress;
  RasterizeOptions options;
  options.progress = &progress;
  copy_resource(*dst, *src, options);
  EXPECT_EQ(store().writes, blocks(50, 37, g_create_block));
  EXPECT_EQ(store().flushes, 1);
  EXPECT_DOUBLE_EQ(progress.progress(), 1.0);
  expect_same(stored("copy.tiles"), pattern(50, 37));
}

TEST_F(DiskImageViewTest, CopyResourceOfDifferentSizesIsAnArgumentError) {
  auto src = DiskImageResource::open("in.tiles");
  ImageFormat f = src->format();
  f.rows += 1;
  auto dst = DiskImageResource::create("copy.tiles", f);
  EXPECT_THROW(copy_resource(*dst, *src), ArgumentErr);
}

TEST_F(DiskImageViewTest, PngThroughDiskImageViewMatchesReadImage) {
  std::string const file = (std::filesystem::temp_directory_path() /
                            ("vw_div_" + std::to_string(::getpid()) + ".png")).string();
  write_image(file, pattern(40, 30));
  DiskImageView<PixelRGB<uint8>> view(file);
  EXPECT_EQ(view.block_size(), Vector2i(40, 30));  // PNG is read whole
  ImageView<PixelRGB<uint8>> flipped = flip_vertical(view);
  expect_same(flipped, flip_vertical(pattern(40, 30)));
  // Copying PNG -> tiles -> PNG through copy_resource keeps every pixel.
  auto src = DiskImageResource::open(file);
  auto dst = DiskImageResource::create("png.tiles", src->format());
  copy_resource(*dst, *src);
  expect_same(stored("png.tiles"), pattern(40, 30));
  std::filesystem::remove(file);
}

TEST_F(DiskImageViewTest, OpeningAMissingFileIsAnIOErr) {
  EXPECT_THROW(DiskImageView<PixelRGB<uint8>>("missing.tiles"), IOErr);
  EXPECT_THROW(DiskImageView<PixelRGB<uint8>>("/nonexistent/dir/file.png"), IOErr);
}

TEST(DiskImageViewConcurrency, ManyThreadsReadingOneViewSeeTheSamePixels) {
  DiskImageResource::register_file_type(".tiles", &TiledMemoryResource::open, &TiledMemoryResource::create);
  {
    std::lock_guard lock(store().mutex);
    store().files["big.tiles"] = Stored{pattern(300, 200), Vector2i(32, 16)};
  }
  Cache cache(64 * 1024);  // small: blocks are evicted and reread while threads run
  DiskImageView<PixelRGB<uint8>> view("big.tiles", cache);
  for (int rep = 0; rep < 3; ++rep) {
    ImageView<PixelRGB<uint8>> out(300, 200);
    RasterizeOptions options;
    options.num_threads = 4;
    options.tile_size = Vector2i(0, 7);
    rasterize(view, out, options);
    expect_same(out, pattern(300, 200));
  }
}

} // namespace
