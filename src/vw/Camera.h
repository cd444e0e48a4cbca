// Umbrella header of the Camera module (guide chapter 7).
#ifndef VW_CAMERA_H
#define VW_CAMERA_H

#include <vw/Camera/CameraModel.h>
#include <vw/Camera/CameraTransform.h>
#include <vw/Camera/LensDistortion.h>
#include <vw/Camera/PinholeModel.h>

#endif // VW_CAMERA_H
