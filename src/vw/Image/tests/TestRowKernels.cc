// Tests of <vw/Image/RowKernels.h>: every kernel, for float and double, on every instruction
// set this CPU runs, against a scalar reference computing the documented order exactly
// (bit for bit), at lengths below, at and around the vector widths, from unaligned starts,
// never writing outside [0, len); and a filter through the public API gives the same pixels
// on every instruction set; the interpolation kernels equal interpolate_at, channel for
// channel, for every channel type they are compiled for, gray and RGB, unit and wider strides.
#include <vw/Core/Exception.h>
#include <vw/Image/Filter.h>
#include <vw/Image/Interpolation.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/PixelTypes.h>
#include <vw/Image/RowKernels.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace {
using namespace vw;
using vw::detail::FilterPair;

// Lengths: empty, below one vector (up to 16 floats of AVX-512), the block sizes of the
// kernels (1, 2 and 8 vectors; 4 for the two-row one) and odd lengths between them.
std::vector<std::ptrdiff_t> const kLengths = {0, 1, 2, 3, 4, 5, 7, 8, 9, 15, 16, 17, 31, 32, 33, 47,
                                              63, 64, 65, 127, 128, 129, 200, 255, 256, 257, 301};
constexpr std::ptrdiff_t kGuard = 5;  // checked cells before and after each output row
constexpr float kGuardValue = -12345.0f;

template <class F> std::vector<F> random_values(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<F> v(n);
  for (F& x : v) x = F(u(rng));
  return v;
}

// The orders RowKernels.h states.
template <class F> F ref_value(F const* const* src, F const* w, int32 n, int sym, std::ptrdiff_t i) {
  if (sym == 0) {
    F acc = w[0] * src[0][i];
    for (int32 k = 1; k < n; ++k) acc = acc + w[k] * src[k][i];
    return acc;
  }
  int32 const h = n / 2;
  F acc = n % 2 ? w[h] * src[h][i] : F(0);
  for (int32 k = 0; k < h; ++k)
    acc = acc + w[k] * (sym > 0 ? src[k][i] + src[n - 1 - k][i] : src[k][i] - src[n - 1 - k][i]);
  return acc;
}

template <class F> bool same_bits(F a, F b) { return std::memcmp(&a, &b, sizeof(F)) == 0; }

template <class F> void check_weighted_sum(std::string const& target) {
  unsigned seed = 1;
  for (int32 n : {1, 2, 3, 4, 7, 25})
    for (int sym : {0, 1, -1}) {
      if (sym != 0 && n < 2) continue;
      std::vector<F> w = random_values<F>(std::size_t(n), seed++);
      for (int32 k = 0; k < n / 2 && sym != 0; ++k) w[std::size_t(n - 1 - k)] = F(sym) * w[std::size_t(k)];
      if (sym < 0 && n % 2) w[std::size_t(n / 2)] = F(0);
      for (std::ptrdiff_t len : kLengths) {
        // Row k starts k % 4 elements into its buffer: unaligned, and differently per row.
        std::vector<std::vector<F>> rows(static_cast<std::size_t>(n));
        std::vector<F const*> src(static_cast<std::size_t>(n));
        for (int32 k = 0; k < n; ++k) {
          rows[std::size_t(k)] = random_values<F>(std::size_t(len + 4), seed++);
          src[std::size_t(k)] = rows[std::size_t(k)].data() + k % 4;
        }
        std::vector<F> out(std::size_t(len + 2 * kGuard + 1), F(kGuardValue));
        F* o = out.data() + kGuard + 1;  // unaligned output too
        detail::weighted_sum(o, src.data(), w.data(), n, sym, len);
        for (std::ptrdiff_t i = 0; i < len; ++i) {
          F const want = ref_value(src.data(), w.data(), n, sym, i);
          ASSERT_TRUE(same_bits(o[i], want)) << target << " n " << n << " sym " << sym << " len " << len
                                             << " i " << i << ": " << o[i] << " != " << want;
        }
        for (std::ptrdiff_t g = 1; g <= kGuard; ++g) {
          ASSERT_EQ(o[-g], F(kGuardValue)) << target << " wrote before the row, len " << len;
          ASSERT_EQ(o[len + g - 1], F(kGuardValue)) << target << " wrote after the row, len " << len;
        }
      }
    }
}

