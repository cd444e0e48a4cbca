// Interest point detectors (guide §11.3): the abstract InterestPointDetector every detector
// derives from; SimpleInterestPointDetector (peaks of one interest image) and
// ScaledInterestPointDetector (peaks in scale space, over octaves of ImageOctave); and
// interest_points(), which runs any detector on any view, in tiles and in parallel.
//
//   LoGInterest<float> log;
//   InterestThreshold<float> thresholder(0.0001);
//   ScaledInterestPointDetector<float> detector(&log, &thresholder);
//   std::vector<InterestPoint> points = interest_points(src, &detector);
//
// Coordinates: x = column, y = row, pixel centres at integers, scale = the Gaussian sigma in
// pixels of the source image.
#ifndef VW_INTERESTPOINT_DETECTOR_H
#define VW_INTERESTPOINT_DETECTOR_H

#include <vw/Core/Exception.h>
#include <vw/Core/Progress.h>
#include <vw/Core/ThreadPool.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/Manipulation.h>
#include <vw/InterestPoint/ImageInterestData.h>
#include <vw/InterestPoint/ImageOctave.h>
#include <vw/InterestPoint/Interest.h>
#include <vw/InterestPoint/InterestData.h>
#include <vw/InterestPoint/Threshold.h>
#include <vw/InterestPoint/Localize.h>
#include <vw/InterestPoint/Orientation.h>
#include <vw/Math/BBox.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <tuple>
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

namespace detail {

inline void check_detector_parts(char const* what, void const* interest, void const* threshold) {
  if (!interest) vw_throw(NullPtrErr() << what << ": no interest measure");
  if (!threshold) vw_throw(NullPtrErr() << what << ": no threshold");
}

/// The pixels, beyond a point, that localizing it (up to 5 moves, then a 3x3 fit) reads.
constexpr int32 localization_reach = 7;
/// The pixels around a point at `sigma` that dominant_orientations reads, with the gradient.
inline int32 orientation_reach(double sigma) { return int32(std::ceil(3 * 1.5 * std::max(sigma, 0.5))) + 2; }

/// One point per dominant orientation of `p` (p itself, orientation 0, when there is none).
template <class T>
void add_oriented(std::vector<InterestPoint>& out, InterestPoint const& p, ImageInterestData<T> const& data) {
  std::vector<float> const angles = dominant_orientations(data, p.x, p.y, p.scale);
  if (angles.empty()) out.push_back(p);
  for (float a : angles) {
    out.push_back(p);
    out.back().orientation = a;
  }
}

} // namespace detail

