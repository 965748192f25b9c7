#include "handpose/eval/sim_report.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <vector>

#include "handpose/barrett/barrett_hand.h"
#include "handpose/core/error.h"
#include "handpose/core/image_io.h"
#include "handpose/hand/fingers.h"
#include "handpose/robot/barrett_mapping.h"

namespace handpose {
namespace {

struct SimRow {
  double wall;
  std::array<double, 4> counts;
  std::array<double, 3> inner_deg;
};

struct Sent {
  long long frame;
  double wall;
  std::array<double, 4> counts;
  std::string state;
};

// The operator's flexion of the human fingers the mapping puts on F1, F2, F3,
// degrees (fingers.h).
std::array<double, 3> OperatorFlexion(const nlohmann::json& angles, const BarrettMapping& m) {
  HandPose pose;
  for (int d = 0; d < kNumDofs; ++d) pose.deg[d] = angles.value(DofTable()[d].name, 0.0);
  std::array<double, 3> out;
  for (int f = 0; f < 3; ++f) out[f] = Flexion(pose, m.fingers[f].human);
  return out;
}

std::vector<nlohmann::json> ReadJsonLines(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot open");
  std::vector<nlohmann::json> rows;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty()) continue;
    try {
      rows.push_back(nlohmann::json::parse(line));
    } catch (const nlohmann::json::exception&) {
      throw InputError(fmt::format("{}:{}", path, n), "not a JSON line");
    }
  }
  return rows;
}

// The simulated state at a wall time (the last row at or before it).
const SimRow& At(const std::vector<SimRow>& rows, double wall) {
  auto it = std::upper_bound(rows.begin(), rows.end(), wall,
                             [](double w, const SimRow& r) { return w < r.wall; });
  return it == rows.begin() ? rows.front() : *(it - 1);
}

double Correlation(const std::vector<double>& a, const std::vector<double>& b) {
  const double n = a.size();
  double ma = 0, mb = 0;
  for (size_t i = 0; i < a.size(); ++i) ma += a[i] / n, mb += b[i] / n;
  double sab = 0, saa = 0, sbb = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  return saa > 0 && sbb > 0 ? sab / std::sqrt(saa * sbb) : 0.0;
}

}  // namespace

