// Umbrella header of the Stereo module (guide chapter 12).
#ifndef VW_STEREO_H
#define VW_STEREO_H

#include <vw/Stereo/Census.h>
#include <vw/Stereo/Correlate.h>

#endif // VW_STEREO_H
