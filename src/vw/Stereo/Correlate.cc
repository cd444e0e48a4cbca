#include <vw/Stereo/Correlate.h>

#include <vw/Core/Exception.h>

#include <cmath>

namespace vw::stereo {

std::string correlator_type_name(CorrelatorType type) {
  switch (type) {
    case ABS_DIFF_CORRELATOR: return "abs-diff";
    case SQR_DIFF_CORRELATOR: return "sqr-diff";
    case NORM_XCORR_CORRELATOR: return "norm-xcorr";
    case CENSUS_CORRELATOR: return "census";
    case TERNARY_CENSUS_CORRELATOR: return "ternary-census";
  }
  return "unknown";
}

void check_correlator_type(char const* what, int type) {
  if (type < ABS_DIFF_CORRELATOR || type > TERNARY_CENSUS_CORRELATOR)
    vw_throw(ArgumentErr() << what << ": unknown correlator type " << type
                           << " (0 abs-diff, 1 sqr-diff, 2 norm-xcorr, 3 census, 4 ternary-census)");
}

int64 cross_corr_consistency_check(ImageView<PixelMask<Vector2f>>& l2r, ImageView<PixelMask<Vector2f>> const& r2l,
                                   double threshold, Vector2i r2l_origin) {
  if (threshold < 0) return 0;
  int64 rejected = 0;
  for (int32 y = 0; y < l2r.rows(); ++y)
    for (int32 x = 0; x < l2r.cols(); ++x) {
      PixelMask<Vector2f>& d = l2r(x, y);
      if (!d.valid()) continue;
      int32 const rx = x + int32(std::lround(d.child().x())) - r2l_origin.x();
      int32 const ry = y + int32(std::lround(d.child().y())) - r2l_origin.y();
      bool keep = rx >= 0 && ry >= 0 && rx < r2l.cols() && ry < r2l.rows() && r2l(rx, ry).valid();
      if (keep) {
        Vector2f const back = r2l(rx, ry).child();
        keep = std::abs(d.child().x() + back.x()) <= threshold && std::abs(d.child().y() + back.y()) <= threshold;
      }
      if (!keep) {
        d.invalidate();
        ++rejected;
      }
    }
  return rejected;
}

}  // namespace vw::stereo
