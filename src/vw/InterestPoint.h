// Umbrella header of the InterestPoint module (guide chapter 11).
#ifndef VW_INTERESTPOINT_H
#define VW_INTERESTPOINT_H

#include <vw/InterestPoint/Detector.h>
#include <vw/InterestPoint/InterestData.h>
#include <vw/InterestPoint/Matcher.h>

#endif // VW_INTERESTPOINT_H
