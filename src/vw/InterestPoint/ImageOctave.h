// Scale space (guide §11.1): ImageOctave, one octave of Gaussian-blurred copies of an image,
// rebuilt destructively as the next octave by build_next(); ImageOctaveHistory keeps every
// octave's planes (of any type: images, ImageInterestData) for the descriptors.
//
//   ImageView<double> source = ...;
//   ImageOctave octave(source, 5);   // ImageOctave<double>: planes 0..6
//   octave.build_next();             // the next octave, half the resolution
//
// An octave of P scales has P + 2 planes; plane k is blurred to sigma0 * 2^(k/P) octave pixels
// with sigma0 = 1.6 / 2^(1/P), so plane 1 is at 1.6 and plane P + 1 at twice that. The
// source is assumed to carry a camera blur of 0.5 pixel already. Each plane is blurred from
// the one before. build_next() halves the resolution: the new planes 0 and 1 are the old
// planes P and P + 1 subsampled by 2 (pixel i of the new octave is pixel 2i of the old), so
// an octave pixel is base_scale source pixels and keeps the same sigmas in its own pixels.
#ifndef VW_INTERESTPOINT_IMAGEOCTAVE_H
#define VW_INTERESTPOINT_IMAGEOCTAVE_H

#include <vw/Core/Exception.h>
#include <vw/Image/Filter.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/Manipulation.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <type_traits>
#include <vector>

namespace vw::ip {

/// The sigmas of an octave of `scales_per_octave` scales, in the octave's own pixels.
struct OctaveSigmas {
  static constexpr double camera_blur = 0.5;
  int scales_per_octave;