/// Peaks of one interest image of the whole image (no scale space), each refined to
/// sub-pixel precision, thresholded and given its dominant orientations. Scale is 1.
template <class T> class SimpleInterestPointDetector : public InterestPointDetector<T> {
public:
  SimpleInterestPointDetector(InterestBase<T>* interest, KeypointThresholdBase<T>* threshold)
      : m_interest(interest), m_threshold(threshold) {
    detail::check_detector_parts("SimpleInterestPointDetector", interest, threshold);
  }

  std::vector<InterestPoint> process_image(ImageView<T> const& image) override {
    if (image.cols() == 0 || image.rows() == 0)
      vw_throw(ArgumentErr() << "SimpleInterestPointDetector: the image is empty");
    ImageInterestData<T> data(image);
    m_interest->compute_interest(data, T(1));
    std::vector<InterestPoint> points;
    find_extrema(points, data);
    localize(points, data);
    threshold(points, data);
    assign_orientations(points, data);
    return points;
  }

  int tile_margin() const override {
    return m_interest->support_radius(T(1)) + 1 + detail::localization_reach + detail::orientation_reach(1);
  }

protected:
  /// The strict 3x3 peaks of data.interest of the measure's type (not on the outer pixels).
  virtual void find_extrema(std::vector<InterestPoint>& points, ImageInterestData<T> const& data) {
    ImageView<T> const& im = data.interest;
    std::ptrdiff_t const s = im.cols();
    for (int32 y = 1; y + 1 < im.rows(); ++y)
      for (int32 x = 1; x + 1 < im.cols(); ++x) {
        T const* p = &im(x, y);
        if (int const kind = detail::peak_kind<T>(p, nullptr, nullptr, s, m_interest->type)) {
          InterestPoint ip(float(x), float(y), 1, float(*p));
          ip.polarity = kind < 0;
          points.push_back(ip);
        }
      }
  }
  /// Sub-pixel positions from a quadratic fit to the 3x3 samples; drops those that do not settle.
  virtual void localize(std::vector<InterestPoint>& points, ImageInterestData<T> const& data) {
    std::vector<ImageView<T> const*> const planes{&data.interest};
    std::vector<InterestPoint> kept;
    for (InterestPoint const& p : points) {
      detail::RefinedPeak r;
      if (!detail::refine_peak(planes, p.ix, p.iy, 0, 0, 0, r)) continue;
      InterestPoint q = p;
      q.x = float(r.x + r.dx);
      q.y = float(r.y + r.dy);
      q.ix = r.x;
      q.iy = r.y;
      q.interest = float(r.value);
      kept.push_back(q);
    }
    points.swap(kept);
  }
  virtual void threshold(std::vector<InterestPoint>& points, ImageInterestData<T> const&) {
    std::erase_if(points, [this](InterestPoint const& p) { return !m_threshold->keep(p); });
  }
  virtual void assign_orientations(std::vector<InterestPoint>& points, ImageInterestData<T> const& data) {
    std::vector<InterestPoint> out;
    for (InterestPoint const& p : points) detail::add_oriented(out, p, data);
    points.swap(out);
  }

  InterestBase<T>* m_interest;
  KeypointThresholdBase<T>* m_threshold;
};

