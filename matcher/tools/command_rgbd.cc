// handmatch rgbd --input DIR|kinect [--out F.jsonl] [--robot ...]: the RGB-D
// front end (Gil et al. 2014) from frames to fingertips to the Barrett hand.
// handmatch rgbd-eval --input DIR: its detection rates against a rendered
// clip's truth (the paper's section 5 criterion).
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <numeric>
#include <sstream>

#include "commands.h"
#include "handpose/core/default_paths.h"
#include "handpose/core/error.h"
#include "handpose/core/image_io.h"
#include "handpose/core/log.h"
#include "handpose/core/text_file.h"
#include "handpose/matcher/robot_sink.h"
#include "handpose/rgbd/fingertip_drive.h"
#include "handpose/rgbd/hand_sensor.h"
#include "handpose/rgbd/rgbd_source.h"
#include "stop_signals.h"

namespace handpose::cli {
namespace {

struct RgbdArgs {
  std::string input;
  std::string out;
  std::vector<std::string> robots;
  std::string mapping = DefaultMappingPath();
  std::string mesh = DefaultMeshPath();
  std::string hand = "right";
  std::string skin = "adaptive";
  std::string overlay;  // a folder for a PNG per frame
  int baud = 9600;
  long long max_frames = 0;
  HandSensorOptions sensor;
};

void AddSensorOptions(CLI::App* cmd, RgbdArgs* a) {
  cmd->add_option("--input", a->input, "a recorded RGB-D folder (docs/rgbd.md) or kinect[:N]")
      ->required();
  cmd->add_option("--hand", a->hand, "the operator's hand")
      ->check(CLI::IsMember({"right", "left"}));
  cmd->add_option("--skin", a->skin,
                  "adaptive (learns the operator's skin; any tone) or paper (the fixed rules 5-7 "
                  "first, as Gil et al.)")
      ->check(CLI::IsMember({"adaptive", "paper"}))
      ->capture_default_str();
  cmd->add_option("--near", a->sensor.near_m, "workspace band-pass, metres")->capture_default_str();
  cmd->add_option("--far", a->sensor.far_m, "workspace band-pass, metres")->capture_default_str();
  cmd->add_option("--voxel", a->sensor.voxel_m, "voxel grid leaf, metres")->capture_default_str();
  cmd->add_option("--tip-palm-radii", a->sensor.tip_palm_radii,
                  "a fingertip is at least this many palm radii from the palm centre")
      ->capture_default_str();
  cmd->add_option("--finger-width", a->sensor.finger_width_m,
                  "a finger is at most this wide (metres) below its tip")
      ->capture_default_str();
  cmd->add_option("--frames", a->max_frames, "stop after this many frames (0: all)");
}

std::unique_ptr<HandSensor> MakeSensor(RgbdArgs* a, const RgbdIntrinsics& k) {
  a->sensor.hand = ParseHandedness(a->hand, "--hand");
  a->sensor.skin = a->skin == "paper" ? SkinMode::kPaper : SkinMode::kAdaptive;
  return std::make_unique<HandSensor>(a->sensor, k);
}

nlohmann::ordered_json PointJson(const SensedPoint& p) {
  return {{"xyz", {p.xyz.x(), p.xyz.y(), p.xyz.z()}}, {"px", {p.px.x(), p.px.y()}}};
}

nlohmann::ordered_json HandsJson(const std::vector<SensedHand>& hands) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const SensedHand& h : hands) {
    nlohmann::ordered_json tips;
    for (int f = 0; f < kNumFingers; ++f) {
      tips[FingerName(static_cast<Finger>(f))] =
          h.tips[f] ? PointJson(*h.tips[f]) : nlohmann::ordered_json(nullptr);
    }
    out.push_back({{"track", h.track},
                   {"confidence", h.confidence},
                   {"palm", PointJson(h.palm)},
                   {"fingertips", tips},
                   {"hull_vertices", h.hull_vertices},
                   {"points", h.points}});
  }
  return out;
}

nlohmann::ordered_json StepsJson(const SensorTimings& t) {
  return {{"cloud", t.cloud},
          {"filter", t.filter},
          {"skin", t.skin},
          {"cluster", t.cluster},
          {"describe", t.describe}};
}

