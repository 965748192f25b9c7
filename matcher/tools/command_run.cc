// handmatch run --db DB.h5 --cam0 SRC --cam1 SRC [--background K | --bg0 IMG --bg1 IMG]
//               [--out FILE.jsonl|FILE.csv] [--robot ...] [--show] ...
#include <dlfcn.h>
#include <sys/resource.h>
#include <unistd.h>

#include <opencv2/highgui.hpp>
#include <opencv2/imgproc.hpp>

#include <fmt/format.h>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <future>
#include <memory>
#include <thread>

#include "commands.h"
#include "handpose/core/default_paths.h"
#include "handpose/core/error.h"
#include "handpose/core/image_io.h"
#include "handpose/matcher/frame_source.h"
#include "handpose/matcher/placement.h"
#include "handpose/matcher/result_writer.h"
#include "handpose/robot/barrett_serial_link.h"
#include "handpose/robot/udp_joint_stream.h"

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
  double fps = 0;
  bool no_verify = false;
  EstimatorOptions options;
  std::string stage2 = "both";
  bool nearest = false, no_filter = false;
  std::vector<std::string> robots;
  std::string mapping = ModelsDir() + "/robots/bh8_fingertip.yaml";
  int baud = 9600;
  bool realtime = false;
};

constexpr int kDefaultBackgroundFrames = 10;
constexpr int kPlacementFrames = 20;
constexpr long long kUnchangedCheckFrames = 30;  // how often the database file is checked

// SIGINT/SIGTERM: the first stops the loop after the frame in hand (the line
// is finished, the summary printed, exit 0); a second one exits at once.
std::atomic<int> g_signals{0};
extern "C" void OnStopSignal(int) {
  if (g_signals.fetch_add(1) >= 1) _exit(kExitInterrupted);
}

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

// A window needs a display the GUI library can reach; without one OpenCV's Qt
// backend aborts. Checked with libX11 itself (loaded only for this).
void RequireDisplay() {
  if (const char* qpa = std::getenv("QT_QPA_PLATFORM"); qpa != nullptr && *qpa != '\0') return;
  const char* display = std::getenv("DISPLAY");
  if (display == nullptr || *display == '\0') {
    throw EnvironmentError("--show", "no display: DISPLAY is not set");
  }
  void* x11 = dlopen("libX11.so.6", RTLD_NOW | RTLD_LOCAL);
  if (x11 == nullptr) throw EnvironmentError("--show", "libX11 is not installed");
  using Open = void* (*)(const char*);
  using Close = int (*)(void*);
  const auto open = reinterpret_cast<Open>(dlsym(x11, "XOpenDisplay"));
  const auto close = reinterpret_cast<Close>(dlsym(x11, "XCloseDisplay"));
  void* connection = open != nullptr ? open(display) : nullptr;
  if (connection != nullptr && close != nullptr) close(connection);
  if (connection == nullptr) {
    throw EnvironmentError("--show", fmt::format("cannot reach the display '{}'", display));
  }
}

// Everything a run holds, from the options to the end-of-run summary.
class RunSession {
 public:
  explicit RunSession(RunArgs args) : a_(std::move(args)) {}
  int Run();

 private:
  void OpenDatabase();
  void OpenSources();
  void ReportSources() const;
  void TakeBackground();
  bool ReadStreams(std::array<cv::Mat, 2>* pair, double* time_s);
  bool NextPair(std::array<cv::Mat, 2>* pair, double* time_s);  // the placement's frames first
  void FindPlacement(PoseEstimator* estimator);
  void Loop(PoseEstimator* estimator, RobotDrive* robot, ResultWriter* writer);
  void DriveRobot(const Estimate& e, FrameRecord* record, RobotDrive* robot, RobotFrame* out);
  void Show(const std::array<cv::Mat, 2>& pair, const Estimate& e, long long frame);
  int Summary(const RobotDrive& robot) const;

