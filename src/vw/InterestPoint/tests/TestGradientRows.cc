// The scale space's row kernels (detail/GradientRows.h) on every instruction set this CPU
// runs: gradient_row against std::atan2 and against the first target bit for bit, extrema_row
// against a brute-force search, at lengths that leave scalar tails.
#include <vw/Image/RowKernels.h>
#include <vw/InterestPoint/detail/GradientRows.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

namespace {
using namespace vw;

struct ResetTarget {
  ~ResetTarget() { vw::detail::set_row_kernel_target(""); }
};

TEST(GradientRows, GradientMagnitudeAndDirectionOnEveryTarget) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-1, 1);
  for (int len : {1, 7, 37, 130}) {
    std::vector<float> above(len), mid(len + 2), below(len);
    for (auto* v : {&above, &mid, &below})
      for (float& x : *v) x = u(rng);
    mid[0] = mid[2] = 0.5f, above[0] = below[0] = 0.25f;  // pixel 0: gx = gy = 0
    std::vector<float> first_mag, first_ang;
    ResetTarget reset;
    for (std::string const& target : vw::detail::row_kernel_targets()) {
      vw::detail::set_row_kernel_target(target);
      std::vector<float> mag(len), ang(len);
      ip::detail::gradient_row(above.data(), mid.data() + 1, below.data(), mag.data(), ang.data(), len);
      for (int i = 0; i < len; ++i) {
        float const gx = mid[i + 2] - mid[i], gy = below[i] - above[i];
        EXPECT_EQ(mag[i], std::sqrt(gx * gx + gy * gy)) << target << " " << i;
        double ref = std::atan2(double(gy), double(gx));
        if (ref < 0) ref += 2 * 3.14159265358979323846;
        EXPECT_NEAR(std::remainder(ang[i] - ref, 2 * 3.14159265358979323846), 0, 2.5e-4) << target << " " << i;
        EXPECT_GE(ang[i], 0.f);
        EXPECT_LT(ang[i], 6.2831855f);
      }
      if (first_mag.empty()) first_mag = mag, first_ang = ang;
      EXPECT_EQ(mag, first_mag) << target;
      EXPECT_EQ(ang, first_ang) << target;
    }
  }
}

TEST(GradientRows, ExtremaAsABruteForceSearchOnEveryTarget) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-1, 1);
  int const len = 203;
  std::vector<std::vector<float>> rows(9, std::vector<float>(len + 2));
  for (auto& r : rows)
    for (float& x : r) x = u(rng);
  // Plant a plateau (equal to a neighbour counts as an extremum) and a weak one.
  rows[4][51] = rows[4][50] = 2.f;
  rows[4][100] = 0.05f;
  std::vector<float const*> ptrs;
  for (auto& r : rows) ptrs.push_back(r.data() + 1);
  float const threshold = 0.1f;
  std::vector<int32> expected;
  for (int i = 0; i < len; ++i) {
    float const c = ptrs[4][i];
    bool mx = c > threshold, mn = c < -threshold;
    for (int k = 0; k < 9; ++k)
      for (int dx = -1; dx <= 1; ++dx) mx = mx && c >= ptrs[k][i + dx], mn = mn && c <= ptrs[k][i + dx];
    if (mx || mn) expected.push_back(i);
  }
  ASSERT_GE(expected.size(), 2u);
  ResetTarget reset;
  for (std::string const& target : vw::detail::row_kernel_targets()) {
    vw::detail::set_row_kernel_target(target);
    std::vector<int32> out(len);
    out.resize(std::size_t(ip::detail::extrema_row(ptrs.data(), threshold, len, out.data())));
    EXPECT_EQ(out, expected) << target;
  }
}

} // namespace
