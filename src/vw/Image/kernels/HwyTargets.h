// The instruction sets the row kernels are compiled for; include first in each kernel file,
// before any Highway header. Highway picks the best of them at run time, so the library is
// built without -m flags (and gets nothing from -march=native: HWY_STATIC_TARGET only drops
// the targets below it). Left out:
//  - SSSE3: CPUs with SSSE3 but not SSE4.1 (2006-2008) run the portable EMU128 code instead,
//    one target less to compile;
//  - the scalable targets (SVE, SVE2, RVV): the kernels keep arrays of vectors, which
//    sizeless vector types do not allow; those CPUs run NEON or EMU128.
#ifndef VW_IMAGE_KERNELS_HWYTARGETS_H
#define VW_IMAGE_KERNELS_HWYTARGETS_H

#ifndef HWY_DISABLED_TARGETS
#define HWY_DISABLED_TARGETS (HWY_SSSE3 | HWY_SVE | HWY_SVE2 | HWY_SVE_256 | HWY_SVE2_128 | HWY_RVV)
#endif

#endif // VW_IMAGE_KERNELS_HWYTARGETS_H
