# InterestPoint: interest point detection (scale spaces, Harris and LoG measures, the
# detectors), descriptors, matching on a KD-tree, and the point files (guide chapter 11).
# RANSAC and the fitting functors it uses live in Math (<vw/Math/RANSAC.h>, <vw/Math/Geometry.h>).
vw_add_module(InterestPoint)
# The gradient loops vectorize only when the square root sets no errno (its argument is
# never negative) and comparisons may be if-converted (nothing here reads FP exceptions).
set_source_files_properties(InterestKernels.cc PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
