// handmatch run --db DB.h5 --cam0 SRC --cam1 SRC [--background K | --bg0 IMG --bg1 IMG]
//               [--out FILE.jsonl|FILE.csv] [--robot ...] [--show] [--record VIEW.avi] ...
#include <sys/resource.h>

#include <fmt/format.h>
#include <future>
#include <memory>

#include "commands.h"
#include "handpose/core/default_paths.h"
#include "handpose/core/error.h"
#include "handpose/core/image_io.h"
#include "handpose/core/log.h"
#include "handpose/matcher/pipeline.h"
#include "handpose/matcher/placement.h"
#include "handpose/matcher/result_writer.h"
#include "handpose/matcher/robot_sink.h"
#include "stop_signals.h"
#include "view_sink.h"

namespace handpose::cli {
namespace {

struct RunArgs {
  std::string db, cam0, cam1, bg0, bg1, out = "-", masks, cameras;
  int background = -1;
  std::string mesh = DefaultMeshPath();
  std::string hand = "right";
  std::string placement = "auto";
  bool mirror0 = false, mirror1 = false;
  int threads = 1;
  bool show = false;
  std::string record;
  OperatorViewOptions view;
  long long max_frames = -1;
  double fps = 0;
  std::string camera_size;  // WxH
  double camera_fps = 0;
  bool lock_exposure = false;
  bool no_verify = false;
  bool arm = false;
  ArmOptions arm_options;
  EstimatorOptions options;
  std::string stage2 = "both";
  bool nearest = false, no_filter = false;
  std::vector<std::string> robots;
  std::string mapping = DefaultMappingPath();
  int baud = 9600;
  bool realtime = false;
};

constexpr int kDefaultBackgroundFrames = 10;

EstimatorOptions EstimatorOptionsOf(const RunArgs& a) {
  EstimatorOptions o = a.options;
  o.search.cells = a.stage2 == "both" ? Stage2Cells::kBothCameras : Stage2Cells::kOtherCamera;
  o.refine.mesh_path = a.mesh;
  o.blend = !a.nearest;
  o.filter.enabled = !a.no_filter;
  o.mirror = CameraFlips({a.mirror0, a.mirror1}, ParseHandedness(a.hand, "--hand"));
  return o;
}

// "640x480"; throws InputError.
cv::Size ParseCameraSize(const std::string& text) {
  const std::optional<cv::Size> size = ParseWxH(text);
  if (!size || size->width < 1 || size->height < 1) {
    throw InputError("--camera-size", fmt::format("'{}' is not WIDTHxHEIGHT, e.g. 640x480", text));
  }
  return *size;
}

CameraSourceOptions SourceOptionsOf(const RunArgs& a, const PoseDatabase& db) {
  CameraSourceOptions o;
  o.frames.fps = a.fps;
  if (!a.camera_size.empty()) o.frames.camera_size = ParseCameraSize(a.camera_size);
  o.frames.camera_fps = a.camera_fps;
  o.frames.lock_exposure = a.lock_exposure;
  // Work at the database's image size at most: bounded time and memory per
  // frame, and the features at the scale the database was rendered at.
  o.frames.max_size = {db.header().image_width, db.header().image_height};
  o.background_frames = a.background > 0 ? a.background : kDefaultBackgroundFrames;
  o.bg0 = a.bg0;
  o.bg1 = a.bg1;
  o.realtime = a.realtime;
  o.cameras_rig = a.cameras;
  return o;
}

int Run(const RunArgs& a) {
  // First: a Ctrl-C during the start-up (the database check, the background,
  // the placement) then ends the run as soon as it starts, with its summary,
  // rather than being lost (a background job inherits SIGINT ignored) or
  // killing it.
  InstallStopSignals();
  InstallBackgroundSignal();
  EstimatorOptions options = EstimatorOptionsOf(a);
  options.Check();
  const Handedness hand = ParseHandedness(a.hand, "--hand");
  if (a.show) RequireDisplay();
  a.view.Check();
  if (!a.record.empty()) CheckVideoPath(a.record);
  if (a.arm) {
    a.arm_options.Check();
    if (a.cameras.empty())
      throw InputError("--arm", "the arm pose needs the cameras' calibration: --cameras RIG.yaml");
  }
  // The structure is checked now; the checksums and values (a full read) on
  // another thread while the mesh loads and the background is taken, and
  // waited for before anything is written or sent.
  const PoseDatabase db =
      PoseDatabase::Open(a.db, PoseDatabase::Access::kMapOrRead, PoseDatabase::Content::kLater);
  std::future<void> content_check;
  if (!a.no_verify) content_check = std::async(std::launch::async, [&db] { db.CheckContent(); });
  const HandModel model = LoadDatabaseHand(db.header(), a.mesh, db.path());
  CameraStereoSource source(a.cam0, a.cam1, SourceOptionsOf(a, db));
  std::unique_ptr<RobotSink> robot;
  if (!a.robots.empty())
    robot = std::make_unique<RobotSink>(RobotSinkOptions{a.robots, a.mapping, a.baud}, model, hand);
  ResultWriter writer(a.out, a.arm);
  std::unique_ptr<ArmEstimator> arm;
  if (a.arm) {
    arm = std::make_unique<ArmEstimator>(CameraRig::Load(a.cameras), source.size(), a.arm_options);
  }
  std::unique_ptr<MaskWriter> masks;
  if (!a.masks.empty()) masks = std::make_unique<MaskWriter>(a.masks);
  if (content_check.valid()) content_check.get();
  // Everything is set up: a bad input was the only line; now say what runs.
  for (int cam = 0; cam < 2; ++cam) LogInfo("{}", source.Describe(cam));
  if (a.placement == "auto" && !a.mirror0 && !a.mirror1) {
    const Placement p =
        DetectPlacement(db, options, source.Peek(kPlacementFrames), source.background());
    options.mirror = p.mirror;
    LogInfo("{}", DescribeDetectedPlacement(p));
  } else {
    LogInfo("placement: {}", DescribePlacement(options.mirror));
  }
  PoseEstimator estimator(db, options);
  PipelineOptions pipeline_options;
  pipeline_options.max_frames = a.max_frames;
  pipeline_options.parallel = a.threads == 2;
  pipeline_options.hand = hand;
  Pipeline pipeline(&source, &estimator, model, pipeline_options);
  pipeline.SetArmEstimator(arm.get());
  if (robot) pipeline.AddSink(robot.get());  // first: the writer records what was sent
  pipeline.AddSink(&writer);
  if (masks) pipeline.AddSink(masks.get());
  std::unique_ptr<OperatorView> view;
  std::unique_ptr<ViewSink> viewer;
  if (a.show || !a.record.empty()) {
    view = std::make_unique<OperatorView>(
        a.view, model, CameraRig::Parse(db.header().rig, db.path() + " (rig attribute)"),
        options.mirror);
    ViewSinkOptions v{a.show, a.record, source.stream(0).fps(), &g_stop_signals,
                      &g_background_requests};
    viewer = std::make_unique<ViewSink>(v, view.get());
    pipeline.AddSink(viewer.get());
  }
  const PipelineSummary s = pipeline.Run(&g_stop_signals, &g_background_requests);
  const double n = std::max<long long>(s.frames, 1);
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  LogInfo(
      "{} frame pairs{}, hand found in {} ({:.1f}%); {:.0f} frame pairs/s (mean {:.0f} us: "
      "extraction {:.0f}, features {:.0f}, search {:.0f}, refine {:.0f}, filter {:.0f}); peak "
      "memory {:.0f} MB",
      s.frames, s.interrupted ? " (stopped)" : "", s.with_hand, 100.0 * s.with_hand / n,
      s.pairs_per_second(), s.latency_us / n, s.stages.extraction_us / n, s.stages.features_us / n,
      s.stages.search_us / n, s.stages.refine_us / n, s.stages.filter_us / n,
      usage.ru_maxrss / 1024.0);
  if (arm) {
    LogInfo("arm pose in {} frame pairs ({:.1f}%), mean {:.0f} us", s.with_arm,
            100.0 * s.with_arm / n, s.arm_us / n);
  }
  if (const std::string capture = source.CaptureSummary(); !capture.empty()) {
    LogInfo("{}", capture);
  }
  if (!robot) return kExitOk;
  for (const std::string& line : robot->Summaries()) LogInfo("{}", line);
  // The estimate is complete, but a robot asked for was never reached.
  return robot->ok() ? kExitOk : kExitRobotUnreachable;
}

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
                              kDefaultBackgroundFrames))
      ->check(CLI::Range(1, 10000));
  cmd->add_option("--bg0", a->bg0, "background image of camera 0");
  cmd->add_option("--bg1", a->bg1, "background image of camera 1");
  cmd->add_option("--cameras", a->cameras,
                  "the cameras' calibration (handmatch calibrate): frames are undistorted");
  cmd->add_flag("--arm", a->arm,
                "the arm pose too (paper section 3.4): wrist, elbow and their vectors in the "
                "rig frame, and the hand's placement; needs --cameras");
  cmd->add_option("--forearm-length", a->arm_options.forearm_length,
                  "the operator's forearm, wrist to elbow, metres (measured in advance)")
      ->capture_default_str();
  cmd->add_option("--wrist-offset", a->arm_options.wrist_offset,
                  "the wrist joint past the arm's narrowest section, as a share of the forearm "
                  "length (0: the paper's rule)")
      ->capture_default_str();
  cmd->add_option("--fps", a->fps,
                  fmt::format("frame rate of sources without one (image sequences: default {}); "
                              "overrides a video's",
                              FrameSourceOptions::kDefaultSequenceFps))
      ->check(CLI::Range(0.001, 10000.0));
  cmd->add_option("--camera-size", a->camera_size,
                  "V4L2 cameras: ask for this capture size, WIDTHxHEIGHT (frames are still scaled "
                  "to the database's size)");
  cmd->add_option("--camera-fps", a->camera_fps, "V4L2 cameras: ask for this frame rate");
  cmd->add_flag("--lock-exposure", a->lock_exposure,
                "V4L2 cameras: auto exposure and white balance off, at the values reached");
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
  cmd->add_option("--threads", a->threads,
                  "1, or 2: the cameras extracted in parallel, the fit's trials two at a time")
      ->check(CLI::Range(1, 2))
      ->capture_default_str();
  cmd->add_flag("--show", a->show,
                "a window with both frames, the masks' outlines, the estimated hand, the angles "
                "and the robot (keys: q quit, p pause, b take the background afresh)");
  cmd->add_option("--record", a->record,
                  "write the --show picture to a video (.avi or .mp4), with or without a window");
  cmd->add_option("--view-scale", a->view.scale,
                  "the picture's camera panels, x the database's size")
      ->capture_default_str();
  cmd->add_option("--masks", a->masks,
                  "write each frame pair's hand masks as DIR/mask_FRAME.png (to check extraction)");
  cmd->add_option("--max-frames", a->max_frames, "stop after this many frame pairs");
  cmd->add_flag("--no-verify", a->no_verify,
                "skip the check of the database's checksums and values at start-up");
  cmd->add_option("--robot", a->robots,
                  "drive a robot: barrett:DEVICE (BH8 serial line) or udp:[HOST:]PORT (JSON "
                  "stream); repeatable");
  cmd->add_option("--mapping", a->mapping, "human-to-robot mapping (YAML)")->capture_default_str();
  cmd->add_option("--baud", a->baud, "serial baud rate (8N1)")->capture_default_str();
  cmd->add_flag("--realtime", a->realtime,
                "pace a recorded clip at its frame rate, as a camera would deliver it");
  EstimatorOptions& o = a->options;
  cmd->add_option("--min-confidence", o.min_confidence, "below this an estimate is 'no hand'")
      ->capture_default_str();
  cmd->add_option("--min-views", o.min_views, "views that must show a plausible hand (1 or 2)")
      ->capture_default_str();
  cmd->add_flag("!--no-gates", o.plausibility.enabled,
                "take any mask as a hand (no plausibility gates)");
  SearchOptions& s = o.search;
  AddSearchOptions(cmd, &s);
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
  cmd->add_flag("--no-filter", a->no_filter, "no temporal filter");
  AddResultOptions(cmd, &o);
  AddTimeOptions(cmd, &o);
  AddRefineOptions(cmd, &o.refine);
  AddExtractorOptions(cmd, &o.extractor);
  return [a]() { return Run(*a); };
}

}  // namespace handpose::cli
