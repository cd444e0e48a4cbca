// Body of run_native / run_portable (VW_PROBE_NAME): a gaussian filter (gray and RGB), a
// dense 5x5 convolution, homography warps (bilinear, bicubic) and colour conversions.
#include "KernelProbe.h"

#include <vw/Image/Filter.h>
#include <vw/Image/ImageMath.h>
#include <vw/Image/Manipulation.h>
#include <vw/Image/Transform.h>

#include <cmath>

namespace vw::probe {

Outputs VW_PROBE_NAME(Inputs const& in) {
  Outputs o;
  o.gauss_gray = gaussian_filter(in.gray, 2.5);
  o.gauss_rgb = gaussian_filter(in.rgb, 1.5);
  o.conv5 = convolution_filter(in.gray, in.k5);
  double const a = 0.2, c = std::cos(a), s = std::sin(a);
  HomographyTransform const h(Matrix3x3(c, -s, 10.0, s, c, -5.0, 1e-4, -2e-4, 1.0));
  o.warp_bilinear = transform(in.gray, h, ZeroEdgeExtension(), BilinearInterpolation());
  o.warp_bicubic = transform(in.gray, h, ConstantEdgeExtension(), BicubicInterpolation());
  o.gray8 = weighted_rgb_to_gray(in.rgb8);
  o.hsv = pixel_cast<PixelHSV<float>>(in.rgb);
  o.xyz = pixel_cast<PixelXYZ<float>>(in.rgb);
  return o;
}

} // namespace vw::probe
