#include <vw/Stereo/CorrelatorView.h>

#include <vw/Core/Exception.h>
#include <vw/FileIO/DiskImageView.h>
#include <vw/FileIO/ReadWrite.h>
#include <vw/Image/Manipulation.h>
#include <vw/Image/Rasterize.h>

#include "PyramidTestSupport.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <mutex>

using namespace vw;
using namespace vw::stereo;
using vw::stereo::test::all_valid;
using vw::stereo::test::share_equal;
using vw::stereo::test::shifted_pair;
using vw::stereo::test::texture;

namespace {
using Disparity = ImageView<PixelMask<Vector2f>>;


bool identical(Disparity const& a, Disparity const& b) {
  if (a.cols() != b.cols() || a.rows() != b.rows()) return false;
  for (int y = 0; y < a.rows(); ++y)
    for (int x = 0; x < a.cols(); ++x)
      if (a(x, y).valid() != b(x, y).valid() || (a(x, y).valid() && a(x, y).child() != b(x, y).child())) return false;
  return true;
}

// A procedural image of any size (the texture shifted by `shift`) that records the box of
// every region read from it.
class RecordingTexture : public ImageViewBase<RecordingTexture> {
public:
  struct Log {
    std::mutex mutex;
    BBox2i touched;
  };
  using pixel_type = PixelGray<float>;
  using result_type = pixel_type;
  using prerasterize_type = BufferView<pixel_type>;
  RecordingTexture(int32 cols, int32 rows, int32 shift, Log* log) : m_cols(cols), m_rows(rows), m_shift(shift), m_log(log) {}
  int32 cols() const { return m_cols; }
  int32 rows() const { return m_rows; }
  int32 planes() const { return 1; }
  pixel_type operator()(int32 x, int32 y, int32 = 0) const { return pixel_type(texture(x - m_shift, y)); }
  prerasterize_type prerasterize(BBox2i const& bbox) const {
    {
      std::lock_guard<std::mutex> lock(m_log->mutex);
      m_log->touched.grow(bbox);
    }
    ImageView<pixel_type> out(bbox.width(), bbox.height());
    for (int32 y = 0; y < bbox.height(); ++y)
      for (int32 x = 0; x < bbox.width(); ++x) out(x, y) = (*this)(bbox.min().x() + x, bbox.min().y() + y);
    return prerasterize_type(out, bbox.min().x(), bbox.min().y(), m_cols, m_rows);
  }
  template <class DestT> void rasterize(DestT const& dest, BBox2i const& bbox) const {
    prerasterize_type const block = prerasterize(bbox);
    for (int32 y = 0; y < bbox.height(); ++y)
      for (int32 x = 0; x < bbox.width(); ++x) dest(x, y) = block(bbox.min().x() + x, bbox.min().y() + y);
  }

private:
  int32 m_cols, m_rows, m_shift;
  Log* m_log;
};

// A mask of any size, valid everywhere.
class AllValid : public ImageViewBase<AllValid> {
public:
  using pixel_type = uint8;
  using result_type = uint8;
  using prerasterize_type = AllValid;
  AllValid(int32 cols, int32 rows) : m_cols(cols), m_rows(rows) {}
  int32 cols() const { return m_cols; }
  int32 rows() const { return m_rows; }
  int32 planes() const { return 1; }
  uint8 operator()(int32, int32, int32 = 0) const { return 255; }
  AllValid const& prerasterize(BBox2i const&) const { return *this; }

private:
  int32 m_cols, m_rows;
};
}  // namespace

