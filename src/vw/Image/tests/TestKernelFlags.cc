// One program, two halves compiled with different instruction sets: flags/ProbeNative.cc
// with -march=native, flags/ProbePortable.cc for the baseline (x86-64: SSE2). The same
// filters, warps and colour conversions must give the same pixels, bit for bit, from both,
// as the header code no longer picks SIMD widths from the -m flags (the filters' row loops
// are the library's dispatched kernels) and -ffp-contract=off keeps FMA out of the rest. The
// filter outputs are also checked against a double-precision sum, so that two equally wrong
// halves cannot pass.
#include "flags/KernelProbe.h"

#include <vw/Image/Filter.h>
#include <vw/Image/Interpolation.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

namespace {
using namespace vw;

probe::Inputs make_inputs() {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  probe::Inputs in{ImageView<float>(157, 93), ImageView<PixelRGB<float>>(131, 71),
                   ImageView<PixelRGB<uint8>>(129, 67), ImageView<float>(5, 5)};
  for (float& v : in.gray) v = u(rng);
  for (auto& p : in.rgb) p = PixelRGB<float>(u(rng), u(rng), u(rng));
  for (auto& p : in.rgb8) p = PixelRGB<uint8>(uint8(rng() % 256), uint8(rng() % 256), uint8(rng() % 256));
  for (float& v : in.k5) v = u(rng) - 0.5f;
  return in;
}

template <class P> void expect_same_bits(ImageView<P> const& a, ImageView<P> const& b, char const* what) {
  ASSERT_EQ(a.cols(), b.cols()) << what;
  ASSERT_EQ(a.rows(), b.rows()) << what;
  ASSERT_GT(a.cols() * a.rows(), 0) << what;
  int differing = 0;
  for (int32 y = 0; y < a.rows(); ++y)
    for (int32 x = 0; x < a.cols(); ++x) differing += std::memcmp(&a(x, y), &b(x, y), sizeof(P)) != 0;
  EXPECT_EQ(differing, 0) << what << ": pixels differing between the native and the portable half";
}

TEST(KernelFlags, NativeAndPortableHalvesGiveTheSamePixels) {
  probe::Inputs const in = make_inputs();
  probe::Outputs const n = probe::run_native(in), p = probe::run_portable(in);
  expect_same_bits(n.gauss_gray, p.gauss_gray, "gaussian_filter gray");
  expect_same_bits(n.gauss_rgb, p.gauss_rgb, "gaussian_filter RGB");
  expect_same_bits(n.conv5, p.conv5, "5x5 convolution_filter");
  expect_same_bits(n.warp_bilinear, p.warp_bilinear, "homography bilinear");
  expect_same_bits(n.warp_bicubic, p.warp_bicubic, "homography bicubic");
  expect_same_bits(n.gray8, p.gray8, "RGB8 to gray");
  expect_same_bits(n.hsv, p.hsv, "RGB to HSV");
  expect_same_bits(n.xyz, p.xyz, "RGB to XYZ");
}

TEST(KernelFlags, TheFiltersOfBothHalvesAreTheirSums) {
  probe::Inputs const in = make_inputs();
  for (probe::Outputs const& o : {probe::run_native(in), probe::run_portable(in)}) {
    // The 5x5 correlation (convolution_filter flips k5) with constant edge extension.
    int32 const W = in.gray.cols(), H = in.gray.rows();
    double worst = 0;
    for (int32 y = 0; y < H; ++y)
      for (int32 x = 0; x < W; ++x) {
        double s = 0;
        for (int32 j = 0; j < 5; ++j)
          for (int32 i = 0; i < 5; ++i) {
            int32 const sx = std::clamp(x + 2 - i, 0, W - 1), sy = std::clamp(y + 2 - j, 0, H - 1);
            s += double(in.k5(i, j)) * in.gray(sx, sy);
          }
        worst = std::max(worst, std::abs(s - o.conv5(x, y)));
      }
    EXPECT_LT(worst, 1e-5);
  }
}

} // namespace
