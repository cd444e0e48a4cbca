// The Gaussian scale space FastDoGDetector finds its points in and GradientHistogramDescriptor
// describes them from: octaves of S + 3 Gaussian planes (sigma0 2^(s/S) in the octave's own
// pixels, s = 0 .. S + 2) and, for detection, their S + 2 differences. Octave 0 is the source
// upsampled 2x (the source's pixel i is octave 0's pixel 2i: pixel centres stay at integers),
// octave o + 1 is plane S of octave o taken every other pixel, so a point at (x, y) of octave o
// is at (x, y) 2^(o - 1) in the source. Blurs are separable, on the library's Highway row
// kernels (<vw/Image/RowKernels.h>), parallel over row strips; planes are plain float rows.
// The gradients of planes 1 .. S (where points are found and described) are computed once
// here, vectorized (detail/GradientRows.h), for the orientations and descriptors to read.
#ifndef VW_INTERESTPOINT_DOGSCALESPACE_H
#define VW_INTERESTPOINT_DOGSCALESPACE_H

#include <vw/FundamentalTypes.h>
#include <vw/Image/ImageView.h>

#include <cstddef>
#include <memory>
#include <vector>

namespace vw::ip {

namespace detail {
struct FreeDeleter {
  void operator()(float* p) const noexcept;
};
/// Uninitialised room for n floats; from 2 MB on, aligned to and advised as huge pages (the
/// planes are written once, front to back: 4 kB pages cost a fault each).
float* allocate_plane(std::size_t n);
} // namespace detail

/// One plane of the scale space: w x h floats, row-major. resize() leaves the values
/// unset (every builder writes all of them; zeroing would cost a pass over memory).
struct ScalePlane {
  int32 w = 0, h = 0;
  std::unique_ptr<float[], detail::FreeDeleter> data;
  void resize(int32 cols, int32 rows) {
    w = cols, h = rows;
    data.reset(detail::allocate_plane(std::size_t(cols) * std::size_t(rows)));
  }
  float* row(int32 y) { return data.get() + std::ptrdiff_t(y) * w; }
  float const* row(int32 y) const { return data.get() + std::ptrdiff_t(y) * w; }
  float operator()(int32 x, int32 y) const { return data[std::size_t(y) * w + x]; }
};

struct ScaleSpaceOctave {
  std::vector<ScalePlane> gauss;  ///< S + 3 planes (empty unless keep_gaussians)
  std::vector<ScalePlane> dog;    ///< S + 2 planes (gauss[s + 1] - gauss[s]), if built
  /// The central-difference gradients of gauss[s] for s = 1 .. S (others empty): magnitude
  /// and direction atan2(dy, dx) in [0, 2 pi), y down; the outermost pixels are not set.
  std::vector<ScalePlane> mag, ang;
};

struct DoGScaleSpaceParams {
  int scales_per_octave = 3;   ///< S
  float sigma0 = 1.6f;         ///< sigma of plane 0 of each octave, in that octave's pixels
  float source_blur = 0.5f;    ///< the blur the source is assumed to have already
  bool upsample = true;        ///< octave 0 at twice the source's resolution
  int max_octaves = 0;         ///< 0: log2(smaller side) - 2, + 1 when upsampled (as SIFT)
  /// Keep the Gaussian planes once their DoG, gradients and next octave are made. The
  /// detector and descriptor need only the rest: dropping them saves a third of the memory.
  bool keep_gaussians = false;
};

class DoGScaleSpace {
public:
  /// Builds the Gaussian planes of `image` (values in [0, 1] for the detector's thresholds),
  /// their gradients and, with `with_dog`, their differences, on `num_threads` threads (0 = the default).
  DoGScaleSpace(ImageView<float> const& image, DoGScaleSpaceParams const& params, bool with_dog,
                int num_threads = 0);

  DoGScaleSpaceParams const& params() const { return m_params; }
  int octaves() const { return int(m_octaves.size()); }
  ScaleSpaceOctave const& octave(int o) const { return m_octaves[o]; }
  /// Source pixels per pixel of octave o: 2^(o - 1) when upsampled, else 2^o.
  float octave_step(int o) const;
  /// sigma0 2^(s / S): the blur of plane s (fractional s allowed) in octave pixels.
  float plane_sigma(float s) const;
  /// 2^(1 / 2S): DoG plane s (gauss[s + 1] - gauss[s]) responds most to a blob of sigma
  /// plane_sigma(s) times this (the extremum over sigma of the DoG of a Gaussian blob of
  /// sigma b is at b / sqrt(k), k = 2^(1/S)), so points report that as their scale.
  float dog_scale_factor() const;
  /// The octave and plane (1 .. S, those with gradients) nearest a blur of `scale` source
  /// pixels (a point's scale divided by dog_scale_factor()): plane 0 of an octave is plane S of the one before, S + 1 is plane 1 of the next.
  void locate(float scale, int& octave, int& plane) const;

private:
  DoGScaleSpaceParams m_params;
  std::vector<ScaleSpaceOctave> m_octaves;
};

namespace detail {
/// dst = src blurred by a Gaussian of `sigma` (kernel radius ceil(3 sigma)), replicating
/// edges; dst is resized to src's size. Parallel over row strips.
void gaussian_blur_plane(ScalePlane const& src, ScalePlane& dst, float sigma, int num_threads);
} // namespace detail

} // namespace vw::ip

#endif // VW_INTERESTPOINT_DOGSCALESPACE_H
