#include <vw/Stereo/Census.h>

#include <vw/Core/Exception.h>
#include <vw/Core/detail/TargetClones.h>

#include <algorithm>
#include <sstream>
#include <vector>

namespace vw::stereo {
namespace {

int32 checked_neighbours(char const* what, Vector2i window, int32 max_neighbours) {
  if (window.x() < 1 || window.y() < 1 || window.x() % 2 == 0 || window.y() % 2 == 0)
    vw_throw(ArgumentErr() << what << ": the window must have odd, positive sides (got " << window.x() << "x"
                           << window.y() << ")");
  int32 const neighbours = window.x() * window.y() - 1;
  if (neighbours > max_neighbours)
    vw_throw(ArgumentErr() << what << ": a " << window.x() << "x" << window.y() << " window has " << neighbours
                           << " neighbours, more than the " << max_neighbours << " a 64-bit code holds");
  return neighbours;
}

// One neighbour's bits for a row: code[x] = code[x] << b | bits(centre[x], neighbour[x]).
// Neighbour by neighbour over whole rows, so that the loops vectorize.
VW_TARGET_CLONES void census_row(uint64* code, float const* centre, float const* neighbour, int32 n) {
  for (int32 x = 0; x < n; ++x) code[x] = (code[x] << 1) | uint64(neighbour[x] < centre[x]);
}
VW_TARGET_CLONES void ternary_row(uint64* code, float const* centre, float const* neighbour, int32 n, float eps) {
  for (int32 x = 0; x < n; ++x) {
    float const v = neighbour[x], c = centre[x];
    code[x] = (code[x] << 2) | (v > c + eps ? uint64(1) : v < c - eps ? uint64(2) : uint64(0));
  }
}

// Runs row_bits(code row, centre row, neighbour row) over the window's neighbours for every
// row, first neighbour in the highest bits. The rows are read from an edge-extended copy of
// the image, so the loops have no bounds checks.
template <class RowF> ImageView<uint64> transform_with(ImageView<float> const& image, Vector2i window, RowF row_bits) {
  int32 const cols = image.cols(), rows = image.rows();
  ImageView<uint64> codes(cols, rows);
  if (cols == 0 || rows == 0) return codes;
  int32 const hx = window.x() / 2, hy = window.y() / 2;
  int32 const padded_cols = cols + 2 * hx;
  std::vector<float> padded(std::size_t(padded_cols) * std::size_t(rows + 2 * hy));
  for (int32 r = 0; r < rows + 2 * hy; ++r) {
    int32 const src_row = std::clamp(r - hy, 0, rows - 1);
    float* out = padded.data() + std::size_t(r) * padded_cols;
    for (int32 c = 0; c < padded_cols; ++c) out[c] = image(std::clamp(c - hx, 0, cols - 1), src_row);
  }
  for (int32 y = 0; y < rows; ++y) {
    uint64* out = &codes(0, y);
    std::fill(out, out + cols, uint64(0));
    float const* centre = padded.data() + std::size_t(y + hy) * padded_cols + hx;
    for (int32 dy = 0; dy < window.y(); ++dy) {
      float const* row = padded.data() + std::size_t(y + dy) * padded_cols;
      for (int32 dx = 0; dx < window.x(); ++dx)
        if (dy != hy || dx != hx) row_bits(out, centre, row + dx, cols);
    }
  }
  return codes;
}

}  // namespace

ImageView<uint64> census_transform(ImageView<float> const& image, Vector2i window) {
  checked_neighbours("census_transform", window, 64);
  return transform_with(image, window, census_row);
}

ImageView<uint64> ternary_census_transform(ImageView<float> const& image, Vector2i window, float epsilon) {
  checked_neighbours("ternary_census_transform", window, 32);
  if (!(epsilon >= 0))
    vw_throw(ArgumentErr() << "ternary_census_transform: epsilon must be at least 0 (got " << epsilon << ")");
  return transform_with(image, window, [epsilon](uint64* code, float const* centre, float const* v, int32 n) {
    ternary_row(code, centre, v, n, epsilon);
  });
}

}  // namespace vw::stereo
