#include <vw/Stereo/OptimizedCorrelator.h>

namespace vw::stereo {

OptimizedCorrelator::OptimizedCorrelator(BBox2i search, Vector2i kernel, float xcorr_thr, float score_thr,
                                         int cost_blur, CorrelatorType type)
    : m_xcorr_thr(xcorr_thr) {
  m_params.search = search;
  m_params.kernel = kernel;
  m_params.cost_blur = cost_blur;
  m_params.type = type;
  m_params.score_thr = score_thr;
  detail::check_block_match_params("OptimizedCorrelator", m_params);
}

OptimizedCorrelator::OptimizedCorrelator(BBox2i search, int kernel, float xcorr_thr, float score_thr, int cost_blur,
                                         CorrelatorType type)
    : OptimizedCorrelator(search, Vector2i(kernel, kernel), xcorr_thr, score_thr, cost_blur, type) {}

void OptimizedCorrelator::set_census_window(Vector2i window, float ternary_epsilon) {
  detail::BlockMatchParams p = m_params;
  p.census_window = window;
  p.ternary_epsilon = ternary_epsilon;
  detail::check_block_match_params("OptimizedCorrelator::set_census_window", p);
  if (ternary_epsilon < 0)
    vw_throw(ArgumentErr() << "OptimizedCorrelator::set_census_window: epsilon must be at least 0 (got "
                           << ternary_epsilon << ")");
  m_params = p;
}

ImageView<PixelMask<Vector2f>> OptimizedCorrelator::correlate(ImageView<float> const& left,
                                                              ImageView<float> const& right,
                                                              ImageView<uint8> const* left_mask,
                                                              ImageView<uint8> const* right_mask) const {
  return detail::correlate_pair(&detail::block_match, left, right, m_params, m_xcorr_thr, left_mask, right_mask);
}

}  // namespace vw::stereo
