#include "handpose/matcher/result_writer.h"

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include <fmt/format.h>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>

#include "handpose/core/error.h"
#include "handpose/core/image_io.h"
#include "handpose/hand/arm.h"

namespace handpose {
namespace {

// v to 1/per_unit, e.g. Round(v, 100) to hundredths, in v's own precision.
template <typename T>
T Round(T v, T per_unit) {
  return std::round(v * per_unit) / per_unit;
}

// A CSV field: quoted when it holds a comma or a quote.
std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (const char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

nlohmann::ordered_json Xyz(const Eigen::Vector3d& v) {
  return {Round(v.x(), 1e5), Round(v.y(), 1e5), Round(v.z(), 1e5)};
}

// The arm's joints; with a hand estimate, also the hand's placement in the
// rig frame: the estimate's joints (hand frame) turned by `rotation` and moved
// to `position` are where the hand is.
void AddArm(const FrameResult& r, nlohmann::ordered_json* j) {
  const ArmEstimate& a = *r.arm;
  if (!a.found) {
    (*j)["arm"] = {{"found", false}, {"note", a.note}};
    return;
  }
  (*j)["arm"] = {{"found", true},
                 {"wrist", Xyz(a.wrist)},
                 {"elbow", Xyz(a.elbow)},
                 {"wrist_vector", Xyz(a.wrist_vector)},
                 {"elbow_vector", a.elbow_vector ? Xyz(*a.elbow_vector) : nullptr},
                 {"confidence", Round(a.confidence, 1e3)}};
  if (!r.estimate.hand) return;
  const Eigen::Quaterniond q = ForearmSwing(a.wrist_vector);
  (*j)["placement"] = {
      {"position", Xyz(a.wrist)},
      {"rotation", {Round(q.w(), 1e6), Round(q.x(), 1e6), Round(q.y(), 1e6), Round(q.z(), 1e6)}}};
}

}  // namespace

ResultWriter::ResultWriter(const std::string& path, bool arm) : path_(path), arm_(arm) {
  csv_ = path.size() > 4 && path.substr(path.size() - 4) == ".csv";
  out_ = path == "-" ? stdout : std::fopen(path.c_str(), "w");
  if (out_ == nullptr)
    throw InputError(path, fmt::format("cannot write: {}", std::strerror(errno)));
  if (csv_) {
    std::string header =
        "frame,time,hand,camera,candidates,widenings,distance,confidence,latency_us";
    for (const DofInfo& d : DofTable()) header += fmt::format(",{}", d.name);
    for (const char* j : MeshJointNames()) header += fmt::format(",{0}_x,{0}_y,{0}_z", j);
    if (arm_) {
      header += ",arm_found";
      for (const char* v : {"arm_wrist", "arm_elbow", "arm_wrist_vector", "arm_elbow_vector"})
        header += fmt::format(",{0}_x,{0}_y,{0}_z", v);
      header += ",arm_confidence";
    }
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

std::string ResultWriter::CsvRow(const FrameResult& r) const {
  const Estimate& e = r.estimate;
  std::string line = fmt::format("{},{:.6f},{},{},{},{},{:.2f},{:.3f},{:.0f}", r.input->index,
                                 r.input->time_s, e.hand ? 1 : 0, e.camera, e.candidates,
                                 e.widenings, e.distance, e.confidence, r.latency_us);
  for (int d = 0; d < kNumDofs; ++d) line += e.hand ? fmt::format(",{:.2f}", e.pose.deg[d]) : ",";
  for (const Eigen::Vector3d& j : r.joints) {
    line += e.hand ? fmt::format(",{:.5f},{:.5f},{:.5f}", j.x(), j.y(), j.z()) : ",,,";
  }
  if (arm_) {
    const bool found = r.arm && r.arm->found;
    line += found ? ",1" : ",0";
    const auto xyz = [&](const std::optional<Eigen::Vector3d>& v) {
      line += found && v ? fmt::format(",{:.5f},{:.5f},{:.5f}", v->x(), v->y(), v->z()) : ",,,";
    };
    xyz(found ? std::optional(r.arm->wrist) : std::nullopt);
    xyz(found ? std::optional(r.arm->elbow) : std::nullopt);
    xyz(found ? std::optional(r.arm->wrist_vector) : std::nullopt);
    xyz(found ? r.arm->elbow_vector : std::nullopt);
    line += found ? fmt::format(",{:.3f}", r.arm->confidence) : ",";
  }
  return line + "," + CsvField(e.note);
}

std::string ResultJsonLine(const FrameResult& r) {
  const Estimate& e = r.estimate;
  nlohmann::ordered_json j;
  j["frame"] = r.input->index;
  j["time"] = Round(r.input->time_s, 1e6);
  if (r.input->grab_gap_ms) j["grab_gap_ms"] = Round(*r.input->grab_gap_ms, 1e3);
  j["hand"] = e.hand;
  if (e.hand) {
    nlohmann::ordered_json angles, joints;
    for (int d = 0; d < kNumDofs; ++d) angles[DofTable()[d].name] = Round(e.pose.deg[d], 100.0);
    for (int k = 0; k < kNumMeshJoints; ++k) {
      const Eigen::Vector3d& p = r.joints[k];
      joints[MeshJointNames()[k]] = {Round(p.x(), 1e5), Round(p.y(), 1e5), Round(p.z(), 1e5)};
    }
    j["angles"] = angles;
    j["joints"] = joints;
    j["camera"] = e.camera;
    j["candidates"] = e.candidates;
    j["widenings"] = e.widenings;
    if (e.exhaustive) j["exhaustive"] = true;
    j["distance"] = Round(e.distance, 100.0f);
    j["confidence"] = Round(e.confidence, 1e3f);
    j["area_ratio"] = Round(e.area_ratio, 1e3f);
    if (e.fit_evaluations > 0) {
      j["fit"] = {{"before", Round(e.fit_before, 1e3)},
                  {"after", Round(e.fit_after, 1e3)},
                  {"evaluations", e.fit_evaluations}};
    }
  } else {
    j["angles"] = nullptr;
    j["joints"] = nullptr;
  }
  j["latency_us"] = std::round(r.latency_us);
  if (!e.note.empty()) j["note"] = e.note;
  if (r.arm) AddArm(r, &j);
  if (r.robot) {
    j["robot"] = {{"wall", Round(r.robot->wall_s, 1e4)},
                  {"state", SafetyStateName(r.robot->command.state)},
                  {"counts", r.robot->command.counts},
                  {"mapped", r.robot->mapped.counts}};
  }
  // File names in notes need not be UTF-8.
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

void ResultWriter::Consume(FrameResult* r) {
  std::fprintf(out_, "%s\n", (csv_ ? CsvRow(*r) : ResultJsonLine(*r)).c_str());
  // Each line as it is made: a reader on a pipe sees every frame at once, and a
  // stopped run leaves no half line.
  errno = 0;
  if (std::fflush(out_) != 0 || std::ferror(out_)) {
    throw EnvironmentError(
        path_, fmt::format("cannot write the results: {}",
                           errno == ENOSPC ? "the disk is full" : std::strerror(errno)));
  }
}

MaskWriter::MaskWriter(const std::string& dir) : dir_(dir) {
  if (!std::filesystem::is_directory(dir)) {
    throw InputError(dir, "the --masks folder does not exist");
  }
}

void MaskWriter::Consume(FrameResult* r) {
  if (r->masks == nullptr) return;
  cv::Mat both;
  cv::hconcat((*r->masks)[0], (*r->masks)[1], both);
  WriteImage(fmt::format("{}/mask_{:06d}.png", dir_, r->input->index), both);
}

}  // namespace handpose
