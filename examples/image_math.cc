// Image math, chapter 4.2: background subtraction, an IIR estimate of the background, and
// gamma correction with one exponent or with an exponent per pixel. Every expression below is
// a lazy view that runs in one pass over the pixels when it is assigned to an image.
#include <vw/Image/ImageMath.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/PixelTypes.h>

#include <cmath>
#include <cstdio>

int main() {
  using namespace vw;
  int32 const cols = 64, rows = 48;

  // A synthetic scene: a smooth background and, in a few frames, a bright moving square.
  auto frame = [&](int t) {
    ImageView<float> im(cols, rows);
    for (int32 y = 0; y < rows; ++y)
      for (int32 x = 0; x < cols; ++x) {
        im(x, y) = 0.2f + 0.3f * float(x) / float(cols);
        if (x >= 10 + t && x < 20 + t && y >= 10 && y < 20) im(x, y) = 0.9f;
      }
    return im;
  };

  // Background subtraction.
  ImageView<float> background = frame(-100);  // the square is off screen
  ImageView<float> input = frame(5);
  ImageView<float> result = input - background;
  std::printf("background subtraction: result(15,15) = %.3f (object), result(40,30) = %.3f\n",
              result(15, 15), result(40, 30));

  // IIR low-pass estimate of the background, as written for single pixels.
  float const alpha = 0.1f;
  ImageView<float> estimate = frame(0);
  for (int t = 0; t < 30; ++t) estimate = alpha * frame(t) + (1 - alpha) * estimate;
  std::printf("IIR background (assignment form) after 30 frames: estimate(15,15) = %.3f\n",
              estimate(15, 15));
  // The same update in place (each pixel reads only itself, so this is safe and one pass).
  ImageView<float> in_place = frame(0);
  for (int t = 0; t < 30; ++t) in_place += alpha * (frame(t) - in_place);
  std::printf("IIR background (in place, +=)     after 30 frames: estimate(15,15) = %.3f\n",
              in_place(15, 15));

  // Gamma correction with one exponent: pow on a float image calls powf per pixel.
  float const gamma = 1.8f;
  ImageView<float> corrected = pow(input, gamma);
  std::printf("gamma %.1f: %.3f -> %.3f\n", gamma, input(40, 30), corrected(40, 30));

  // A gamma per pixel: a second image as the exponent.
  ImageView<float> gamma_image(cols, rows);
  for (int32 y = 0; y < rows; ++y)
    for (int32 x = 0; x < cols; ++x) gamma_image(x, y) = 1.0f + float(x) / float(cols);
  corrected = pow(input, gamma_image);
  std::printf("per-pixel gamma: at x=0 gamma %.2f gives %.3f, at x=63 gamma %.2f gives %.3f\n",
              gamma_image(0, 30), corrected(0, 30), gamma_image(63, 30), corrected(63, 30));

  // Color images work per channel; division by zero gives zero.
  ImageView<PixelRGB<float>> color(2, 1), divisor(2, 1);
  color(0, 0) = PixelRGB<float>(0.5f, 0.25f, 1.0f);
  divisor(0, 0) = PixelRGB<float>(2.0f, 0.0f, 4.0f);
  ImageView<PixelRGB<float>> ratio = color / divisor;
  std::printf("per-channel division: (%.3f, %.3f, %.3f) (the zero divisor gave 0)\n",
              ratio(0, 0).r(), ratio(0, 0).g(), ratio(0, 0).b());
  return 0;
}