namespace {

struct SimLog {
  std::vector<SimRow> rows;
  std::vector<std::pair<double, std::string>> frames;  // wall time, PNG file
};

SimLog ReadSimLog(const std::string& path) {
  SimLog log;
  for (const auto& j : ReadJsonLines(path)) {
    if (j.contains("counts")) {
      SimRow r{j["wall"].get<double>(), {}, {}};
      for (int m = 0; m < 4; ++m) r.counts[m] = j["counts"][m].get<double>();
      for (int f = 0; f < 3; ++f)
        r.inner_deg[f] = j["joints_deg"][fmt::format("f{}_inner", f + 1)].get<double>();
      log.rows.push_back(r);
    } else if (j.value("event", "") == "frame") {
      log.frames.emplace_back(j["wall"].get<double>(), j["file"].get<std::string>());
    }
  }
  if (log.rows.empty()) throw InputError(path, "no joint states in the log");
  return log;
}

// What the matcher sent (its results' robot fields).
std::vector<Sent> ReadSent(const std::string& path) {
  std::vector<Sent> sent;
  for (const auto& j : ReadJsonLines(path)) {
    if (!j.contains("robot")) continue;
    const auto& r = j["robot"];
    Sent s{j["frame"].get<long long>(), r["wall"].get<double>(), {}, r["state"].get<std::string>()};
    for (int m = 0; m < 4; ++m) s.counts[m] = r["counts"][m].get<double>();
    sent.push_back(s);
  }
  if (sent.size() < 2) throw InputError(path, "no robot targets (run handmatch with --robot)");
  return sent;
}

// The hand follows with a lag (the motors' speed, one command at a time): the
// delay that best lines the simulated motors up with the targets.
double FollowLag(const std::vector<SimRow>& sim, const std::vector<Sent>& sent) {
  double best_lag = 0, best_error = 1e300;
  for (double lag = 0; lag <= 1.5001; lag += 0.05) {
    double e = 0;
    for (const Sent& s : sent) {
      const SimRow& r = At(sim, s.wall + lag);
      for (int f = 0; f < 3; ++f) e += std::abs(r.counts[f] - s.counts[f]);
    }
    if (e < best_error) best_error = e, best_lag = lag;
  }
  return best_lag;
}

// How each finger's inner joint followed its target.
std::string FollowLines(const std::vector<SimRow>& sim, const std::vector<Sent>& sent, double lag) {
  const BarrettSpec spec;
  std::string text;
  for (int f = 0; f < 3; ++f) {
    std::vector<double> want, got;
    double abs_deg = 0;
    for (const Sent& s : sent) {
      const SimRow& r = At(sim, s.wall + lag);
      want.push_back(InnerDegFromCounts(s.counts[f], spec));
      got.push_back(r.inner_deg[f]);
      abs_deg += std::abs(want.back() - got.back()) / sent.size();
    }
    const auto [lo, hi] = std::minmax_element(want.begin(), want.end());
    text += fmt::format(
        "  F{} inner joint: target {:.0f}..{:.0f} deg, simulated within {:.1f} deg (mean abs), "
        "correlation {:.2f}\n",
        f + 1, *lo, *hi, abs_deg, Correlation(want, got));
  }
  return text;
}

// Does the robot follow the person, not just the commands?
std::string OperatorLine(const ReportOptions& o, const std::vector<SimRow>& sim,
                         const std::vector<Sent>& sent, double lag) {
  // The operator's hand: the clip's ground truth when given, else the estimate.
  const BarrettMapping mapping = BarrettMapping::Load(o.mapping_path);
  std::map<long long, std::array<double, 3>> operator_flexion;
  for (const auto& j : ReadJsonLines(o.truth_path.empty() ? o.estimate_path : o.truth_path)) {
    if (j.contains("angles") && j["angles"].is_object()) {
      operator_flexion[j["frame"].get<long long>()] = OperatorFlexion(j["angles"], mapping);
    }
  }
  std::string text = fmt::format("  operator ({}) vs simulated inner joints, correlation:",
                                 o.truth_path.empty() ? "estimated" : "ground truth");
  for (int f = 0; f < 3; ++f) {
    const std::string name = fmt::format("{}-F{}", FingerName(mapping.fingers[f].human), f + 1);
    std::vector<double> human, robot;
    for (const Sent& s : sent) {
      const auto it = operator_flexion.find(s.frame);
      if (it == operator_flexion.end()) continue;
      human.push_back(it->second[f]);
      robot.push_back(At(sim, s.wall + lag).inner_deg[f]);
    }
    text += human.size() > 2 ? fmt::format(" {} {:.2f}", name, Correlation(human, robot))
                             : fmt::format(" {} -", name);
  }
  return text + "\n";
}

// The frames of the input videos at the given frame numbers.
std::map<long long, std::array<cv::Mat, 2>> InputFrames(const ReportOptions& o,
                                                        const std::vector<long long>& wanted) {
  std::map<long long, std::array<cv::Mat, 2>> out;
  for (long long f : wanted) out[f] = {};
  const std::string videos[2] = {o.cam0, o.cam1};
  for (int cam = 0; cam < 2; ++cam) {
    cv::VideoCapture cap(videos[cam]);
    if (!cap.isOpened()) throw InputError(videos[cam], "cannot open the video");
    cv::Mat frame;
    for (long long i = 0; cap.read(frame) && i <= out.rbegin()->first; ++i) {
      if (out.contains(i)) out[i][cam] = frame.clone();
    }
  }
  return out;
}

// Camera 0 over camera 1 over the simulated hand, at evenly spaced moments.
int WriteStrip(const ReportOptions& o, const SimLog& log, const std::vector<Sent>& sent,
               double lag) {
  const int columns = std::clamp(o.columns, 1, static_cast<int>(sent.size()));
  std::vector<size_t> picks;
  std::vector<long long> frames;
  for (int c = 0; c < columns; ++c) {
    picks.push_back((sent.size() - 1) * c / std::max(1, columns - 1));
    frames.push_back(sent[picks.back()].frame);
  }
  auto input = InputFrames(o, frames);
  std::vector<cv::Mat> cols;
  const cv::Size size(320, 240);
  for (size_t p : picks) {
    const Sent& s = sent[p];
    std::array<cv::Mat, 3> tiles;
    for (int cam = 0; cam < 2; ++cam) {
      const cv::Mat& f = input[s.frame][cam];
      tiles[cam] = f.empty() ? cv::Mat(size, CV_8UC3, cv::Scalar::all(0)) : f;
      cv::resize(tiles[cam], tiles[cam], size);
    }
    tiles[2] = cv::Mat(size, CV_8UC3, cv::Scalar::all(0));
    if (!log.frames.empty()) {
      const double t = s.wall + lag;
      const auto nearest = std::min_element(
          log.frames.begin(), log.frames.end(),
          [&](auto& a, auto& b) { return std::abs(a.first - t) < std::abs(b.first - t); });
      cv::resize(ReadImage(o.frames_dir + "/" + nearest->second, cv::IMREAD_COLOR), tiles[2], size);
    }
    cv::Mat col;
    cv::vconcat(std::vector<cv::Mat>{tiles[0], tiles[1], tiles[2]}, col);
    cv::putText(col, fmt::format("frame {} ({})", s.frame, s.state), {6, 18},
                cv::FONT_HERSHEY_SIMPLEX, 0.5, {0, 255, 255}, 1, cv::LINE_AA);
    cv::putText(col,
                fmt::format("F1 {:.0f} F2 {:.0f} F3 {:.0f} S {:.0f}", s.counts[0], s.counts[1],
                            s.counts[2], s.counts[3]),
                {6, 2 * 240 + 18}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {255, 255, 255}, 1, cv::LINE_AA);
    cols.push_back(col);
  }
  cv::Mat strip;
  cv::hconcat(cols, strip);
  WriteImage(o.strip_path, strip);
  return columns;
}

}  // namespace

std::string WriteSimReport(const ReportOptions& o) {
  const SimLog log = ReadSimLog(o.log_path);
  const std::vector<Sent> sent = ReadSent(o.estimate_path);
  const double lag = FollowLag(log.rows, sent);
  std::string text =
      fmt::format("robot: {} targets over {:.1f} s; the simulated hand follows {:.2f} s behind\n",
                  sent.size(), sent.back().wall - sent.front().wall, lag);
  text += FollowLines(log.rows, sent, lag);
  text += OperatorLine(o, log.rows, sent, lag);
  std::map<std::string, int> states;
  for (const Sent& s : sent) ++states[s.state];
  text += "  safety states:";
  for (const auto& [name, n] : states) text += fmt::format(" {} {}", name, n);
  text += "\n";
  const int columns = WriteStrip(o, log, sent, lag);
  text += fmt::format("  strip: {} (cameras above the simulated hand, {} moments)\n", o.strip_path,
                      columns);
  return text;
}

}  // namespace handpose
