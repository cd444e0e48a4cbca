// A SIFT-like gradient-histogram descriptor and the orientation assignment it relies on, both
// read from the Gaussian plane of a DoGScaleSpace nearest the point's scale.
//
// GradientHistogramDescriptor: a cells x cells grid of square cells `cell_width` sigma wide,
// rotated to the point's orientation, each an 8-bin histogram of the gradient directions
// (relative to the orientation) weighted by magnitude and by a Gaussian over the grid, with
// trilinear interpolation between cells and bins (4 x 4 x 8 = 128 values). Normalized to unit
// L2, clamped at 0.2 and renormalized; then, with `root` (the default, RootSIFT), L1-normalized
// and square-rooted, so that the L2 distance between two descriptors compares them as the
// Hellinger distance between the histograms: better matches at no cost, and still unit L2.
#ifndef VW_INTERESTPOINT_GRADIENTDESCRIPTOR_H
#define VW_INTERESTPOINT_GRADIENTDESCRIPTOR_H

#include <vw/Image/ImageView.h>
#include <vw/InterestPoint/DoGScaleSpace.h>
#include <vw/InterestPoint/InterestData.h>

#include <list>
#include <vector>

namespace vw::ip {

/// The dominant gradient directions (radians in (-pi, pi], atan2(dI/dy, dI/dx) with y down
/// the rows) around (x, y) of a plane of blur `sigma` whose gradient magnitudes and directions
/// are `mag` and `ang` (ScaleSpaceOctave; all in the plane's pixels): the peaks of a
/// 36-bin histogram over a Gaussian window of 1.5 sigma, smoothed, at least `peak_ratio` times
/// the highest, each refined by a parabola through its bin and the two beside it.
std::vector<float> dominant_orientations(ScalePlane const& mag, ScalePlane const& ang, float x, float y,
                                         float sigma, float peak_ratio = 0.8f);

struct GradientHistogramDescriptor {
  int cells = 4;            ///< cells per side of the grid
  int bins = 8;             ///< orientation bins per cell
  float cell_width = 3.f;   ///< a cell's side, in units of the point's scale
  float clamp = 0.2f;       ///< the largest value after the first normalization
  bool root = true;         ///< RootSIFT: L1-normalize and take square roots at the end
  int num_threads = 0;      ///< for generate_descriptors; 0 = the default

  /// The descriptor's length: cells^2 bins.
  int size() const { return cells * cells * bins; }

  /// Fills point.descriptor from the plane of `space` nearest point.scale, at point.x, y,
  /// orientation (source pixels). Thread-safe (const, no shared state).
  void describe(DoGScaleSpace const& space, InterestPoint& point) const;
  /// The same on a plane's gradients given directly: (x, y) and sigma in its pixels.
  void describe(ScalePlane const& mag, ScalePlane const& ang, float x, float y, float sigma, float orientation,
                Vector<float>& out) const;
};

/// Describes every point (its x, y, scale, orientation are read, descriptor written) from a
/// scale space of `image` built as FastDoGDetector builds it (values in [0, 1]), in parallel.
void generate_descriptors(std::vector<InterestPoint>& points, ImageView<float> const& image,
                          GradientHistogramDescriptor const& descriptor);
void generate_descriptors(std::list<InterestPoint>& points, ImageView<float> const& image,
                          GradientHistogramDescriptor const& descriptor);
} // namespace vw::ip

#endif // VW_INTERESTPOINT_GRADIENTDESCRIPTOR_H
