// Must not compile: PixelGray * PixelRGB (image math does not promote gray to RGB). With
// VW_COMPILE_FAIL_CONTROL it multiplies two PixelRGB instead, which must compile, so the test
// cannot pass merely because the file is broken.
#include <vw/Image/PixelTypes.h>

int main() {
  vw::PixelRGB<float> rgb(1, 2, 3);
#ifdef VW_COMPILE_FAIL_CONTROL
  auto p = rgb * vw::PixelRGB<float>(2, 2, 2);
#else
  auto p = vw::PixelGray<float>(2) * rgb;
#endif
  return int(p[0]);
}