// The guide's example (§12.2), as written, on images read from disk.
TEST(CorrelatorView, TheGuidesExample) {
  auto const pair = shifted_pair(260, 200, -11, 3);
  std::filesystem::path const dir = std::filesystem::temp_directory_path() / "vw_correlator_view_guide";
  std::filesystem::create_directories(dir);
  write_image((dir / "left.tif").string(), pair.left);
  write_image((dir / "right.tif").string(), pair.right);
  DiskImageView<PixelGray<float>> left_disk_image((dir / "left.tif").string());
  DiskImageView<PixelGray<float>> right_disk_image((dir / "right.tif").string());
  ImageView<uint8> left_mask = all_valid(260, 200), right_mask = all_valid(260, 200);
  BBox2i search_range(-20, -6, 40, 12);

  CorrelatorView<PixelGray<float>, vw::uint8, SlogStereoPreprocessingFilter> corr_view(
      left_disk_image, right_disk_image, left_mask, right_mask, SlogStereoPreprocessingFilter(1.5));
  corr_view.set_search_range(search_range);
  corr_view.set_kernel_size(Vector2i(25, 25));
  corr_view.set_correlator_options(1, ABS_DIFF_CORRELATOR);

  // Begin processing
  ImageView<PixelMask<Vector2f> > disparity_map = corr_view;

  ASSERT_EQ(disparity_map.cols(), 260);
  ASSERT_EQ(disparity_map.rows(), 200);
  EXPECT_GT(share_equal(disparity_map, BBox2i(40, 30, 180, 140), -11, 3), 0.99);
  std::filesystem::remove_all(dir);
}

TEST(CorrelatorView, DefaultsAndSetters) {
  auto const pair = shifted_pair(64, 64, 0, 0);
  CorrelatorView<PixelGray<float>, uint8, NullStereoPreprocessingFilter> view(
      pair.left, pair.right, all_valid(64, 64), all_valid(64, 64), NullStereoPreprocessingFilter());
  EXPECT_EQ(view.search_range(), BBox2i(-50, -50, 100, 100));
  EXPECT_EQ(view.kernel_size(), Vector2i(24, 24));
  EXPECT_EQ(view.cost_blur(), 1);
  EXPECT_EQ(view.correlator_type(), ABS_DIFF_CORRELATOR);
  EXPECT_FLOAT_EQ(view.cross_corr_threshold(), 2.0f);
  EXPECT_FLOAT_EQ(view.corr_score_threshold(), 1.3f);
  EXPECT_TRUE(view.pyramid());
  view.set_correlator_options(3, SQR_DIFF_CORRELATOR);
  view.set_cross_corr_threshold(-1);
  view.set_corr_score_threshold(1);
  view.set_pyramid(false);
  EXPECT_EQ(view.cost_blur(), 3);
  EXPECT_EQ(view.correlator_type(), SQR_DIFF_CORRELATOR);
  EXPECT_FLOAT_EQ(view.cross_corr_threshold(), -1.0f);
  EXPECT_FALSE(view.pyramid());
  EXPECT_THROW(view.set_search_range(BBox2i(Vector2i(0, 0), Vector2i(-1, 3))), ArgumentErr);
  EXPECT_THROW(view.set_kernel_size(Vector2i(0, 3)), ArgumentErr);
  EXPECT_THROW(view.set_correlator_options(0, ABS_DIFF_CORRELATOR), ArgumentErr);
  EXPECT_THROW(view.set_pyramid_levels(0), ArgumentErr);
}

TEST(CorrelatorView, SizeMismatchOrSeveralChannelsIsAnArgumentError) {
  ImageView<PixelGray<float>> a(50, 40), b(50, 41);
  using View = CorrelatorView<PixelGray<float>, uint8, NullStereoPreprocessingFilter>;
  EXPECT_THROW(View(a, b, all_valid(50, 40), all_valid(50, 41), NullStereoPreprocessingFilter()), ArgumentErr);
  EXPECT_THROW(View(a, a, all_valid(50, 41), all_valid(50, 40), NullStereoPreprocessingFilter()), ArgumentErr);
  ImageView<PixelRGB<float>> rgb(50, 40);
  using RgbView = CorrelatorView<PixelRGB<float>, uint8, NullStereoPreprocessingFilter>;
  EXPECT_THROW(RgbView(rgb, rgb, all_valid(50, 40), all_valid(50, 40), NullStereoPreprocessingFilter()), ArgumentErr);
  ImageView<float> planes(50, 40, 2);
  using PlaneView = CorrelatorView<float, uint8, NullStereoPreprocessingFilter>;
  EXPECT_THROW(PlaneView(planes, planes, all_valid(50, 40), all_valid(50, 40), NullStereoPreprocessingFilter()),
               ArgumentErr);
}

