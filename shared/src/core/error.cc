#include "handpose/core/error.h"

#include <cstdio>
#include <cstdlib>

namespace handpose {

void CheckFailed(const char* condition, const char* file, int line) {
  std::fprintf(stderr, "internal error: check failed: %s at %s:%d\n", condition, file, line);
  std::fflush(stderr);
  std::_Exit(kExitInternal);
}

}  // namespace handpose
