// The brute-force nearest-neighbour kernel of the matchers (Matcher.h): for each query
// descriptor, a short list of candidates among the train descriptors that holds its two
// nearest, found with a cache-blocked, SIMD distance computation (Highway, dispatched at run
// time). The matcher then ranks the candidates by exact distance.
#ifndef VW_INTERESTPOINT_DETAIL_NEARESTTWO_H
#define VW_INTERESTPOINT_DETAIL_NEARESTTWO_H

#include <cstddef>
#include <cstdint>
#include <vector>

namespace vw::ip::detail {

/// The train descriptors packed for the kernel: panels of `panel_width` descriptors stored
/// dimension by dimension (so one vector load reads one dimension of many descriptors), and
/// their squared norms.
class NearestTwoTrain {
public:
  static constexpr std::size_t panel_width = 16;
  /// Candidates per query: the two nearest in each of the panel's columns.
  static constexpr std::size_t candidates = 2 * panel_width;

  /// rows: n descriptors of dims floats, row-major.
  NearestTwoTrain(float const* rows, std::size_t n, std::size_t dims);

  std::size_t size() const { return m_size; }
  std::size_t dims() const { return m_dims; }

  /// For queries [0, m) (row-major, dims floats each): `candidates` train indices per query
  /// in out[q * candidates, ...), -1 where there are fewer, with their float squared
  /// distances |q|^2 + |t|^2 - 2 q.t in out_dist (infinite for -1), and each query's squared
  /// norm in query_norms[q]. The two nearest train rows by that distance are among them.
  void find(float const* queries, std::size_t m, int32_t* out, float* out_dist, float* query_norms) const;

  /// The largest squared norm of a train row, for bounding the float distances' error.
  float max_norm() const { return m_max_norm; }

private:
  std::size_t m_size, m_dims, m_panels;
  float m_max_norm = 0;
  std::vector<float> m_packed, m_norms;
};

} // namespace vw::ip::detail

#endif // VW_INTERESTPOINT_DETAIL_NEARESTTWO_H
