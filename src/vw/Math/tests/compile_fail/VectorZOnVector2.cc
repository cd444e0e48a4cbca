// Must not compile: z() on a 2-vector. With VW_COMPILE_FAIL_CONTROL it calls x() instead,
// which must compile, so the test cannot pass merely because the file is broken.
#include <vw/Math/Vector.h>

int main() {
  vw::Vector2 v(1, 2);
#ifdef VW_COMPILE_FAIL_CONTROL
  return int(v.x());
#else
  return int(v.z());
#endif
}
