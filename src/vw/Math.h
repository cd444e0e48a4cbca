// Umbrella header of the Math module: vectors, matrices, bounding boxes, linear algebra.
#ifndef VW_MATH_H
#define VW_MATH_H

#endif
