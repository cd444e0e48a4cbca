// Umbrella header of the Image module: pixel types, image views in memory and lazy views,
// manipulation, algorithms, image math, masks, filters, and the (block) rasterizer.
#ifndef VW_IMAGE_H
#define VW_IMAGE_H

#include <vw/Image/PixelTypes.h>
#include <vw/Image/ImageViewBase.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/ImageViewRef.h>
#include <vw/Image/PerPixelViews.h>
#include <vw/Image/PerPixelAccessorViews.h>
#include <vw/Image/Rasterize.h>
#include <vw/Image/BlockRasterize.h>
#include <vw/Image/Manipulation.h>
#include <vw/Image/Algorithms.h>
#include <vw/Image/ImageMath.h>
#include <vw/Image/MaskViews.h>
#include <vw/Image/Filter.h>
#include <vw/Image/Transform.h>

#endif // VW_IMAGE_H
