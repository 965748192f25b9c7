// Scans of a binary image's bytes (0 unset, anything else set) for the
// feature code's row loops (run_pieces.cc, forearm.cc): eight or 64 bytes a
// step. Internal to the features library.
#pragma once

#include <bit>
#include <cstdint>
#include <cstring>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace handpose {

inline uint64_t Load8(const uint8_t* p) {
  uint64_t v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

// The high bit of each byte of v that is not zero, exactly.
inline uint64_t NonZeroBytes(uint64_t v) {
  constexpr uint64_t kHighs = 0x8080808080808080ull, kLows = 0x7f7f7f7f7f7f7f7full;
  return (((v & kLows) + kLows) | v) & kHighs;
}

// The first set byte at or after x (before `width`); `width` if none. 32
// unset bytes a step first, since most of a frame's mask is background, then
// eight, the step's first match by its bit position.
inline int FindSetByte(const uint8_t* p, int x, int width) {
  for (; x + 32 <= width; x += 32) {
    if ((Load8(p + x) | Load8(p + x + 8) | Load8(p + x + 16) | Load8(p + x + 24)) != 0) break;
  }
  for (; x + 8 <= width; x += 8) {
    const uint64_t hits = NonZeroBytes(Load8(p + x));
    if (hits != 0) return x + std::countr_zero(hits) / 8;
  }
  while (x < width && p[x] == 0) ++x;
  return x;
}

// The last set byte before x (at or after 0); -1 if none. Eight bytes a step
// from the right, the step's last match by its bit position.
inline int FindLastSetByte(const uint8_t* p, int x) {
  for (; x >= 8; x -= 8) {
    const uint64_t hits = NonZeroBytes(Load8(p + x - 8));
    if (hits != 0) return x - 8 + (63 - std::countl_zero(hits)) / 8;
  }
  while (x > 0 && p[x - 1] == 0) --x;
  return x - 1;
}

// Bit i: whether byte i of the 64 from p is set (non-zero).
inline uint64_t SetBits64(const uint8_t* p) {
#if defined(__SSE2__)
  const __m128i zero = _mm_setzero_si128();
  uint64_t unset = 0;
  for (int k = 0; k < 4; ++k) {
    const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + 16 * k));
    const int bits = _mm_movemask_epi8(_mm_cmpeq_epi8(v, zero));
    unset |= static_cast<uint64_t>(static_cast<uint16_t>(bits)) << (16 * k);
  }
  return ~unset;
#else
  // Each byte's flag (its lowest bit) gathered into the top byte by a multiply.
  uint64_t set = 0;
  for (int k = 0; k < 8; ++k) {
    const uint64_t flags = NonZeroBytes(Load8(p + 8 * k)) >> 7;
    set |= ((flags * 0x0102040810204080ull) >> 56) << (8 * k);
  }
  return set;
#endif
}

}  // namespace handpose
