// The matcher's output, one record per frame pair: a JSON line (.jsonl, or "-"
// for standard output) or a CSV row (.csv); docs/matcher.md lists the fields.
// A pipeline sink: add it after a robot sink, so that it records what was sent.
#pragma once

#include <cstdio>
#include <string>

#include "handpose/matcher/pipeline.h"

namespace handpose {

// One frame pair's JSON line (no newline), as ResultWriter writes it.
std::string ResultJsonLine(const FrameResult& r);

class ResultWriter : public FrameSink {
 public:
  // `arm`: CSV rows gain the arm pose's columns (JSON lines have it whenever
  // the frame result does). Throws InputError.
  explicit ResultWriter(const std::string& path, bool arm = false);
  ~ResultWriter() override;
  ResultWriter(const ResultWriter&) = delete;
  ResultWriter& operator=(const ResultWriter&) = delete;
  // Writes and flushes the line (a reader on a pipe gets every frame as it is
  // made). EnvironmentError when it cannot be written (a full disk).
  void Consume(FrameResult* result) override;

 private:
  std::string CsvRow(const FrameResult& r) const;

  std::string path_;
  std::FILE* out_ = nullptr;
  bool csv_ = false;
  bool arm_ = false;
};

// Writes each usable pair's two hand masks side by side as DIR/mask_FRAME.png.
class MaskWriter : public FrameSink {
 public:
  explicit MaskWriter(const std::string& dir);  // throws InputError when it does not exist
  void Consume(FrameResult* result) override;

 private:
  std::string dir_;
};

}  // namespace handpose
