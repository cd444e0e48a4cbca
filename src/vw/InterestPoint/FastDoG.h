// FastDoGDetector: scale-space extrema of the difference of Gaussians (DoGScaleSpace: octave 0
// upsampled 2x, S = 3 scales per octave), with
//   - sub-pixel and sub-scale localization: Newton steps on the quadratic fit of the 3x3x3
//     neighbourhood (up to 5, moving to the neighbour the step points at);
//   - contrast rejection (|DoG at the fitted extremum| S < contrast) and edge rejection
//     (principal curvature ratio above edge_ratio, from the 2x2 Hessian of the DoG);
//   - orientation assignment: one point per gradient-histogram peak (dominant_orientations);
//   - optionally the GradientHistogramDescriptor of each point, from the same scale space.
// Every stage is parallel (row strips, then points) and its results are merged in a fixed
// order, so the output does not depend on the thread count. Pixel values are taken to be in
// [0, 1] (the contrast threshold is in those units). Images larger than tile_size on a side are
// processed in tiles with tile_margin() pixels of overlap, one at a time, to bound memory.
#ifndef VW_INTERESTPOINT_FASTDOG_H
#define VW_INTERESTPOINT_FASTDOG_H

#include <vw/InterestPoint/Detector.h>
#include <vw/InterestPoint/DoGScaleSpace.h>
#include <vw/InterestPoint/GradientDescriptor.h>

#include <vector>

namespace vw::ip {

struct FastDoGParams {
  DoGScaleSpaceParams space;
  /// Minimum |DoG| S at the fitted extremum. Lowe's 0.04 finds ~3 % more points here than
  /// OpenCV's SIFT on the same images (exact Gaussian steps, no half-pixel shift in the
  /// upsampling); 0.044 finds as many (graf1 2592 vs 2665, graf3 3491 vs 3498).
  float contrast = 0.044f;
  float edge_ratio = 10.f;    ///< maximum ratio of the principal curvatures
  int border = 5;             ///< octave pixels left out at each edge
  float peak_ratio = 0.8f;    ///< orientation peaks kept, relative to the highest
  int max_points = 0;         ///< > 0: keep the most interesting ones only
  bool describe = true;       ///< attach descriptors during detection
  GradientHistogramDescriptor descriptor;
  int num_threads = 0;        ///< 0 = the default thread count
  int tile_size = 2048;       ///< larger images are processed in tiles of this size
};

class FastDoGDetector : public InterestPointDetector<float> {
public:
  explicit FastDoGDetector(FastDoGParams const& params = {}) : m_params(params) {}

  FastDoGParams const& params() const { return m_params; }

  /// The points of `image` (x = column, y = row, scale = sigma in source pixels, orientation
  /// in radians, interest = |DoG| at the extremum, polarity = bright blob), sorted by
  /// descending interest when max_points > 0, else in detection order (octave, level, row).
  std::vector<InterestPoint> process_image(ImageView<float> const& image) override;
  /// Context the points near a tile's edge need: the descriptor window of a point of scale 8.
  int tile_margin() const override { return 96; }

  /// The points of an already built scale space (with its DoG planes).
  std::vector<InterestPoint> detect(DoGScaleSpace const& space) const;

private:
  std::vector<InterestPoint> process_whole(ImageView<float> const& image) const;
  FastDoGParams m_params;
};

} // namespace vw::ip

#endif // VW_INTERESTPOINT_FASTDOG_H
