// The optimized block matcher's engine, included twice by BlockMatch.cc: once for the baseline
// target and once for AVX2 (see the file's comment there). No include guard on purpose.

// Population count written with shifts and masks, which the compiler vectorizes on 8-, 16-
// and 32-bit lanes (std::popcount stays scalar without AVX-512).
template <class T> inline T swar_popcount(T v) {
  if constexpr (sizeof(T) == 8) {
    return T(std::popcount(v));
  } else {
    v = T(v - ((v >> 1) & T(0x5555555555555555ull)));
    v = T((v & T(0x3333333333333333ull)) + ((v >> 2) & T(0x3333333333333333ull)));
    v = T((v + (v >> 4)) & T(0x0f0f0f0f0f0f0f0full));
    if constexpr (sizeof(T) >= 2) v = T(v + (v >> 8));
    if constexpr (sizeof(T) >= 4) v = T(v + (v >> 16));
    return T(v & T(0x7f));
  }
}

// The per-band result: best, worst and best non-adjacent costs of each pixel.
struct BandState {
  int32 x0, cols, y0;
  std::vector<int64> best, worst, alt;
  std::vector<int32> bdx, bdy;
  std::vector<uint8> has_alt;
  BandState(int32 x0, int32 cols, int32 y0, int32 rows)
      : x0(x0), cols(cols), y0(y0), best(size_t(cols) * rows, std::numeric_limits<int64>::max()),
        worst(size_t(cols) * rows, std::numeric_limits<int64>::min()),
        alt(size_t(cols) * rows, std::numeric_limits<int64>::max()), bdx(size_t(cols) * rows),
        bdy(size_t(cols) * rows), has_alt(size_t(cols) * rows) {}
  size_t at(int32 x, int32 y) const { return size_t(y - y0) * cols + (x - x0); }
};

// A right-image row with room for every dx on both sides: row(y)[x + dx] is readable for
// x ∈ [0, cols) and dx ∈ [dx0, dx1] (the padding holds zeros, never a candidate).
template <class T> struct PaddedRows {
  int32 pad_before = 0, stride = 0;
  std::vector<T> data;
  PaddedRows(ImageView<T> const& image, int32 dx0, int32 dx1) {
    pad_before = std::max(0, -dx0);
    stride = image.cols() + pad_before + std::max(0, dx1);
    data.assign(size_t(stride) * image.rows(), T(0));
    for (int32 y = 0; y < image.rows(); ++y)
      for (int32 x = 0; x < image.cols(); ++x) data[size_t(y) * stride + pad_before + x] = image(x, y);
  }
  T const* row(int32 y) const { return data.data() + size_t(y) * stride + pad_before; }
};

// The costs of one left pixel value against nx contiguous right values, and the row loops.
enum class Term { Abs, Sqr, Product, Hamming };

template <Term K, class Acc, class T> inline Acc term(T a, T b) {
  if constexpr (K == Term::Abs) return Acc(a > b ? a - b : b - a);
  else if constexpr (K == Term::Sqr) return Acc((int64(a) - b) * (int64(a) - b));
  else if constexpr (K == Term::Product) return Acc(int64(a) * b);
  else return Acc(swar_popcount(T(a ^ b)));
}

// colsum[x][d] += term(la[x], ra[x + dx0 + d]) − term(ls[x], rs[x + dx0 + d]); subtract rows
// may be null (the first rows only add).
template <Term K, class Acc, class T>
inline void add_rows(Acc* colsum, int32 ca, int32 cb, int32 nx, int32 dx0, T const* la, T const* ra, T const* ls,
                     T const* rs) {
  for (int32 x = ca; x < cb; ++x) {
    Acc* __restrict c = colsum + size_t(x - ca) * nx;
    T const a = la[x];
    T const* __restrict r = ra + x + dx0;
    if (ls) {
      T const s = ls[x];
      T const* __restrict q = rs + x + dx0;
      for (int32 d = 0; d < nx; ++d) c[d] = Acc(c[d] + term<K, Acc>(a, r[d]) - term<K, Acc>(s, q[d]));
    } else {
      for (int32 d = 0; d < nx; ++d) c[d] = Acc(c[d] + term<K, Acc>(a, r[d]));
    }
  }
}

