// The same image work compiled twice into TestKernelFlags: once with -march=native
// (ProbeNative.cc) and once for the baseline instruction set (ProbePortable.cc).
#ifndef VW_IMAGE_TESTS_FLAGS_KERNELPROBE_H
#define VW_IMAGE_TESTS_FLAGS_KERNELPROBE_H

#include <vw/Image/ImageView.h>
#include <vw/Image/PixelTypes.h>

#include <cstdint>

namespace vw::probe {

struct Inputs {
  ImageView<float> gray;
  ImageView<PixelRGB<float>> rgb;
  ImageView<PixelRGB<uint8>> rgb8;
  ImageView<float> k5;
};

struct Outputs {
  ImageView<float> gauss_gray, conv5, warp_bilinear, warp_bicubic;
  ImageView<PixelRGB<float>> gauss_rgb;
  ImageView<PixelGray<uint8>> gray8;
  ImageView<PixelHSV<float>> hsv;
  ImageView<PixelXYZ<float>> xyz;
};

Outputs run_native(Inputs const& in);
Outputs run_portable(Inputs const& in);

} // namespace vw::probe

#endif
