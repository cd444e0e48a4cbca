#include <vw/Stereo/DisparityMap.h>

#include <cmath>

namespace vw::stereo::detail {

void check_same_size(char const* what, int32 cols, int32 rows, int32 mask_cols, int32 mask_rows) {
  if (cols != mask_cols || rows != mask_rows)
    vw_throw(ArgumentErr() << what << ": the left mask is " << mask_cols << "x" << mask_rows
                           << ", the disparity map " << cols << "x" << rows);
}

void check_range(char const* what, Vector2f const& min, Vector2f const& max) {
  for (int i = 0; i < 2; ++i)
    if (!std::isfinite(min[i]) || !std::isfinite(max[i]) || min[i] > max[i])
      vw_throw(ArgumentErr() << what << ": the range " << min << " to " << max << " is not a finite range");
}

void check_outlier_args(int32 half_h, int32 half_v, double pix_thr, double rej_thr) {
  if (half_h <= 0 || half_v <= 0)
    vw_throw(ArgumentErr() << "remove_outliers: half kernel sizes must be positive, not " << half_h << " and "
                           << half_v);
  if (!(pix_thr >= 0) || !std::isfinite(pix_thr))
    vw_throw(ArgumentErr() << "remove_outliers: pixel threshold " << pix_thr << " is not a finite value >= 0");
  if (!(rej_thr >= 0 && rej_thr <= 1))
    vw_throw(ArgumentErr() << "remove_outliers: rejection threshold " << rej_thr << " is not a share in [0, 1]");
}

void check_kernel(char const* what, int32 kern_w, int32 kern_h) {
  if (kern_w <= 0 || kern_h <= 0)
    vw_throw(ArgumentErr() << what << ": kernel size " << kern_w << "x" << kern_h << " is not positive");
}

PixelRGB<uint8> missing_pixel_color(bool valid) {
  return valid ? PixelRGB<uint8>(200, 200, 200) : PixelRGB<uint8>(255, 0, 0);
}

}  // namespace vw::stereo::detail
