#include "handpose/matcher/result_writer.h"

#include <nlohmann/json.hpp>

#include <fmt/format.h>
#include <cerrno>
#include <cstring>

#include "handpose/core/error.h"

namespace handpose {

ResultWriter::ResultWriter(const std::string& path) : path_(path) {
  csv_ = path.size() > 4 && path.substr(path.size() - 4) == ".csv";
  out_ = path == "-" ? stdout : std::fopen(path.c_str(), "w");
  if (out_ == nullptr)
    throw InputError(path, fmt::format("cannot write: {}", std::strerror(errno)));
  if (csv_) {
    std::string header =
        "frame,time,hand,camera,candidates,widenings,distance,confidence,latency_us";
    for (const DofInfo& d : DofTable()) header += fmt::format(",{}", d.name);
    for (const char* j : MeshJointNames()) header += fmt::format(",{0}_x,{0}_y,{0}_z", j);
    header += ",note";
    std::fprintf(out_, "%s\n", header.c_str());
  }
}

ResultWriter::~ResultWriter() {
  if (out_ != nullptr && out_ != stdout)
    std::fclose(out_);
  else if (out_ == stdout)
    std::fflush(stdout);
}

void ResultWriter::Write(const FrameRecord& r) {
  const Estimate& e = *r.estimate;
  if (csv_) {
    std::string line =
        fmt::format("{},{:.6f},{},{},{},{},{:.2f},{:.3f},{:.0f}", r.frame, r.time_s, e.hand ? 1 : 0,
                    e.camera, e.candidates, e.widenings, e.distance, e.confidence, r.latency_us);
    for (int d = 0; d < kNumDofs; ++d) line += e.hand ? fmt::format(",{:.2f}", e.pose.deg[d]) : ",";
    for (int j = 0; j < kNumMeshJoints; ++j) {
      line += e.hand ? fmt::format(",{:.5f},{:.5f},{:.5f}", r.joints[j].x(), r.joints[j].y(),
                                   r.joints[j].z())
                     : ",,,";
    }
    line += "," + r.note;
    std::fprintf(out_, "%s\n", line.c_str());
  } else {
    nlohmann::ordered_json j;
    j["frame"] = r.frame;
    j["time"] = std::round(r.time_s * 1e6) / 1e6;
    j["hand"] = e.hand;
    if (e.hand) {
      nlohmann::ordered_json angles, joints;
      for (int d = 0; d < kNumDofs; ++d)
        angles[DofTable()[d].name] = std::round(e.pose.deg[d] * 100) / 100;
      for (int k = 0; k < kNumMeshJoints; ++k) {
        joints[MeshJointNames()[k]] = {std::round(r.joints[k].x() * 1e5) / 1e5,
                                       std::round(r.joints[k].y() * 1e5) / 1e5,
                                       std::round(r.joints[k].z() * 1e5) / 1e5};
      }
      j["angles"] = angles;
      j["joints"] = joints;
      j["camera"] = e.camera;
      j["candidates"] = e.candidates;
      j["widenings"] = e.widenings;
      if (e.exhaustive) j["exhaustive"] = true;
      j["distance"] = std::round(e.distance * 100) / 100;
      j["confidence"] = std::round(e.confidence * 1000) / 1000;
      j["area_ratio"] = std::round(e.area_ratio * 1000) / 1000;
    } else {
      j["angles"] = nullptr;
      j["joints"] = nullptr;
    }
    j["latency_us"] = std::round(r.latency_us);
    if (!r.note.empty()) j["note"] = r.note;
    if (r.robot != nullptr) {
      j["robot"] = {{"wall", std::round(r.robot->wall_s * 1e4) / 1e4},
                    {"state", SafetyStateName(r.robot->command.state)},
                    {"counts", r.robot->command.counts},
                    {"mapped", r.robot->mapped.counts}};
    }
    std::fprintf(out_, "%s\n",
                 j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace).c_str());
  }
  // Each line as it is made: a reader on a pipe sees every frame at once, and a
  // stopped run leaves no half line.
  errno = 0;
  if (std::fflush(out_) != 0 || std::ferror(out_)) {
    throw EnvironmentError(
        path_, fmt::format("cannot write the results: {}",
                           errno == ENOSPC ? "the disk is full" : std::strerror(errno)));
  }
}

}  // namespace handpose
