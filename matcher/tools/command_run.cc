// handmatch run --db DB.h5 --cam0 SRC --cam1 SRC [--background K | --bg0 IMG --bg1 IMG]
//               [--out FILE.jsonl|FILE.csv] [--show] ...
#include <opencv2/highgui.hpp>
#include <opencv2/imgproc.hpp>

#include <fmt/format.h>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <thread>

#include "commands.h"
#include "handpose/core/default_paths.h"
#include "handpose/core/error.h"
#include "handpose/core/image_io.h"
#include "handpose/matcher/barrett_serial_link.h"
#include "handpose/matcher/frame_source.h"
#include "handpose/matcher/placement.h"
#include "handpose/matcher/result_writer.h"
#include "handpose/matcher/udp_joint_stream.h"

namespace handpose::cli {
namespace {

struct RunArgs {
  std::string db, cam0, cam1, bg0, bg1, out = "-", masks;
  int background = -1;
  std::string mesh = DefaultMeshPath();
  std::string hand = "right";
  std::string placement = "auto";
  bool mirror0 = false, mirror1 = false;
  int threads = 1;
  bool show = false;
  long long max_frames = -1;
  EstimatorOptions options;
  std::string stage2 = "both";
  bool nearest = false, no_filter = false;
  std::vector<std::string> robots;
  std::string mapping = std::string(HANDPOSE_MODELS_DIR) + "/robots/bh8_fingertip.yaml";
  int baud = 9600;
  bool realtime = false;
};

// The robot side of a run: mapping, safety guard and the outputs it feeds.
struct RobotDrive {
  std::unique_ptr<HandToBarrett> mapper;
  std::unique_ptr<SafetyGuard> guard;
  std::vector<std::unique_ptr<RobotOutput>> outputs;
  std::vector<BarrettSerialLink*> links;
};

RobotDrive MakeRobotDrive(const RunArgs& a, const HandModel& model, Handedness hand) {
  RobotDrive drive;
  if (a.robots.empty()) return drive;
  const BarrettMapping mapping = BarrettMapping::Load(a.mapping);
  drive.mapper = std::make_unique<HandToBarrett>(mapping, model, hand);
  drive.guard = std::make_unique<SafetyGuard>(mapping);
  for (const std::string& spec : a.robots) {
    if (spec.rfind("barrett:", 0) == 0) {
      BarrettLinkOptions o;
      o.device = spec.substr(8);
      o.baud = a.baud;
      auto link = std::make_unique<BarrettSerialLink>(o);
      drive.links.push_back(link.get());
      drive.outputs.push_back(std::move(link));
    } else if (spec.rfind("udp:", 0) == 0) {
      drive.outputs.push_back(std::make_unique<UdpJointStream>(spec.substr(4)));
    } else {
      throw InputError("--robot",
                       fmt::format("'{}' is neither barrett:DEVICE nor udp:HOST:PORT", spec));
    }
  }
  return drive;
}

constexpr int kDefaultBackgroundFrames = 10;
constexpr int kPlacementFrames = 20;

}  // namespace

Action AddRunCommand(CLI::App& app) {
  auto a = std::make_shared<RunArgs>();
  CLI::App* cmd = app.add_subcommand("run", "estimate the hand pose from two camera streams");
  cmd->add_option("--db", a->db, "pose database (HDF5)")->required();
  cmd->add_option("--cam0", a->cam0,
                  "camera 0: video file, image pattern (%04d), device, or GStreamer pipeline")
      ->required();
  cmd->add_option("--cam1", a->cam1, "camera 1")->required();
  cmd->add_option("--background", a->background,
                  fmt::format("average the first K frames of each stream as the hand-free "
                              "background (default {} when no --bg0/--bg1)",
                              kDefaultBackgroundFrames));
  cmd->add_option("--bg0", a->bg0, "background image of camera 0");
  cmd->add_option("--bg1", a->bg1, "background image of camera 1");
  cmd->add_option("--out", a->out, "results: .jsonl, .csv, or - for standard output")
      ->capture_default_str();
  cmd->add_option("--mesh", a->mesh, "the database's mesh, for the joint positions")
      ->capture_default_str();
  cmd->add_option("--hand", a->hand, "the operator's hand")
      ->check(CLI::IsMember({"right", "left"}))
      ->capture_default_str();
  cmd->add_option(
         "--placement", a->placement,
         "auto: find which cameras are mirrored over the first frames; fixed: use --mirror0/1")
      ->check(CLI::IsMember({"auto", "fixed"}))
      ->capture_default_str();
  cmd->add_flag("--mirror0", a->mirror0, "camera 0 sees the back of the hand");
  cmd->add_flag("--mirror1", a->mirror1, "camera 1 sees the thumb side");
  cmd->add_option("--threads", a->threads, "1, or 2 to extract the cameras in parallel")
      ->check(CLI::Range(1, 2))
      ->capture_default_str();
  cmd->add_flag("--show", a->show, "show the frames, masks and estimate in a window");
  cmd->add_option("--masks", a->masks,
                  "write each frame pair's hand masks as DIR/mask_FRAME.png (to check extraction)");
  cmd->add_option("--max-frames", a->max_frames, "stop after this many frame pairs");
  cmd->add_option("--robot", a->robots,
                  "drive a robot: barrett:DEVICE (BH8 serial line) or udp:[HOST:]PORT (JSON "
                  "stream); repeatable");
  cmd->add_option("--mapping", a->mapping, "human-to-robot mapping (YAML)")->capture_default_str();
  cmd->add_option("--baud", a->baud, "serial baud rate (8N1)")->capture_default_str();
  cmd->add_flag("--realtime", a->realtime,
                "pace a recorded clip at its frame rate, as a camera would deliver it");
  SearchOptions& s = a->options.search;
  cmd->add_option("--k", s.k, "entries blended")->capture_default_str();
  cmd->add_option("--th-tall", s.thresholds[0], "stage-1 threshold on R_tall")
      ->capture_default_str();
  cmd->add_option("--th-topheavy", s.thresholds[1], "stage-1 threshold on R_topheavy")
      ->capture_default_str();
  cmd->add_option("--th-rightbiased", s.thresholds[2], "stage-1 threshold on R_rightbiased")
      ->capture_default_str();
  cmd->add_option("--min-candidates", s.min_candidates,
                  "widen the stage-1 thresholds until this many entries pass (1: the paper's rule)")
      ->capture_default_str();
  cmd->add_option("--widen-factor", s.widen_factor, "threshold growth per widening")
      ->capture_default_str();
  cmd->add_option("--stage2", a->stage2,
                  "cells compared in stage 2: both cameras, or the other camera (the paper)")
      ->check(CLI::IsMember({"both", "other"}))
      ->capture_default_str();
  cmd->add_flag("--nearest", a->nearest, "the best entry alone instead of a blend of the k best");
  cmd->add_option("--prior-weight", a->options.prior_weight,
                  "re-rank candidates towards the previous pose (0: off)")
      ->capture_default_str();
  cmd->add_flag("--no-filter", a->no_filter, "no temporal filter");
  cmd->add_option("--min-cutoff", a->options.filter.min_cutoff_hz,
                  "One Euro filter cut-off at rest, Hz")
      ->capture_default_str();
  cmd->add_option("--beta", a->options.filter.beta, "One Euro filter speed coefficient")
      ->capture_default_str();
  ExtractorOptions& x = a->options.extractor;
  cmd->add_option("--hue-threshold", x.hue_threshold, "background subtraction: hue difference")
      ->capture_default_str();
  cmd->add_option("--saturation-threshold", x.saturation_threshold, "saturation difference")
      ->capture_default_str();
  cmd->add_option("--value-threshold", x.value_threshold, "brightness difference")
      ->capture_default_str();
  cmd->add_option("--opening", x.opening_size, "opening kernel size, pixels")
      ->capture_default_str();
  return [a]() {
    EstimatorOptions options = a->options;
    options.search.cells =
        a->stage2 == "both" ? Stage2Cells::kBothCameras : Stage2Cells::kOtherCamera;
    options.blend = !a->nearest;
    options.filter.enabled = !a->no_filter;
    const bool left = a->hand == "left";
    options.mirror = {a->mirror0 != left, a->mirror1 != left};

    const PoseDatabase db = PoseDatabase::Open(a->db);
    const HandModel model =
        HandModel::Load(a->mesh, HandShape::FromJson(db.header().hand_shape, a->db));
    if (model.mesh_digest() != db.header().mesh_digest) {
      throw InputError(a->db, fmt::format("built from mesh {}, but {} is {}; pass --mesh",
                                          db.header().mesh_digest, a->mesh, model.mesh_digest()));
    }
    FrameSource source0(a->cam0), source1(a->cam1);
    if (source0.size() != source1.size()) {
      throw InputError(
          a->cam1, fmt::format("frames are {}x{}, camera 0's are {}x{}", source1.size().width,
                               source1.size().height, source0.size().width, source0.size().height));
    }
    std::array<BackgroundModel, 2> background;
    if (!a->bg0.empty() || !a->bg1.empty()) {
      if (a->bg0.empty() || a->bg1.empty()) throw InputError("--bg0/--bg1", "give both or neither");
      const std::string paths[2] = {a->bg0, a->bg1};
      for (int cam = 0; cam < 2; ++cam) {
        const cv::Mat bg = ReadImage(paths[cam], cv::IMREAD_COLOR);
        if (bg.size() != source0.size()) {
          throw InputError(paths[cam], "the background is not the size of the camera frames");
        }
        background[cam].Add(bg);
      }
    } else {
      const int k = a->background >= 0 ? a->background : kDefaultBackgroundFrames;
      FrameSource* sources[2] = {&source0, &source1};
      cv::Mat frame;
      for (int cam = 0; cam < 2; ++cam) {
        for (int i = 0; i < k && sources[cam]->Read(&frame); ++i) {
          if (!frame.empty() && frame.size() == source0.size()) background[cam].Add(frame);
        }
        if (background[cam].empty()) {
          throw InputError(sources[cam]->spec(), "no frames left for the background model");
        }
      }
    }
    if (a->show && std::getenv("DISPLAY") == nullptr) {
      std::fprintf(stderr, "handmatch: --show needs a display (DISPLAY is not set); not showing\n");
      a->show = false;
    }

    RobotDrive robot = MakeRobotDrive(*a, model, left ? Handedness::kLeft : Handedness::kRight);
    PoseEstimator estimator(db, options);
    ResultWriter writer(a->out);
    const double fps = source0.fps();
    const auto now = [] { return std::chrono::steady_clock::now(); };

    // Frames are numbered as in the streams, background frames included.
    const long long first_frame = source0.frames_read();
    // Read pairs until either stream ends; buffer the first ones to find the placement.
    std::vector<std::array<cv::Mat, 2>> pending;
    bool ended = false;
    const auto read_pair = [&](std::array<cv::Mat, 2>* pair) {
      const bool ok0 = source0.Read(&(*pair)[0]);
      const bool ok1 = source1.Read(&(*pair)[1]);
      if (ok0 && ok1) return true;
      if (ok0 != ok1) {
        std::fprintf(stderr, "handmatch: %s ended after %d frames, %s goes on; stopping\n",
                     (ok0 ? source1 : source0).spec().c_str(),
                     (ok0 ? source1 : source0).frames_read(),
                     (ok0 ? source0 : source1).spec().c_str());
      }
      ended = true;
      return false;
    };
    if (a->placement == "auto" && !a->mirror0 && !a->mirror1) {
      std::vector<std::array<cv::Mat, 2>> masks;
      std::array<cv::Mat, 2> pair;
      while (static_cast<int>(pending.size()) < kPlacementFrames && read_pair(&pair)) {
        pending.push_back({pair[0].clone(), pair[1].clone()});
        if (pair[0].empty() || pair[1].empty() || pair[0].size() != source0.size() ||
            pair[1].size() != source0.size()) {
          continue;
        }
        std::array<cv::Mat, 2> m;
        estimator.Masks(pending.back(), background, &m);
        masks.push_back({m[0].clone(), m[1].clone()});
      }
      const Placement p = DetectPlacement(&estimator, masks);
      std::fprintf(stderr,
                   "handmatch: placement from %d frames: %s (mean match distance %.1f; others %.1f "
                   "%.1f %.1f %.1f)\n",
                   p.frames, DescribePlacement(p.mirror).c_str(),
                   p.mean_distance[p.mirror[0] + 2 * p.mirror[1]], p.mean_distance[0],
                   p.mean_distance[1], p.mean_distance[2], p.mean_distance[3]);
    } else {
      std::fprintf(stderr, "handmatch: placement: %s\n", DescribePlacement(options.mirror).c_str());
    }

    long long frame_index = first_frame, with_hand = 0;
    double total_us = 0;
    StageTimes sum;
    size_t next_pending = 0;
    std::array<cv::Mat, 2> pair;
    const auto run_start = now();
    while (a->max_frames < 0 || frame_index - first_frame < a->max_frames) {
      if (a->realtime) {
        std::this_thread::sleep_until(
            run_start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                            std::chrono::duration<double>((frame_index - first_frame) / fps)));
      }
      if (next_pending < pending.size()) {
        pair = pending[next_pending++];
      } else if (ended || !read_pair(&pair)) {
        break;
      }
      FrameRecord record;
      record.frame = frame_index;
      record.time_s = frame_index / fps;
      Estimate e;
      if (pair[0].empty() || pair[1].empty()) {
        record.note = "empty frame";
      } else if (pair[0].size() != source0.size() || pair[1].size() != source0.size()) {
        record.note = "frame size changed";
      } else {
        const auto t0 = now();
        e = estimator.FromFrames(pair, background, record.time_s, a->threads == 2);
        record.latency_us = std::chrono::duration<double, std::micro>(now() - t0).count();
        total_us += record.latency_us;
        sum.extraction_us += e.times.extraction_us;
        sum.features_us += e.times.features_us;
        sum.search_us += e.times.search_us;
        sum.filter_us += e.times.filter_us;
        if (e.hand) {
          record.joints =
              model.JointPositions(e.pose, left ? Handedness::kLeft : Handedness::kRight);
          ++with_hand;
        } else {
          record.note = "no hand";
        }
      }
      record.estimate = &e;
      RobotFrame robot_frame;
      if (robot.guard) {
        robot_frame.frame = frame_index;
        robot_frame.time_s = record.time_s;
        robot_frame.hand = e.hand;
        robot_frame.confidence = e.confidence;
        robot_frame.pose = e.pose;
        if (e.hand) robot_frame.mapped = robot.mapper->Map(e.pose, record.joints);
        for (BarrettSerialLink* link : robot.links) {
          MotorCounts actual;
          if (link->TakeReconnected(&actual)) robot.guard->Reset(actual);
        }
        robot_frame.command =
            robot.guard->Step(record.time_s, e.hand, e.confidence, robot_frame.mapped.counts);
        robot_frame.wall_s =
            std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch())
                .count();
        for (auto& output : robot.outputs) output->Publish(robot_frame);
        record.robot = &robot_frame;
      }
      writer.Write(record);
      if (!a->masks.empty() && record.note != "empty frame" &&
          record.note != "frame size changed") {
        std::array<cv::Mat, 2> m;
        estimator.Masks(pair, background, &m);
        cv::Mat both;
        cv::hconcat(m[0], m[1], both);
        WriteImage(fmt::format("{}/mask_{:06d}.png", a->masks, frame_index), both);
      }
      if (a->show) {
        cv::Mat view;
        cv::hconcat(pair[0], pair[1], view);
        cv::putText(view,
                    e.hand ? fmt::format("frame {} camera {} conf {:.2f}", frame_index, e.camera,
                                         e.confidence)
                           : fmt::format("frame {} no hand", frame_index),
                    {5, 15}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 255, 255}, 1);
        cv::imshow("handmatch", view);
        cv::waitKey(1);
      }
      ++frame_index;
    }
    const long long pairs = frame_index - first_frame;
    const double n = std::max<long long>(pairs, 1);
    std::fprintf(stderr,
                 "handmatch: %lld frame pairs, hand found in %lld (%.1f%%); %.0f frame pairs/s "
                 "(mean %.0f us: extraction %.0f, features %.0f, search %.0f, filter %.0f)\n",
                 pairs, with_hand, 100.0 * with_hand / n, total_us > 0 ? 1e6 * n / total_us : 0.0,
                 total_us / n, sum.extraction_us / n, sum.features_us / n, sum.search_us / n,
                 sum.filter_us / n);
    bool robots_ok = true;
    for (const auto& output : robot.outputs) {
      std::fprintf(stderr, "handmatch: %s\n", output->Summary().c_str());
      robots_ok = robots_ok && output->ok();
    }
    // The estimate is complete, but a robot asked for was never reached.
    return robots_ok ? 0 : 2;
  };
}

}  // namespace handpose::cli
