// Fuzz target: any bytes read as a pinhole camera file either throw a vw::Exception or give
// a valid model, which writes out and reads back to the same parameters and whose
// projections either succeed or throw the documented projection errors.
#include <vw/Camera/PinholeModel.h>

#include "FuzzInputFile.h"

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

namespace {
void check(bool condition) {
  if (!condition) std::abort();
}
} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace vw;
  using namespace vw::camera;
  std::string const& file = vw::fuzz::write_input_file(data, size, ".pinhole");
  PinholeModel cam;
  try {
    cam.read_file(file);
  } catch (vw::Exception const&) {
    return 0;  // malformed input must be reported as an exception, and is
  }
  check(cam.focal_length()(0) > 0 && cam.focal_length()(1) > 0 && cam.pixel_pitch() > 0);

  cam.write_file(file);
  PinholeModel const back(file);
  check(back.camera_center() == cam.camera_center());
  check(back.camera_rotation() == cam.camera_rotation());
  check(back.focal_length() == cam.focal_length());
  check(back.point_offset() == cam.point_offset());
  check(back.pixel_pitch() == cam.pixel_pitch());
  check(back.lens_distortion().name() == cam.lens_distortion().name());
  check(back.lens_distortion().parameters() == cam.lens_distortion().parameters());

  for (Vector2 const pix : {cam.point_offset(), Vector2(0, 0), Vector2(639, 479)}) {
    try {
      Vector3 const dir = cam.pixel_to_vector(pix);
      (void)cam.point_to_pixel(cam.camera_center() + dir * 10.0);
    } catch (PixelToRayErr const&) {
    } catch (PointToPixelErr const&) {
    }
  }
  return 0;
}