#if VW_BLOCK_MATCH_AVX2_COPY
// The AVX2 copy's census rows for 8-bit codes (3×3 census), the hot loop of the census
// matcher: popcounts by nibble lookup (vpshufb), entering minus leaving as bytes, widened
// once. The compiler's version of the generic loop shifts bytes through 16-bit lanes.
inline __m256i popcount_bytes(__m256i v) {
  __m256i const lut = _mm256_setr_epi8(0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4, 0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2,
                                       3, 2, 3, 3, 4);
  __m256i const low = _mm256_set1_epi8(0x0f);
  return _mm256_add_epi8(_mm256_shuffle_epi8(lut, _mm256_and_si256(v, low)),
                         _mm256_shuffle_epi8(lut, _mm256_and_si256(_mm256_srli_epi16(v, 4), low)));
}

template <>
inline void add_rows<Term::Hamming, uint16, uint8>(uint16* colsum, int32 ca, int32 cb, int32 nx, int32 dx0,
                                                   uint8 const* la, uint8 const* ra, uint8 const* ls,
                                                   uint8 const* rs) {
  for (int32 x = ca; x < cb; ++x) {
    uint16* c = colsum + size_t(x - ca) * nx;
    __m256i const a = _mm256_set1_epi8(char(la[x]));
    __m256i const s = _mm256_set1_epi8(char(ls ? ls[x] : 0));
    uint8 const* r = ra + x + dx0;
    uint8 const* q = ls ? rs + x + dx0 : nullptr;
    int32 d = 0;
    for (; d + 32 <= nx; d += 32) {
      __m256i e = popcount_bytes(_mm256_xor_si256(a, _mm256_loadu_si256(reinterpret_cast<__m256i const*>(r + d))));
      if (q)
        e = _mm256_sub_epi8(e, popcount_bytes(_mm256_xor_si256(s, _mm256_loadu_si256(reinterpret_cast<__m256i const*>(q + d)))));
      __m256i const lo = _mm256_cvtepi8_epi16(_mm256_castsi256_si128(e));
      __m256i const hi = _mm256_cvtepi8_epi16(_mm256_extracti128_si256(e, 1));
      __m256i* c0 = reinterpret_cast<__m256i*>(c + d);
      __m256i* c1 = reinterpret_cast<__m256i*>(c + d + 16);
      _mm256_storeu_si256(c0, _mm256_add_epi16(_mm256_loadu_si256(c0), lo));
      _mm256_storeu_si256(c1, _mm256_add_epi16(_mm256_loadu_si256(c1), hi));
    }
    for (; d < nx; ++d)
      c[d] = uint16(c[d] + term<Term::Hamming, uint16>(la[x], r[d]) - (q ? term<Term::Hamming, uint16>(ls[x], q[d]) : 0));
  }
}

// The same with byte column sums: no widening at all.
template <>
inline void add_rows<Term::Hamming, uint8, uint8>(uint8* colsum, int32 ca, int32 cb, int32 nx, int32 dx0,
                                                  uint8 const* la, uint8 const* ra, uint8 const* ls, uint8 const* rs) {
  for (int32 x = ca; x < cb; ++x) {
    uint8* c = colsum + size_t(x - ca) * nx;
    __m256i const a = _mm256_set1_epi8(char(la[x]));
    __m256i const s = _mm256_set1_epi8(char(ls ? ls[x] : 0));
    uint8 const* r = ra + x + dx0;
    uint8 const* q = ls ? rs + x + dx0 : nullptr;
    int32 d = 0;
    for (; d + 32 <= nx; d += 32) {
      __m256i e = popcount_bytes(_mm256_xor_si256(a, _mm256_loadu_si256(reinterpret_cast<__m256i const*>(r + d))));
      if (q)
        e = _mm256_sub_epi8(e, popcount_bytes(_mm256_xor_si256(s, _mm256_loadu_si256(reinterpret_cast<__m256i const*>(q + d)))));
      __m256i* cd = reinterpret_cast<__m256i*>(c + d);
      _mm256_storeu_si256(cd, _mm256_add_epi8(_mm256_loadu_si256(cd), e));
    }
    for (; d < nx; ++d)
      c[d] = uint8(c[d] + term<Term::Hamming, uint8>(la[x], r[d]) - (q ? term<Term::Hamming, uint8>(ls[x], q[d]) : 0));
  }
}
#endif