/// Peaks in scale space: over `octaves` octaves of `scales` scales each (ImageOctave), the
/// points whose interest beats its 26 neighbours in position and scale, refined by a
/// quadratic fit in (x, y, scale), thresholded and given their dominant orientations.
///
/// The hooks (find_extrema, localize, threshold, assign_orientations) run once per octave,
/// in that order, on the octave's planes (ImageInterestData with the interest filled); the
/// points they pass on are in the octave's pixels: x, y, ix, iy and scale (the blur in
/// octave pixels), with `octave` and `scale_lvl` (the nearest plane). process_image then
/// converts them to source pixels. Unless history is recorded, the planes the hooks see
/// have no grad_x and grad_y any more (released once the interest is computed); magnitude,
/// orientation and interest remain. Memory: about 30 values (T) per pixel of the image (or
/// tile) at the first octave, the most.
template <class T> class ScaledInterestPointDetector : public InterestPointDetector<T> {
public:
  using Planes = std::vector<ImageInterestData<T>>;

  ScaledInterestPointDetector(InterestBase<T>* interest, KeypointThresholdBase<T>* threshold, int scales = 5,
                              int octaves = 3)
      : m_interest(interest), m_threshold(threshold), m_scales(scales), m_octaves(octaves) {
    detail::check_detector_parts("ScaledInterestPointDetector", interest, threshold);
    if (scales < 1) vw_throw(ArgumentErr() << "ScaledInterestPointDetector: scales must be at least 1, not " << scales);
    if (octaves < 1)
      vw_throw(ArgumentErr() << "ScaledInterestPointDetector: octaves must be at least 1, not " << octaves);
  }

  /// Keeps every octave's planes in `history` (cleared at each process_image; null stops).
  /// While recording, the detector must not run on tiles in parallel (concurrent() is false).
  void record_history(ImageOctaveHistory<ImageInterestData<T>>* history) { m_history = history; }

  std::vector<InterestPoint> process_image(ImageView<T> const& image) override {
    if (image.cols() == 0 || image.rows() == 0)
      vw_throw(ArgumentErr() << "ScaledInterestPointDetector: the image is empty");
    if (m_history) m_history->clear();
    ImageOctave<T> octave(image, m_scales);
    std::vector<InterestPoint> all;
    for (int o = 0; o < m_octaves; ++o) {
      if (o > 0) {
        if (std::min(octave.cols(), octave.rows()) < 16) break;  // too small to halve again
        octave.build_next();
      }
      // The planes' gradients and interest are independent of one another: in parallel.
      Planes planes(std::size_t(octave.num_planes()));
      parallel_for(planes.size(), [&](std::size_t k) {
        planes[k] = ImageInterestData<T>(octave.scales[k]);
        m_interest->compute_interest(planes[k], T(octave.plane_sigma(float(k))));
        if (!m_history) {  // a third of the planes' memory, needed by the measure only
          planes[k].grad_x.reset();
          planes[k].grad_y.reset();
        }
      });
      std::vector<InterestPoint> points;
      find_extrema(points, planes, octave, o);
      localize(points, planes, octave);
      threshold(points, planes, octave);
      assign_orientations(points, planes, octave);
      float const b = octave.base_scale;
      for (InterestPoint& p : points) {
        p.x *= b;
        p.y *= b;
        p.ix = int32(p.ix * b);
        p.iy = int32(p.iy * b);
        p.scale *= b;
        all.push_back(p);
      }
      if (m_history) m_history->add_octave(std::move(planes), m_scales);
    }
    return all;
  }

  /// The reach, in source pixels, of everything a point's result depends on: the blurs of
  /// every plane (each kernel's radius, doubled per octave), the interest measure's support,
  /// the peak test, the localization and the orientation window.
  int tile_margin() const override {
    OctaveSigmas const sig{m_scales};
    int const planes = m_scales + 2;
    auto radius = [](double sigma) { return gaussian_kernel_size(sigma) / 2; };
    std::vector<int64> reach(static_cast<std::size_t>(planes));  // of each plane, source pixels
    int64 margin = 0, b = 1;
    for (int o = 0; o < m_octaves; ++o, b *= 2) {
      if (o == 0) {
        reach[0] = radius(sig.increment(0));
      } else {
        reach[0] = reach[std::size_t(m_scales)];
        reach[1] = reach[std::size_t(m_scales + 1)];
      }
      for (int k = o == 0 ? 1 : 2; k < planes; ++k) reach[std::size_t(k)] = reach[std::size_t(k - 1)] + b * radius(sig.increment(k));
      for (int k = 0; k < planes; ++k) {
        double const s = sig.sigma(k);
        int64 const around = m_interest->support_radius(T(s)) + 1 + detail::localization_reach +
                             detail::orientation_reach(s);
        margin = std::max(margin, reach[std::size_t(k)] + b * around);
      }
    }
    return int(margin);
  }

  bool concurrent() const override { return m_history == nullptr; }
  int scales() const { return m_scales; }
  int octaves() const { return m_octaves; }

protected:
  /// The strict 3x3x3 peaks, of the measure's type, on planes 1 .. scales.
  virtual void find_extrema(std::vector<InterestPoint>& points, Planes const& planes, ImageOctave<T> const& octave,
                            int octave_index) {
    int32 const cols = octave.cols(), rows = octave.rows();
    std::ptrdiff_t const s = cols;
    for (int k = 1; k + 1 < int(planes.size()); ++k) {
      ImageView<T> const &below = planes[std::size_t(k - 1)].interest, &here = planes[std::size_t(k)].interest,
                         &above = planes[std::size_t(k + 1)].interest;
      for (int32 y = 1; y + 1 < rows; ++y)
        for (int32 x = 1; x + 1 < cols; ++x) {
          T const* p = &here(x, y);
          int const kind = detail::peak_kind<T>(p, &below(x, y), &above(x, y), s, m_interest->type);
          if (!kind) continue;
          InterestPoint ip(float(x), float(y), octave.plane_sigma(float(k)), float(*p));
          ip.polarity = kind < 0;
          ip.octave = uint32(octave_index);
          ip.scale_lvl = uint32(k);
          points.push_back(ip);
        }
    }
  }

  /// Sub-pixel, sub-scale positions from a quadratic fit in (x, y, plane); the points that
  /// do not settle on planes 1 .. scales are dropped (a neighbouring octave has them), and
  /// so are those on edges and ridges (principal curvatures of the interest more than
  /// edge_ratio apart: the LoG's responses along a step, or around a blob's rim).
  virtual void localize(std::vector<InterestPoint>& points, Planes const& planes, ImageOctave<T> const& octave) {
    std::vector<ImageView<T> const*> interest;
    for (ImageInterestData<T> const& d : planes) interest.push_back(&d.interest);
    std::vector<InterestPoint> kept;
    for (InterestPoint const& p : points) {
      detail::RefinedPeak r;
      if (!detail::refine_peak(interest, p.ix, p.iy, int32(p.scale_lvl), 1, m_scales, r)) continue;
      if (!r.is_blob_like(edge_ratio)) continue;
      InterestPoint q = p;
      q.x = float(r.x + r.dx);
      q.y = float(r.y + r.dy);
      q.ix = r.x;
      q.iy = r.y;
      q.scale_lvl = uint32(r.k);
      q.scale = octave.plane_sigma(float(r.k + r.dk));
      q.interest = float(r.value);
      kept.push_back(q);
    }
    // Two peaks may settle on the same sample: keep one.
    std::sort(kept.begin(), kept.end(), [](InterestPoint const& a, InterestPoint const& b) {
      return std::tie(a.scale_lvl, a.iy, a.ix, a.x, a.y) < std::tie(b.scale_lvl, b.iy, b.ix, b.x, b.y);
    });
    kept.erase(std::unique(kept.begin(), kept.end(),
                           [](InterestPoint const& a, InterestPoint const& b) {
                             return a.scale_lvl == b.scale_lvl && a.ix == b.ix && a.iy == b.iy;
                           }),
               kept.end());
    points.swap(kept);
  }

  virtual void threshold(std::vector<InterestPoint>& points, Planes const&, ImageOctave<T> const&) {
    std::erase_if(points, [this](InterestPoint const& p) { return !m_threshold->keep(p); });
  }

  /// One point per peak of the gradient-direction histogram (dominant_orientations) on the
  /// point's nearest plane.
  virtual void assign_orientations(std::vector<InterestPoint>& points, Planes const& planes, ImageOctave<T> const&) {
    std::vector<InterestPoint> out;
    for (InterestPoint const& p : points) detail::add_oriented(out, p, planes[p.scale_lvl]);
    points.swap(out);
  }

  /// The largest ratio of principal curvatures localize accepts (Lowe's 10).
  double edge_ratio = 10;
  InterestBase<T>* m_interest;
  KeypointThresholdBase<T>* m_threshold;
  int m_scales, m_octaves;
  ImageOctaveHistory<ImageInterestData<T>>* m_history = nullptr;
};