// Each run builds a new view, so no block comes from the cache of an earlier one.
TEST(CorrelatorView, SameMapForAnyTileSizeAndThreadCount) {
  // Two disparities (a step at right column 150), over 2 × 2 blocks.
  auto const pair = shifted_pair(300, 280, [](int x) { return x < 150 ? -9 : -3; }, 1);
  auto run = [&](bool pyramid, Vector2i tile, int threads) {
    CorrelatorView<PixelGray<float>, uint8, LogStereoPreprocessingFilter> view(
        pair.left, pair.right, all_valid(300, 280), all_valid(300, 280), LogStereoPreprocessingFilter(1.0), pyramid);
    view.set_search_range(BBox2i(-16, -3, 32, 6));
    view.set_kernel_size(Vector2i(9, 9));
    Disparity out(300, 280);
    RasterizeOptions options;
    options.tile_size = tile;
    options.num_threads = threads;
    rasterize(view, out, options);
    return out;
  };
  for (bool pyramid : {true, false}) {
    Disparity const reference = run(pyramid, Vector2i(0, 0), 2);
    EXPECT_GT(share_equal(reference, BBox2i(30, 20, 110, 240), -9, 1), 0.99) << pyramid;
    EXPECT_GT(share_equal(reference, BBox2i(170, 20, 110, 240), -3, 1), 0.99) << pyramid;
    struct Run {
      Vector2i tile;
      int threads;
    };
    for (Run r : {Run{Vector2i(64, 64), 1}, Run{Vector2i(100, 37), 2}, Run{Vector2i(300, 280), 1}, Run{Vector2i(0, 16), 2}})
      EXPECT_TRUE(identical(run(pyramid, r.tile, r.threads), reference)) << r.tile << " " << r.threads;
  }
}

TEST(CorrelatorView, PyramidAgreesWithTheOptimizedCorrelator) {
  // Over 2 × 2 blocks, a step at right column 150.
  auto const pair = shifted_pair(320, 290, [](int x) { return x < 150 ? 14 : 4; }, -2);
  auto run = [&](bool pyramid) {
    CorrelatorView<PixelGray<float>, uint8, NullStereoPreprocessingFilter> view(
        pair.left, pair.right, all_valid(320, 290), all_valid(320, 290), NullStereoPreprocessingFilter(), pyramid);
    view.set_search_range(BBox2i(-20, -4, 40, 8));
    view.set_kernel_size(Vector2i(11, 11));
    return Disparity(view);
  };
  Disparity const p = run(true), o = run(false);
  long same = 0, total = 0;
  for (int y = 20; y < 270; ++y)
    for (int x = 30; x < 290; ++x) {
      if (x >= 125 && x < 160) continue;  // the step and its occlusion
      ++total;
      same += p(x, y).valid() == o(x, y).valid() && (!p(x, y).valid() || p(x, y).child() == o(x, y).child());
    }
  EXPECT_GT(double(same) / double(total), 0.99) << same << " of " << total;
}

TEST(CorrelatorView, MasksAreRespected) {
  auto const pair = shifted_pair(300, 300, 6, 0);
  ImageView<uint8> lmask = all_valid(300, 300), rmask = all_valid(300, 300);
  for (int y = 250; y < 280; ++y)  // across the block boundary at 256
    for (int x = 240; x < 270; ++x) lmask(x, y) = 0;
  for (int y = 50; y < 80; ++y)
    for (int x = 56; x < 86; ++x) rmask(x, y) = 0;
  for (bool pyramid : {true, false}) {
    CorrelatorView<PixelGray<float>, uint8, NullStereoPreprocessingFilter> view(
        pair.left, pair.right, lmask, rmask, NullStereoPreprocessingFilter(), pyramid);
    view.set_search_range(BBox2i(-12, -4, 24, 8));
    view.set_kernel_size(Vector2i(9, 9));
    Disparity const d = view;
    for (int y = 250; y < 280; ++y)
      for (int x = 240; x < 270; ++x) EXPECT_FALSE(d(x, y).valid());
    for (int y = 0; y < 300; ++y)
      for (int x = 0; x < 300; ++x)
        if (d(x, y).valid()) {
          int const rx = x + int(d(x, y).child().x()), ry = y + int(d(x, y).child().y());
          ASSERT_TRUE(rx >= 0 && ry >= 0 && rx < 300 && ry < 300);
          EXPECT_NE(rmask(rx, ry), 0);
        }
    EXPECT_GT(share_equal(d, BBox2i(100, 100, 100, 100), 6, 0), 0.99) << pyramid;
  }
}