// out[x] = Σ_{i=−before..after} in[x + i] for x ∈ [first, last], rows of nx values; column x
// at index x − ca.
template <class In, class Acc>
inline void box_rows(In const* in, Acc* out, int32 ca, int32 nx, int32 before, int32 after, int32 first,
                     int32 last) {
  if (first > last) return;
  Acc* __restrict o = out + size_t(first - ca) * nx;
  for (int32 d = 0; d < nx; ++d) o[d] = 0;
  for (int32 i = first - before; i <= first + after; ++i) {
    In const* __restrict v = in + size_t(i - ca) * nx;
    for (int32 d = 0; d < nx; ++d) o[d] = Acc(o[d] + v[d]);
  }
  for (int32 x = first + 1; x <= last; ++x) {
    Acc const* __restrict prev = out + size_t(x - 1 - ca) * nx;
    In const* __restrict enter = in + size_t(x + after - ca) * nx;
    In const* __restrict leave = in + size_t(x - 1 - before - ca) * nx;
    Acc* __restrict cur = out + size_t(x - ca) * nx;
    for (int32 d = 0; d < nx; ++d) cur[d] = Acc(prev[d] + enter[d] - leave[d]);
  }
}

template <class Acc> inline Acc min_of(Acc const* v, int32 lo, int32 hi) {
  Acc a = std::numeric_limits<Acc>::max();
  for (int32 d = lo; d <= hi; ++d) a = v[d] < a ? v[d] : a;
  return a;
}
// Minimum (its first index) and maximum of v[lo..hi] in one pass, with GCC vector extensions
// (32-byte vectors: one AVX2 register, two SSE ones): each lane keeps its minimum and the
// first index where it occurred; the lanes are merged at the end, smallest index among the
// lanes holding the minimum. Indices are kept in the cost's own lane type, so nx must fit in it.
template <class Acc> inline void min_index_max(Acc const* v, int32 lo, int32 hi, Acc& mn, int32& at, Acc& mx) {
  constexpr int L = 32 / int(sizeof(Acc));
  typedef Acc Vec __attribute__((vector_size(32)));
  int32 d = lo;
  Acc best = std::numeric_limits<Acc>::max(), worst = 0;
  int32 best_at = hi;
  if (hi - lo + 1 >= 2 * L && uint64(hi) + L < uint64(std::numeric_limits<Acc>::max())) {
    Vec vmin, vmax = Vec{} , vidx = Vec{}, step, cur;
    for (int k = 0; k < L; ++k) vmin[k] = std::numeric_limits<Acc>::max(), cur[k] = Acc(lo + k), step[k] = Acc(L);
    for (; d + L - 1 <= hi; d += L, cur += step) {
      Vec x;
      __builtin_memcpy(&x, v + d, sizeof(Vec));
      auto const less = x < vmin;
      vmin = less ? x : vmin;
      vidx = less ? cur : vidx;
      vmax = x > vmax ? x : vmax;
    }
    for (int k = 0; k < L; ++k) {
      if (vmin[k] < best || (vmin[k] == best && int32(vidx[k]) < best_at)) best = vmin[k], best_at = int32(vidx[k]);
      worst = std::max(worst, Acc(vmax[k]));
    }
  }
  for (; d <= hi; ++d) {
    if (v[d] < best) best = v[d], best_at = d;
    worst = std::max(worst, v[d]);
  }
  mn = best, at = best_at, mx = worst;
}

