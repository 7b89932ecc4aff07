// Runtime choice of the vector width for the batch kernels.
//
// SUBDISP_BATCH_KERNEL before a function definition makes GCC compile it
// three times, for the x86-64 baseline (SSE2), for x86-64-v3 (AVX2) and for
// x86-64-v4 (AVX-512: twice the lanes, and 32 vector registers, which the
// frame kernel's ~18 live derivatives per lane need), and pick one at load
// time by the CPU (an ifunc). Helpers marked SUBDISP_ALWAYS_INLINE are
// compiled into each. The hot files are built with -ffp-contract=off, so
// the AVX2 and AVX-512 copies make no fused multiply-adds: all copies give
// bit-identical results (tests compare the batch paths with the scalar code
// exactly).
// Elsewhere (clang, other architectures) it is a plain function.
#pragma once

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__)
#define SUBDISP_BATCH_KERNEL __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define SUBDISP_BATCH_KERNEL
#endif
// For the loop bodies the kernels are made of: GCC does not inline an
// ordinary inline function into the clones by itself.
#if defined(__GNUC__)
#define SUBDISP_ALWAYS_INLINE inline __attribute__((always_inline))
#else
#define SUBDISP_ALWAYS_INLINE inline
#endif