// The reference correlator through the view gives the optimized one's map.
TEST(CorrelatorView, ReferenceAlgorithmEqualsOptimized) {
  auto const pair = shifted_pair(90, 70, 3, -1);
  auto run = [&](CorrelatorAlgorithm a) {
    CorrelatorView<PixelGray<float>, uint8, LogStereoPreprocessingFilter> view(
        pair.left, pair.right, all_valid(90, 70), all_valid(90, 70), LogStereoPreprocessingFilter(1.0));
    view.set_algorithm(a);
    EXPECT_EQ(view.algorithm(), a);
    view.set_search_range(BBox2i(-4, -2, 8, 4));
    view.set_kernel_size(Vector2i(7, 7));
    view.set_correlator_options(2, SQR_DIFF_CORRELATOR);
    return Disparity(view);
  };
  Disparity const opt = run(CorrelatorAlgorithm::OPTIMIZED);
  EXPECT_GT(share_equal(opt, BBox2i(10, 10, 70, 50), 3, -1), 0.99);
  EXPECT_TRUE(identical(run(CorrelatorAlgorithm::REFERENCE), opt));
}

// The SLoG bit-image path on or off gives the same map; On where it cannot run is an error.
TEST(CorrelatorView, BitImageOnAndOffAgree) {
  auto const pair = shifted_pair(200, 150, 5, -1);
  for (bool pyramid : {true, false}) {
    auto run = [&](BitImageMode mode) {
      CorrelatorView<PixelGray<float>, uint8, SlogStereoPreprocessingFilter> view(
          pair.left, pair.right, all_valid(200, 150), all_valid(200, 150), SlogStereoPreprocessingFilter(1.0), pyramid);
      view.set_search_range(BBox2i(-8, -4, 16, 8));
      view.set_kernel_size(Vector2i(11, 11));
      view.set_bit_image(mode);
      EXPECT_EQ(view.bit_image(), mode);
      return Disparity(view);
    };
    Disparity const on = run(BitImageMode::On);
    EXPECT_GT(share_equal(on, BBox2i(20, 20, 160, 110), 5, -1), 0.99) << pyramid;
    EXPECT_TRUE(identical(on, run(BitImageMode::Off))) << pyramid;
  }
  CorrelatorView<PixelGray<float>, uint8, LogStereoPreprocessingFilter> log_view(
      pair.left, pair.right, all_valid(200, 150), all_valid(200, 150), LogStereoPreprocessingFilter(1.0));
  log_view.set_bit_image(BitImageMode::On);
  EXPECT_THROW(Disparity d = log_view, ArgumentErr);
}

// A map of a 40000 × 30000 pair is read only around the region asked for.
TEST(CorrelatorView, ReadsOnlyTheNeededRegions) {
  RecordingTexture::Log llog, rlog;
  RecordingTexture const left(40000, 30000, 0, &llog), right(40000, 30000, 5, &rlog);  // right x + 5 = left x
  AllValid const lmask(40000, 30000);
  CorrelatorView<PixelGray<float>, uint8, NullStereoPreprocessingFilter> view(left, right, lmask, lmask,
                                                                              NullStereoPreprocessingFilter());
  view.set_search_range(BBox2i(-20, -4, 40, 8));
  view.set_kernel_size(Vector2i(9, 9));
  // A region inside the block at (20224, 15104) (256-blocks: 79 × 256, 59 × 256).
  Disparity const d = crop(view, 20300, 15200, 50, 40);
  EXPECT_GT(share_equal(d, BBox2i(0, 0, 50, 40), 5, 0), 0.99);
  BBox2i const block(20224, 15104, 256, 256);
  Vector2i const reach(9 + 1, 9 + 1);
  EXPECT_EQ(llog.touched, BBox2i(block.min() - reach, block.max() + reach));
  EXPECT_EQ(rlog.touched, BBox2i(block.min() + Vector2i(-20, -4) - reach, block.max() + Vector2i(20, 4) + reach + Vector2i(1, 1)));
}
