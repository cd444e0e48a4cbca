// Must not compile: the cross product of two fixed 2-vectors. The control build takes the
// cross product of 3-vectors instead.
#include <vw/Math/Vector.h>

int main() {
#ifdef VW_COMPILE_FAIL_CONTROL
  vw::Vector3 a(1, 0, 0), b(0, 1, 0);
#else
  vw::Vector2 a(1, 0), b(0, 1);
#endif
  return int(vw::cross_prod(a, b)(0));
}