  RunArgs a_;
  EstimatorOptions options_;
  bool left_ = false;
  std::unique_ptr<PoseDatabase> db_;
  std::future<void> content_check_;
  std::unique_ptr<HandModel> model_;
  std::array<std::unique_ptr<FrameSource>, 2> sources_;
  std::array<BackgroundModel, 2> background_;
  std::vector<std::pair<std::array<cv::Mat, 2>, double>> pending_;  // read for the placement
  size_t next_pending_ = 0;
  bool ended_ = false;
  long long first_frame_ = 0, frames_ = 0, with_hand_ = 0;
  double total_us_ = 0;
  StageTimes sum_;
  bool interrupted_ = false;
};

void RunSession::OpenDatabase() {
  // The structure is checked now; the checksums and values (a full read) on
  // another thread while the mesh loads and the background is taken, and
  // waited for before anything is written or sent.
  db_ = std::make_unique<PoseDatabase>(
      PoseDatabase::Open(a_.db, PoseDatabase::Access::kMapOrRead, PoseDatabase::Content::kLater));
  if (!a_.no_verify) {
    content_check_ = std::async(std::launch::async, [db = db_.get()] { db->CheckContent(); });
  }
  if (db_->header().feature_params != FeatureOptions{}.ToJson()) {
    throw InputError(a_.db, "built with other feature parameters than this program's; rebuild it");
  }
  model_ = std::make_unique<HandModel>(
      HandModel::Load(a_.mesh, HandShape::FromJson(db_->header().hand_shape, a_.db)));
  if (model_->mesh_digest() != db_->header().mesh_digest) {
    throw InputError(a_.db, fmt::format("built from mesh {}, but {} is {}; pass --mesh",
                                        db_->header().mesh_digest, a_.mesh, model_->mesh_digest()));
  }
}

void RunSession::OpenSources() {
  FrameSourceOptions o;
  o.fps = a_.fps;
  // Work at the database's image size at most: bounded time and memory per
  // frame, and the features at the scale the database was rendered at.
  o.max_size = {db_->header().image_width, db_->header().image_height};
  sources_[0] = std::make_unique<FrameSource>(a_.cam0, o);
  sources_[1] = std::make_unique<FrameSource>(a_.cam1, o);
  const FrameSource &s0 = *sources_[0], &s1 = *sources_[1];
  if (s0.size() != s1.size()) {
    throw InputError(a_.cam1, fmt::format("frames are {}x{}, camera 0's are {}x{}",
                                          s1.native_size().width, s1.native_size().height,
                                          s0.native_size().width, s0.native_size().height));
  }
}

void RunSession::ReportSources() const {
  for (const auto& s : sources_) {
    std::fprintf(stderr, "handmatch: %s: %dx%d%s, %s at %.4g fps (%s)\n", s->spec().c_str(),
                 s->native_size().width, s->native_size().height,
                 s->size() != s->native_size()
                     ? fmt::format(" scaled to {}x{}", s->size().width, s->size().height).c_str()
                     : "",
                 s->live() ? "live" : "timed", s->fps(), s->fps_source().c_str());
  }
}

void RunSession::TakeBackground() {
  if (!a_.bg0.empty() || !a_.bg1.empty()) {
    if (a_.bg0.empty() || a_.bg1.empty()) throw InputError("--bg0/--bg1", "give both or neither");
    const std::string paths[2] = {a_.bg0, a_.bg1};
    for (int cam = 0; cam < 2; ++cam) {
      cv::Mat bg = ReadBgrImage(paths[cam]);
      FitWithin(sources_[cam]->size(), &bg);
      if (bg.size() != sources_[cam]->size()) {
        throw InputError(paths[cam], fmt::format("the background is {}x{}, the camera frames {}x{}",
                                                 bg.cols, bg.rows, sources_[cam]->size().width,
                                                 sources_[cam]->size().height));
      }
      background_[cam].Add(bg);
    }
    return;
  }
  const int k = a_.background >= 0 ? a_.background : kDefaultBackgroundFrames;
  for (int cam = 0; cam < 2; ++cam) {
    FrameSource& s = *sources_[cam];
    cv::Mat frame;
    int taken = 0;
    for (int i = 0; i < k; ++i) {
      if (!s.Read(&frame)) {
        throw InputError(s.spec(), fmt::format("the stream has only {} frames: --background {} "
                                               "leaves none to estimate",
                                               s.frames_read(), k));
      }
      if (!frame.empty() && frame.size() == s.size()) background_[cam].Add(frame), ++taken;
    }
    if (taken == 0) throw InputError(s.spec(), "no readable frame for the background model");
  }
}

