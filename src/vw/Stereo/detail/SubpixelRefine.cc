// SubpixelView's tile plan, its pyramids, the padded level buffers, and mode 1 (parabola).
#include <vw/Stereo/detail/SubpixelKernels.h>

#include <vw/Core/Exception.h>
#include <vw/Image/Rasterize.h>

#include <algorithm>
#include <cmath>

namespace vw::stereo::detail {
namespace {

/// The size of a level of an n-pixel axis: each level keeps the even pixels of the one below.
int32 level_size(int32 n, int32 level) {
  for (int32 k = 0; k < level; ++k) n = (n + 1) / 2;
  return n;
}

/// The box with inclusive corners (x0, y0) and (x1, y1).
BBox2i inclusive(int64 x0, int64 y0, int64 x1, int64 y1) {
  return BBox2i(int32(x0), int32(y0), int32(x1 - x0 + 1), int32(y1 - y0 + 1));
}

/// The raw (level 0) pixels whose values a level's box (level coordinates) depends on: the
/// box grown by the filter's reach and clamped to the level (border repeats stand for what
/// lies past it), then taken down the pyramid, each level reading two pixels around twice its
/// position (2^(L+1) - 2 raw pixels in all, rounded up to 2^(L+1)).
BBox2i raw_cover(BBox2i const& box, int32 level, int32 margin, int32 cols, int32 rows) {
  int32 const lc = level_size(cols, level), lr = level_size(rows, level);
  int64 const x0 = std::clamp<int64>(box.min().x() - margin, 0, lc - 1);
  int64 const x1 = std::clamp<int64>(box.max().x() - 1 + margin, 0, lc - 1);
  int64 const y0 = std::clamp<int64>(box.min().y() - margin, 0, lr - 1);
  int64 const y1 = std::clamp<int64>(box.max().y() - 1 + margin, 0, lr - 1);
  int64 const scale = int64(1) << level, cone = level == 0 ? 0 : 2 * scale;
  return inclusive(std::clamp<int64>(x0 * scale - cone, 0, cols - 1), std::clamp<int64>(y0 * scale - cone, 0, rows - 1),
                   std::clamp<int64>(x1 * scale + cone, 0, cols - 1), std::clamp<int64>(y1 * scale + cone, 0, rows - 1));
}

/// The union of raw_cover over the levels, its corner moved down to a multiple of 2^(levels-1)
/// so each level of the crop falls on the image's level grid.
BBox2i raw_box(std::array<BBox2i, kSubpixelLevels> const& read, int32 levels, int32 margin, int32 cols, int32 rows) {
  BBox2i box = raw_cover(read[0], 0, margin, cols, rows);
  for (int32 l = 1; l < levels; ++l) box.grow(raw_cover(read[l], l, margin, cols, rows));
  int32 const align = 1 << (levels - 1);
  int32 const x0 = box.min().x() / align * align, y0 = box.min().y() / align * align;
  return BBox2i(x0, y0, box.max().x() - x0, box.max().y() - y0);
}

/// The level's crop over `read`, the level's border repeated past it.
LevelBuffer pad_level(ImageView<float> const& crop, int32 cx0, int32 cy0, BBox2i const& read, int32 level_cols,
                      int32 level_rows) {
  LevelBuffer out{vw::detail::scratch_image<float>(read.width(), read.height(), 1), read.min().x(), read.min().y()};
  for (int32 y = 0; y < read.height(); ++y) {
    int32 const sy = std::clamp(read.min().y() + y, 0, level_rows - 1) - cy0;
    int32 const sx0 = std::clamp(read.min().x(), 0, level_cols - 1) - cx0;
    int32 const sx1 = std::clamp(read.max().x() - 1, 0, level_cols - 1) - cx0;
    if (sy < 0 || sy >= crop.rows() || sx0 < 0 || sx1 >= crop.cols())
      vw_throw(LogicErr() << "SubpixelView: a level crop misses the region it must cover");
    float* row = &out.pix(0, y);
    for (int32 x = 0; x < read.width(); ++x)
      row[x] = crop(std::clamp(read.min().x() + x, 0, level_cols - 1) - cx0, sy);
  }
  return out;
}

constexpr int32 kLanes = 8;

/// Σ (a[i] - b[i])² in kLanes independent sums (vectorizable without reassociation).
inline float ssd_row(float const* a, float const* b, int32 n) {
  float acc[kLanes] = {};
  int32 i = 0;
  for (; i + kLanes <= n; i += kLanes)
    for (int32 l = 0; l < kLanes; ++l) {
      float const d = a[i + l] - b[i + l];
      acc[l] += d * d;
    }
  for (int32 l = 0; i < n; ++i, ++l) {
    float const d = a[i] - b[i];
    acc[l] += d * d;
  }
  float s = 0;
  for (float v : acc) s += v;
  return s;
}

}  // namespace

LevelWindow subpixel_window(SubpixelParams const& p, int32 level) {
  if (level == 0) return {-(p.kern_w / 2), -(p.kern_h / 2), p.kern_w, p.kern_h};
  int32 const hx = std::max((p.kern_w / 2) >> level, 2), hy = std::max((p.kern_h / 2) >> level, 2);
  return {-hx, -hy, 2 * hx + 1, 2 * hy + 1};
}

bool subpixel_refinable(SubpixelParams const& p, int32 x, int32 y, Vector2f d) {
  if (!std::isfinite(d.x()) || !std::isfinite(d.y())) return false;
  double const mx = x + double(d.x()), my = y + double(d.y());
  return mx > -p.kern_w && mx < p.cols + p.kern_w && my > -p.kern_h && my < p.rows + p.kern_h;
}

SubpixelPlan plan_subpixel_tile(SubpixelParams const& p, BBox2i const& bbox,
                                ImageView<PixelMask<Vector2f>> const& disparity) {
  SubpixelPlan plan;
  if (p.mode == 0 || (!p.do_h && !p.do_v) || bbox.empty()) return plan;
  double lo[2] = {HUGE_VAL, HUGE_VAL}, hi[2] = {-HUGE_VAL, -HUGE_VAL};
  for (int32 y = 0; y < disparity.rows(); ++y)
    for (int32 x = 0; x < disparity.cols(); ++x) {
      PixelMask<Vector2f> const& d = disparity(x, y);
      if (!d.valid() || !subpixel_refinable(p, bbox.min().x() + x, bbox.min().y() + y, d.child())) continue;
      for (int k = 0; k < 2; ++k) {
        double const v = p.mode == 1 ? std::round(double(d.child()[k])) : double(d.child()[k]);
        lo[k] = std::min(lo[k], v);
        hi[k] = std::max(hi[k], v);
      }
    }
  if (!(lo[0] <= hi[0])) return plan;

  int64 const bx0 = bbox.min().x(), by0 = bbox.min().y(), bx1 = bbox.max().x() - 1, by1 = bbox.max().y() - 1;
  if (p.mode == 1) {
    LevelWindow const w = subpixel_window(p, 0);
    int64 const ex = w.lo_x + w.n_x - 1, ey = w.lo_y + w.n_y - 1;
    plan.levels = 1;
    plan.left_read[0] = inclusive(bx0 + w.lo_x, by0 + w.lo_y, bx1 + ex, by1 + ey);
    plan.right_read[0] = inclusive(bx0 + int64(lo[0]) - 1 + w.lo_x, by0 + int64(lo[1]) - 1 + w.lo_y,
                                   bx1 + int64(hi[0]) + 1 + ex, by1 + int64(hi[1]) + 1 + ey);
  } else {
    plan.levels = kSubpixelLevels;
    for (int32 l = 0; l < plan.levels; ++l) {
      LevelWindow const w = subpixel_window(p, l);
      double const s = std::ldexp(1.0, -l);
      int64 const hx = std::max(-w.lo_x, w.lo_x + w.n_x - 1), hy = std::max(-w.lo_y, w.lo_y + w.n_y - 1);
      // The template: the window around x / 2^l, one pixel more for its gradient, one for
      // the bilinear taps.
      plan.left_read[l] = inclusive(int64(std::floor(bx0 * s)) - hx - 2, int64(std::floor(by0 * s)) - hy - 2,
                                    int64(std::ceil(bx1 * s)) + hx + 2, int64(std::ceil(by1 * s)) + hy + 2);
      // The warped window: its centre within the drift bound, its corners within the
      // deformation bound.
      int64 const rx = int64(std::ceil((1 + kSubpixelMaxDeform) * hx + kSubpixelMaxDeform * hy)) + 2;
      int64 const ry = int64(std::ceil((1 + kSubpixelMaxDeform) * hy + kSubpixelMaxDeform * hx)) + 2;
      plan.right_read[l] = inclusive(int64(std::floor((bx0 + lo[0] - kSubpixelMaxDrift) * s)) - rx,
                                     int64(std::floor((by0 + lo[1] - kSubpixelMaxDrift) * s)) - ry,
                                     int64(std::ceil((bx1 + hi[0] + kSubpixelMaxDrift) * s)) + rx,
                                     int64(std::ceil((by1 + hi[1] + kSubpixelMaxDrift) * s)) + ry);
    }
  }
  plan.left_raw = raw_box(plan.left_read, plan.levels, p.filter_margin, p.cols, p.rows);
  plan.right_raw = raw_box(plan.right_read, plan.levels, p.filter_margin, p.cols, p.rows);
  return plan;
}

std::vector<ImageView<float>> downsample_levels(ImageView<float> const& raw, int32 levels) {
  std::vector<ImageView<float>> out{raw};
  constexpr float k[5] = {1 / 16.0f, 4 / 16.0f, 6 / 16.0f, 4 / 16.0f, 1 / 16.0f};
  for (int32 l = 1; l < levels; ++l) {
    ImageView<float> const& in = out.back();
    int32 const w = in.cols(), h = in.rows(), ow = (w + 1) / 2, oh = (h + 1) / 2;
    // Rows first: every input row blurred and halved; then columns of that.
    ImageView<float> half(ow, h), next(ow, oh);
    for (int32 y = 0; y < h; ++y)
      for (int32 x = 0; x < ow; ++x) {
        float s = 0;
        for (int32 t = 0; t < 5; ++t) s += k[t] * in(std::clamp(2 * x + t - 2, 0, w - 1), y);
        half(x, y) = s;
      }
    for (int32 y = 0; y < oh; ++y)
      for (int32 x = 0; x < ow; ++x) {
        float s = 0;
        for (int32 t = 0; t < 5; ++t) s += k[t] * half(x, std::clamp(2 * y + t - 2, 0, h - 1));
        next(x, y) = s;
      }
    out.push_back(std::move(next));
  }
  return out;
}

Vector2f refine_parabola(SubpixelParams const& p, int32 x, int32 y, Vector2f d, LevelBuffer const& left,
                         LevelBuffer const& right) {
  LevelWindow const w = subpixel_window(p, 0);
  int32 const ix = int32(std::lround(d.x())), iy = int32(std::lround(d.y()));
  double c[3][3];  // c[j + 1][i + 1]: the cost at (ix + i, iy + j)
  for (int32 j = -1; j <= 1; ++j)
    for (int32 i = -1; i <= 1; ++i) {
      double s = 0;
      for (int32 v = w.lo_y; v < w.lo_y + w.n_y; ++v)
        s += ssd_row(left.at(x + w.lo_x, y + v), right.at(x + ix + i + w.lo_x, y + iy + j + v), w.n_x);
      c[j + 1][i + 1] = s;
    }
  // Least squares of a x² + b y² + c xy + d x + e y + f on the 3 x 3 grid, in closed form
  // (the grid's symmetry makes the normal equations nearly diagonal).
  double sum = 0, sx2 = 0, sy2 = 0;
  for (int32 j = 0; j < 3; ++j)
    for (int32 i = 0; i < 3; ++i) {
      sum += c[j][i];
      if (i != 1) sx2 += c[j][i];
      if (j != 1) sy2 += c[j][i];
    }
  double const a = sx2 / 2 - sum / 3, b = sy2 / 2 - sum / 3;
  double const cxy = (c[2][2] + c[0][0] - c[0][2] - c[2][0]) / 4;
  double const dx = (c[0][2] + c[1][2] + c[2][2] - c[0][0] - c[1][0] - c[2][0]) / 6;
  double const dy = (c[2][0] + c[2][1] + c[2][2] - c[0][0] - c[0][1] - c[0][2]) / 6;
  double ox = 0, oy = 0;  // no minimum on an axis: the integer disparity stays
  if (p.do_h && p.do_v) {
    double const det = 4 * a * b - cxy * cxy;
    if (a > 0 && det > 0) {
      ox = (cxy * dy - 2 * b * dx) / det;
      oy = (cxy * dx - 2 * a * dy) / det;
    }
  } else if (p.do_h && a > 0) {
    ox = -dx / (2 * a);  // along the row: the other axis stays at its integer
  } else if (p.do_v && b > 0) {
    oy = -dy / (2 * b);
  }
  Vector2f out = d;
  if (p.do_h) out.x() = float(ix + std::clamp(ox, -1.0, 1.0));
  if (p.do_v) out.y() = float(iy + std::clamp(oy, -1.0, 1.0));
  return out;
}

void refine_subpixel_tile(SubpixelParams const& p, SubpixelPlan const& plan, BBox2i const& bbox,
                          std::vector<ImageView<float>> const& left, std::vector<ImageView<float>> const& right,
                          ImageView<PixelMask<Vector2f>>& disparity) {
  if (p.mode == 0 || (!p.do_h && !p.do_v)) return;
  for (int32 y = 0; y < bbox.height(); ++y)
    for (int32 x = 0; x < bbox.width(); ++x) {
      PixelMask<Vector2f>& d = disparity(x, y);
      if (d.valid() && !subpixel_refinable(p, bbox.min().x() + x, bbox.min().y() + y, d.child())) d.invalidate();
    }
  if (plan.levels == 0) return;
  if (int32(left.size()) < plan.levels || int32(right.size()) < plan.levels)
    vw_throw(LogicErr() << "SubpixelView: " << plan.levels << " pyramid levels expected");
  LevelBuffer lbuf[kSubpixelLevels], rbuf[kSubpixelLevels];
  for (int32 l = 0; l < plan.levels; ++l) {
    int32 const lc = level_size(p.cols, l), lr = level_size(p.rows, l);
    lbuf[l] = pad_level(left[l], plan.left_raw.min().x() >> l, plan.left_raw.min().y() >> l, plan.left_read[l], lc, lr);
    rbuf[l] = pad_level(right[l], plan.right_raw.min().x() >> l, plan.right_raw.min().y() >> l, plan.right_read[l],
                        lc, lr);
  }
  if (p.mode == 1) {
    for (int32 y = 0; y < bbox.height(); ++y)
      for (int32 x = 0; x < bbox.width(); ++x) {
        PixelMask<Vector2f>& d = disparity(x, y);
        if (d.valid())
          d.child() = refine_parabola(p, bbox.min().x() + x, bbox.min().y() + y, d.child(), lbuf[0], rbuf[0]);
      }
    return;
  }
  AffineRefiner refiner(p, plan.levels);
  for (int32 y = 0; y < bbox.height(); ++y)
    for (int32 x = 0; x < bbox.width(); ++x) {
      PixelMask<Vector2f>& d = disparity(x, y);
      if (!d.valid()) continue;
      Vector2f out;
      if (refiner.refine(bbox.min().x() + x, bbox.min().y() + y, d.child(), lbuf, rbuf, out))
        d.child() = out;
      else
        d.invalidate();
    }
}

}  // namespace vw::stereo::detail