// Folds one cost row (output row y, disparity row dy) into the band's state. Pass 1 finds the
// best and worst (and, for a single dy row, the non-adjacent best); pass 2 the non-adjacent
// best of a 2-D search once the best is known.
template <class Acc>
inline void fold_row(Acc const* cost, int32 ca, Geometry const& g, int32 y, int32 dy, int pass, bool want_alt,
                     BandState& st) {
  int32 const nx = g.nx();
  for (int32 x = std::max(g.xlo, st.x0); x <= std::min(g.xhi, st.x0 + st.cols - 1); ++x) {
    int32 const lo = g.dx_lo(x) - g.dx0, hi = g.dx_hi(x) - g.dx0;
    if (lo > hi) continue;
    Acc const* v = cost + size_t(x - ca) * nx;
    size_t const i = st.at(x, y);
    if (pass == 1) {
      Acc mn, mx;
      int32 k;
      min_index_max(v, lo, hi, mn, k, mx);
      st.worst[i] = std::max(st.worst[i], int64(mx));
      if (int64(mn) < st.best[i]) {
        st.best[i] = int64(mn), st.bdx[i] = g.dx0 + k, st.bdy[i] = dy;
        if (want_alt && g.ny() == 1) {
          Acc a = std::numeric_limits<Acc>::max();
          if (k - 2 >= lo) a = std::min(a, min_of(v, lo, k - 2));
          if (k + 2 <= hi) a = std::min(a, min_of(v, k + 2, hi));
          st.has_alt[i] = (k - 2 >= lo || k + 2 <= hi) ? 1 : 0;
          st.alt[i] = int64(a);
        }
      }
    } else {
      if (st.best[i] == std::numeric_limits<int64>::max()) continue;
      int32 const k = st.bdx[i] - g.dx0;
      if (std::abs(dy - st.bdy[i]) > 1) {
        st.alt[i] = std::min(st.alt[i], int64(min_of(v, lo, hi)));
        st.has_alt[i] = 1;
      } else {
        if (k - 2 >= lo) st.alt[i] = std::min(st.alt[i], int64(min_of(v, lo, k - 2))), st.has_alt[i] = 1;
        if (k + 2 <= hi) st.alt[i] = std::min(st.alt[i], int64(min_of(v, k + 2, hi))), st.has_alt[i] = 1;
      }
    }
  }
}

// The column sums of one kernel row position, for the integer terms: la/ra the left and
// (padded) right images.
// Col, the column sums' type, may be narrower than the costs' (uint8 for 3×3 census codes
// over at most 31 rows): the sums wrap exactly as long as the true ones fit.
template <Term K, class Col, class T> struct TermSource {
  using column_type = Col;
  ImageView<T> const& left;
  PaddedRows<T> const& right;
  Geometry const& g;
  T const* lrow(int32 y) const { return &left(0, y); }
  void init(Col* colsum, int32 ca, int32 cb, int32 yy, int32 dy) const {
    std::fill(colsum, colsum + size_t(cb - ca) * g.nx(), Col(0));
    for (int32 j = yy - g.ky0; j <= yy + g.ky1; ++j)
      add_rows<K, Col, T>(colsum, ca, cb, g.nx(), g.dx0, lrow(j), right.row(j + dy), nullptr, nullptr);
  }
  void advance(Col* colsum, int32 ca, int32 cb, int32 yy, int32 dy) const {
    int32 const in = yy + g.ky1, out = yy - g.ky0 - 1;
    add_rows<K, Col, T>(colsum, ca, cb, g.nx(), g.dx0, lrow(in), right.row(in + dy), lrow(out), right.row(out + dy));
  }
};

// The bit-image column sums: words hold the kernel's column of bits (bit j = row y − ky0 + j).
template <class Acc, class W> struct BitSource {
  using column_type = Acc;
  ImageView<W> const& left;
  PaddedRows<W> const& right;
  Geometry const& g;
  void init(Acc* colsum, int32 ca, int32 cb, int32 yy, int32 dy) const { advance(colsum, ca, cb, yy, dy); }
  void advance(Acc* colsum, int32 ca, int32 cb, int32 yy, int32 dy) const {
    W const* la = &left(0, yy);
    W const* ra = right.row(yy + dy);
    int32 const nx = g.nx();
    for (int32 x = ca; x < cb; ++x) {
      Acc* __restrict c = colsum + size_t(x - ca) * nx;
      W const a = la[x];
      W const* __restrict r = ra + x + g.dx0;
      for (int32 d = 0; d < nx; ++d) c[d] = Acc(swar_popcount(W(a ^ r[d])));
    }
  }
};

// NCC: the per-pixel window sums Σl, Σl² of each image (valid where the kernel fits), and the
// transform of a row of Σlr into costs.
struct WindowSums {
  ImageView<int64> s, s2;
  WindowSums(ImageView<int32> const& image, Geometry const& g) : s(image.cols(), image.rows()), s2(image.cols(), image.rows()) {
    for (int32 y = g.ky0; y < image.rows() - g.ky1; ++y)
      for (int32 x = g.kx0; x < image.cols() - g.kx1; ++x) {
        int64 a = 0, b = 0;
        for (int32 j = -g.ky0; j <= g.ky1; ++j)
          for (int32 i = -g.kx0; i <= g.kx1; ++i) {
            int64 const v = image(x + i, y + j);
            a += v, b += v * v;
          }
        s(x, y) = a, s2(x, y) = b;
      }
  }
};

