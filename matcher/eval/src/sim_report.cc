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

// The operator's flexion of the fingers that drive F1, F2, F3 in the bundled
// mappings (index, middle, thumb), degrees, summed over the finger's joints.
std::array<double, 3> OperatorFlexion(const nlohmann::json& angles) {
  const auto sum = [&](std::initializer_list<const char*> names) {
    double total = 0;
    for (const char* n : names) total += angles.value(n, 0.0);
    return total;
  };
  return {sum({"index_mcp_flexion", "index_pip_flexion"}),
          sum({"middle_mcp_flexion", "middle_pip_flexion"}),
          sum({"thumb_cm_flexion", "thumb_mcp_flexion", "thumb_ip_flexion"})};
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

std::string WriteSimReport(const ReportOptions& o) {
  std::vector<SimRow> sim;
  std::vector<std::pair<double, std::string>> frames;
  for (const auto& j : ReadJsonLines(o.log_path)) {
    if (j.contains("counts")) {
      SimRow r{j["wall"].get<double>(), {}, {}};
      for (int m = 0; m < 4; ++m) r.counts[m] = j["counts"][m].get<double>();
      for (int f = 0; f < 3; ++f)
        r.inner_deg[f] = j["joints_deg"][fmt::format("f{}_inner", f + 1)].get<double>();
      sim.push_back(r);
    } else if (j.value("event", "") == "frame") {
      frames.emplace_back(j["wall"].get<double>(), j["file"].get<std::string>());
    }
  }
  if (sim.empty()) throw InputError(o.log_path, "no joint states in the log");
  std::vector<Sent> sent;
  for (const auto& j : ReadJsonLines(o.estimate_path)) {
    if (!j.contains("robot")) continue;
    const auto& r = j["robot"];
    Sent s{j["frame"].get<long long>(), r["wall"].get<double>(), {}, r["state"].get<std::string>()};
    for (int m = 0; m < 4; ++m) s.counts[m] = r["counts"][m].get<double>();
    sent.push_back(s);
  }
  if (sent.size() < 2) {
    throw InputError(o.estimate_path, "no robot targets (run handmatch with --robot)");
  }
  // The operator's hand: the clip's ground truth when given, else the estimate.
  std::map<long long, std::array<double, 3>> operator_flexion;
  for (const auto& j : ReadJsonLines(o.truth_path.empty() ? o.estimate_path : o.truth_path)) {
    if (j.contains("angles") && j["angles"].is_object()) {
      operator_flexion[j["frame"].get<long long>()] = OperatorFlexion(j["angles"]);
    }
  }
  // The hand follows with a lag (the motors' speed, one command at a time): find
  // it as the delay that best lines the simulated motors up with the targets.
  double best_lag = 0, best_error = 1e300;
  for (double lag = 0; lag <= 1.5001; lag += 0.05) {
    double e = 0;
    for (const Sent& s : sent) {
      const SimRow& r = At(sim, s.wall + lag);
      for (int f = 0; f < 3; ++f) e += std::abs(r.counts[f] - s.counts[f]);
    }
    if (e < best_error) best_error = e, best_lag = lag;
  }
  const BarrettSpec spec;
  std::string text =
      fmt::format("robot: {} targets over {:.1f} s; the simulated hand follows {:.2f} s behind\n",
                  sent.size(), sent.back().wall - sent.front().wall, best_lag);
  for (int f = 0; f < 3; ++f) {
    std::vector<double> want, got;
    double abs_deg = 0;
    for (const Sent& s : sent) {
      const SimRow& r = At(sim, s.wall + best_lag);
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
  // Does the robot follow the person, not just the commands?
  text += fmt::format("  operator ({}) vs simulated inner joints, correlation:",
                      o.truth_path.empty() ? "estimated" : "ground truth");
  const char* names[3] = {"index-F1", "middle-F2", "thumb-F3"};
  for (int f = 0; f < 3; ++f) {
    std::vector<double> human, robot;
    for (const Sent& s : sent) {
      const auto it = operator_flexion.find(s.frame);
      if (it == operator_flexion.end()) continue;
      human.push_back(it->second[f]);
      robot.push_back(At(sim, s.wall + best_lag).inner_deg[f]);
    }
    text += human.size() > 2 ? fmt::format(" {} {:.2f}", names[f], Correlation(human, robot))
                             : fmt::format(" {} -", names[f]);
  }
  text += "\n";
  std::map<std::string, int> states;
  for (const Sent& s : sent) ++states[s.state];
  text += "  safety states:";
  for (const auto& [name, n] : states) text += fmt::format(" {} {}", name, n);
  text += "\n";

  // The strip: camera 0 over camera 1 over the simulated hand, at evenly spaced moments.
  const int columns = std::clamp(o.columns, 1, static_cast<int>(sent.size()));
  std::vector<size_t> picks;
  for (int c = 0; c < columns; ++c)
    picks.push_back((sent.size() - 1) * c / std::max(1, columns - 1));
  std::map<long long, std::array<cv::Mat, 2>> wanted;
  for (size_t p : picks) wanted[sent[p].frame] = {};
  const std::string videos[2] = {o.cam0, o.cam1};
  for (int cam = 0; cam < 2; ++cam) {
    cv::VideoCapture cap(videos[cam]);
    if (!cap.isOpened()) throw InputError(videos[cam], "cannot open the video");
    cv::Mat frame;
    for (long long i = 0; cap.read(frame) && i <= wanted.rbegin()->first; ++i) {
      if (wanted.contains(i)) wanted[i][cam] = frame.clone();
    }
  }
  std::vector<cv::Mat> cols;
  for (size_t p : picks) {
    const Sent& s = sent[p];
    const cv::Size size(320, 240);
    std::array<cv::Mat, 3> tiles;
    for (int cam = 0; cam < 2; ++cam) {
      const cv::Mat& f = wanted[s.frame][cam];
      tiles[cam] = f.empty() ? cv::Mat(size, CV_8UC3, cv::Scalar::all(0)) : f;
      cv::resize(tiles[cam], tiles[cam], size);
    }
    tiles[2] = cv::Mat(size, CV_8UC3, cv::Scalar::all(0));
    if (!frames.empty()) {
      const double t = s.wall + best_lag;
      const auto nearest = std::min_element(frames.begin(), frames.end(), [&](auto& a, auto& b) {
        return std::abs(a.first - t) < std::abs(b.first - t);
      });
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
  text += fmt::format("  strip: {} (cameras above the simulated hand, {} moments)\n", o.strip_path,
                      columns);
  return text;
}

}  // namespace handpose
