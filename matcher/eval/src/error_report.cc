#include "handpose/eval/error_report.h"

#include <nlohmann/json.hpp>

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>

#include "handpose/core/error.h"
#include "json_lines.h"

namespace handpose {

void ErrorReport::Add(const HandPose& truth, const HandPose* estimate) {
  truths_.push_back(truth);
  estimates_.push_back(estimate ? *estimate : HandPose{});
  found_flags_.push_back(estimate != nullptr);
  found_ += estimate != nullptr;
}

std::vector<double> ErrorReport::Errors(int dof) const {
  std::vector<double> e(truths_.size(), std::numeric_limits<double>::quiet_NaN());
  for (size_t i = 0; i < truths_.size(); ++i) {
    if (found_flags_[i]) e[i] = estimates_[i].deg[dof] - truths_[i].deg[dof];
  }
  return e;
}

std::array<DofErrorStats, kNumDofs> ErrorReport::Stats() const {
  std::array<DofErrorStats, kNumDofs> out{};
  for (int d = 0; d < kNumDofs; ++d) {
    DofErrorStats& s = out[d];
    std::vector<double> abs_errors;
    double sum = 0, sum2 = 0, truth_mean = 0;
    for (const HandPose& t : truths_) truth_mean += t.deg[d];
    truth_mean /= std::max<size_t>(1, truths_.size());
    for (const HandPose& t : truths_) s.baseline_mae += std::abs(t.deg[d] - truth_mean);
    s.baseline_mae /= std::max<size_t>(1, truths_.size());
    for (double e : Errors(d)) {
      if (std::isnan(e)) continue;
      sum += e;
      sum2 += e * e;
      abs_errors.push_back(std::abs(e));
    }
    const double n = static_cast<double>(abs_errors.size());
    if (n == 0) continue;
    s.mean = sum / n;
    s.sd = std::sqrt(std::max(0.0, sum2 / n - s.mean * s.mean));
    double mae = 0;
    for (double a : abs_errors) mae += a;
    s.mae = mae / n;
    std::sort(abs_errors.begin(), abs_errors.end());
    s.p95 = abs_errors[std::min<size_t>(abs_errors.size() - 1, static_cast<size_t>(0.95 * n))];
  }
  return out;
}

double ErrorReport::FingerMae() const {
  const auto s = Stats();
  double sum = 0;
  for (int d = 0; d < kNumFingerDofs; ++d) sum += s[d].mae;
  return sum / kNumFingerDofs;
}

double ErrorReport::FingerBaselineMae() const {
  const auto s = Stats();
  double sum = 0;
  for (int d = 0; d < kNumFingerDofs; ++d) sum += s[d].baseline_mae;
  return sum / kNumFingerDofs;
}

std::string ErrorReport::Table() const {
  const auto stats = Stats();
  std::string out = fmt::format("{:<20} {:>8} {:>8} {:>8} {:>8} {:>10}\n", "dof (degrees)", "mean",
                                "sd", "MAE", "p95", "truth-mean");
  for (int d = 0; d < kNumDofs; ++d) {
    const DofErrorStats& s = stats[d];
    out += fmt::format("{:<20} {:>8.2f} {:>8.2f} {:>8.2f} {:>8.2f} {:>10.2f}\n", DofTable()[d].name,
                       s.mean, s.sd, s.mae, s.p95, s.baseline_mae);
  }
  out += fmt::format("{:<20} {:>35.2f} {:>10.2f}\n", "finger DOFs (MAE)", FingerMae(),
                     FingerBaselineMae());
  out += fmt::format("hand found in {} of {} frames ({:.1f}%)\n", found_, frames(),
                     frames() ? 100.0 * found_ / frames() : 0.0);
  return out;
}

std::string ErrorReport::Json() const {
  nlohmann::ordered_json j;
  j["frames"] = frames();
  j["found"] = found_;
  j["finger_mae"] = FingerMae();
  j["finger_baseline_mae"] = FingerBaselineMae();
  const auto stats = Stats();
  for (int d = 0; d < kNumDofs; ++d) {
    j["dofs"][DofTable()[d].name] = {{"mean", stats[d].mean},
                                     {"sd", stats[d].sd},
                                     {"mae", stats[d].mae},
                                     {"p95", stats[d].p95},
                                     {"baseline_mae", stats[d].baseline_mae}};
  }
  return j.dump(2);
}

namespace {

HandPose AnglesOf(const nlohmann::json& angles, const std::string& path, long long line) {
  HandPose p;
  for (int d = 0; d < kNumDofs; ++d) {
    const auto it = angles.find(DofTable()[d].name);
    if (it == angles.end() || !it->is_number()) {
      throw InputError(path, fmt::format("line {}: no angle {}", line, DofTable()[d].name));
    }
    p.deg[d] = it->get<double>();
  }
  return p;
}

}  // namespace

std::map<long long, HandPose> ReadGroundTruth(const std::string& path) {
  std::map<long long, HandPose> truth;
  internal::ForEachJsonLine(path, [&](const nlohmann::json& j, long long line) {
    // A scripted clip's hand-away frames have no pose to compare with, and in
    // its camera-failure frames the right answer is "no hand".
    if (!j.value("hand", true) || j.contains("camera_failure")) return;
    truth[j["frame"].get<long long>()] =
        AnglesOf(j.value("angles", nlohmann::json::object()), path, line);
  });
  return truth;
}

std::map<long long, HandPose> ReadEstimate(const std::string& path,
                                           std::vector<long long>* frames) {
  std::map<long long, HandPose> estimate;
  internal::ForEachJsonLine(path, [&](const nlohmann::json& j, long long line) {
    const long long frame = j["frame"].get<long long>();
    if (frames) frames->push_back(frame);
    if (j.value("hand", false)) estimate[frame] = AnglesOf(j["angles"], path, line);
  });
  return estimate;
}

}  // namespace handpose