// The one frame loop of both commands: each frame through the sensor, then `use`.
template <typename Use>
long long ForEachFrame(RgbdSource* source, HandSensor* sensor, long long max_frames, Use use) {
  RgbdFrame frame;
  long long n = 0;
  while ((max_frames == 0 || n < max_frames) && !StopRequested() && source->Next(&frame)) {
    if (!frame.error.empty()) LogWarning("frame {}: {} (no hand in it)", frame.index, frame.error);
    const std::vector<SensedHand> hands = sensor->Process(frame);
    use(frame, hands);
    ++n;
  }
  return n;
}

// The frame with its hands drawn: the palm circle, each fingertip with its
// finger's initial, the track number.
void WriteOverlay(const std::string& dir, const RgbdFrame& f, const std::vector<SensedHand>& hands,
                  const RgbdIntrinsics& intrinsics) {
  if (f.bgr.empty()) return;  // a frame that could not be read
  cv::Mat im = f.bgr.clone();
  for (const SensedHand& h : hands) {
    const cv::Point palm(static_cast<int>(h.palm.px.x()), static_cast<int>(h.palm.px.y()));
    const int r = static_cast<int>(h.palm_radius_m * intrinsics.fx / h.palm.xyz.z());
    cv::circle(im, palm, std::max(2, r), {0, 255, 255}, 1, cv::LINE_AA);
    cv::putText(im, fmt::format("hand {}", h.track), palm + cv::Point(-20, r + 14),
                cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 255, 255}, 1, cv::LINE_AA);
    for (int k = 0; k < kNumFingers; ++k) {
      if (!h.tips[k]) continue;
      const cv::Point p(static_cast<int>(h.tips[k]->px.x()), static_cast<int>(h.tips[k]->px.y()));
      cv::line(im, palm, p, {0, 200, 0}, 1, cv::LINE_AA);
      cv::circle(im, p, 3, {0, 0, 255}, cv::FILLED, cv::LINE_AA);
      cv::putText(im, std::string(1, FingerName(static_cast<Finger>(k))[0]), p + cv::Point(4, -4),
                  cv::FONT_HERSHEY_SIMPLEX, 0.45, {255, 255, 255}, 1, cv::LINE_AA);
    }
  }
  WriteImage(fmt::format("{}/{:06d}.png", dir, f.index), im);
}

int RunRgbd(RgbdArgs a) {
  InstallStopSignals();  // Ctrl-C ends a live run: the frames so far are a whole result
  auto source = OpenRgbdSource(a.input);
  auto sensor = MakeSensor(&a, source->intrinsics());
  std::unique_ptr<RobotSink> robot;
  std::unique_ptr<FingertipDrive> drive;
  if (!a.robots.empty()) {
    const HandModel model = HandModel::Load(a.mesh);  // the fingers' proportions
    robot = std::make_unique<RobotSink>(RobotSinkOptions{a.robots, a.mapping, a.baud}, model,
                                        a.sensor.hand);
    drive = std::make_unique<FingertipDrive>(robot->mapper(), model, a.mapping);
  }
  if (std::error_code ec;
      !a.overlay.empty() && !std::filesystem::create_directories(a.overlay, ec) && ec)
    throw InputError(a.overlay, "cannot create the folder: " + ec.message());
  std::ofstream out;
  const std::string partial = a.out + ".partial";
  if (!a.out.empty()) {
    out.open(partial);
    if (!out) throw InputError(a.out, "cannot write");
  }
  long long with_hand = 0;
  double total_ms = 0;
  const long long frames =
      ForEachFrame(source.get(), sensor.get(), a.max_frames,
                   [&](const RgbdFrame& f, const std::vector<SensedHand>& hands) {
                     nlohmann::ordered_json line = {{"frame", f.index},
                                                    {"time", f.time_s},
                                                    {"hands", HandsJson(hands)},
                                                    {"ms", sensor->timings().total},
                                                    {"ms_steps", StepsJson(sensor->timings())}};
                     if (!f.error.empty()) line["error"] = f.error;
                     with_hand += hands.empty() ? 0 : 1;
                     total_ms += sensor->timings().total;
                     if (robot) {
                       const SensedHand* first = hands.empty() ? nullptr : &hands.front();
                       const auto target = first ? drive->Map(*first) : std::nullopt;
                       const RobotFrame sent = robot->Drive(
                           f.index, f.time_s, target.has_value(), target ? first->confidence : 0.0,
                           HandPose{}, target.value_or(BarrettTarget{}));
                       line["robot"] = {{"state", SafetyStateName(sent.command.state)},
                                        {"counts", sent.command.counts}};
                     }
                     if (out.is_open()) out << line.dump() << "\n";
                     if (!a.overlay.empty())
                       WriteOverlay(a.overlay, f, hands, source->intrinsics());
                   });
  if (out.is_open()) {
    out.close();
    if (!out) throw EnvironmentError(a.out, "cannot write the whole file (disk full?)");
    std::filesystem::rename(partial, a.out);
  }
  LogInfo("{} frames, a hand in {} ({:.1f} ms a frame)", frames, with_hand,
          frames > 0 ? total_ms / frames : 0.0);
  if (!robot) return kExitOk;
  for (const std::string& s : robot->Summaries()) LogInfo("{}", s);
  return robot->ok() ? kExitOk : kExitRobotUnreachable;
}

