// HANDPOSE_VECTOR_CLONES before a function with a plain loop that the
// compiler vectorises: on x86-64 with GCC the function is compiled twice, for
// AVX2 and for the baseline (SSE2), and its first call picks what the CPU has
// (an ifunc). The AVX2 target brings no FMA, and vectorising a loop whose
// elements do not depend on each other reorders nothing, so both give the
// same bits: a database or a mask does not depend on the machine.
#pragma once

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define HANDPOSE_VECTOR_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define HANDPOSE_VECTOR_CLONES
#endif