template <class F> void check_weighted_sum2(std::string const& target) {
  unsigned seed = 100;
  for (int32 kw : {1, 3, 5})
    for (int32 kh : {2, 3, 5}) {
      int32 const ne = kw * (kh + 1);
      std::vector<FilterPair<F>> pairs(static_cast<std::size_t>(ne));
      std::vector<F> const w0 = random_values<F>(std::size_t(ne), seed++), w1 = random_values<F>(std::size_t(ne), seed++);
      for (int32 e = 0; e < ne; ++e)  // row 0 feeds only the first output, row kh only the second
        pairs[std::size_t(e)] = {e / kw, e % kw, e < kw * kh ? w0[std::size_t(e)] : F(0),
                                 e >= kw ? w1[std::size_t(e)] : F(0)};
      for (std::ptrdiff_t len : kLengths) {
        std::vector<std::vector<F>> rows(static_cast<std::size_t>(ne));
        std::vector<F const*> src(static_cast<std::size_t>(ne));
        for (int32 e = 0; e < ne; ++e) {
          rows[std::size_t(e)] = random_values<F>(std::size_t(len + 3), seed++);
          src[std::size_t(e)] = rows[std::size_t(e)].data() + e % 3;
        }
        std::vector<F> out0(std::size_t(len + 2 * kGuard), F(kGuardValue)), out1 = out0;
        F* o0 = out0.data() + kGuard;
        F* o1 = out1.data() + kGuard;
        detail::weighted_sum2(o0, o1, src.data(), pairs.data(), kw, kh, len);
        for (std::ptrdiff_t i = 0; i < len; ++i) {
          F s0 = pairs[0].w0 * src[0][i];
          for (int32 e = 1; e < kw * kh; ++e) s0 = s0 + pairs[std::size_t(e)].w0 * src[std::size_t(e)][i];
          F s1 = pairs[std::size_t(kw)].w1 * src[std::size_t(kw)][i];
          for (int32 e = kw + 1; e < ne; ++e) s1 = s1 + pairs[std::size_t(e)].w1 * src[std::size_t(e)][i];
          ASSERT_TRUE(same_bits(o0[i], s0)) << target << " kw " << kw << " kh " << kh << " len " << len << " i " << i;
          ASSERT_TRUE(same_bits(o1[i], s1)) << target << " kw " << kw << " kh " << kh << " len " << len << " i " << i;
        }
        for (std::ptrdiff_t g = 1; g <= kGuard; ++g) {
          ASSERT_EQ(o0[-g], F(kGuardValue));
          ASSERT_EQ(o1[-g], F(kGuardValue));
          ASSERT_EQ(o0[len + g - 1], F(kGuardValue));
          ASSERT_EQ(o1[len + g - 1], F(kGuardValue));
        }
      }
    }
}

/// Runs `body(target)` with the kernels forced to each instruction set, then the best again.
template <class Body> void for_each_target(Body const& body) {
  std::vector<std::string> const targets = detail::row_kernel_targets();
  ASSERT_FALSE(targets.empty());
  for (std::string const& t : targets) {
    detail::set_row_kernel_target(t);
    ASSERT_EQ(detail::row_kernel_target(), t);
    body(t);
  }
  detail::set_row_kernel_target("");
}

