#include "handpose/eval/arm_report.h"

#include <nlohmann/json.hpp>

#include <fmt/format.h>
#include <algorithm>
#include <cmath>

#include "handpose/core/error.h"
#include "json_lines.h"

namespace handpose {
namespace {

Eigen::Vector3d VectorOf(const nlohmann::json& j, const std::string& path, long long line) {
  if (!j.is_array() || j.size() != 3 || !j[0].is_number() || !j[1].is_number() ||
      !j[2].is_number()) {
    throw InputError(path, fmt::format("line {}: an arm joint is not [x, y, z]", line));
  }
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}

double AngleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double c = a.normalized().dot(b.normalized());
  return std::acos(std::clamp(c, -1.0, 1.0)) * 180.0 / 3.14159265358979323846;
}

}  // namespace

std::map<long long, ArmRecord> ReadArms(const std::string& path) {
  std::map<long long, ArmRecord> arms;
  internal::ForEachJsonLine(path, [&](const nlohmann::json& j, long long line) {
    const auto it = j.find("arm");
    if (it == j.end() || !it->is_object() || !it->value("found", true)) return;
    const nlohmann::json& a = *it;
    for (const char* key : {"wrist", "elbow", "wrist_vector"}) {
      if (!a.contains(key))
        throw InputError(path, fmt::format("line {}: the arm has no {}", line, key));
    }
    ArmRecord r{VectorOf(a["wrist"], path, line), VectorOf(a["elbow"], path, line),
                VectorOf(a["wrist_vector"], path, line), std::nullopt, std::nullopt};
    if (a.contains("elbow_vector") && !a["elbow_vector"].is_null())
      r.elbow_vector = VectorOf(a["elbow_vector"], path, line);
    if (j.contains("placement") && j["placement"].contains("rotation")) {
      const nlohmann::json& q = j["placement"]["rotation"];
      if (!q.is_array() || q.size() != 4 || !q[0].is_number() || !q[1].is_number() ||
          !q[2].is_number() || !q[3].is_number()) {
        throw InputError(
            path, fmt::format("line {}: the placement's rotation is not [w, x, y, z]", line));
      }
      r.hand_rotation = Eigen::Quaterniond(q[0].get<double>(), q[1].get<double>(),
                                           q[2].get<double>(), q[3].get<double>())
                            .normalized();
    }
    arms[j["frame"].get<long long>()] = r;
  });
  return arms;
}

void ArmReport::Add(const ArmRecord& truth, const ArmRecord* estimate) {
  ++frames_;
  // The database's placement: wrist at the origin, forearm straight down.
  const Eigen::Vector3d down(0, -1, 0);
  baseline_wrist_m_.push_back(truth.wrist.norm());
  baseline_elbow_m_.push_back((truth.elbow - (truth.elbow - truth.wrist).norm() * down).norm());
  baseline_forearm_deg_.push_back(AngleDeg(truth.wrist_vector, down));
  if (estimate == nullptr) return;
  wrist_m_.push_back((estimate->wrist - truth.wrist).norm());
  elbow_m_.push_back((estimate->elbow - truth.elbow).norm());
  forearm_deg_.push_back(AngleDeg(estimate->wrist_vector, truth.wrist_vector));
  if (estimate->elbow_vector && truth.elbow_vector)
    upper_deg_.push_back(AngleDeg(*estimate->elbow_vector, *truth.elbow_vector));
  if (estimate->hand_rotation && truth.hand_rotation) {
    rotation_deg_.push_back(estimate->hand_rotation->angularDistance(*truth.hand_rotation) * 180.0 /
                            3.14159265358979323846);
  }
}

ArmErrorStats ArmReport::Stats(std::vector<double> v) {
  ArmErrorStats s;
  s.count = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.median = v[v.size() / 2];
  s.p90 = v[std::min(v.size() - 1, v.size() * 9 / 10)];
  for (const double x : v) s.mean += x;
  s.mean /= static_cast<double>(v.size());
  return s;
}

std::string ArmReport::Table() const {
  std::string t = fmt::format("arm pose in {} of {} frames ({:.1f}%)\n", found(), frames(),
                              100.0 * found() / std::max<size_t>(1, frames()));
  t += fmt::format("{:<28}{:>9}{:>9}{:>9}{:>22}\n", "", "median", "mean", "p90", "baseline median");
  const auto row = [&](const char* name, const ArmErrorStats& s, const ArmErrorStats* base,
                       double scale, const char* unit) {
    t += fmt::format("{:<28}{:>9.2f}{:>9.2f}{:>9.2f}", fmt::format("{} ({})", name, unit),
                     scale * s.median, scale * s.mean, scale * s.p90);
    t += base ? fmt::format("{:>22.2f}\n", scale * base->median) : fmt::format("{:>22}\n", "-");
  };
  const ArmErrorStats bw = BaselineWrist(), be = BaselineElbow(), bf = BaselineForearm();
  row("wrist", Wrist(), &bw, 100, "cm");
  row("elbow", Elbow(), &be, 100, "cm");
  row("forearm direction", Forearm(), &bf, 1, "deg");
  row("upper arm direction", UpperArm(), nullptr, 1, "deg");
  row("hand rotation", HandRotation(), nullptr, 1, "deg");
  t += fmt::format(
      "(upper arm direction in {} frames, the hand's placement in {}; baseline: the wrist at the "
      "rig's origin, the forearm straight down)",
      UpperArm().count, HandRotation().count);
  return t;
}

std::string ArmReport::Json() const {
  const auto stats = [](const ArmErrorStats& s) {
    return nlohmann::ordered_json{
        {"median", s.median}, {"mean", s.mean}, {"p90", s.p90}, {"count", s.count}};
  };
  nlohmann::ordered_json j = {{"frames", frames()},
                              {"found", found()},
                              {"wrist_m", stats(Wrist())},
                              {"elbow_m", stats(Elbow())},
                              {"forearm_deg", stats(Forearm())},
                              {"upper_arm_deg", stats(UpperArm())},
                              {"hand_rotation_deg", stats(HandRotation())},
                              {"baseline",
                               {{"wrist_m", stats(BaselineWrist())},
                                {"elbow_m", stats(BaselineElbow())},
                                {"forearm_deg", stats(BaselineForearm())}}}};
  return j.dump(2);
}

}  // namespace handpose
