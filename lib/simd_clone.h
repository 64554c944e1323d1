// LYAPKIT_SIMD_CLONE before a function compiles it twice, for the x86-64 baseline (SSE2) and for
// AVX2, and picks the AVX2 one at load time on a CPU that has it (GCC's target_clones). AVX2
// without FMA: both clones round every operation alike, so they give the same bits.
#pragma once

#if defined(__x86_64__) && defined(__linux__) && defined(__GNUC__)
#define LYAPKIT_SIMD_CLONE __attribute__((target_clones("avx2", "default")))
#else
#define LYAPKIT_SIMD_CLONE
#endif
