// Out-of-line members of CameraModel, so its vtable lives in one library.
#include <vw/Camera/CameraModel.h>

namespace vw::camera {

CameraModel::~CameraModel() = default;

Quat CameraModel::camera_pose(Vector2 const&) const {
  vw_throw(NoImplErr() << type() << " camera model: camera_pose is not defined");
}

} // namespace vw::camera
