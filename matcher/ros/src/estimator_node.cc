// handpose_ros: the two-camera estimator as a ROS node. Its frames come from
// two sources it opens itself (~cam0, ~cam1: what handmatch run takes), or from
// two sensor_msgs/Image topics (~cam0/image, ~cam1/image; pairs of equal stamps).
// It publishes what RosSink lists. Parameters (private):
//   ~db (required), ~mapping, ~hand (right|left), ~placement (auto|fixed),
//   ~mirror0, ~mirror1, ~cam0, ~cam1, ~fps, ~realtime, ~background_frames (10),
//   ~frame_id (hand), ~wait_for_subscribers (0: wait for none, up to 10 s).
// Exit codes as the tools' (docs/exit-codes.md); a stream's end ends the node.
#include <map>

#include "handpose/core/default_paths.h"
#include "handpose/core/error.h"
#include "handpose/core/log.h"
#include "handpose/matcher/placement.h"
#include "handpose/matcher/robot_sink.h"
#include "image_message.h"
#include "node_main.h"
#include "ros_sink.h"

namespace handpose::ros_node {
namespace {

struct NodeParams {
  std::string db, mapping = DefaultMappingPath(), placement = "auto";
  Handedness hand = Handedness::kRight;
  bool mirror0 = false, mirror1 = false, realtime = false;
  std::string cam0, cam1, frame_id = "hand";
  double fps = 0;
  int background_frames = 10, wait_for_subscribers = 0;
};

NodeParams ReadParams(const ros::NodeHandle& p) {
  NodeParams n;
  if (!p.getParam("db", n.db)) throw InputError("~db", "the pose database is required");
  p.getParam("mapping", n.mapping);
  std::string hand = HandednessName(n.hand);
  p.getParam("hand", hand);
  n.hand = ParseHandedness(hand, "~hand");
  p.getParam("placement", n.placement);
  p.getParam("mirror0", n.mirror0);
  p.getParam("mirror1", n.mirror1);
  p.getParam("cam0", n.cam0);
  p.getParam("cam1", n.cam1);
  p.getParam("fps", n.fps);
  p.getParam("realtime", n.realtime);
  p.getParam("background_frames", n.background_frames);
  p.getParam("frame_id", n.frame_id);
  p.getParam("wait_for_subscribers", n.wait_for_subscribers);
  if (n.placement != "auto" && n.placement != "fixed")
    throw InputError("~placement", "auto or fixed");
  if (n.cam0.empty() != n.cam1.empty())
    throw InputError("~cam0", "give both ~cam0 and ~cam1, or neither");
  if (n.background_frames < 1) throw InputError("~background_frames", "must be at least 1");
  return n;
}

EstimatorOptions OptionsOf(const NodeParams& n) {
  EstimatorOptions o;
  o.mirror = CameraFlips({n.mirror0, n.mirror1}, n.hand);
  o.Check();
  return o;
}

// As handmatch run: placement found from the first frames unless fixed or given.
bool DetectsPlacement(const NodeParams& n) {
  return n.placement == "auto" && !n.mirror0 && !n.mirror1;
}

// The estimator for the frames: with ~placement auto, its flips found from them.
PoseEstimator EstimatorFor(const PoseDatabase& db, const NodeParams& n,
                           const std::vector<StereoFrame>& frames,
                           const std::array<BackgroundModel, 2>& background) {
  EstimatorOptions options = OptionsOf(n);
  if (DetectsPlacement(n)) {
    const Placement p = DetectPlacement(db, options, frames, background);
    options.mirror = p.mirror;
    LogInfo("{}", DescribeDetectedPlacement(p));
  }
  return PoseEstimator(db, options);
}

// The recorders a launch or test starts with the node: up to 10 s.
void WaitForSubscribers(const RosSink& sink, int count) {
  const ros::WallTime until = ros::WallTime::now() + ros::WallDuration(10.0);
  while (count > 0 && sink.FewestSubscribers() < static_cast<uint32_t>(count) &&
         ros::WallTime::now() < until && ros::ok()) {
    ros::WallDuration(0.05).sleep();
  }
}

// Frame pairs from two image topics, in the order of their stamps: the first
// background_frames pairs make the background, the next kPlacementFrames (with
// ~placement auto) tell the placement, then every pair goes through the pipeline.
class TopicStereoSource {
 public:
  TopicStereoSource(ros::NodeHandle* node, int background_frames)
      : background_frames_(background_frames) {
    for (int cam = 0; cam < 2; ++cam) {
      const boost::function<void(const ImagePtr&)> callback = [this, cam](const ImagePtr& m) {
        OnImage(cam, m);
      };
      subscribers_[cam] =
          node->subscribe<Image>("cam" + std::to_string(cam) + "/image", kQueuedImages, callback);
    }
  }
  // Pairs (usable or not) waiting, oldest first.
  std::vector<StereoFrame>& pending() { return pending_; }
  std::array<BackgroundModel, 2> background;
  bool have_background() const { return taken_ >= background_frames_; }

