// Reading a JSON-lines file (ground truth, estimates) for the reports.
#pragma once

#include <nlohmann/json.hpp>

#include <fmt/format.h>
#include <fstream>
#include <string>

#include "handpose/core/error.h"

namespace handpose::internal {

// Calls f(json, line number) for every non-empty line; InputError naming the
// file and the line for one that is not a JSON object with a "frame".
template <typename F>
void ForEachJsonLine(const std::string& path, F f) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot open");
  std::string text;
  long long line = 0;
  while (std::getline(in, text)) {
    ++line;
    if (text.empty()) continue;
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(text);
    } catch (const nlohmann::json::exception& e) {
      throw InputError(path, fmt::format("line {}: not JSON", line));
    }
    if (!j.contains("frame")) throw InputError(path, fmt::format("line {}: no frame", line));
    f(j, line);
  }
}

}  // namespace handpose::internal
