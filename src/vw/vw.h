// Umbrella header of the whole Vision Workbench: every module this install was built with.
#ifndef VW_VW_H
#define VW_VW_H

#include <vw/config.h>

#include <vw/Core.h>
#if VW_HAVE_MODULE_MATH
#include <vw/Math.h>
#endif
#if VW_HAVE_MODULE_IMAGE
#include <vw/Image.h>
#endif
#if VW_HAVE_MODULE_FILEIO
#include <vw/FileIO.h>
#endif
#if VW_HAVE_MODULE_CAMERA
#include <vw/Camera.h>
#endif
#if VW_HAVE_MODULE_INTERESTPOINT
#include <vw/InterestPoint.h>
#endif
#if VW_HAVE_MODULE_STEREO
#include <vw/Stereo.h>
#endif

#endif