TEST(RowKernels, TheBestTargetIsChosenAndThePortableOneIsThere) {
  std::vector<std::string> const targets = detail::row_kernel_targets();
  ASSERT_FALSE(targets.empty());
  EXPECT_EQ(detail::row_kernel_target(), targets.front());
  // The portable fallback every CPU runs (Highway's EMU128, or SCALAR where EMU128 is broken).
  EXPECT_TRUE(targets.back() == "EMU128" || targets.back() == "SCALAR") << targets.back();
#if defined(__x86_64__)
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) {
    EXPECT_NE(std::find(targets.begin(), targets.end(), "AVX2"), targets.end());
    EXPECT_TRUE(detail::row_kernel_target() == "AVX2" || detail::row_kernel_target() == "AVX3");
  }
#endif
}

TEST(RowKernels, AnUnknownTargetIsAnArgumentError) {
  EXPECT_THROW(detail::set_row_kernel_target("no-such-isa"), ArgumentErr);
  EXPECT_EQ(detail::row_kernel_target(), detail::row_kernel_targets().front());
}

TEST(RowKernels, WeightedSumIsTheScalarSumOnEveryTarget) {
  for_each_target([](std::string const& t) {
    check_weighted_sum<float>(t);
    check_weighted_sum<double>(t);
  });
}

TEST(RowKernels, WeightedSum2IsTheScalarSumOnEveryTarget) {
  for_each_target([](std::string const& t) {
    check_weighted_sum2<float>(t);
    check_weighted_sum2<double>(t);
  });
}

TEST(RowKernels, FiltersGiveTheSamePixelsOnEveryTarget) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  ImageView<PixelRGB<float>> rgb(123, 77);
  for (auto& p : rgb) p = PixelRGB<float>(u(rng), u(rng), u(rng));
  ImageView<double> gray(97, 61);
  for (double& v : gray) v = u(rng);
  ImageView<float> k5(5, 5);
  for (float& v : k5) v = u(rng) - 0.5f;
  ImageView<PixelRGB<float>> want_g;
  ImageView<double> want_c;
  for_each_target([&](std::string const& t) {
    ImageView<PixelRGB<float>> const g = gaussian_filter(rgb, 2.0);
    ImageView<double> const c = convolution_filter(gray, k5);
    if (want_g.cols() == 0) {
      want_g = g;
      want_c = c;
      return;
    }
    EXPECT_EQ(std::memcmp(g.data(), want_g.data(), sizeof(PixelRGB<float>) * 123 * 77), 0) << t;
    EXPECT_EQ(std::memcmp(c.data(), want_c.data(), sizeof(double) * 97 * 61), 0) << t;
  });
}

// ---- Interpolation kernels ----------------------------------------------------------------

/// Positions over and around a window [x0, x0 + w) x [y0, y0 + h): inside, on and past its
/// edges, and not finite.
std::vector<double> positions(int32 lo, int32 size, int32 n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(lo - 3.0, lo + size + 3.0);
  std::vector<double> v(static_cast<std::size_t>(n));
  for (double& x : v) x = u(rng);
  if (n > 4) v[0] = lo, v[1] = lo + size - 1.0, v[2] = std::numeric_limits<double>::quiet_NaN(), v[3] = lo + 1.0;
  if (n > 5) v[4] = std::numeric_limits<double>::infinity(), v[5] = lo + size - 2.0;
  return v;
}

