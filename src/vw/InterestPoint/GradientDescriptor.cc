#include <vw/Core/ThreadPool.h>
#include <vw/InterestPoint/GradientDescriptor.h>

#include <algorithm>
#include <cmath>

namespace vw::ip {
namespace {

constexpr float kTwoPi = 6.28318531f;
constexpr int kOrientationBins = 36;

// (-pi, pi]
float wrap_angle(float a) {
  a = std::fmod(a, kTwoPi);
  if (a <= -kTwoPi / 2) a += kTwoPi;
  if (a > kTwoPi / 2) a -= kTwoPi;
  return a;
}

template <class Points> void describe_all(Points& points, ImageView<float> const& image,
                                          GradientHistogramDescriptor const& d) {
  if (points.empty()) return;
  DoGScaleSpace const space(image, DoGScaleSpaceParams{}, false, d.num_threads);
  std::vector<InterestPoint*> ptrs;
  for (InterestPoint& p : points) ptrs.push_back(&p);
  parallel_for(ptrs.size(), [&](std::size_t i) { d.describe(space, *ptrs[i]); }, d.num_threads);
}

} // namespace

std::vector<float> dominant_orientations(ScalePlane const& mag, ScalePlane const& ang, float x, float y,
                                         float sigma, float peak_ratio) {
  float const sw = 1.5f * sigma;
  int const radius = std::max(1, int(std::lround(3 * sw)));
  int const ix = int(std::lround(x)), iy = int(std::lround(y));
  float const ex = -1.f / (2 * sw * sw);
  float hist[kOrientationBins + 1] = {};  // bin 36 folds into bin 0
  std::vector<float> wx(std::size_t(2 * radius + 1));
  for (int d = -radius; d <= radius; ++d) {
    float const o = float(ix + d) - x;
    wx[d + radius] = std::exp(o * o * ex);
  }
  int const x0 = std::max(1, ix - radius), x1 = std::min(mag.w - 2, ix + radius);
  for (int yy = std::max(1, iy - radius); yy <= std::min(mag.h - 2, iy + radius); ++yy) {
    float const oy = float(yy) - y, wy = std::exp(oy * oy * ex);
    float const* m = mag.row(yy);
    float const* a = ang.row(yy);
    for (int xx = x0; xx <= x1; ++xx) {
      float const v = m[xx] * wx[xx - ix + radius] * wy;
      float const b = a[xx] * (kOrientationBins / kTwoPi);  // [0, 36]
      int const b0 = std::min(int(b), kOrientationBins - 1);
      float const f = b - float(b0);
      hist[b0] += v * (1 - f);
      hist[b0 + 1] += v * f;
    }
  }
  hist[0] += hist[kOrientationBins];
  float smooth[kOrientationBins];
  float top = 0;
  for (int i = 0; i < kOrientationBins; ++i) {
    auto at = [&](int k) { return hist[(i + k + kOrientationBins) % kOrientationBins]; };
    smooth[i] = (at(-2) + at(2)) * (1.f / 16) + (at(-1) + at(1)) * (4.f / 16) + at(0) * (6.f / 16);
    top = std::max(top, smooth[i]);
  }
  std::vector<float> out;
  if (!(top > 0)) return out;
  for (int i = 0; i < kOrientationBins; ++i) {
    float const l = smooth[(i + kOrientationBins - 1) % kOrientationBins], c = smooth[i],
                rr = smooth[(i + 1) % kOrientationBins];
    if (!(c > l && c > rr && c >= peak_ratio * top)) continue;
    float const bin = float(i) + 0.5f * (l - rr) / (l - 2 * c + rr);
    out.push_back(wrap_angle(bin * (kTwoPi / kOrientationBins)));
  }
  return out;
}

void GradientHistogramDescriptor::describe(ScalePlane const& mag, ScalePlane const& ang, float x, float y,
                                           float sigma, float orientation, Vector<float>& out) const {
  int const d = cells, n = bins, dp = d + 2, np = n + 2;
  float const hw = cell_width * sigma;
  double const diag = std::hypot(double(mag.w), double(mag.h));
  int const radius = int(std::min(diag, double(std::lround(hw * 1.41421356f * (d + 1) * 0.5f))));
  int const ix = int(std::lround(x)), iy = int(std::lround(y));
  float const cos_t = std::cos(orientation) / hw, sin_t = std::sin(orientation) / hw;
  // Grid coordinates + 1 (so that the cells a pixel touches are >= 0 and truncation floors).
  float const half = 0.5f * float(d) + 0.5f;
  // Gaussian over the grid, sigma = half its width (in cells): separable in the offsets.
  float const ex = -1.f / (0.5f * float(d) * float(d) * hw * hw);
  std::vector<float> wx(std::size_t(2 * radius + 1)), wy(std::size_t(2 * radius + 1));
  for (int k = -radius; k <= radius; ++k) {
    float const ox = float(ix + k) - x, oy = float(iy + k) - y;
    wx[k + radius] = std::exp(ox * ox * ex);
    wy[k + radius] = std::exp(oy * oy * ex);
  }
  // (d + 2) x (d + 2) x (n + 2) bins: the padding takes the spill past the grid's edges and
  // past the last orientation bin without tests; the orientation spill folds back below.
  std::vector<float> hist(std::size_t(dp * dp * np), 0.f);
  float const bin_scale = float(n) / kTwoPi, ori = orientation < 0 ? orientation + kTwoPi : orientation;
  int const x0 = std::max(1, ix - radius), x1 = std::min(mag.w - 2, ix + radius);
  for (int yy = std::max(1, iy - radius); yy <= std::min(mag.h - 2, iy + radius); ++yy) {
    float const oy = float(yy) - y, wyy = wy[yy - iy + radius];
    float const* m = mag.row(yy);
    float const* a = ang.row(yy);
    // The columns whose grid position can fall inside (0, d + 1)^2: the intersection of two
    // slabs, widened by a pixel; the test below settles the edges.
    double lo = x0, hi = x1;
    auto slab = [&](double f0, double slope) {  // f(xx) = f0 + slope (xx - x) in (0, d + 1)
      if (std::abs(slope) < 1e-12) {
        if (!(f0 > 0 && f0 < d + 1)) hi = lo - 1;
        return;
      }
      double a = x - f0 / slope, b = x + (d + 1 - f0) / slope;
      if (a > b) std::swap(a, b);
      lo = std::max(lo, a - 1), hi = std::min(hi, b + 1);
    };
    slab(oy * sin_t + half, cos_t);
    slab(oy * cos_t + half, -sin_t);
    if (lo > hi) continue;
    int const xs = int(std::ceil(lo)), xe = int(std::floor(hi));
    float cb = (float(xs) - x) * cos_t + oy * sin_t + half;
    float rb = -(float(xs) - x) * sin_t + oy * cos_t + half;
    for (int xx = xs; xx <= xe; ++xx, cb += cos_t, rb -= sin_t) {
      if (!(rb > 0 && rb < float(d + 1) && cb > 0 && cb < float(d + 1))) continue;
      float const v = m[xx] * wx[xx - ix + radius] * wyy;
      float ob = (a[xx] - ori) * bin_scale;
      ob += ob < 0 ? float(n) : 0.f;
      int const r0 = int(rb), c0 = int(cb), o0 = std::min(int(ob), n - 1);
      float const fr = rb - float(r0), fc = cb - float(c0), fo = ob - float(o0);
      float const v1 = v * fr, v0 = v - v1;
      float const v11 = v1 * fc, v10 = v1 - v11, v01 = v0 * fc, v00 = v0 - v01;
      float* h = &hist[std::size_t((r0 * dp + c0) * np + o0)];
      h[0] += v00 * (1 - fo), h[1] += v00 * fo;
      h[np] += v01 * (1 - fo), h[np + 1] += v01 * fo;
      h[dp * np] += v10 * (1 - fo), h[dp * np + 1] += v10 * fo;
      h[dp * np + np] += v11 * (1 - fo), h[dp * np + np + 1] += v11 * fo;
    }
  }
  std::vector<float> desc(std::size_t(d * d * n));
  for (int r = 0; r < d; ++r)
    for (int c = 0; c < d; ++c) {
      float const* h = &hist[std::size_t(((r + 1) * dp + c + 1) * np)];
      float* o = &desc[std::size_t((r * d + c) * n)];
      for (int k = 0; k < n; ++k) o[k] = h[k];
      o[0] += h[n];
      o[1 % n] += h[n + 1];
    }
  // Unit L2, clamped, unit L2 again; then RootSIFT.
  auto l2 = [&] {
    double s = 0;
    for (float v : desc) s += double(v) * v;
    return float(std::sqrt(s));
  };
  float norm = l2();
  if (norm > 0) {
    float const cap = clamp * norm;
    for (float& v : desc) v = std::min(v, cap);
    norm = l2();
  }
  float const inv = norm > 0 ? 1.f / norm : 0.f;
  for (float& v : desc) v *= inv;
  if (root) {
    double s = 0;
    for (float v : desc) s += v;
    float const l1 = s > 0 ? float(1 / s) : 0.f;
    for (float& v : desc) v = std::sqrt(v * l1);
  }
  out.set_size(desc.size());
  std::copy(desc.begin(), desc.end(), out.begin());
}

void GradientHistogramDescriptor::describe(DoGScaleSpace const& space, InterestPoint& point) const {
  if (space.octaves() == 0) {
    point.descriptor.set_size(std::size_t(size()));
    std::fill(point.descriptor.begin(), point.descriptor.end(), 0.f);
    return;
  }
  // The window sizes are in units of the blur of the plane the point was found on.
  float const blur = point.scale / space.dog_scale_factor();
  int o, s;
  space.locate(blur, o, s);
  float const step = space.octave_step(o);
  ScaleSpaceOctave const& oct = space.octave(o);
  describe(oct.mag[std::size_t(s)], oct.ang[std::size_t(s)], point.x / step, point.y / step, blur / step,
           point.orientation, point.descriptor);
}

void generate_descriptors(std::vector<InterestPoint>& points, ImageView<float> const& image,
                          GradientHistogramDescriptor const& descriptor) {
  describe_all(points, image, descriptor);
}

void generate_descriptors(std::list<InterestPoint>& points, ImageView<float> const& image,
                          GradientHistogramDescriptor const& descriptor) {
  describe_all(points, image, descriptor);
}

} // namespace vw::ip