struct NccTransform {
  WindowSums const* left = nullptr;
  WindowSums const* right = nullptr;
  int64 n = 0;
  // row[x][d] (Σlr, two's complement in uint64) -> ncc_cost, for x ∈ [first, last].
  void operator()(uint64* row, int32 ca, int32 first, int32 last, Geometry const& g, int32 yy, int32 dy) const {
    int32 const nx = g.nx();
    for (int32 x = first; x <= last; ++x) {
      uint64* v = row + size_t(x - ca) * nx;
      for (int32 d = 0; d < nx; ++d) {
        int32 const xr = x + g.dx0 + d;
        if (xr < g.kx0 || xr > g.cols - 1 - g.kx1) {
          v[d] = 0;
          continue;
        }
        v[d] = uint64(ncc_cost(n, int64(v[d]), left->s(x, yy), left->s2(x, yy), right->s(xr, yy + dy),
                               right->s2(xr, yy + dy)));
      }
    }
  }
};

// One tile, output rows [ya, yb) × columns [xa, xb), every dy, one pass. The buffers hold the
// columns [ca, cb) the tile's windows read.
template <class Acc, class Source>
void sweep(Source const& src, NccTransform const* ncc, Geometry const& g, BlockMatchParams const& p, int32 ya,
           int32 yb, int32 xa, int32 xb, int pass, bool want_alt, BandState& st) {
  int32 const nx = g.nx(), kb = p.cost_blur;
  int32 const ca = std::max(0, xa - g.kx0 - g.bx0), cb = std::min(g.cols, xb + g.kx1 + g.bx1);
  int32 const cfirst = ca + g.kx0, clast = cb - 1 - g.kx1;  // kernel costs computed
  int32 const bfirst = std::max(g.xlo, xa), blast = std::min(g.xhi, xb - 1);
  size_t const row_size = size_t(cb - ca) * nx;
  // Per-thread buffers, kept between tiles: fresh pages for every tile cost more than the work.
  // Each is written before it is read (colsum by init, the others over the columns later read).
  using Col = typename Source::column_type;
  thread_local std::vector<Col> colsum_buf;
  thread_local std::vector<Acc> ring_buf, vsum_buf, blurred_buf;
  if (colsum_buf.size() < row_size) colsum_buf.resize(row_size);
  for (auto* b : {&vsum_buf, &blurred_buf})
    if (b->size() < row_size) b->resize(row_size);
  if (ring_buf.size() < row_size * kb) ring_buf.resize(row_size * kb);
  Col* const colsum = colsum_buf.data();
  Acc* const ring = ring_buf.data();
  Acc* const vsum = vsum_buf.data();
  Acc* const blurred = blurred_buf.data();
  for (int32 dy = g.dy0; dy <= g.dy1; ++dy) {
    int32 const ys = std::max({ya, g.ylo, g.ylo - dy}), ye = std::min({yb - 1, g.yhi, g.yhi - dy});
    if (ys > ye) continue;
    int32 const c0 = ys - g.by0, c1 = ye + g.by1;  // the kernel-cost rows the blur reads
    for (int32 yy = c0; yy <= c1; ++yy) {
      if (yy == c0) src.init(colsum, ca, cb, yy, dy);
      else src.advance(colsum, ca, cb, yy, dy);
      Acc* crow = ring + size_t((yy - c0) % kb) * row_size;
      box_rows(colsum, crow, ca, nx, g.kx0, g.kx1, cfirst, clast);
      if constexpr (std::is_same_v<Acc, uint64>)
        if (ncc) (*ncc)(crow, ca, cfirst, clast, g, yy, dy);
      if (yy - c0 < kb - 1) continue;
      int32 const y = yy - g.by1;
      Acc const* cost = crow;
      if (kb > 1) {
        for (int32 x = cfirst; x <= clast; ++x) {
          Acc* __restrict o = vsum + size_t(x - ca) * nx;
          for (int32 d = 0; d < nx; ++d) o[d] = 0;
          for (int32 r = 0; r < kb; ++r) {
            Acc const* __restrict v = ring + size_t(r) * row_size + size_t(x - ca) * nx;
            for (int32 d = 0; d < nx; ++d) o[d] = Acc(o[d] + v[d]);
          }
        }
        box_rows(vsum, blurred, ca, nx, g.bx0, g.bx1, bfirst, blast);
        cost = blurred;
      }
      fold_row(cost, ca, g, y, dy, pass, want_alt, st);
    }
  }
}

