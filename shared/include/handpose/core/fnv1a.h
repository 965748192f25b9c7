// FNV-1a, 64 bits: a fast, stable digest to tell inputs apart (a mesh file, a
// build's parameters). Not for security.
#pragma once

#include <cstdint>
#include <string_view>

namespace handpose {

inline constexpr uint64_t kFnv1aOffset = 1469598103934665603ull;

// Continues the digest `h` over `bytes`, so that several parts can be chained.
inline uint64_t Fnv1a64(std::string_view bytes, uint64_t h = kFnv1aOffset) {
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

}  // namespace handpose
