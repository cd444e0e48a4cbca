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

std::vector<float> dominant_orientations(ScalePlane const& plane, float x, float y, float sigma, float peak_ratio) {
  float const sw = 1.5f * sigma;
  int const radius = std::max(1, int(std::lround(3 * sw)));
  int const ix = int(std::lround(x)), iy = int(std::lround(y));
  float const ex = -1.f / (2 * sw * sw);
  float hist[kOrientationBins] = {};
  std::vector<float> wx(std::size_t(2 * radius + 1));
  for (int d = -radius; d <= radius; ++d) {
    float const o = float(ix + d) - x;
    wx[d + radius] = std::exp(o * o * ex);
  }
  for (int dy = -radius; dy <= radius; ++dy) {
    int const yy = iy + dy;
    if (yy <= 0 || yy >= plane.h - 1) continue;
    float const oy = float(yy) - y, wy = std::exp(oy * oy * ex);
    float const* r = plane.row(yy);
    float const* up = plane.row(yy - 1);
    float const* dn = plane.row(yy + 1);
    for (int dx = -radius; dx <= radius; ++dx) {
      int const xx = ix + dx;
      if (xx <= 0 || xx >= plane.w - 1) continue;
      float const gx = r[xx + 1] - r[xx - 1], gy = dn[xx] - up[xx];
      float const mag = std::sqrt(gx * gx + gy * gy) * wx[dx + radius] * wy;
      float b = detail::fast_atan2(gy, gx) * (kOrientationBins / kTwoPi);
      if (b < 0) b += kOrientationBins;
      int const b0 = int(b);
      float const f = b - float(b0);
      hist[b0 % kOrientationBins] += mag * (1 - f);
      hist[(b0 + 1) % kOrientationBins] += mag * f;
    }
  }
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

void GradientHistogramDescriptor::describe(ScalePlane const& plane, float x, float y, float sigma,
                                           float orientation, Vector<float>& out) const {
  int const d = cells, n = bins;
  float const hw = cell_width * sigma;
  double const diag = std::hypot(double(plane.w), double(plane.h));
  int const radius = int(std::min(diag, double(std::lround(hw * 1.41421356f * (d + 1) * 0.5f))));
  int const ix = int(std::lround(x)), iy = int(std::lround(y));
  float const cos_t = std::cos(orientation) / hw, sin_t = std::sin(orientation) / hw;
  float const half = 0.5f * float(d) - 0.5f;
  // Gaussian over the grid, sigma = half its width (in cells): separable in the offsets.
  float const ex = -1.f / (0.5f * float(d) * float(d) * hw * hw);
  std::vector<float> wx(std::size_t(2 * radius + 1)), wy(std::size_t(2 * radius + 1));
  for (int k = -radius; k <= radius; ++k) {
    float const ox = float(ix + k) - x, oy = float(iy + k) - y;
    wx[k + radius] = std::exp(ox * ox * ex);
    wy[k + radius] = std::exp(oy * oy * ex);
  }
  std::vector<float> hist(std::size_t(d * d * n), 0.f);
  float const bin_scale = float(n) / kTwoPi;
  for (int dy = -radius; dy <= radius; ++dy) {
    int const yy = iy + dy;
    if (yy <= 0 || yy >= plane.h - 1) continue;
    float const oy = float(yy) - y;
    float const* r = plane.row(yy);
    float const* up = plane.row(yy - 1);
    float const* dn = plane.row(yy + 1);
    for (int dx = -radius; dx <= radius; ++dx) {
      int const xx = ix + dx;
      if (xx <= 0 || xx >= plane.w - 1) continue;
      float const ox = float(xx) - x;
      float const cb = ox * cos_t + oy * sin_t + half;   // column of the grid, in cells
      float const rb = -ox * sin_t + oy * cos_t + half;  // row
      if (!(rb > -1 && rb < float(d) && cb > -1 && cb < float(d))) continue;
      float const gx = r[xx + 1] - r[xx - 1], gy = dn[xx] - up[xx];
      float const mag = std::sqrt(gx * gx + gy * gy) * wx[dx + radius] * wy[dy + radius];
      float ob = (detail::fast_atan2(gy, gx) - orientation) * bin_scale;
      ob -= float(n) * std::floor(ob / float(n));
      int const r0 = int(std::floor(rb)), c0 = int(std::floor(cb));
      int o0 = int(ob);
      float const fr = rb - float(r0), fc = cb - float(c0), fo = ob - float(o0);
      o0 = o0 % n;
      int const o1 = (o0 + 1) % n;
      for (int i = 0; i < 2; ++i) {
        int const rr = r0 + i;
        if (rr < 0 || rr >= d) continue;
        float const vr = mag * (i ? fr : 1 - fr);
        for (int j = 0; j < 2; ++j) {
          int const cc = c0 + j;
          if (cc < 0 || cc >= d) continue;
          float const vc = vr * (j ? fc : 1 - fc);
          float* h = &hist[std::size_t((rr * d + cc) * n)];
          h[o0] += vc * (1 - fo);
          h[o1] += vc * fo;
        }
      }
    }
  }
  // Unit L2, clamped, unit L2 again; then RootSIFT.
  auto l2 = [&] {
    double s = 0;
    for (float v : hist) s += double(v) * v;
    return float(std::sqrt(s));
  };
  float norm = l2();
  if (norm > 0) {
    float const cap = clamp * norm;
    for (float& v : hist) v = std::min(v, cap);
    norm = l2();
  }
  float const inv = norm > 0 ? 1.f / norm : 0.f;
  for (float& v : hist) v *= inv;
  if (root) {
    double s = 0;
    for (float v : hist) s += v;
    float const l1 = s > 0 ? float(1 / s) : 0.f;
    for (float& v : hist) v = std::sqrt(v * l1);
  }
  out.set_size(hist.size());
  std::copy(hist.begin(), hist.end(), out.begin());
}

void GradientHistogramDescriptor::describe(DoGScaleSpace const& space, InterestPoint& point) const {
  if (space.octaves() == 0) {
    point.descriptor.set_size(std::size_t(size()));
    std::fill(point.descriptor.begin(), point.descriptor.end(), 0.f);
    return;
  }
  int o, s;
  float level;
  space.locate(point.scale, o, s, level);
  float const step = space.octave_step(o);
  describe(space.octave(o).gauss[std::size_t(s)], point.x / step, point.y / step, point.scale / step,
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
