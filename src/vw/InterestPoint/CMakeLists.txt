# InterestPoint: interest point detection (scale spaces, Harris and LoG measures, the
# detectors), descriptors, matching on a KD-tree, and the point files (guide chapter 11).
# RANSAC and the fitting functors it uses live in Math (<vw/Math/RANSAC.h>, <vw/Math/Geometry.h>).
vw_add_module(InterestPoint)