bool RunSession::NextPair(std::array<cv::Mat, 2>* pair, double* time_s) {
  if (next_pending_ < pending_.size()) {
    *pair = pending_[next_pending_].first;
    *time_s = pending_[next_pending_++].second;
    return true;
  }
  return ReadStreams(pair, time_s);
}

bool RunSession::ReadStreams(std::array<cv::Mat, 2>* pair, double* time_s) {
  if (ended_) return false;
  double t1 = 0;
  const bool ok0 = sources_[0]->Read(&(*pair)[0], time_s);
  const bool ok1 = sources_[1]->Read(&(*pair)[1], &t1);
  if (ok0 && ok1) return true;
  ended_ = true;
  for (int cam = 0; cam < 2; ++cam) {
    const FrameSource& s = *sources_[cam];
    const bool ok = cam == 0 ? ok0 : ok1;
    if (!ok && !s.end_reason().empty()) {
      std::fprintf(stderr, "handmatch: %s: %s\n", s.spec().c_str(), s.end_reason().c_str());
    }
  }
  if (ok0 != ok1) {
    const FrameSource& done = *sources_[ok0 ? 1 : 0];
    std::fprintf(stderr, "handmatch: %s ended after %d frames, %s goes on; stopping\n",
                 done.spec().c_str(), done.frames_read(), sources_[ok0 ? 0 : 1]->spec().c_str());
  }
  return false;
}

void RunSession::FindPlacement(PoseEstimator* estimator) {
  if (a_.placement != "auto" || a_.mirror0 || a_.mirror1) {
    std::fprintf(stderr, "handmatch: placement: %s\n", DescribePlacement(options_.mirror).c_str());
    return;
  }
  std::vector<std::array<cv::Mat, 2>> masks;
  std::array<cv::Mat, 2> pair;
  double t = 0;
  while (static_cast<int>(pending_.size()) < kPlacementFrames && ReadStreams(&pair, &t)) {
    pending_.push_back({{pair[0].clone(), pair[1].clone()}, t});
    if (pair[0].empty() || pair[1].empty()) continue;
    std::array<cv::Mat, 2> m;
    estimator->Masks(pending_.back().first, background_, &m);
    masks.push_back({m[0].clone(), m[1].clone()});
  }
  const Placement p = DetectPlacement(estimator, masks);
  std::fprintf(stderr,
               "handmatch: placement from %d frames: %s (mean match distance %.1f; others %.1f "
               "%.1f %.1f %.1f)\n",
               p.frames, DescribePlacement(p.mirror).c_str(),
               p.mean_distance[p.mirror[0] + 2 * p.mirror[1]], p.mean_distance[0],
               p.mean_distance[1], p.mean_distance[2], p.mean_distance[3]);
}

void RunSession::DriveRobot(const Estimate& e, FrameRecord* record, RobotDrive* robot,
                            RobotFrame* out) {
  out->frame = record->frame;
  out->time_s = record->time_s;
  out->hand = e.hand;
  out->confidence = e.confidence;
  out->pose = e.pose;
  if (e.hand) out->mapped = robot->mapper->Map(e.pose, record->joints);
  for (BarrettSerialLink* link : robot->links) {
    MotorCounts actual;
    if (link->TakeReconnected(&actual)) robot->guard->Reset(actual);
  }
  out->command = robot->guard->Step(record->time_s, e.hand, e.confidence, out->mapped.counts);
  out->wall_s =
      std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  for (auto& output : robot->outputs) output->Publish(*out);
  record->robot = out;
}

