// Umbrella header of the Math module: vectors, matrices, bounding boxes, linear algebra.
#ifndef VW_MATH_H
#define VW_MATH_H

#include <vw/Math/BBox.h>
#include <vw/Math/Geometry.h>
#include <vw/Math/KDTree.h>
#include <vw/Math/LevenbergMarquardt.h>
#include <vw/Math/LinearAlgebra.h>
#include <vw/Math/Matrix.h>
#include <vw/Math/Quaternion.h>
#include <vw/Math/RANSAC.h>
#include <vw/Math/Vector.h>

#endif // VW_MATH_H
