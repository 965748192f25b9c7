// The one way libraries tell the user something that is not an error: a
// connection made or lost, a test clip written, a resumed build. A tool sets
// the sink once (cli_main.h prints "<tool>: <message>" on stderr); libraries
// never print under a tool's name themselves.
#pragma once

#include <functional>
#include <string_view>

#include <fmt/format.h>

namespace handpose {

enum class LogLevel { kInfo, kWarning };

using LogSink = std::function<void(LogLevel, std::string_view message)>;

// Replaces the sink (thread-safe); an empty sink restores the default, which
// prints "handpose: <message>" on stderr.
void SetLogSink(LogSink sink);
// Sends one message (one line, no newline) to the sink; callable from any thread.
void Log(LogLevel level, std::string_view message);

template <typename... Args>
void LogInfo(fmt::format_string<Args...> f, Args&&... args) {
  Log(LogLevel::kInfo, fmt::format(f, std::forward<Args>(args)...));
}
template <typename... Args>
void LogWarning(fmt::format_string<Args...> f, Args&&... args) {
  Log(LogLevel::kWarning, fmt::format(f, std::forward<Args>(args)...));
}

}  // namespace handpose
