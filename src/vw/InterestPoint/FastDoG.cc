#include <vw/Core/ThreadPool.h>
#include <vw/InterestPoint/FastDoG.h>
#include <vw/InterestPoint/detail/GradientRows.h>

#include <algorithm>
#include <cmath>

namespace vw::ip {
namespace {

constexpr int kStripRows = 32;
constexpr int kMaxSteps = 5;

struct Candidate {
  float x, y, scale, sigma_oct, interest;  // source pixels; sigma in octave pixels
  int octave, level;
  bool polarity;
};

// Newton steps towards the extremum of the quadratic fit; false when it leaves the octave,
// does not settle, or fails the contrast or edge test.
bool localize(ScaleSpaceOctave const& oct, FastDoGParams const& prm, int& s, int32& c, int32& r,
              float (&off)[3], float& contrast) {
  int const S = prm.space.scales_per_octave;
  int32 const w = oct.dog[0].w, h = oct.dog[0].h, b = prm.border;
  float dD[3] = {}, H[3][3] = {};
  int step = 0;
  for (; step < kMaxSteps; ++step) {
    ScalePlane const &P = oct.dog[std::size_t(s - 1)], &C = oct.dog[std::size_t(s)], &N = oct.dog[std::size_t(s + 1)];
    float const v = C(c, r);
    dD[0] = 0.5f * (C(c + 1, r) - C(c - 1, r));
    dD[1] = 0.5f * (C(c, r + 1) - C(c, r - 1));
    dD[2] = 0.5f * (N(c, r) - P(c, r));
    H[0][0] = C(c + 1, r) + C(c - 1, r) - 2 * v;
    H[1][1] = C(c, r + 1) + C(c, r - 1) - 2 * v;
    H[2][2] = N(c, r) + P(c, r) - 2 * v;
    H[0][1] = H[1][0] = 0.25f * (C(c + 1, r + 1) - C(c - 1, r + 1) - C(c + 1, r - 1) + C(c - 1, r - 1));
    H[0][2] = H[2][0] = 0.25f * (N(c + 1, r) - N(c - 1, r) - P(c + 1, r) + P(c - 1, r));
    H[1][2] = H[2][1] = 0.25f * (N(c, r + 1) - N(c, r - 1) - P(c, r + 1) + P(c, r - 1));
    // off = -H^-1 dD by the adjugate.
    double const a = H[0][0], bb = H[0][1], cc = H[0][2], d = H[1][1], e = H[1][2], f = H[2][2];
    double const A = d * f - e * e, B = cc * e - bb * f, Cc = bb * e - cc * d;
    double const det = a * A + bb * B + cc * Cc;
    if (!(std::abs(det) > 1e-20)) return false;
    double const D2 = a * f - cc * cc, E = bb * cc - a * e, F = a * d - bb * bb;
    off[0] = float(-(A * dD[0] + B * dD[1] + Cc * dD[2]) / det);
    off[1] = float(-(B * dD[0] + D2 * dD[1] + E * dD[2]) / det);
    off[2] = float(-(Cc * dD[0] + E * dD[1] + F * dD[2]) / det);
    if (std::abs(off[0]) < 0.5f && std::abs(off[1]) < 0.5f && std::abs(off[2]) < 0.5f) break;
    if (std::abs(off[0]) > 1e4f || std::abs(off[1]) > 1e4f || std::abs(off[2]) > 1e4f) return false;
    c += int32(std::lround(off[0]));
    r += int32(std::lround(off[1]));
    s += int(std::lround(off[2]));
    if (s < 1 || s > S || c < b || c >= w - b || r < b || r >= h - b) return false;
  }
  if (step == kMaxSteps) return false;
  contrast = oct.dog[std::size_t(s)](c, r) + 0.5f * (dD[0] * off[0] + dD[1] * off[1] + dD[2] * off[2]);
  if (std::abs(contrast) * float(S) < prm.contrast) return false;
  float const tr = H[0][0] + H[1][1], det2 = H[0][0] * H[1][1] - H[0][1] * H[0][1];
  float const er = prm.edge_ratio;
  return det2 > 0 && tr * tr * er < (er + 1) * (er + 1) * det2;
}

} // namespace

std::vector<InterestPoint> FastDoGDetector::detect(DoGScaleSpace const& space) const {
  FastDoGParams const& prm = m_params;
  int const S = prm.space.scales_per_octave;
  // Candidates below half the final contrast cannot pass it (the fit moves |DoG| little).
  float const pre = 0.5f * prm.contrast / float(S);

  // Stage 1: extrema, localized, per (octave, level, strip) task, merged in that order.
  struct Task { int o, s; int32 y0, y1; };
  std::vector<Task> tasks;
  for (int o = 0; o < space.octaves(); ++o) {
    ScaleSpaceOctave const& oct = space.octave(o);
    if (oct.dog.empty()) continue;
    int32 const h = oct.dog[0].h, w = oct.dog[0].w;
    if (w <= 2 * prm.border || h <= 2 * prm.border) continue;
    for (int s = 1; s <= S; ++s)
      for (int32 y = prm.border; y < h - prm.border; y += kStripRows)
        tasks.push_back({o, s, y, std::min(h - prm.border, y + kStripRows)});
  }
  std::vector<std::vector<Candidate>> found(tasks.size());
  parallel_for(tasks.size(), [&](std::size_t t) {
    Task const& task = tasks[t];
    ScaleSpaceOctave const& oct = space.octave(task.o);
    int32 const w = oct.dog[0].w;
    float const step = space.octave_step(task.o);
    int32 const len = w - 2 * prm.border;
    std::vector<int32> hits(std::size_t(std::max(0, len)));
    for (int32 r = task.y0; r < task.y1; ++r) {
      float const* rows[9];
      for (int k = 0; k < 3; ++k)
        for (int j = 0; j < 3; ++j) rows[3 * k + j] = oct.dog[std::size_t(task.s - 1 + k)].row(r - 1 + j) + prm.border;
      int32 const n_hits = detail::extrema_row(rows, pre, len, hits.data());
      for (int32 h = 0; h < n_hits; ++h) {
        int32 const c = prm.border + hits[std::size_t(h)];
        int s = task.s;
        int32 cc = c, rr = r;
        float off[3], contrast;
        if (!localize(oct, prm, s, cc, rr, off, contrast)) continue;
        float const sigma = space.plane_sigma(float(s) + off[2]);
        // A bright blob has a negative DoG (blurring lowers its peak).
        found[t].push_back({(float(cc) + off[0]) * step, (float(rr) + off[1]) * step,
                            sigma * step * space.dog_scale_factor(), sigma, std::abs(contrast), task.o, s,
                            contrast < 0});
      }
    }
  }, prm.num_threads);
  std::vector<Candidate> cands;
  for (auto& f : found) cands.insert(cands.end(), f.begin(), f.end());

  // Stage 2: orientations (one point per peak) and descriptors, per candidate.
  std::vector<std::vector<InterestPoint>> points(cands.size());
  parallel_for(cands.size(), [&](std::size_t i) {
    Candidate const& k = cands[i];
    float const step = space.octave_step(k.octave);
    ScaleSpaceOctave const& oct = space.octave(k.octave);
    for (float ori : dominant_orientations(oct.mag[std::size_t(k.level)], oct.ang[std::size_t(k.level)], k.x / step, k.y / step, k.sigma_oct, prm.peak_ratio)) {
      InterestPoint p(k.x, k.y, k.scale, k.interest, ori, k.polarity, uint32(k.octave), uint32(k.level));
      p.ix = int32(std::lround(k.x));
      p.iy = int32(std::lround(k.y));
      if (prm.describe) prm.descriptor.describe(space, p);
      points[i].push_back(std::move(p));
    }
  }, prm.num_threads);
  std::vector<InterestPoint> out;
  for (auto& v : points)
    for (auto& p : v) out.push_back(std::move(p));
  if (prm.max_points > 0 && int(out.size()) > prm.max_points) {
    std::stable_sort(out.begin(), out.end());
    out.resize(std::size_t(prm.max_points));
  }
  return out;
}

std::vector<InterestPoint> FastDoGDetector::process_whole(ImageView<float> const& image) const {
  DoGScaleSpace const space(image, m_params.space, true, m_params.num_threads);
  return detect(space);
}

std::vector<InterestPoint> FastDoGDetector::process_image(ImageView<float> const& image) {
  int32 const W = image.cols(), H = image.rows(), T = std::max(64, m_params.tile_size), M = tile_margin();
  if (W <= T && H <= T) return process_whole(image);
  // Tiles of T x T with M pixels of context around each; a tile keeps the points of its own
  // T x T part, so each point comes from the one tile that owns it.
  FastDoGParams per_tile = m_params;
  per_tile.max_points = 0;  // the best points are chosen among all tiles' at the end
  FastDoGDetector const whole(per_tile);
  std::vector<InterestPoint> out;
  for (int32 ty = 0; ty < H; ty += T)
    for (int32 tx = 0; tx < W; tx += T) {
      int32 const x0 = std::max(0, tx - M), y0 = std::max(0, ty - M);
      int32 const x1 = std::min(W, tx + T + M), y1 = std::min(H, ty + T + M);
      ImageView<float> tile(x1 - x0, y1 - y0);
      for (int32 y = y0; y < y1; ++y)
        for (int32 x = x0; x < x1; ++x) tile(x - x0, y - y0) = image(x, y);
      for (InterestPoint& p : whole.process_whole(tile)) {
        p.x += float(x0), p.y += float(y0), p.ix += x0, p.iy += y0;
        if (p.x >= float(tx) - 0.5f && p.x < float(std::min(W, tx + T)) - 0.5f && p.y >= float(ty) - 0.5f &&
            p.y < float(std::min(H, ty + T)) - 0.5f)
          out.push_back(std::move(p));
      }
    }
  if (m_params.max_points > 0 && int(out.size()) > m_params.max_points) {
    std::stable_sort(out.begin(), out.end());
    out.resize(std::size_t(m_params.max_points));
  }
  return out;
}

} // namespace vw::ip
