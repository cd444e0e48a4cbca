#include <vw/Core/Exception.h>
#include <vw/Core/ThreadPool.h>
#include <vw/Image/RowKernels.h>
#include <vw/InterestPoint/DoGScaleSpace.h>
#include <vw/InterestPoint/detail/GradientRows.h>

#include <sys/mman.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <new>

namespace vw::ip {
namespace {

constexpr int32 kStripRows = 16;

// Small planes are not worth handing to other threads.
int threads_for(ScalePlane const& p, int num_threads) {
  return std::size_t(p.w) * p.h < 65536 ? 1 : num_threads;
}

std::vector<float> gaussian_kernel(float sigma) {
  int const r = std::max(1, int(std::ceil(3 * sigma)));
  std::vector<float> k(2 * r + 1);
  double sum = 0;
  for (int i = -r; i <= r; ++i) sum += k[i + r] = float(std::exp(-0.5 * double(i) * i / (double(sigma) * sigma)));
  for (float& v : k) v = float(v / sum);
  return k;
}

// Octave 0 of an upsampled space: source pixel (i, j) lands on (2i, 2j); the pixels between
// are the means of their neighbours (bilinear at half steps), the last row and column repeat.
void upsample(ImageView<float> const& im, ScalePlane& out, int num_threads) {
  int32 const W = im.cols(), H = im.rows();
  out.resize(2 * W, 2 * H);
  parallel_for(std::size_t(H), [&](std::size_t jj) {
    int32 const j = int32(jj), j1 = std::min(j + 1, H - 1);
    float* r0 = out.row(2 * j);
    float* r1 = out.row(2 * j + 1);
    for (int32 i = 0; i < W; ++i) {
      int32 const i1 = std::min(i + 1, W - 1);
      float const a = im(i, j), b = im(i1, j), c = im(i, j1), d = im(i1, j1);
      r0[2 * i] = a;
      r0[2 * i + 1] = 0.5f * (a + b);
      r1[2 * i] = 0.5f * (a + c);
      r1[2 * i + 1] = 0.25f * ((a + b) + (c + d));
    }
  }, out.w * out.h < 65536 ? 1 : num_threads);
}

void copy_source(ImageView<float> const& im, ScalePlane& out) {
  out.resize(im.cols(), im.rows());
  for (int32 y = 0; y < out.h; ++y)
    for (int32 x = 0; x < out.w; ++x) out.row(y)[x] = im(x, y);
}

void subsample(ScalePlane const& src, ScalePlane& out) {
  out.resize((src.w + 1) / 2, (src.h + 1) / 2);
  for (int32 y = 0; y < out.h; ++y) {
    float const* s = src.row(2 * y);
    float* d = out.row(y);
    for (int32 x = 0; x < out.w; ++x) d[x] = s[2 * x];
  }
}

} // namespace

namespace detail {

void FreeDeleter::operator()(float* p) const noexcept { std::free(p); }

float* allocate_plane(std::size_t n) {
  constexpr std::size_t kHuge = std::size_t(2) << 20;
  std::size_t const bytes = std::max<std::size_t>(n, 1) * sizeof(float);
  void* p = nullptr;
  if (bytes >= kHuge) {
    p = std::aligned_alloc(kHuge, (bytes + kHuge - 1) / kHuge * kHuge);
    if (p) madvise(p, bytes, MADV_HUGEPAGE);  // advice only: failure leaves normal pages
  } else {
    p = std::malloc(bytes);
  }
  if (!p) throw std::bad_alloc();
  return static_cast<float*>(p);
}

void gaussian_blur_plane(ScalePlane const& src, ScalePlane& dst, float sigma, int num_threads) {
  std::vector<float> const k = gaussian_kernel(sigma);
  int32 const n = int32(k.size()), r = n / 2, w = src.w, h = src.h;
  dst.resize(w, h);
  std::size_t const strips = std::size_t((h + kStripRows - 1) / kStripRows);
  parallel_for(strips, [&](std::size_t strip) {
    // One output row at a time: the vertical pass into a row padded by r on each side
    // (edges replicated), then the horizontal pass as the same weighted sum over shifted
    // pointers into it.
    std::vector<float> buf(std::size_t(w + 2 * r));
    std::vector<float const*> rows(static_cast<std::size_t>(n));
    int32 const y0 = int32(strip) * kStripRows, y1 = std::min(h, y0 + kStripRows);
    for (int32 y = y0; y < y1; ++y) {
      for (int32 t = 0; t < n; ++t) rows[t] = src.row(std::clamp(y - r + t, 0, h - 1));
      vw::detail::weighted_sum(buf.data() + r, rows.data(), k.data(), n, 1, w);
      std::fill(buf.begin(), buf.begin() + r, buf[r]);
      std::fill(buf.begin() + r + w, buf.end(), buf[r + w - 1]);
      for (int32 t = 0; t < n; ++t) rows[t] = buf.data() + t;
      vw::detail::weighted_sum(dst.row(y), rows.data(), k.data(), n, 1, w);
    }
  }, threads_for(src, num_threads));
}

} // namespace detail

DoGScaleSpace::DoGScaleSpace(ImageView<float> const& image, DoGScaleSpaceParams const& params, bool with_dog,
                             int num_threads)
    : m_params(params) {
  if (params.scales_per_octave < 1 || !(params.sigma0 > 0) || image.planes() != 1)
    vw_throw(ArgumentErr() << "DoGScaleSpace: need one plane, scales_per_octave >= 1 and sigma0 > 0");
  int32 const W = image.cols(), H = image.rows();
  if (W < 2 || H < 2) return;  // nothing to detect in
  int const S = params.scales_per_octave;
  int n_oct = int(std::lround(std::log2(double(std::min(W, H))) - 2)) + (params.upsample ? 1 : 0);
  n_oct = std::max(1, n_oct);
  if (params.max_octaves > 0) n_oct = std::min(n_oct, params.max_octaves);
  m_octaves.resize(std::size_t(n_oct));

  ScalePlane base;
  if (params.upsample) upsample(image, base, num_threads);
  else copy_source(image, base);
  float const have = params.source_blur * (params.upsample ? 2.f : 1.f);
  float const first = std::sqrt(std::max(0.01f, params.sigma0 * params.sigma0 - have * have));

  double const k = std::pow(2.0, 1.0 / S);
  std::vector<float> step(std::size_t(S + 3));  // the blur taking plane s - 1 to plane s
  for (int s = 1; s < S + 3; ++s) {
    double const prev = params.sigma0 * std::pow(k, s - 1), next = prev * k;
    step[s] = float(std::sqrt(next * next - prev * prev));
  }

  // Plane by plane: blur gauss[s] from gauss[s - 1], then (one parallel pass over row
  // strips) DoG plane s - 1 and the gradients of gauss[s - 1]; then gauss[s - 1] is dropped
  // unless kept, plane S having given the next octave its base first. Two Gaussian planes
  // are alive at a time.
  ScalePlane next;  // the next octave's plane 0
  for (int o = 0; o < n_oct; ++o) {
    ScaleSpaceOctave& oct = m_octaves[o];
    oct.gauss.resize(std::size_t(S + 3));
    if (o == 0) detail::gaussian_blur_plane(base, oct.gauss[0], first, num_threads);
    else oct.gauss[0] = std::move(next);
    base = ScalePlane();
    int32 const w = oct.gauss[0].w, h = oct.gauss[0].h;
    int const threads = threads_for(oct.gauss[0], num_threads);
    oct.mag.resize(std::size_t(S + 3));
    oct.ang.resize(std::size_t(S + 3));
    oct.dog.resize(std::size_t(with_dog ? S + 2 : 0));
    std::size_t const strips = std::size_t((h + kStripRows - 1) / kStripRows);
    for (int s = 1; s < S + 3; ++s) {
      detail::gaussian_blur_plane(oct.gauss[s - 1], oct.gauss[s], step[s], num_threads);
      int const g = s - 1;  // the plane finished with after this pass
      bool const grad = g >= 1 && g <= S;
      if (with_dog) oct.dog[g].resize(w, h);
      if (grad) oct.mag[g].resize(w, h), oct.ang[g].resize(w, h);
      parallel_for(strips, [&](std::size_t strip) {
        int32 const y0 = int32(strip) * kStripRows, y1 = std::min(h, y0 + kStripRows);
        if (with_dog)
          for (int32 y = y0; y < y1; ++y) {
            float const* a = oct.gauss[g].row(y);
            float const* b = oct.gauss[s].row(y);
            float* d = oct.dog[g].row(y);
            for (int32 x = 0; x < w; ++x) d[x] = b[x] - a[x];
          }
        if (grad && w > 2) {
          ScalePlane const& gp = oct.gauss[g];
          for (int32 y = std::max(y0, 1); y < std::min(y1, h - 1); ++y)
            detail::gradient_row(gp.row(y - 1) + 1, gp.row(y) + 1, gp.row(y + 1) + 1, oct.mag[g].row(y) + 1,
                                 oct.ang[g].row(y) + 1, w - 2);
        }
      }, threads);
      if (g == S && o + 1 < n_oct) subsample(oct.gauss[g], next);
      if (!params.keep_gaussians) oct.gauss[g] = ScalePlane();
    }
    if (!params.keep_gaussians) oct.gauss.clear();
  }
}

float DoGScaleSpace::octave_step(int o) const {
  return std::ldexp(1.f, m_params.upsample ? o - 1 : o);
}

float DoGScaleSpace::plane_sigma(float s) const {
  return m_params.sigma0 * std::exp2(s / float(m_params.scales_per_octave));
}

float DoGScaleSpace::dog_scale_factor() const {
  return std::exp2(0.5f / float(m_params.scales_per_octave));
}

void DoGScaleSpace::locate(float scale, int& octave, int& plane) const {
  int const S = m_params.scales_per_octave;
  // scale = sigma0 2^(o + s / S) x (1/2 when upsampled): the nearest o S + s, then the
  // (octave, plane) with plane in 1 .. S that names it.
  double const t = std::log2(std::max(1e-6, double(scale) / m_params.sigma0)) + (m_params.upsample ? 1 : 0);
  long const k = std::clamp(std::lround(t * S), 1L, long(octaves()) * S);
  octave = int((k - 1) / S);
  plane = int(k - long(octave) * S);
}

} // namespace vw::ip
