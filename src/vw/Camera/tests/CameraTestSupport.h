// What several Camera test files share: small constructors and the path of the opencv-doc
// test images (VW_TEST_DATA_DIR/opencv, fetched by scripts/setup.sh).
#ifndef VW_CAMERA_TESTS_CAMERATESTSUPPORT_H
#define VW_CAMERA_TESTS_CAMERATESTSUPPORT_H

#include <vw/Math/Matrix.h>
#include <vw/Math/Vector.h>

#include <exception>
#include <initializer_list>
#include <string>

namespace vw::camera::test {

inline Vector<double> vec(std::initializer_list<double> v) { return Vector<double>(v.size(), v.begin()); }

inline Matrix3x3 identity() {
  Matrix3x3 r;
  r.set_identity();
  return r;
}

/// The message of the exception f() throws, or "(no exception)".
std::string what_of(auto&& f) {
  try {
    f();
  } catch (std::exception const& e) {
    return e.what();
  }
  return "(no exception)";
}

/// A file of opencv-doc's examples/data.
inline std::string data_file(std::string const& name) {
#ifdef VW_TEST_DATA_DIR
  return std::string(VW_TEST_DATA_DIR) + "/opencv/" + name;
#else
  return name;
#endif
}

} // namespace vw::camera::test

#endif // VW_CAMERA_TESTS_CAMERATESTSUPPORT_H