// The truth of one frame: each hand's five tips and palm, sensor frame.
struct TruthHand {
  std::array<Eigen::Vector3d, kNumFingers> tips;
  Eigen::Vector3d palm;
  bool all_visible = true;  // no fingertip hidden behind another finger
};
std::vector<std::vector<TruthHand>> ReadTruth(const std::string& path) {
  std::vector<std::vector<TruthHand>> frames;
  std::istringstream lines(ReadTextFile(path, "ground truth"));
  std::string line;
  auto xyz = [](const nlohmann::json& p) {
    return Eigen::Vector3d(p.at("xyz")[0], p.at("xyz")[1], p.at("xyz")[2]);
  };
  for (int n = 1; std::getline(lines, line); ++n) {
    try {
      const nlohmann::json j = nlohmann::json::parse(line);
      std::vector<TruthHand> hands;
      for (const auto& h : j.at("hands")) {
        TruthHand t;
        t.palm = xyz(h.at("palm"));
        for (int f = 0; f < kNumFingers; ++f) {
          const auto& tip = h.at("fingertips").at(FingerName(static_cast<Finger>(f)));
          t.tips[f] = xyz(tip);
          t.all_visible = t.all_visible && tip.value("visible", true);
        }
        hands.push_back(t);
      }
      frames.push_back(hands);
    } catch (const nlohmann::json::exception& e) {
      throw InputError(fmt::format("{}:{}", path, n), fmt::format("malformed truth: {}", e.what()));
    }
  }
  return frames;
}

double Median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