 private:
  // The two topics arrive each in order but not in step with each other (a
  // camera's next image may come before the other's current one), so images
  // wait by stamp for their partner; a pair made means any older image still
  // alone lost its partner.
  void OnImage(int cam, const ImagePtr& m) {
    auto at = waiting_.emplace(m->header.stamp, std::array<ImagePtr, 2>{}).first;
    at->second[cam] = m;
    if (!at->second[0] || !at->second[1]) {
      if (waiting_.size() > kQueuedImages) waiting_.erase(waiting_.begin());  // a camera is silent
      return;
    }
    const std::array<ImagePtr, 2> pair = at->second;
    waiting_.erase(waiting_.begin(), std::next(at));
    StereoFrame f;
    f.index = next_index_++;
    f.time_s = pair[0]->header.stamp.toSec();
    for (int c = 0; c < 2; ++c) f.problem += ImageOfMessage(*pair[c], &f.images[c]);
    f.usable = f.problem.empty() && f.images[0].size() == f.images[1].size();
    if (f.usable && f.images[0].size() != size_ && !size_.empty()) {
      f.usable = false;
      f.problem = "the frames changed size";
    }
    if (!f.usable) {
      if (have_background()) pending_.push_back(std::move(f));
      return;
    }
    if (!have_background()) {
      size_ = f.images[0].size();
      for (int c = 0; c < 2; ++c) background[c].Add(f.images[c]);
      ++taken_;
      return;
    }
    pending_.push_back(std::move(f));
  }

  // Nothing is taken from the topics while the placement is being found (a
  // second or two on a busy machine): the queue keeps the images that arrive
  // meanwhile, 5 s of 30 fps cameras, where a short one lost pairs.
  static constexpr uint32_t kQueuedImages = 150;
  int background_frames_, taken_ = 0;
  std::array<ros::Subscriber, 2> subscribers_;
  std::map<ros::Time, std::array<ImagePtr, 2>> waiting_;  // by stamp, one camera's so far
  std::vector<StereoFrame> pending_;
  cv::Size size_;
  long long next_index_ = 0;
};

int RunOnTopics(const NodeParams& n, const PoseDatabase& db, const HandModel& model,
                ros::NodeHandle* node, RosSink* sink, RobotSink* robot) {
  TopicStereoSource source(node, n.background_frames);
  const size_t placement_frames = DetectsPlacement(n) ? kPlacementFrames : 0;
  while (ros::ok() && !g_stop &&
         (!source.have_background() || source.pending().size() < placement_frames)) {
    ros::spinOnce();
    ros::WallDuration(0.002).sleep();
  }
  if (!ros::ok() || g_stop) return kExitOk;
  PoseEstimator estimator = EstimatorFor(db, n, source.pending(), source.background);
  Pipeline pipeline(source.background, &estimator, model, PipelineOptions{.hand = n.hand});
  pipeline.AddSink(robot);
  pipeline.AddSink(sink);
  while (ros::ok() && !g_stop) {
    ros::spinOnce();
    std::vector<StereoFrame> pairs;
    pairs.swap(source.pending());
    for (const StereoFrame& f : pairs) pipeline.Step(f);
    if (pairs.empty()) ros::WallDuration(0.002).sleep();
  }
  return kExitOk;
}

int RunOnSources(const NodeParams& n, const PoseDatabase& db, const HandModel& model, RosSink* sink,
                 RobotSink* robot) {
  CameraSourceOptions so;
  so.frames.fps = n.fps;
  so.frames.max_size = {db.header().image_width, db.header().image_height};
  so.background_frames = n.background_frames;
  so.realtime = n.realtime;
  CameraStereoSource source(n.cam0, n.cam1, so);
  const std::vector<StereoFrame> none;
  PoseEstimator estimator = EstimatorFor(
      db, n, DetectsPlacement(n) ? source.Peek(kPlacementFrames) : none, source.background());
  Pipeline pipeline(&source, &estimator, model, PipelineOptions{.hand = n.hand});
  pipeline.AddSink(robot);
  pipeline.AddSink(sink);
  const PipelineSummary s = pipeline.Run(&g_stop);
  LogInfo("{} frame pairs, hand found in {}; {:.0f} frame pairs/s", s.frames, s.with_hand,
          s.pairs_per_second());
  ros::WallDuration(0.5).sleep();  // the last messages reach the subscribers
  return kExitOk;
}

int Run() {
  ros::NodeHandle private_node("~");
  const NodeParams n = ReadParams(private_node);
  const PoseDatabase db = PoseDatabase::Open(n.db);
  const HandModel model = LoadDatabaseHand(db.header(), DefaultMeshPath(), db.path());
  RobotSink robot(RobotSinkOptions{{}, n.mapping}, model, n.hand);  // mapping and guard, no output
  RosSink sink(&private_node, n.frame_id);
  WaitForSubscribers(sink, n.wait_for_subscribers);
  return n.cam0.empty() ? RunOnTopics(n, db, model, &private_node, &sink, &robot)
                        : RunOnSources(n, db, model, &sink, &robot);
}

}  // namespace
}  // namespace handpose::ros_node

int main(int argc, char** argv) {
  return handpose::ros_node::RunNode(argc, argv, "handpose", "handpose_ros",
                                     handpose::ros_node::Run);
}