/// Checks kernel (bilinear or bicubic, per `Interp`) on a window of image `im` (pixels P of
/// channels T), sampling channel `first` of nch channels, against interpolate_at on `ref` (the
/// sampled channels as an image), at n positions.
template <class Interp, class T, class P, class RefP>
void check_interpolation(std::string const& target, ImageView<P> const& im, ImageView<RefP> const& ref, int32 first,
                         int32 nch, int32 n) {
  constexpr int32 N = int32(PixelNumChannels_v<P>);
  constexpr int32 before = std::is_same_v<Interp, BicubicInterpolation> ? 1 : 0;
  constexpr int32 after = std::is_same_v<Interp, BicubicInterpolation> ? 2 : 1;
  int32 const x0 = 3, y0 = 2, w = im.cols() - 5, h = im.rows() - 4;
  detail::SampleWindow<T> const win{reinterpret_cast<T const*>(&im(x0, y0)) + first, N, im.rstride() * N,
                                    x0, y0, w, h, nch};
  std::vector<double> const sx = positions(x0, w, n, unsigned(n)), sy = positions(y0, h, n, unsigned(n + 1));
  T const guard = T(77);
  std::vector<T> out(std::size_t(n) * nch, guard);
  std::vector<unsigned char> inside(std::size_t(n), 2);
  if constexpr (std::is_same_v<Interp, BicubicInterpolation>) detail::bicubic_row(win, sx.data(), sy.data(), n, out.data(), inside.data());
  else detail::bilinear_row(win, sx.data(), sy.data(), n, out.data(), inside.data());
  int32 count = 0;
  for (int32 i = 0; i < n; ++i) {
    double const x = sx[std::size_t(i)], y = sy[std::size_t(i)];
    bool const want_in = x >= x0 + before && x < x0 + w - after && y >= y0 + before && y < y0 + h - after;
    ASSERT_EQ(inside[std::size_t(i)], want_in ? 1 : 0) << target << " at " << x << ", " << y;
    if (!want_in) {
      for (int32 c = 0; c < nch; ++c) ASSERT_EQ(out[std::size_t(i) * nch + c], guard) << target << " wrote outside";
      continue;
    }
    ++count;
    RefP const v = interpolate_at(ref, x, y, 0, Interp());
    for (int32 c = 0; c < nch; ++c) {
      T const want = reinterpret_cast<T const*>(&v)[c];
      ASSERT_TRUE(same_bits(out[std::size_t(i) * nch + c], want))
          << target << " n " << n << " at " << x << ", " << y << " channel " << c << ": "
          << double(out[std::size_t(i) * nch + c]) << " != " << double(want);
    }
  }
  if (n > 20) EXPECT_GT(count, n / 4);  // most positions are inside
}

template <class T> void check_interpolation_type(std::string const& target) {
  std::mt19937 rng(5);
  ImageView<PixelRGB<T>> rgb(41, 29);
  ImageView<T> green(41, 29), gray(37, 23);
  auto value = [&rng]() {
    if constexpr (std::is_floating_point_v<T>) return T(std::uniform_real_distribution<double>(-2.0, 300.0)(rng));
    else return T(std::uniform_int_distribution<int64>(std::numeric_limits<T>::lowest(), std::numeric_limits<T>::max())(rng));
  };
  for (int32 y = 0; y < rgb.rows(); ++y)
    for (int32 x = 0; x < rgb.cols(); ++x) {
      rgb(x, y) = PixelRGB<T>(value(), value(), value());
      green(x, y) = rgb(x, y).g();
    }
  for (T& v : gray) v = value();
  for (int32 n : {0, 1, 3, 7, 8, 17, 64, 129, 300}) {
    check_interpolation<BilinearInterpolation, T>(target, gray, gray, 0, 1, n);
    check_interpolation<BicubicInterpolation, T>(target, gray, gray, 0, 1, n);
    check_interpolation<BilinearInterpolation, T>(target, rgb, rgb, 0, 3, n);
    check_interpolation<BicubicInterpolation, T>(target, rgb, rgb, 0, 3, n);
    check_interpolation<BilinearInterpolation, T>(target, rgb, green, 1, 1, n);  // a column stride of 3
    check_interpolation<BicubicInterpolation, T>(target, rgb, green, 1, 1, n);
  }
}

TEST(RowKernels, InterpolationIsInterpolateAtOnEveryTarget) {
  for_each_target([](std::string const& t) {
    check_interpolation_type<uint8>(t);
    check_interpolation_type<uint16>(t);
    check_interpolation_type<int16>(t);
    check_interpolation_type<float>(t);
    check_interpolation_type<double>(t);
  });
}

} // namespace