int RunRgbdEval(RgbdArgs a, bool json) {
  const auto truth = ReadTruth(a.input + "/ground_truth.jsonl");
  auto source = OpenRgbdSource(a.input);
  auto sensor = MakeSensor(&a, source->intrinsics());
  // Frames with at least k correct tips: all frames, and those whose five
  // fingertips the sensor can see (the paper's sequences keep them in view).
  std::array<long long, 6> correct{}, correct_seen{};
  long long frames = 0, seen = 0;
  std::vector<double> tip_mm, palm_mm, ms;
  ForEachFrame(
      source.get(), sensor.get(), a.max_frames,
      [&](const RgbdFrame& f, const std::vector<SensedHand>& hands) {
        ++frames;
        ms.push_back(sensor->timings().total);
        if (f.index >= static_cast<long long>(truth.size()) || truth[f.index].empty()) return;
        const TruthHand& t = truth[f.index].front();
        seen += t.all_visible ? 1 : 0;
        // The sensed hand nearest the true one (the operator's).
        const SensedHand* best = nullptr;
        for (const SensedHand& h : hands) {
          if ((h.palm.xyz - t.palm).norm() < 0.1 &&
              (best == nullptr || (h.palm.xyz - t.palm).norm() < (best->palm.xyz - t.palm).norm()))
            best = &h;
        }
        if (best == nullptr) return;
        palm_mm.push_back(1000 * (best->palm.xyz - t.palm).norm());
        int ok = 0;
        for (int k = 0; k < kNumFingers; ++k) {
          if (!best->tips[k]) continue;
          const double err = (best->tips[k]->xyz - t.tips[k]).norm();
          tip_mm.push_back(1000 * err);
          // The paper's criterion: within 10% of this fingertip's distance to the palm.
          if (err < 0.1 * (t.tips[k] - t.palm).norm()) ++ok;
        }
        for (int k = 0; k <= ok; ++k) {
          ++correct[k];
          if (t.all_visible) ++correct_seen[k];
        }
      });
  const double mean_ms =
      std::accumulate(ms.begin(), ms.end(), 0.0) / std::max<size_t>(1, ms.size());
  double var = 0;
  for (const double m : ms) var += (m - mean_ms) * (m - mean_ms);
  const double sd_ms = std::sqrt(var / std::max<size_t>(1, ms.size()));
  auto rate = [&](int k) { return frames > 0 ? 100.0 * correct[k] / frames : 0.0; };
  auto rate_seen = [&](int k) { return seen > 0 ? 100.0 * correct_seen[k] / seen : 0.0; };
  if (json) {
    nlohmann::ordered_json j = {{"input", a.input},
                                {"skin", a.skin},
                                {"frames", frames},
                                {"five", rate(5)},
                                {"four", rate(4)},
                                {"three", rate(3)},
                                {"tip_error_median_mm", Median(tip_mm)},
                                {"palm_error_median_mm", Median(palm_mm)},
                                {"ms_mean", mean_ms},
                                {"ms_sd", sd_ms}};
    std::printf("%s\n", j.dump().c_str());
  } else {
    std::printf(
        "%s (%s skin): %lld frames; correct with 5 / 4 / 3 fingers: %.1f%% / %.1f%% / %.1f%% "
        "(the %lld with every tip in view: %.1f%% / %.1f%% / %.1f%%); fingertip error median "
        "%.1f mm, palm %.1f mm; %.1f +/- %.1f ms a frame\n",
        a.input.c_str(), a.skin.c_str(), frames, rate(5), rate(4), rate(3), seen, rate_seen(5),
        rate_seen(4), rate_seen(3), Median(tip_mm), Median(palm_mm), mean_ms, sd_ms);
  }
  return kExitOk;
}

}  // namespace

Action AddRgbdCommand(CLI::App& app) {
  auto a = std::make_shared<RgbdArgs>();
  CLI::App* cmd = app.add_subcommand(
      "rgbd", "RGB-D hand sensing (Gil et al.): fingertips and palm per frame, and the robot");
  AddSensorOptions(cmd, a.get());
  cmd->add_option("--out", a->out, "one JSON line per frame (hands, fingertips, palm)");
  cmd->add_option("--robot", a->robots,
                  "drive a robot: barrett:DEVICE (BH8 serial line) or udp:[HOST:]PORT");
  cmd->add_option("--mapping", a->mapping, "human-to-robot mapping (YAML, fingertip mode)")
      ->capture_default_str();
  cmd->add_option("--baud", a->baud, "serial line speed")->capture_default_str();
  cmd->add_option("--mesh", a->mesh, "hand mesh (the fingers' proportions)")->capture_default_str();
  cmd->add_option(
      "--overlay", a->overlay,
      "write each frame with its hands drawn (palm, labelled fingertips) to this folder");
  return [a]() { return RunRgbd(*a); };
}

Action AddRgbdEvalCommand(CLI::App& app) {
  auto a = std::make_shared<RgbdArgs>();
  auto json = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand(
      "rgbd-eval", "RGB-D detection rates against a rendered clip's truth (handdb rgbd-clip)");
  AddSensorOptions(cmd, a.get());
  cmd->add_flag("--json", *json, "one JSON line instead of text");
  return [a, json]() { return RunRgbdEval(*a, *json); };
}

}  // namespace handpose::cli
