#include <vw/Stereo/PyramidCorrelator.h>

#include <vw/FileIO/ReadWrite.h>
#include <vw/Stereo/OptimizedCorrelator.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace vw::stereo {
namespace detail {

namespace {
int32 clamp_index(int32 i, int32 n) { return std::clamp(i, int32(0), n - 1); }
}  // namespace

ImageView<float> pyramid_down(ImageView<float> const& in) {
  static constexpr float kWeights[5] = {1.0f / 16, 4.0f / 16, 6.0f / 16, 4.0f / 16, 1.0f / 16};
  int32 const w = in.cols(), h = in.rows(), ow = (w + 1) / 2, oh = (h + 1) / 2;
  ImageView<float> across(ow, h), out(ow, oh);
  if (w == 0 || h == 0) return out;
  for (int32 y = 0; y < h; ++y)
    for (int32 ox = 0; ox < ow; ++ox) {
      float sum = 0;
      for (int32 k = -2; k <= 2; ++k) sum += kWeights[k + 2] * in(clamp_index(2 * ox + k, w), y);
      across(ox, y) = sum;
    }
  for (int32 oy = 0; oy < oh; ++oy)
    for (int32 ox = 0; ox < ow; ++ox) {
      float sum = 0;
      for (int32 k = -2; k <= 2; ++k) sum += kWeights[k + 2] * across(ox, clamp_index(2 * oy + k, h));
      out(ox, oy) = sum;
    }
  return out;
}

ImageView<uint8> pyramid_down_mask(ImageView<uint8> const& in) {
  int32 const w = in.cols(), h = in.rows();
  ImageView<uint8> out((w + 1) / 2, (h + 1) / 2);
  for (int32 oy = 0; oy < out.rows(); ++oy)
    for (int32 ox = 0; ox < out.cols(); ++ox) {
      bool valid = true;
      for (int32 y = 2 * oy; y < std::min(2 * oy + 2, h); ++y)
        for (int32 x = 2 * ox; x < std::min(2 * ox + 2, w); ++x) valid = valid && in(x, y) != 0;
      out(ox, oy) = valid ? 1 : 0;
    }
  return out;
}

int32 pyramid_levels(Vector2i const& size, Vector2i const& kernel, int32 requested) {
  int32 levels = std::max(requested, int32(1));
  while (levels > 1) {
    int32 const scale = int32(1) << (levels - 1);
    if (size.x() / scale >= 2 * kernel.x() && size.y() / scale >= 2 * kernel.y()) break;
    --levels;
  }
  return levels;
}

namespace {
// The share of the seeds left out at each end of a patch's range: isolated wrong matches
// (common on the small top level) would otherwise widen the range of every patch they
// fall in, and the cost of a patch grows with its range.
constexpr double kSeedTrim = 0.02;

// The range the valid disparities of `coarse` over `box` (clipped) ask for at the finer
// level; false when there are none.
bool seed_range(ImageView<PixelMask<Vector2f>> const& coarse, BBox2i box, SearchRange const& bound, int32 margin,
                SearchRange& out) {
  box.crop(BBox2i(0, 0, coarse.cols(), coarse.rows()));
  std::vector<float> xs, ys;
  for (int32 y = box.min().y(); y < box.max().y(); ++y)
    for (int32 x = box.min().x(); x < box.max().x(); ++x) {
      PixelMask<Vector2f> const& d = coarse(x, y);
      if (!d.valid()) continue;
      xs.push_back(d.child().x());
      ys.push_back(d.child().y());
    }
  if (xs.empty()) return false;
  size_t const n = xs.size(), cut = size_t(double(n) * kSeedTrim);
  auto quantiles = [&](std::vector<float>& v) {
    std::nth_element(v.begin(), v.begin() + cut, v.end());
    float const lo = v[cut];
    std::nth_element(v.begin(), v.begin() + (n - 1 - cut), v.end());
    return std::pair<float, float>(lo, v[n - 1 - cut]);
  };
  auto const [lo_x, hi_x] = quantiles(xs);
  auto const [lo_y, hi_y] = quantiles(ys);
  out.min = Vector2i(std::max(int32(std::floor(2 * lo_x)) - margin, bound.min.x()),
                     std::max(int32(std::floor(2 * lo_y)) - margin, bound.min.y()));
  out.max = Vector2i(std::min(int32(std::ceil(2 * hi_x)) + margin, bound.max.x()),
                     std::min(int32(std::ceil(2 * hi_y)) + margin, bound.max.y()));
  return out.min.x() <= out.max.x() && out.min.y() <= out.max.y();
}
}  // namespace

std::vector<PatchSearch> seeded_patches(ImageView<PixelMask<Vector2f>> const& coarse, int32 cols, int32 rows,
                                        SearchRange const& level_range, int32 patch_size, int32 margin) {
  std::vector<PatchSearch> out;
  for (int32 y0 = 0; y0 < rows; y0 += patch_size)
    for (int32 x0 = 0; x0 < cols; x0 += patch_size) {
      BBox2i const patch(x0, y0, std::min(patch_size, cols - x0), std::min(patch_size, rows - y0));
      // The coarse pixels under the patch, grown by one; then by half a patch, then a patch.
      BBox2i const under(Vector2i(patch.min().x() / 2, patch.min().y() / 2),
                         Vector2i((patch.max().x() + 1) / 2, (patch.max().y() + 1) / 2));
      SearchRange range;
      for (int32 grow : {1, patch_size / 2, patch_size}) {
        BBox2i box = under;
        box.expand(grow);
        if (seed_range(coarse, box, level_range, margin, range)) {
          out.push_back({patch, range});
          break;
        }
      }
    }
  return out;
}

}  // namespace detail

