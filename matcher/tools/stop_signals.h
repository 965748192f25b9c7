// SIGINT and SIGTERM in handmatch's frame loops (docs/exit-codes.md): the first
// asks the loop to stop after the frame in hand, so that the output is finished
// and the summary printed; a second exits at once.
#pragma once

#include <unistd.h>

#include <atomic>
#include <csignal>

#include "handpose/core/error.h"

namespace handpose::cli {

// How many stop signals have come since InstallStopSignals().
inline std::atomic<int> g_stop_signals{0};

extern "C" inline void OnStopSignal(int) {
  if (g_stop_signals.fetch_add(1) >= 1) _exit(kExitInterrupted);
}

inline void InstallStopSignals() {
  std::signal(SIGINT, OnStopSignal);
  std::signal(SIGTERM, OnStopSignal);
}

inline bool StopRequested() { return g_stop_signals.load() > 0; }

}  // namespace handpose::cli