void RunSession::Show(const std::array<cv::Mat, 2>& pair, const Estimate& e, long long frame) {
  cv::Mat view;
  cv::hconcat(pair[0], pair[1], view);
  cv::putText(view,
              e.hand ? fmt::format("frame {} camera {} conf {:.2f}", frame, e.camera, e.confidence)
                     : fmt::format("frame {} no hand", frame),
              {5, 15}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 255, 255}, 1);
  cv::imshow("handmatch", view);
  cv::waitKey(1);
}

void RunSession::Loop(PoseEstimator* estimator, RobotDrive* robot, ResultWriter* writer) {
  const Handedness hand = left_ ? Handedness::kLeft : Handedness::kRight;
  const auto now = [] { return std::chrono::steady_clock::now(); };
  std::array<cv::Mat, 2> pair;
  double time_s = 0;
  // Frames are numbered as in the streams, background frames included.
  long long frame = first_frame_;
  const auto run_start = now();
  double first_time = -1;
  while (a_.max_frames < 0 || frame - first_frame_ < a_.max_frames) {
    if (g_signals.load() > 0) {
      interrupted_ = true;
      break;
    }
    if (!NextPair(&pair, &time_s)) break;
    if (first_time < 0) first_time = time_s;
    if (a_.realtime && !sources_[0]->live()) {
      std::this_thread::sleep_until(run_start +
                                    std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                        std::chrono::duration<double>(time_s - first_time)));
    }
    FrameRecord record;
    record.frame = frame;
    record.time_s = time_s;
    Estimate e;
    const bool usable = !pair[0].empty() && !pair[1].empty() &&
                        pair[0].size() == sources_[0]->size() &&
                        pair[1].size() == sources_[1]->size();
    if (!usable) {
      e.note = pair[0].empty() || pair[1].empty() ? "a frame could not be decoded"
                                                  : "the frame size changed";
    } else {
      const auto t0 = now();
      e = estimator->FromFrames(pair, background_, time_s, a_.threads == 2);
      record.latency_us = std::chrono::duration<double, std::micro>(now() - t0).count();
      total_us_ += record.latency_us;
      sum_.extraction_us += e.times.extraction_us;
      sum_.features_us += e.times.features_us;
      sum_.search_us += e.times.search_us;
      sum_.filter_us += e.times.filter_us;
      if (e.hand) {
        record.joints = model_->JointPositions(e.pose, hand);
        for (const auto& j : record.joints) {
          if (!j.allFinite()) {
            e.hand = false;
            e.outcome = Outcome::kNotFinite;
            e.note = "the joint positions are not finite";
          }
        }
      }
      with_hand_ += e.hand;
    }
    record.note = e.note;
    record.estimate = &e;
    if (frame % kUnchangedCheckFrames == 0 && !db_->Unchanged()) {
      throw InputError(a_.db,
                       "the database file was rewritten while in use; replace a database "
                       "by renaming a new file over it, never in place");
    }
    RobotFrame robot_frame;
    if (robot->guard) DriveRobot(e, &record, robot, &robot_frame);
    writer->Write(record);
    if (!a_.masks.empty() && usable) {
      cv::Mat both;
      cv::hconcat(estimator->last_masks()[0], estimator->last_masks()[1], both);
      WriteImage(fmt::format("{}/mask_{:06d}.png", a_.masks, frame), both);
    }
    if (a_.show && usable) Show(pair, e, frame);
    ++frame;
  }
  frames_ = frame - first_frame_;
}

