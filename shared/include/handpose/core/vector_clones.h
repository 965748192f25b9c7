// HANDPOSE_VECTOR_CLONES before a function with a plain loop that the
// compiler vectorises: on x86-64 with GCC the function is compiled three times,
// for AVX-512 (x86-64-v4: 32 vector registers, so that long loop bodies do not
// spill), AVX2 and the baseline (SSE2), and its first call picks what the CPU
// has (an ifunc). The project compiles with -ffp-contract=off, so that the
// AVX-512 target's FMA fuses no multiply and add, and vectorising a loop whose
// elements do not depend on each other reorders nothing, so all three give the
// same bits: a database or a mask does not depend on the machine.
#pragma once

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define HANDPOSE_VECTOR_CLONES __attribute__((target_clones("arch=x86-64-v4", "avx2", "default")))
#else
#define HANDPOSE_VECTOR_CLONES
#endif
