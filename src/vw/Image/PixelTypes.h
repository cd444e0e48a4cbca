// The pixel layer in one include: traits, the color pixel classes, per-channel arithmetic,
// conversions, PixelMask and the per-channel math functions.
#ifndef VW_IMAGE_PIXEL_TYPES_H
#define VW_IMAGE_PIXEL_TYPES_H

#include <vw/Image/PixelApply.h>
#include <vw/Image/PixelArithmetic.h>
#include <vw/Image/PixelColor.h>
#include <vw/Image/PixelConvert.h>
#include <vw/Image/PixelMask.h>
#include <vw/Image/PixelMath.h>
#include <vw/Image/PixelTypeInfo.h>

#endif // VW_IMAGE_PIXEL_TYPES_H
