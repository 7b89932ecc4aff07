// Runtime choice of the vector width for the batch kernels.
//
// SUBDISP_BATCH_KERNEL before a function definition makes GCC compile it
// three times, for the x86-64 baseline (SSE2), for x86-64-v3 (AVX2) and for
// x86-64-v4 (AVX-512: twice the lanes, and 32 vector registers, which the
// frame kernel's ~18 live derivatives per lane need), and pick one at load
// time by the CPU (an ifunc). Helpers marked SUBDISP_ALWAYS_INLINE are
// compiled into each. The hot files are built with -ffp-contract=fast, so
// the AVX2 and AVX-512 copies fuse multiply-adds (the baseline copy and the
// scalar code cannot: the baseline has no FMA): the copies agree to
// rounding, not bit for bit (tests compare the batch paths with the scalar
// code within 1e-12 of each value's size). Code that caches a kernel's
// intermediate results must not hand them to the scalar code, or the
// reverse (FaceEvaluator's row cache serves the scalar code only; the batch
// kernels keep no state). The B-spline batch kernels also differ from the
// scalar code in their arithmetic (power form in v, subdivision.cpp), so
// they too agree with it to rounding in every copy.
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
