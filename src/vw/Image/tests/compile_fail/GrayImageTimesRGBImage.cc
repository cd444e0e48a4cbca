// Must not compile: a PixelGray image times a PixelRGB image (image math does not promote
// gray to RGB). With VW_COMPILE_FAIL_CONTROL it multiplies two PixelRGB images instead, which
// must compile, so the test cannot pass merely because the file is broken.
#include <vw/Image/ImageMath.h>
#include <vw/Image/ImageView.h>

int main() {
  vw::ImageView<vw::PixelRGB<float>> rgb(4, 4);
#ifdef VW_COMPILE_FAIL_CONTROL
  vw::ImageView<vw::PixelRGB<float>> other(4, 4);
  vw::ImageView<vw::PixelRGB<float>> product = other * rgb;
#else
  vw::ImageView<vw::PixelGray<float>> gray(4, 4);
  vw::ImageView<vw::PixelRGB<float>> product = gray * rgb;
#endif
  return int(product(0, 0)[0]);
}
