// A new neighbourhood view written from docs/how-it-works.md alone ("What to declare for a
// new view"): the 3x3 local maximum (a grey-level dilation), with the image's edge pixels
// repeated beyond its borders. It declares source_bbox, computes a tile into a buffer in
// prerasterize, reads its child only through child.prerasterize(source_bbox(tile)), and tells
// the aliasing rule it reads other positions, so `image = local_max(image)` is right.
// Runs without arguments and checks itself.
#include "ExampleCheck.h"
#include <vw/Image/Algorithms.h>
#include <vw/Image/BufferView.h>
#include <vw/Image/ImageMath.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/ImageViewBase.h>
#include <vw/Image/Manipulation.h>
#include <vw/Image/Rasterize.h>
#include <vw/Image/ViewTraits.h>

#include <algorithm>
#include <iostream>
#include <random>
#include <string>

using namespace vw;

/// out(x, y) = the largest child pixel of the 3x3 square around (x, y), the square clamped
/// to the image (its edge pixels stand for what lies beyond). Scalar pixels.
template <class ViewT> class LocalMaxView : public ImageViewBase<LocalMaxView<ViewT>> {
public:
  using pixel_type = typename ViewT::pixel_type;
  using result_type = pixel_type;
  using prerasterize_type = BufferView<pixel_type>;  // what prerasterize returns

  explicit LocalMaxView(ViewT child) : m_child(std::move(child)) {}

  int32 cols() const { return m_child.cols(); }
  int32 rows() const { return m_child.rows(); }
  int32 planes() const { return m_child.planes(); }

  /// One pixel, for random access (the rasterizer uses prerasterize instead).
  pixel_type operator()(int32 x, int32 y, int32 p = 0) const {
    BBox2i const s = source_bbox(BBox2i(x, y, 1, 1));
    pixel_type m = m_child(s.min().x(), s.min().y(), p);
    for (int32 j = s.min().y(); j < s.max().y(); ++j)
      for (int32 i = s.min().x(); i < s.max().x(); ++i) m = std::max<pixel_type>(m, m_child(i, j, p));
    return m;
  }

  /// The child pixels the output region `out` reads: out grown by one pixel on each side,
  /// clamped to the image (the clamped edge pixels stand for the ones beyond).
  BBox2i source_bbox(BBox2i const& out) const {
    if (out.empty() || cols() == 0 || rows() == 0) return BBox2i();
    int32 const x0 = std::clamp(out.min().x() - 1, 0, cols() - 1), x1 = std::clamp(out.max().x(), 0, cols() - 1);
    int32 const y0 = std::clamp(out.min().y() - 1, 0, rows() - 1), y1 = std::clamp(out.max().y(), 0, rows() - 1);
    return BBox2i(x0, y0, x1 - x0 + 1, y1 - y0 + 1);
  }

  /// The pixels of bbox, computed now into a buffer: the child is read once, over
  /// source_bbox(bbox), through its own prerasterize (so a lazy child is computed once).
  prerasterize_type prerasterize(BBox2i const& bbox) const {
    ImageView<pixel_type> out(bbox.width(), bbox.height(), planes());
    BBox2i const need = source_bbox(bbox);
    auto const src = m_child.prerasterize(need);
    auto clamp_x = [&](int32 x) { return std::clamp(x, need.min().x(), need.max().x() - 1); };
    for (int32 p = 0; p < planes(); ++p)
      for (int32 y = bbox.min().y(); y < bbox.max().y(); ++y) {
        // The three child rows around y (clamped), read through row accessors.
        auto const r0 = src.row(std::clamp(y - 1, need.min().y(), need.max().y() - 1), p);
        auto const r1 = src.row(std::clamp(y, need.min().y(), need.max().y() - 1), p);
        auto const r2 = src.row(std::clamp(y + 1, need.min().y(), need.max().y() - 1), p);
        for (int32 x = bbox.min().x(); x < bbox.max().x(); ++x) {
          pixel_type m = r1[clamp_x(x)];
          for (int32 dx = -1; dx <= 1; ++dx) {
            int32 const cx = clamp_x(x + dx);
            m = std::max<pixel_type>({m, r0[cx], r1[cx], r2[cx]});
          }
          out(x - bbox.min().x(), y - bbox.min().y(), p) = m;
        }
      }
    return prerasterize_type(std::move(out), bbox.min().x(), bbox.min().y(), cols(), rows());
  }
  // rasterize(dest, bbox): ImageViewBase's default (prerasterize, then the row loops).

  /// Reads its child at other positions than the pixel it computes (the aliasing rule).
  MemoryReads reads_memory(MemoryLayout const& dest) const { return reads_elsewhere(view_reads_memory(m_child, dest)); }

private:
  ViewT m_child;
};

template <ImageViewConcept V> LocalMaxView<V> local_max(V const& view) { return LocalMaxView<V>(view); }

int main() {
  using example::check;
  std::cout << "A 3x3 local-maximum view written from docs/how-it-works.md:\n";

  // Known answers on a 4x3 image with one bright pixel.
  ImageView<float> im(4, 3);
  im(0, 0) = 9;
  im(3, 2) = 5;
  ImageView<float> const m = local_max(im);
  check(m(0, 0) == 9 && m(1, 1) == 9 && m(2, 1) == 5 && m(3, 0) == 0, "the bright pixels spread to their 3x3 squares");
  check(m(2, 0) == 0 && m(1, 2) == 0 && m(0, 2) == 0, "and no further");

  // source_bbox: one pixel around, clamped at the borders.
  LocalMaxView<ImageView<float>> const v(im);
  check(v.source_bbox(BBox2i(1, 1, 2, 1)) == BBox2i(0, 0, 4, 3), "source_bbox inside the image");
  check(v.source_bbox(BBox2i(0, 0, 1, 1)) == BBox2i(0, 0, 2, 2), "source_bbox at a corner");

  // The rasterized view equals operator() pixel for pixel, at any tiling, over a lazy child.
  ImageView<float> noise(61, 47);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (float& px : noise) px = u(rng);
  auto const lazy = local_max(transpose(noise * 2.0f));
  ImageView<float> whole = lazy;
  bool same = true;
  for (int32 y = 0; y < whole.rows(); ++y)
    for (int32 x = 0; x < whole.cols(); ++x) same = same && whole(x, y) == lazy(x, y);
  check(same, "rasterized pixels equal operator()");
  for (int32 tile_rows : {1, 5, 64}) {
    ImageView<float> tiled(whole.cols(), whole.rows());
    rasterize(lazy, tiled, RasterizeOptions{2, Vector2i(0, tile_rows), nullptr});
    bool equal = true;
    for (int32 y = 0; y < tiled.rows(); ++y)
      for (int32 x = 0; x < tiled.cols(); ++x) equal = equal && tiled(x, y) == whole(x, y);
    check(equal, "tiles of " + std::to_string(tile_rows) + " rows give the same pixels");
  }

  // Assigning into its own input goes through a temporary (reads_memory says overlapping).
  ImageView<float> in_place = copy(noise);
  ImageView<float> const fresh = local_max(noise);
  in_place = local_max(in_place);
  bool right = true;
  for (int32 y = 0; y < fresh.rows(); ++y)
    for (int32 x = 0; x < fresh.cols(); ++x) right = right && in_place(x, y) == fresh(x, y);
  check(right, "image = local_max(image) gives the fresh-image result");
  return example::result();
}
