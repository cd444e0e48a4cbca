// Umbrella header of the InterestPoint module (guide chapter 11).
#ifndef VW_INTERESTPOINT_H
#define VW_INTERESTPOINT_H

#include <vw/InterestPoint/Descriptor.h>
#include <vw/InterestPoint/Detector.h>
#include <vw/InterestPoint/DoGScaleSpace.h>
#include <vw/InterestPoint/FastDoG.h>
#include <vw/InterestPoint/GradientDescriptor.h>
#include <vw/InterestPoint/ImageInterestData.h>
#include <vw/InterestPoint/ImageOctave.h>
#include <vw/InterestPoint/Interest.h>
#include <vw/InterestPoint/InterestData.h>
#include <vw/InterestPoint/Matcher.h>
#include <vw/InterestPoint/Threshold.h>

#endif // VW_INTERESTPOINT_H
