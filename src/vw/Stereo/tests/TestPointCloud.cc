#include <vw/Stereo/PointCloud.h>

#include <vw/Core/Exception.h>
#include <vw/FileIO/DiskImageResource.h>
#include <vw/FileIO/PixelFormat.h>
#include <vw/FileIO/ReadWrite.h>
#include <vw/Image/Manipulation.h>

#include "../../FileIO/tests/ScratchDirTest.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>

using namespace vw;
using namespace vw::stereo;

namespace {
using PointCloudTest = NamedScratchDirTest<"stereo_pointcloud">;

std::string file_bytes(std::string const& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

double double_at(std::string const& bytes, std::size_t offset) {  // little-endian
  std::uint64_t bits = 0;
  for (int i = 0; i < 8; ++i) bits |= std::uint64_t(static_cast<unsigned char>(bytes[offset + i])) << (8 * i);
  double v;
  std::memcpy(&v, &bits, 8);
  return v;
}

/// 3 x 2 with two empty points and a NaN: three to write.
ImageView<Vector3> small_cloud() {
  ImageView<Vector3> c(3, 2);
  c(0, 0) = Vector3(1.5, -2, 1e6 + 0.125);
  c(2, 0) = Vector3(0, 0, 3);
  c(1, 1) = Vector3(std::numeric_limits<double>::quiet_NaN(), 1, 1);
  c(2, 1) = Vector3(-7, 8, -9);
  return c;
}
}  // namespace

TEST_F(PointCloudTest, PlyHoldsTheNonZeroPointsAsLittleEndianDoubles) {
  EXPECT_EQ(write_point_cloud_ply(path("c.ply"), small_cloud()), 3u);
  std::string const bytes = file_bytes(path("c.ply"));
  std::string const header =
      "ply\nformat binary_little_endian 1.0\ncomment NASA Vision Workbench point cloud\nelement vertex 3\n"
      "property double x\nproperty double y\nproperty double z\nend_header\n";
  ASSERT_EQ(bytes.size(), header.size() + 3 * 24);
  EXPECT_EQ(bytes.substr(0, header.size()), header);
  std::size_t const o = header.size();
  EXPECT_EQ(double_at(bytes, o), 1.5);
  EXPECT_EQ(double_at(bytes, o + 16), 1e6 + 0.125);
  EXPECT_EQ(double_at(bytes, o + 24 + 16), 3.0);  // (0, 0, 3) is a point
  EXPECT_EQ(double_at(bytes, o + 48), -7.0);
  EXPECT_EQ(double_at(bytes, o + 64), -9.0);
  EXPECT_EQ(entries(), 1);
}

TEST_F(PointCloudTest, PlyWithColours) {
  ImageView<PixelRGB<uint8>> rgb(3, 2);
  rgb(0, 0) = PixelRGB<uint8>(10, 20, 30);
  rgb(2, 0) = PixelRGB<uint8>(40, 50, 60);
  rgb(2, 1) = PixelRGB<uint8>(255, 0, 7);
  EXPECT_EQ(write_point_cloud_ply(path("c.ply"), small_cloud(), rgb), 3u);
  std::string const bytes = file_bytes(path("c.ply"));
  std::size_t const end = bytes.find("end_header\n");
  ASSERT_NE(end, std::string::npos);
  EXPECT_NE(bytes.find("property uchar red\nproperty uchar green\nproperty uchar blue\n"), std::string::npos);
  std::size_t const o = end + 11;
  ASSERT_EQ(bytes.size(), o + 3 * 27);
  EXPECT_EQ(static_cast<unsigned char>(bytes[o + 24]), 10);
  EXPECT_EQ(static_cast<unsigned char>(bytes[o + 27 + 26]), 60);
  EXPECT_EQ(double_at(bytes, o + 54), -7.0);
  EXPECT_EQ(static_cast<unsigned char>(bytes[o + 54 + 24]), 255);
  EXPECT_EQ(static_cast<unsigned char>(bytes[o + 54 + 26]), 7);
  EXPECT_THROW(write_point_cloud_ply(path("d.ply"), small_cloud(), ImageView<PixelRGB<uint8>>(2, 2)), ArgumentErr);
}

TEST_F(PointCloudTest, PlyIsWrittenAtomically) {
  write_point_cloud_ply(path("c.ply"), small_cloud());
  ImageView<Vector3> one(1, 1);
  one(0, 0) = Vector3(1, 2, 3);
  write_point_cloud_ply(path("c.ply"), one);  // replaces it
  EXPECT_NE(file_bytes(path("c.ply")).find("element vertex 1\n"), std::string::npos);
  EXPECT_EQ(entries(), 1);  // no temporary left
  EXPECT_THROW(write_point_cloud_ply(path("missing/c.ply"), one), IOErr);
  EXPECT_EQ(entries(), 1);
}

TEST_F(PointCloudTest, ThreeChannelFloatTiffThroughWriteImage) {
  ImageView<Vector3> const cloud = small_cloud();
  write_image(path("c-PC.tif"), cloud);
  auto const res = DiskImageResource::open(path("c-PC.tif"));
  EXPECT_EQ(num_channels(res->pixel_format()) * res->planes(), 3);
  EXPECT_EQ(res->channel_type(), VW_CHANNEL_FLOAT64);
  ImageView<Vector3> back;
  read_image(back, path("c-PC.tif"));
  ASSERT_EQ(back.cols(), 3);
  EXPECT_EQ(back(0, 0), cloud(0, 0));
  EXPECT_EQ(back(2, 1), cloud(2, 1));
  EXPECT_TRUE(std::isnan(back(1, 1)[0]));
  ImageView<Vector3f> single;  // float32 clouds, as viewers prefer, through a pixel cast
  write_image(path("c-PC32.tif"), ImageView<Vector3f>(pixel_cast<Vector3f>(cloud)));
  EXPECT_EQ(DiskImageResource::open(path("c-PC32.tif"))->channel_type(), VW_CHANNEL_FLOAT32);
  read_image(single, path("c-PC32.tif"));
  EXPECT_EQ(single(2, 1), Vector3f(-7, 8, -9));
  EXPECT_EQ(entries(), 2);
}
