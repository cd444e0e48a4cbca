// Must not compile: adding fixed vectors of different sizes. The control adds equal sizes.
#include <vw/Math/Vector.h>

int main() {
  vw::Vector3 a(1, 2, 3);
#ifdef VW_COMPILE_FAIL_CONTROL
  vw::Vector3 b(1, 2, 3);
#else
  vw::Vector2 b(1, 2);
#endif
  return int((a + b)(0));
}
