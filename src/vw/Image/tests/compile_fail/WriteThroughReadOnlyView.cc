// Must not compile: writing into a read-only view (the sum of two images). The control
// writes into a crop of an image in memory, which is writable.
#include <vw/Image/ImageMath.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/Manipulation.h>

int main() {
  vw::ImageView<float> a(4, 4), b(4, 4), small(2, 2);
#ifdef VW_COMPILE_FAIL_CONTROL
  vw::crop(a, 1, 1, 2, 2) = small;
#else
  vw::crop(a + b, 1, 1, 2, 2) = small;
#endif
  return 0;
}