// Every tile, both passes when a 2-D search needs the non-adjacent best, then the decision.
// Tiles are a few hundred kilobytes of buffers each, so a sweep stays in the L2 cache.
template <class Acc, class Source>
void run_bands(Source const& src, NccTransform const* ncc, Geometry const& g, BlockMatchParams const& p,
               ImageView<PixelMask<Vector2f>>& out) {
  bool const want_alt = p.score_thr > 1;
  int32 const band = 96;
  int32 const strip = std::max<int32>(32, int32(65536 / (sizeof(Acc) * g.nx())));
  int32 const bands = (g.rows + band - 1) / band, strips = (g.cols + strip - 1) / strip;
  parallel_for(
      size_t(bands) * strips,
      [&](size_t t) {
        int32 const ya = int32(t / strips) * band, yb = std::min(g.rows, ya + band);
        int32 const xa = int32(t % strips) * strip, xb = std::min(g.cols, xa + strip);
        BandState st(xa, xb - xa, ya, yb - ya);
        sweep<Acc>(src, ncc, g, p, ya, yb, xa, xb, 1, want_alt, st);
        if (want_alt && g.ny() > 1) sweep<Acc>(src, ncc, g, p, ya, yb, xa, xb, 2, want_alt, st);
        for (int32 y = ya; y < yb; ++y)
          for (int32 x = xa; x < xb; ++x) {
            size_t const i = st.at(x, y);
            if (st.best[i] == std::numeric_limits<int64>::max()) continue;
            if (keep_match(st.best[i], st.worst[i], st.has_alt[i] != 0, st.alt[i], p.score_thr))
              out(x, y) = PixelMask<Vector2f>(Vector2f(float(st.bdx[i]), float(st.bdy[i])));
          }
      },
      p.threads);
}

// The integer-term paths, one compiled function per (term, accumulator, pixel) type.
template <Term K, class Acc, class T, class Col = Acc>
void run_terms(ImageView<T> const& left, ImageView<T> const& right, NccTransform const* ncc, Geometry const& g,
               BlockMatchParams const& p, ImageView<PixelMask<Vector2f>>& out) {
  PaddedRows<T> const padded(right, g.dx0, g.dx1);
  TermSource<K, Col, T> const src{left, padded, g};
  run_bands<Acc>(src, ncc, g, p, out);
}

// Bit j of out(x, y) = image(x, y − ky0 + j) ≠ 0, for the rows where the kernel fits: one
// shift and one new bit per row.
template <class W>
ImageView<W> pack_columns(ImageView<float> const& image, Geometry const& g) {
  ImageView<W> out(image.cols(), image.rows());
  int32 const kh = g.ky0 + g.ky1 + 1;
  std::vector<W> w(size_t(image.cols()), W(0));
  for (int32 y = 0; y < image.rows(); ++y) {
    // After row y, w[x] holds rows y − kh + 1 .. y: the window of output row y − ky1.
    float const* in = &image(0, y);
    for (int32 x = 0; x < image.cols(); ++x) w[x] = W((w[x] >> 1) | (W(in[x] != 0.0f ? 1 : 0) << (kh - 1)));
    if (y - g.ky1 >= g.ky0)
      for (int32 x = 0; x < image.cols(); ++x) out(x, y - g.ky1) = w[x];
  }
  return out;
}

template <class Acc, class W>
void run_bits(ImageView<float> const& left, ImageView<float> const& right, Geometry const& g, BlockMatchParams const& p,
              ImageView<PixelMask<Vector2f>>& out) {
  ImageView<W> const lw = pack_columns<W>(left, g), rw = pack_columns<W>(right, g);
  PaddedRows<W> const padded(rw, g.dx0, g.dx1);
  BitSource<Acc, W> const src{lw, padded, g};
  run_bands<Acc>(src, nullptr, g, p, out);
}

