// Interest point detectors (guide §11.3): the abstract InterestPointDetector every detector
// derives from.
#ifndef VW_INTERESTPOINT_DETECTOR_H
#define VW_INTERESTPOINT_DETECTOR_H

#include <vw/Image/ImageView.h>
#include <vw/InterestPoint/InterestData.h>

#include <vector>

namespace vw::ip {

/// A detector finds the interest points of one image held in memory, in that image's pixel
/// coordinates. interest_points() feeds it whole images or, for large ones, overlapping
/// tiles, possibly several at once.
template <class T>
class InterestPointDetector {
public:
  using pixel_type = T;
  virtual ~InterestPointDetector() = default;

  /// The points of `image`, in its pixel coordinates.
  virtual std::vector<InterestPoint> process_image(ImageView<T> const& image) = 0;

  /// How many pixels of context beyond a tile's edge the detector needs for the points of
  /// the tile's interior to come out as they would on the whole image.
  virtual int tile_margin() const { return 0; }

  /// False when process_image must not run on two images at once (it records history).
  virtual bool concurrent() const { return true; }
};

} // namespace vw::ip

#endif // VW_INTERESTPOINT_DETECTOR_H
