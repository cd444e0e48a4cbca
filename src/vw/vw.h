// Umbrella header of the whole Vision Workbench: every module this install was built with.
#ifndef VW_VW_H
#define VW_VW_H

#include <vw/Core.h>
#include <vw/Math.h>
#include <vw/Image.h>
#include <vw/FileIO.h>
#include <vw/Camera.h>

#endif