namespace detail {

/// Strongest first (descending |interest|), ties broken by position, scale and orientation,
/// so that the order does not depend on how the image was tiled or on thread timing.
inline bool detection_order(InterestPoint const& a, InterestPoint const& b) {
  float const ia = std::abs(a.interest), ib = std::abs(b.interest);
  if (ia != ib) return ia > ib;
  return std::tie(a.y, a.x, a.scale, a.orientation) < std::tie(b.y, b.x, b.scale, b.orientation);
}

/// Tile origins are multiples of this, so that detectors which subsample (by up to 2^6)
/// see the same sample grid in a tile as in the whole image.
constexpr int32 tile_alignment = 64;

} // namespace detail

/// The interest points of `src` (one plane, any view: it is rasterized to T) found by
/// `detector`, any InterestPointDetector, strongest first (detail::detection_order).
///
/// With max_keypoint_image_dimension > 0, an image larger than that is split into tiles of
/// about that size (rounded up to a multiple of 64), each read with detector->tile_margin()
/// pixels of context on every side (only that region of the view is rasterized, so a
/// DiskImageView is read piece by piece and memory stays bounded by the tiles in flight).
/// Tiles run in parallel on the thread pool when detector->concurrent(). Each point is kept
/// by the one tile whose core holds its position (rounded to the nearest pixel). `progress`
/// is told the fraction of tiles done.
template <class ViewT, class T>
std::vector<InterestPoint> interest_points(ImageViewBase<ViewT> const& src, InterestPointDetector<T>* detector,
                                           unsigned max_keypoint_image_dimension = 0,
                                           ProgressCallback const& progress = ProgressCallback::dummy_instance()) {
  if (!detector) vw_throw(NullPtrErr() << "interest_points: no detector");
  ViewT const& view = src.impl();
  int32 const cols = view.cols(), rows = view.rows();
  if (cols == 0 || rows == 0) vw_throw(ArgumentErr() << "interest_points: the image is empty (" << cols << "x" << rows << ")");
  if (view.planes() != 1) vw_throw(ArgumentErr() << "interest_points: the image has " << view.planes() << " planes, not 1");
  std::vector<InterestPoint> result;
  unsigned const max_dim = max_keypoint_image_dimension;
  if (max_dim == 0 || (unsigned(cols) <= max_dim && unsigned(rows) <= max_dim)) {
    ImageView<T> image = view;
    result = detector->process_image(image);
  } else {
    auto const round_up = [](int64 v) { return (v + detail::tile_alignment - 1) / detail::tile_alignment * detail::tile_alignment; };
    int32 const core = int32(std::min<int64>(round_up(int64(max_dim)), int64(1) << 30));
    int32 const margin = int32(round_up(std::max(detector->tile_margin(), 0)));
    std::vector<BBox2i> cores;
    for (int32 y = 0; y < rows; y += core)
      for (int32 x = 0; x < cols; x += core)
        cores.emplace_back(x, y, std::min(core, cols - x), std::min(core, rows - y));
    std::vector<std::vector<InterestPoint>> found(cores.size());
    auto run = [&](std::size_t i) {
      BBox2i const& c = cores[i];
      int32 const x0 = std::max(c.min().x() - margin, 0), y0 = std::max(c.min().y() - margin, 0);
      int32 const x1 = std::min(c.max().x() + margin, cols), y1 = std::min(c.max().y() + margin, rows);
      ImageView<T> tile = crop(view, x0, y0, x1 - x0, y1 - y0);
      for (InterestPoint p : detector->process_image(tile)) {
        p.x += float(x0);
        p.y += float(y0);
        p.ix += x0;
        p.iy += y0;
        int32 const px = std::clamp(int32(std::floor(p.x + 0.5f)), 0, cols - 1);
        int32 const py = std::clamp(int32(std::floor(p.y + 0.5f)), 0, rows - 1);
        if (px >= c.min().x() && px < c.max().x() && py >= c.min().y() && py < c.max().y()) found[i].push_back(p);
      }
    };
    if (detector->concurrent()) {
      parallel_for(cores.size(), run, progress);
    } else {
      for (std::size_t i = 0; i < cores.size(); ++i) {
        run(i);
        progress.report_incremental_progress(1.0 / double(cores.size()));
      }
    }
    for (auto& f : found) result.insert(result.end(), f.begin(), f.end());
  }
  std::sort(result.begin(), result.end(), detail::detection_order);
  return result;
}

} // namespace vw::ip

#endif // VW_INTERESTPOINT_DETECTOR_H