int RunSession::Summary(const RobotDrive& robot) const {
  const double n = std::max<long long>(frames_, 1);
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  std::fprintf(stderr,
               "handmatch: %lld frame pairs%s, hand found in %lld (%.1f%%); %.0f frame pairs/s "
               "(mean %.0f us: extraction %.0f, features %.0f, search %.0f, filter %.0f); peak "
               "memory %.0f MB\n",
               frames_, interrupted_ ? " (stopped by a signal)" : "", with_hand_,
               100.0 * with_hand_ / n, total_us_ > 0 ? 1e6 * n / total_us_ : 0.0, total_us_ / n,
               sum_.extraction_us / n, sum_.features_us / n, sum_.search_us / n, sum_.filter_us / n,
               usage.ru_maxrss / 1024.0);
  bool robots_ok = true;
  for (const auto& output : robot.outputs) {
    std::fprintf(stderr, "handmatch: %s\n", output->Summary().c_str());
    robots_ok = robots_ok && output->ok();
  }
  // The estimate is complete, but a robot asked for was never reached.
  return robots_ok ? kExitOk : kExitRobotUnreachable;
}

int RunSession::Run() {
  options_ = a_.options;
  options_.search.cells =
      a_.stage2 == "both" ? Stage2Cells::kBothCameras : Stage2Cells::kOtherCamera;
  options_.blend = !a_.nearest;
  options_.filter.enabled = !a_.no_filter;
  left_ = a_.hand == "left";
  options_.mirror = {a_.mirror0 != left_, a_.mirror1 != left_};
  options_.Check();
  if (a_.show) RequireDisplay();
  if (!a_.masks.empty() && !std::filesystem::is_directory(a_.masks)) {
    throw InputError(a_.masks, "the --masks folder does not exist");
  }
  OpenDatabase();
  OpenSources();
  TakeBackground();
  first_frame_ = sources_[0]->frames_read();
  RobotDrive robot = MakeRobotDrive(a_, *model_, left_ ? Handedness::kLeft : Handedness::kRight);
  PoseEstimator estimator(*db_, options_);
  ResultWriter writer(a_.out);
  std::signal(SIGINT, OnStopSignal);
  std::signal(SIGTERM, OnStopSignal);
  // Nothing is said or sent before the database is known to be sound; the
  // check ran beside the start-up above.
  if (content_check_.valid()) content_check_.get();
  ReportSources();  // once everything is set up: a bad input is the only line
  FindPlacement(&estimator);
  Loop(&estimator, &robot, &writer);
  return Summary(robot);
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
  cmd->add_option("--fps", a->fps,
                  fmt::format("frame rate of sources without one (image sequences: default {}); "
                              "overrides a video's",
                              FrameSourceOptions::kDefaultSequenceFps))
      ->check(CLI::Range(0.001, 10000.0));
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
  cmd->add_flag("--show", a->show, "show the frames and the estimate in a window");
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
  cmd->add_option("--prior-weight", o.prior_weight,
                  "re-rank candidates towards the previous pose (0: off)")
      ->capture_default_str();
  cmd->add_flag("--no-filter", a->no_filter, "no temporal filter");
  cmd->add_option("--min-cutoff", o.filter.min_cutoff_hz, "One Euro filter cut-off at rest, Hz")
      ->capture_default_str();
  cmd->add_option("--beta", o.filter.beta, "One Euro filter speed coefficient")
      ->capture_default_str();
  ExtractorOptions& x = o.extractor;
  cmd->add_option("--hue-threshold", x.hue_threshold, "background subtraction: hue difference")
      ->capture_default_str();
  cmd->add_option("--saturation-threshold", x.saturation_threshold, "saturation difference")
      ->capture_default_str();
  cmd->add_option("--value-threshold", x.value_threshold, "brightness difference")
      ->capture_default_str();
  cmd->add_option("--opening", x.opening_size, "opening kernel size, pixels")
      ->capture_default_str();
  return [a]() { return RunSession(*a).Run(); };
}

}  // namespace handpose::cli