namespace {
using Disparity = ImageView<PixelMask<Vector2f>>;

// The box of `image` (zero outside it) as an image of the box's size.
template <class P> ImageView<P> zero_extended_crop(ImageView<P> const& image, BBox2i const& box) {
  ImageView<P> out(box.width(), box.height());
  BBox2i const inside = intersection(box, BBox2i(0, 0, image.cols(), image.rows()));
  for (int32 y = inside.min().y(); y < inside.max().y(); ++y)
    for (int32 x = inside.min().x(); x < inside.max().x(); ++x)
      out(x - box.min().x(), y - box.min().y()) = image(x, y);
  return out;
}

// Writes `d` as two 8-bit previews (each component scaled over its range; invalid black).
void write_debug_level(Disparity const& d, std::string const& prefix, int32 level) {
  for (int32 c = 0; c < 2; ++c) {
    float lo = std::numeric_limits<float>::max(), hi = -lo;
    for (int32 y = 0; y < d.rows(); ++y)
      for (int32 x = 0; x < d.cols(); ++x)
        if (d(x, y).valid()) {
          lo = std::min(lo, d(x, y).child()[c]);
          hi = std::max(hi, d(x, y).child()[c]);
        }
    ImageView<uint8> preview(d.cols(), d.rows());
    for (int32 y = 0; y < d.rows(); ++y)
      for (int32 x = 0; x < d.cols(); ++x)
        if (d(x, y).valid())
          preview(x, y) = uint8(hi > lo ? std::lround(55 + 200 * (d(x, y).child()[c] - lo) / (hi - lo)) : 255);
    write_image(prefix + "level" + std::to_string(level) + (c == 0 ? "-H.png" : "-V.png"), preview);
  }
}
}  // namespace

PyramidCorrelator::PyramidCorrelator(BBox2 const& search, Vector2i const& kernel, float xcorr_thr, float score_thr,
                                     int cost_blur, CorrelatorType type, int levels)
    : m_kernel(kernel), m_xcorr_thr(xcorr_thr), m_score_thr(score_thr), m_cost_blur(cost_blur), m_type(type),
      m_levels(levels) {
  if (search.empty()) vw_throw(ArgumentErr() << "PyramidCorrelator: empty search range " << search);
  if (kernel.x() < 1 || kernel.y() < 1)
    vw_throw(ArgumentErr() << "PyramidCorrelator: kernel " << kernel.x() << "x" << kernel.y() << " is not positive");
  if (cost_blur < 1) vw_throw(ArgumentErr() << "PyramidCorrelator: cost blur " << cost_blur << " is below 1");
  if (levels < 1) vw_throw(ArgumentErr() << "PyramidCorrelator: " << levels << " pyramid levels (at least 1)");
  check_correlator_type("PyramidCorrelator", int(type));
  m_search.min = Vector2i(int32(std::floor(search.min().x())), int32(std::floor(search.min().y())));
  m_search.max = Vector2i(int32(std::ceil(search.max().x())), int32(std::ceil(search.max().y())));
}

