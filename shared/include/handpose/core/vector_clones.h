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

namespace handpose {

// Runs body(at, count) over [0, n) in blocks of 64 elements, then one last
// block of 32 or 64 that ends at n and overlaps the one before it; body(0, n)
// once when n < 64. For a loop whose every element is a function of its
// inputs alone (the same element computed twice gives the same value), such
// as a row of pixels: GCC's AVX-512 loop takes 64 a step (four registers of
// floats), its vector epilogue 32, and leaves the rest to a scalar loop that
// costs several times as much an element, so that a row of a hundred-odd
// pixels spends much of its time there. With the element loop inlined into
// body (always_inline) and body into this, a block's count is a constant and
// its loop vector code only.
template <typename Body>
[[gnu::always_inline]] inline void InOverlappingBlocks(int n, const Body& body) {
  constexpr int kBlock = 64, kHalf = 32;
  if (n < kBlock) {
    body(0, n);
    return;
  }
  int at = 0;
  for (; at + kBlock <= n; at += kBlock) body(at, kBlock);
  if (at == n) return;
  if (n - at <= kHalf) {
    body(n - kHalf, kHalf);
  } else {
    body(n - kBlock, kBlock);
  }
}

}  // namespace handpose
