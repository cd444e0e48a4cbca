// Umbrella header of the Stereo module (guide chapter 12).
#ifndef VW_STEREO_H
#define VW_STEREO_H

#include <vw/Stereo/Census.h>
#include <vw/Stereo/Correlate.h>
#include <vw/Stereo/CorrelatorView.h>
#include <vw/Stereo/DisparityMap.h>
#include <vw/Stereo/OptimizedCorrelator.h>
#include <vw/Stereo/PointCloud.h>
#include <vw/Stereo/PyramidCorrelator.h>
#include <vw/Stereo/ReferenceCorrelator.h>
#include <vw/Stereo/SemiGlobalMatcher.h>
#include <vw/Stereo/StereoModel.h>
#include <vw/Stereo/StereoView.h>
#include <vw/Stereo/SubpixelView.h>

#endif // VW_STEREO_H
