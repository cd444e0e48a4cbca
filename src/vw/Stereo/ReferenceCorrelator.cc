#include <vw/Stereo/ReferenceCorrelator.h>

#include <vw/Core/Log.h>

namespace vw::stereo {

ReferenceCorrelator::ReferenceCorrelator(int min_h, int max_h, int min_v, int max_v, int kern_width, int kern_height,
                                         bool verbose, double xcorr_thr, bool h_subpixel, bool v_subpixel,
                                         bool affine_subpixel)
    : m_xcorr_thr(xcorr_thr), m_verbose(verbose), m_h_subpixel(h_subpixel), m_v_subpixel(v_subpixel),
      m_affine_subpixel(affine_subpixel) {
  m_params.search = BBox2i(Vector2i(min_h, min_v), Vector2i(max_h, max_v));
  m_params.kernel = Vector2i(kern_width, kern_height);
  m_params.threads = 1;
  detail::check_block_match_params("ReferenceCorrelator", m_params);
}

void ReferenceCorrelator::set_correlator_options(int cost_blur, CorrelatorType type) {
  detail::BlockMatchParams p = m_params;
  p.cost_blur = cost_blur;
  p.type = type;
  detail::check_block_match_params("ReferenceCorrelator::set_correlator_options", p);
  m_params = p;
}

void ReferenceCorrelator::set_corr_score_threshold(float score_thr) { m_params.score_thr = score_thr; }

void ReferenceCorrelator::set_census_window(Vector2i window, float ternary_epsilon) {
  detail::BlockMatchParams p = m_params;
  p.census_window = window;
  p.ternary_epsilon = ternary_epsilon;
  detail::check_block_match_params("ReferenceCorrelator::set_census_window", p);
  if (ternary_epsilon < 0)
    vw_throw(ArgumentErr() << "ReferenceCorrelator::set_census_window: epsilon must be at least 0 (got "
                           << ternary_epsilon << ")");
  m_params = p;
}

ImageView<PixelMask<Vector2f>> ReferenceCorrelator::correlate(ImageView<float> const& left,
                                                              ImageView<float> const& right,
                                                              ImageView<uint8> const* left_mask,
                                                              ImageView<uint8> const* right_mask) const {
  if (m_verbose)
    vw_out(InfoMessage, "stereo") << "ReferenceCorrelator: " << left.cols() << "x" << left.rows() << ", search "
                                  << m_params.search << ", kernel " << m_params.kernel.x() << "x"
                                  << m_params.kernel.y() << "\n";
  return detail::correlate_pair(&detail::reference_block_match, left, right, m_params, m_xcorr_thr, left_mask,
                                right_mask);
}

}  // namespace vw::stereo
