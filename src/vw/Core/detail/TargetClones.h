// VW_TARGET_CLONES: a function compiled twice, for AVX2 and for the baseline x86-64, with the
// copy chosen when the library loads (GCC's target_clones, an IFUNC), for the few loops the
// compiler vectorizes well by itself and that do not go through Highway. Empty elsewhere:
// other compilers and CPUs, and the sanitizer builds, whose loader runs an IFUNC's
// instrumented resolver before the sanitizer's runtime has started (under ThreadSanitizer
// that crashes every program before main).
#ifndef VW_CORE_DETAIL_TARGETCLONES_H
#define VW_CORE_DETAIL_TARGETCLONES_H

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__) && \
    !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
#define VW_TARGET_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define VW_TARGET_CLONES
#endif

#endif // VW_CORE_DETAIL_TARGETCLONES_H