void PyramidCorrelator::check_inputs(int32 lc, int32 lr, int32 lch, int32 rc, int32 rr, int32 rch, Vector2i lm,
                                     Vector2i rm) {
  if (lch != 1 || rch != 1)
    vw_throw(ArgumentErr() << "PyramidCorrelator: the images must have one channel, not " << lch << " and " << rch);
  if (lm != Vector2i(lc, lr) || rm != Vector2i(rc, rr))
    vw_throw(ArgumentErr() << "PyramidCorrelator: masks of " << lm.x() << "x" << lm.y() << " and " << rm.x() << "x"
                           << rm.y() << " for images of " << lc << "x" << lr << " and " << rc << "x" << rr);
}

Disparity PyramidCorrelator::correlate(detail::PyramidInput const& in) const {
  int32 const levels = int32(in.left.size());
  int32 const top = levels - 1;
  // Level k searches the range divided by 2^k, rounded outwards.
  auto level_range = [&](int32 k) {
    double const s = double(int32(1) << k);
    detail::SearchRange r;
    r.min = Vector2i(int32(std::floor(m_search.min.x() / s)), int32(std::floor(m_search.min.y() / s)));
    r.max = Vector2i(int32(std::ceil(m_search.max.x() / s)), int32(std::ceil(m_search.max.y() / s)));
    return r;
  };
  // The patch a level is cut into: large enough that the kernel margins of its crops stay
  // a fraction of it.
  int32 const patch = std::max(128, 4 * std::max(m_kernel.x(), m_kernel.y()));
  // Margins of the crops: the kernel's reach and the cost blur's, on every side.
  Vector2i const reach = m_kernel + Vector2i(m_cost_blur, m_cost_blur);

  Disparity coarse;
  for (int32 k = top; k >= 0; --k) {
    ImageView<float> const& L = in.left[k];
    ImageView<float> const& R = in.right[k];
    ImageView<uint8> const& LM = in.left_mask[k];
    ImageView<uint8> const& RM = in.right_mask[k];
    detail::SearchRange const bound = level_range(k);
    std::vector<detail::PatchSearch> patches;
    if (k == top) {
      patches.push_back({BBox2i(0, 0, L.cols(), L.rows()), bound});
    } else {
      patches = detail::seeded_patches(coarse, L.cols(), L.rows(), bound, patch, 2);
    }
    Disparity level(L.cols(), L.rows());
    for (detail::PatchSearch const& ps : patches) {
      detail::SearchRange const& s = ps.search;
      // Equal-size crops: the right one shifted by the range's start and grown by the
      // kernel and the range, so that crop disparities run over [0, width) x [0, height).
      BBox2i const rbox(ps.patch.min() + s.min - reach,
                        ps.patch.max() + s.max + reach + Vector2i(1, 1));
      BBox2i const lbox(ps.patch.min() - reach, ps.patch.min() - reach + rbox.size());
      ImageView<float> const lc = zero_extended_crop(L, lbox), rc = zero_extended_crop(R, rbox);
      ImageView<uint8> const lmc = zero_extended_crop(LM, lbox), rmc = zero_extended_crop(RM, rbox);
      OptimizedCorrelator corr(BBox2i(0, 0, s.width() - 1, s.height() - 1), m_kernel, m_xcorr_thr, m_score_thr,
                               m_cost_blur, m_type);
      corr.set_threads(m_threads);
      corr.set_bit_image(m_bit_image);
      Disparity const d = corr.correlate(lc, rc, &lmc, &rmc);
      for (int32 y = ps.patch.min().y(); y < ps.patch.max().y(); ++y)
        for (int32 x = ps.patch.min().x(); x < ps.patch.max().x(); ++x) {
          PixelMask<Vector2f> const v = d(x - lbox.min().x(), y - lbox.min().y());
          if (v.valid()) level(x, y) = PixelMask<Vector2f>(v.child() + Vector2f(float(s.min.x()), float(s.min.y())));
        }
    }
    if (!m_debug_prefix.empty()) write_debug_level(level, m_debug_prefix, k);
    coarse = level;
  }
  return coarse;
}

}  // namespace vw::stereo
