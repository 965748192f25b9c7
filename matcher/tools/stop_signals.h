// SIGINT and SIGTERM in handmatch's frame loops (docs/exit-codes.md): the first
// asks the loop to stop after the frame in hand, so that the output is finished
// and the summary printed; a second exits at once. SIGUSR1 takes the background
// afresh.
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

// SIGUSR1 asks handmatch run to take the background afresh from the next
// frames (Pipeline::Run's recapture), as the viewer's b key does.
inline std::atomic<int> g_background_requests{0};

extern "C" inline void OnBackgroundSignal(int) { g_background_requests.store(1); }

inline void InstallBackgroundSignal() { std::signal(SIGUSR1, OnBackgroundSignal); }

}  // namespace handpose::cli
