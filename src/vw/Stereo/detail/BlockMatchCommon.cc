// The definitions both block matchers share (BlockMatch.h), and the brute-force reference.
#include <vw/Stereo/BlockMatch.h>

#include <vw/Core/Exception.h>
#include <vw/Stereo/Census.h>

#include <cmath>
#include <limits>
#include <vector>

namespace vw::stereo::detail {

void check_block_match_params(char const* what, BlockMatchParams const& p) {
  if (p.kernel.x() < 1 || p.kernel.y() < 1)
    vw_throw(ArgumentErr() << what << ": the kernel must be at least 1x1 (got " << p.kernel.x() << "x"
                           << p.kernel.y() << ")");
  if (p.cost_blur < 1) vw_throw(ArgumentErr() << what << ": the cost blur must be at least 1 (got " << p.cost_blur << ")");
  if (p.search.max().x() < p.search.min().x() || p.search.max().y() < p.search.min().y())
    vw_throw(ArgumentErr() << what << ": empty search range " << p.search);
  check_correlator_type(what, int(p.type));
  if (p.type == NORM_XCORR_CORRELATOR && int64(p.kernel.x()) * p.kernel.y() > 65535)
    vw_throw(ArgumentErr() << what << ": NORM_XCORR_CORRELATOR takes kernels of at most 65535 pixels (got "
                           << p.kernel.x() << "x" << p.kernel.y() << ")");
  {
    // Census.h checks the window when the codes are made; check here so the message comes first.
    int32 const n = p.census_window.x() * p.census_window.y() - 1;
    int32 const limit = p.type == TERNARY_CENSUS_CORRELATOR ? 32 : 64;
    if (p.census_window.x() < 1 || p.census_window.y() < 1 || p.census_window.x() % 2 == 0 ||
        p.census_window.y() % 2 == 0 || n > limit)
      vw_throw(ArgumentErr() << what << ": census window " << p.census_window.x() << "x" << p.census_window.y()
                             << " must have odd sides and at most " << limit << " neighbours");
  }
}

void check_pair(char const* what, int32 lcols, int32 lrows, int32 rcols, int32 rrows) {
  if (lcols != rcols || lrows != rrows)
    vw_throw(ArgumentErr() << what << ": the left image is " << lcols << "x" << lrows << " but the right one is "
                           << rcols << "x" << rrows << " (they must have the same size)");
  if (lcols <= 0 || lrows <= 0) vw_throw(ArgumentErr() << what << ": empty images");
}

Geometry::Geometry(int32 cols, int32 rows, BlockMatchParams const& p)
    : cols(cols), rows(rows), dx0(p.search.min().x()), dx1(p.search.max().x()), dy0(p.search.min().y()),
      dy1(p.search.max().y()), kx0(window_before(p.kernel.x())), kx1(window_after(p.kernel.x())),
      ky0(window_before(p.kernel.y())), ky1(window_after(p.kernel.y())), bx0(window_before(p.cost_blur)),
      bx1(window_after(p.cost_blur)), by0(window_before(p.cost_blur)), by1(window_after(p.cost_blur)),
      xlo(kx0 + bx0), xhi(cols - 1 - kx1 - bx1), ylo(ky0 + by0), yhi(rows - 1 - ky1 - by1) {}

namespace {
float max_magnitude(ImageView<float> const& image) {
  float m = 0;
  for (int32 y = 0; y < image.rows(); ++y)
    for (int32 x = 0; x < image.cols(); ++x) {
      float const v = image(x, y);
      if (!std::isfinite(v)) vw_throw(ArgumentErr() << "block matching: the preprocessed image holds " << v);
      m = std::max(m, std::abs(v));
    }
  return m;
}

ImageView<int32> quantize(ImageView<float> const& image, int exponent) {
  ImageView<int32> out(image.cols(), image.rows());
  for (int32 y = 0; y < image.rows(); ++y)
    for (int32 x = 0; x < image.cols(); ++x) out(x, y) = int32(std::nearbyint(std::ldexp(double(image(x, y)), exponent)));
  return out;
}
}  // namespace

PreparedPair prepare_pair(ImageView<float> const& left, ImageView<float> const& right, BlockMatchParams const& p) {
  PreparedPair pp;
  if (p.type == CENSUS_CORRELATOR) {
    pp.left_code = census_transform(left, p.census_window);
    pp.right_code = census_transform(right, p.census_window);
    return pp;
  }
  if (p.type == TERNARY_CENSUS_CORRELATOR) {
    pp.left_code = ternary_census_transform(left, p.census_window, p.ternary_epsilon);
    pp.right_code = ternary_census_transform(right, p.census_window, p.ternary_epsilon);
    return pp;
  }
  // One scale for both images (symmetric, so the right-to-left pass uses the same): the
  // largest magnitude lands in [2^14, 2^15].
  float const m = std::max(max_magnitude(left), max_magnitude(right));
  int exponent = 0;
  if (m > 0) {
    int e = 0;
    std::frexp(double(m), &e);  // m = f · 2^e, f ∈ [0.5, 1)
    exponent = 15 - e;
  }
  pp.left = quantize(left, exponent);
  pp.right = quantize(right, exponent);
  return pp;
}

int64 ncc_cost(int64 n, int64 slr, int64 sl, int64 sl2, int64 sr, int64 sr2) {
  // n² times the covariance and variances: exact in int64 for windows below 2^16 pixels.
  int64 const cov = n * slr - sl * sr;
  int64 const vl = n * sl2 - sl * sl;
  int64 const vr = n * sr2 - sr * sr;
  constexpr int64 one = int64(1) << 30;
  if (vl <= 0 || vr <= 0) return one;
  double const ncc = double(cov) / std::sqrt(double(vl) * double(vr));
  return std::llround(std::ldexp(1.0 - std::clamp(ncc, -1.0, 1.0), 30));
}

bool is_zero_one(ImageView<float> const& left, ImageView<float> const& right) {
  for (ImageView<float> const* image : {&left, &right})
    for (int32 y = 0; y < image->rows(); ++y)
      for (int32 x = 0; x < image->cols(); ++x)
        if (float const v = (*image)(x, y); v != 0.0f && v != 1.0f) return false;
  return true;
}

// ---- The reference: every window summed afresh --------------------------------------------

namespace {
// The cost of the kernel window at (x, y) for disparity (dx, dy), summed term by term.
int64 window_cost(Geometry const& g, BlockMatchParams const& p, PreparedPair const& pp, int32 x, int32 y, int32 dx,
                  int32 dy) {
  int64 sum = 0, sl = 0, sl2 = 0, sr = 0, sr2 = 0;
  for (int32 j = -g.ky0; j <= g.ky1; ++j)
    for (int32 i = -g.kx0; i <= g.kx1; ++i) {
      sum += pixel_term(p.type, pp, x + i, y + j, x + i + dx, y + j + dy);
      if (p.type == NORM_XCORR_CORRELATOR) {
        int64 const l = pp.left(x + i, y + j), r = pp.right(x + i + dx, y + j + dy);
        sl += l, sl2 += l * l, sr += r, sr2 += r * r;
      }
    }
  if (p.type != NORM_XCORR_CORRELATOR) return sum;
  return ncc_cost(int64(p.kernel.x()) * p.kernel.y(), sum, sl, sl2, sr, sr2);
}
}  // namespace

ImageView<PixelMask<Vector2f>> reference_block_match(ImageView<float> const& left, ImageView<float> const& right,
                                                     BlockMatchParams const& p) {
  check_block_match_params("ReferenceCorrelator", p);
  check_pair("ReferenceCorrelator", left.cols(), left.rows(), right.cols(), right.rows());
  Geometry const g(left.cols(), left.rows(), p);
  PreparedPair const pp = prepare_pair(left, right, p);
  ImageView<PixelMask<Vector2f>> out(left.cols(), left.rows());  // invalid everywhere
  struct Candidate {
    int32 dx, dy;
    int64 cost;
  };
  std::vector<Candidate> candidates;
  for (int32 y = g.ylo; y <= g.yhi; ++y)
    for (int32 x = g.xlo; x <= g.xhi; ++x) {
      candidates.clear();
      for (int32 dy = g.dy_lo(y); dy <= g.dy_hi(y); ++dy)
        for (int32 dx = g.dx_lo(x); dx <= g.dx_hi(x); ++dx) {
          int64 cost = 0;
          for (int32 bj = -g.by0; bj <= g.by1; ++bj)
            for (int32 bi = -g.bx0; bi <= g.bx1; ++bi) cost += window_cost(g, p, pp, x + bi, y + bj, dx, dy);
          candidates.push_back({dx, dy, cost});
        }
      if (candidates.empty()) continue;
      Candidate best = candidates.front();
      int64 worst = best.cost;
      for (Candidate const& c : candidates) {
        if (c.cost < best.cost) best = c;
        worst = std::max(worst, c.cost);
      }
      bool has_alt = false;
      int64 alt = std::numeric_limits<int64>::max();
      for (Candidate const& c : candidates)
        if (std::max(std::abs(c.dx - best.dx), std::abs(c.dy - best.dy)) > 1) has_alt = true, alt = std::min(alt, c.cost);
      if (keep_match(best.cost, worst, has_alt, alt, p.score_thr))
        out(x, y) = PixelMask<Vector2f>(Vector2f(float(best.dx), float(best.dy)));
    }
  return out;
}

// ---- Both directions, the check, the masks ------------------------------------------------

ImageView<PixelMask<Vector2f>> correlate_pair(MatcherFn matcher, ImageView<float> const& left,
                                              ImageView<float> const& right, BlockMatchParams const& p,
                                              double xcorr_thr, ImageView<uint8> const* lmask,
                                              ImageView<uint8> const* rmask) {
  ImageView<PixelMask<Vector2f>> l2r = matcher(left, right, p);
  if (xcorr_thr >= 0) {
    BlockMatchParams back = p;
    back.search = BBox2i(Vector2i(-p.search.max().x(), -p.search.max().y()),
                         Vector2i(-p.search.min().x(), -p.search.min().y()));
    ImageView<PixelMask<Vector2f>> const r2l = matcher(right, left, back);
    cross_corr_consistency_check(l2r, r2l, xcorr_thr);
  }
  if (lmask || rmask) {
    for (ImageView<uint8> const* m : {lmask, rmask})
      if (m) check_pair("block matching mask", left.cols(), left.rows(), m->cols(), m->rows());
    for (int32 y = 0; y < l2r.rows(); ++y)
      for (int32 x = 0; x < l2r.cols(); ++x) {
        PixelMask<Vector2f>& d = l2r(x, y);
        if (!d.valid()) continue;
        int32 const rx = x + int32(std::lround(d.child().x())), ry = y + int32(std::lround(d.child().y()));
        if ((lmask && (*lmask)(x, y) == 0) || (rmask && (*rmask)(rx, ry) == 0)) d.invalidate();
      }
  }
  return l2r;
}

}  // namespace vw::stereo::detail