  double sigma0() const { return 1.6 / std::exp2(1.0 / scales_per_octave); }
  /// The blur of plane k (k may be fractional: a sub-scale position).
  double sigma(double k) const { return sigma0() * std::exp2(k / scales_per_octave); }
  /// The blur that takes plane k - 1 to plane k (k >= 1); for k = 0, the source (at the
  /// camera blur) to plane 0.
  double increment(int k) const {
    double const from = k == 0 ? camera_blur : sigma(k - 1);
    return std::sqrt(sigma(k) * sigma(k) - from * from);
  }
};

template <class PixelT> class ImageOctave {
  static_assert(std::is_floating_point_v<PixelT>, "ImageOctave blurs float or double images");

public:
  using pixel_type = PixelT;

  /// The planes of the current octave (scales_per_octave + 2 of them).
  std::vector<ImageView<PixelT>> scales;
  /// Source pixels per octave pixel: 1, then 2, 4, ... after each build_next().
  float base_scale = 1;

  template <class Tin> ImageOctave(ImageView<Tin> const& src, int scales_per_octave) : m_sigmas{scales_per_octave} {
    if (scales_per_octave < 1)
      vw_throw(ArgumentErr() << "ImageOctave: scales_per_octave must be at least 1, not " << scales_per_octave);
    if (src.cols() == 0 || src.rows() == 0)
      vw_throw(ArgumentErr() << "ImageOctave: the source image is empty (" << src.cols() << "x" << src.rows() << ")");
    if (src.planes() != 1)
      vw_throw(ArgumentErr() << "ImageOctave: the source has " << src.planes() << " planes, not 1");
    ImageView<PixelT> base = src;  // converts the pixels
    scales.resize(num_planes());
    scales[0] = gaussian_filter(base, m_sigmas.increment(0));
    blur_from(1);
  }

  /// Replaces this octave by the next one (half the resolution, twice the base scale).
  void build_next() {
    int const p = scales_per_octave();
    // Plane P is at sigma 2 sigma0 here: sigma0 in the pixels of the next octave.
    ImageView<PixelT> s0 = subsample(scales[p], 2, 2);
    ImageView<PixelT> s1 = subsample(scales[p + 1], 2, 2);
    scales[0] = s0;
    scales[1] = s1;
    base_scale *= 2;
    blur_from(2);
  }

  int scales_per_octave() const { return m_sigmas.scales_per_octave; }
  int num_planes() const { return m_sigmas.scales_per_octave + 2; }
  int32 cols() const { return scales[0].cols(); }
  int32 rows() const { return scales[0].rows(); }
  OctaveSigmas const& sigmas() const { return m_sigmas; }

  /// The blur of (fractional) plane k, in octave pixels.
  float plane_sigma(float k) const { return float(m_sigmas.sigma(k)); }
  /// The blur of plane k in source pixels: the scale of a point found there.
  float plane_index_to_scale(float k) const { return base_scale * plane_sigma(k); }
  /// The (fractional) plane of a scale in source pixels.
  float scale_to_plane_index(float scale) const {
    return float(scales_per_octave() * std::log2(scale / (base_scale * m_sigmas.sigma0())));
  }

private:
  void blur_from(int first) {
    for (int k = first; k < num_planes(); ++k) scales[k] = gaussian_filter(scales[k - 1], m_sigmas.increment(k));
  }

  OctaveSigmas m_sigmas;
};

/// `ImageOctave octave(source, n);` makes an octave of the source's pixel type.
template <class T> ImageOctave(ImageView<T> const&, int) -> ImageOctave<T>;

/// Every octave's planes, kept as a scale-space detector makes them (record_history), so
/// that descriptors can read the plane blurred to each point's scale. ImageT is the plane
/// type: an ImageView, or ImageInterestData with its gradients.
template <class ImageT> class ImageOctaveHistory {
public:
  /// The planes of each octave, octave 0 first.
  std::vector<std::vector<ImageT>> const& octaves() const { return m_octaves; }
  /// Scales per octave (each octave holds scales() + 2 planes); 0 before the first octave.
  int scales() const { return m_sigmas.scales_per_octave; }
  /// Source pixels per octave pixel of octave o.
  float base_scale(std::size_t o) const { return float(std::exp2(double(o))); }

  /// Appends the next octave's planes (octave 0 first; its base scale is 2^index).
  void add_octave(std::vector<ImageT> planes, int scales_per_octave) {
    if (scales_per_octave < 1 || int(planes.size()) != scales_per_octave + 2)
      vw_throw(ArgumentErr() << "ImageOctaveHistory::add_octave: " << planes.size() << " planes for "
                             << scales_per_octave << " scales per octave (want scales + 2)");
    if (!m_octaves.empty() && scales_per_octave != scales())
      vw_throw(ArgumentErr() << "ImageOctaveHistory::add_octave: " << scales_per_octave
                             << " scales per octave after " << scales());
    m_sigmas.scales_per_octave = scales_per_octave;
    m_octaves.push_back(std::move(planes));
  }
  void clear() { m_octaves.clear(); }

  /// Where the plane nearest to `scale` (a sigma in source pixels) is: its octave, and its
  /// plane in that octave (1 .. scales(), the planes points are found on; the first and last
  /// octaves extend to planes 0 and scales() + 1 for scales beyond the range).
  void locate(float scale, std::size_t& octave, int& plane) const {
    if (m_octaves.empty()) vw_throw(LogicErr() << "ImageOctaveHistory: no octave recorded");
    int const p = scales();
    // The fractional plane in octave 0's numbering, then folded into octaves of p planes.
    double const k0 = p * std::log2(std::max(double(scale), 1e-6) / m_sigmas.sigma0());
    long k = std::lround(k0);
    long o = k >= 1 ? (k - 1) / p : 0;
    o = std::min<long>(o, long(m_octaves.size()) - 1);
    plane = int(std::clamp<long>(k - o * p, 0, p + 1));
    octave = std::size_t(o);
  }
  /// The plane nearest to `scale` (sigma in source pixels).
  ImageT const& image_at_scale(float scale) const {
    std::size_t o;
    int k;
    locate(scale, o, k);
    return m_octaves[o][std::size_t(k)];
  }

private:
  std::vector<std::vector<ImageT>> m_octaves;
  OctaveSigmas m_sigmas{0};
};

} // namespace vw::ip

#endif // VW_INTERESTPOINT_IMAGEOCTAVE_H
