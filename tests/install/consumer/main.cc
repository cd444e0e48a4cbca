// A user's program: uses the installed headers and libraries of several modules.
#include <vw/vw.h>

#include <iostream>

int main() {
  try {
    vw::vw_throw(vw::IOErr() << "Unable to open \"" << "nothing.png" << "\"");
  } catch (vw::IOErr const& e) {
    std::cout << "caught: " << e.what() << "\n";
  }
  vw::Matrix3x3 m;
  m.set_identity();
  vw::ImageView<vw::PixelRGB<float>> image(64, 32);
  vw::fill(image, vw::PixelRGB<float>(0.25f, 0.5f, 1.0f));
  vw::ImageView<vw::PixelGray<float>> gray = vw::weighted_rgb_to_gray(vw::crop(image * 2.0f, 8, 8, 16, 16));
  bool const ok = gray.cols() == 16 && vw::math::trace(m) == 3 &&
                  std::abs(gray(3, 3).v() - 2 * (0.299f * 0.25f + 0.587f * 0.5f + 0.114f)) < 1e-5f;
  std::cout << (ok ? "vw consumer: ok\n" : "vw consumer: wrong values\n");
  return ok ? 0 : 1;
}