template <class Acc>
void run_bits_width(ImageView<float> const& left, ImageView<float> const& right, Geometry const& g,
                    BlockMatchParams const& p, ImageView<PixelMask<Vector2f>>& out) {
  int32 const kh = p.kernel.y();
  if (kh <= 8) run_bits<Acc, uint8>(left, right, g, p, out);
  else if (kh <= 16) run_bits<Acc, uint16>(left, right, g, p, out);
  else if (kh <= 32) run_bits<Acc, uint32>(left, right, g, p, out);
  else run_bits<Acc, uint64>(left, right, g, p, out);
}

template <class T> ImageView<T> narrow_codes(ImageView<uint64> const& codes) {
  ImageView<T> out(codes.cols(), codes.rows());
  for (int32 y = 0; y < codes.rows(); ++y)
    for (int32 x = 0; x < codes.cols(); ++x) out(x, y) = T(codes(x, y));
  return out;
}

template <class Acc>
void run_census(PreparedPair const& pp, int bits, Geometry const& g, BlockMatchParams const& p,
                ImageView<PixelMask<Vector2f>>& out) {
  if (bits <= 8 && 8 * p.kernel.y() <= 255)
    run_terms<Term::Hamming, Acc, uint8, uint8>(narrow_codes<uint8>(pp.left_code), narrow_codes<uint8>(pp.right_code), nullptr, g, p, out);
  else if (bits <= 8) run_terms<Term::Hamming, Acc>(narrow_codes<uint8>(pp.left_code), narrow_codes<uint8>(pp.right_code), nullptr, g, p, out);
  else if (bits <= 16) run_terms<Term::Hamming, Acc>(narrow_codes<uint16>(pp.left_code), narrow_codes<uint16>(pp.right_code), nullptr, g, p, out);
  else if (bits <= 32) run_terms<Term::Hamming, Acc>(narrow_codes<uint32>(pp.left_code), narrow_codes<uint32>(pp.right_code), nullptr, g, p, out);
  else run_terms<Term::Hamming, Acc>(pp.left_code, pp.right_code, nullptr, g, p, out);
}

// The largest sum a window can reach: per-term maximum × terms per cost.
uint64 max_sum(uint64 term_max, BlockMatchParams const& p) {
  return term_max * uint64(p.kernel.x()) * uint64(p.kernel.y()) * uint64(p.cost_blur) * uint64(p.cost_blur);
}

// The entry of this copy of the engine: the bit-image path or the cost type's.
void run_engine(ImageView<float> const& left, ImageView<float> const& right, bool bits, Geometry const& g,
                BlockMatchParams const& p, ImageView<PixelMask<Vector2f>>& out) {
  if (bits) {
    if (max_sum(64, p) <= 0xffff) run_bits_width<uint16>(left, right, g, p, out);
    else run_bits_width<uint32>(left, right, g, p, out);
    return;
  }
  PreparedPair const pp = prepare_pair(left, right, p);
  switch (p.type) {
    case ABS_DIFF_CORRELATOR:
      if (max_sum(uint64(1) << 16, p) <= 0xffffffffull) run_terms<Term::Abs, uint32>(pp.left, pp.right, nullptr, g, p, out);
      else run_terms<Term::Abs, uint64>(pp.left, pp.right, nullptr, g, p, out);
      break;
    case SQR_DIFF_CORRELATOR: run_terms<Term::Sqr, uint64>(pp.left, pp.right, nullptr, g, p, out); break;
    case NORM_XCORR_CORRELATOR: {
      WindowSums const ls(pp.left, g), rs(pp.right, g);
      NccTransform const ncc{&ls, &rs, int64(p.kernel.x()) * p.kernel.y()};
      run_terms<Term::Product, uint64>(pp.left, pp.right, &ncc, g, p, out);
      break;
    }
    default: {
      int const bits_per_code =
          (p.census_window.x() * p.census_window.y() - 1) * (p.type == TERNARY_CENSUS_CORRELATOR ? 2 : 1);
      if (max_sum(uint64(bits_per_code), p) <= 0xffff) run_census<uint16>(pp, bits_per_code, g, p, out);
      else run_census<uint32>(pp, bits_per_code, g, p, out);
    }
  }
}
