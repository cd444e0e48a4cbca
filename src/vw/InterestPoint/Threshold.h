// Thresholds (guide §11.3): which of the detected peaks a detector keeps.
#ifndef VW_INTERESTPOINT_THRESHOLD_H
#define VW_INTERESTPOINT_THRESHOLD_H

#include <vw/InterestPoint/InterestData.h>

#include <cmath>

namespace vw::ip {

/// Decides, point by point, what a detector keeps (after localization). Subclass it for
/// another rule; keep() may be called from several threads at once.
template <class T> class KeypointThresholdBase {
public:
  virtual ~KeypointThresholdBase() = default;
  virtual bool keep(InterestPoint const& point) const = 0;
};

/// Keeps the points whose interest exceeds `min` in magnitude (|interest| > min).
template <class T> class InterestThreshold : public KeypointThresholdBase<T> {
public:
  explicit InterestThreshold(T min = 0) : m_min(min) {}
  bool keep(InterestPoint const& point) const override { return std::abs(T(point.interest)) > m_min; }
  T threshold() const { return m_min; }

private:
  T m_min;
};

} // namespace vw::ip

#endif // VW_INTERESTPOINT_THRESHOLD_H
