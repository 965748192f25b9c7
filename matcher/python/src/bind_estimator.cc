// handpose.Estimator: the matcher's frame step for frames the caller holds
// (NumPy images): the same estimator, filter, joint positions and robot
// mapping as handmatch run, through the same Pipeline::Step.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <fmt/format.h>

#include <memory>
#include <optional>

#include "bindings.h"
#include "handpose/core/default_paths.h"
#include "handpose/core/error.h"
#include "handpose/matcher/pipeline.h"
#include "handpose/matcher/placement.h"
#include "handpose/matcher/robot_sink.h"
#include "numpy_image.h"

namespace py = pybind11;

namespace handpose::python {
namespace {

using Image = py::array_t<uint8_t, py::array::c_style>;

// One camera's background from a BGR frame (H, W, 3) or a stack of hand-free
// frames (N, H, W, 3), averaged as handmatch run averages its first frames.
BackgroundModel BackgroundOf(const Image& frames, int cam) {
  const std::string what = fmt::format("background[{}]", cam);
  BackgroundModel model;  // accumulates: the frames are read in place, not kept
  if (frames.ndim() != 4) {
    model.Add(MatOf(frames, what, 3));
    return model;
  }
  if (frames.shape(0) < 1 || frames.shape(1) < 1 || frames.shape(2) < 1 || frames.shape(3) != 3) {
    throw InputError(what, "expected a uint8 array of shape (N, H, W, 3) (BGR)");
  }
  for (py::ssize_t i = 0; i < frames.shape(0); ++i) {
    model.Add(cv::Mat(static_cast<int>(frames.shape(1)), static_cast<int>(frames.shape(2)), CV_8UC3,
                      const_cast<uint8_t*>(frames.data(i, 0, 0, 0))));
  }
  return model;
}

// handmatch run's estimator options (EstimatorOptionsOf there): the defaults,
// with the mirror flips as --mirror0/--mirror1 and --hand give them.
EstimatorOptions OptionsOf(Handedness hand, std::array<bool, 2> mirror, bool refine,
                           double min_confidence, const std::string& mesh) {
  EstimatorOptions o;
  o.mirror = CameraFlips(mirror, hand);
  o.refine.enabled = refine;
  o.refine.mesh_path = mesh;
  o.min_confidence = min_confidence;
  o.Check();
  return o;
}

py::dict ResultDict(const FrameResult& r) {
  const Estimate& e = r.estimate;
  py::dict d;
  d["frame"] = r.input->index;
  d["time"] = r.input->time_s;
  d["hand"] = e.hand;
  d["angles"] = py::none();
  d["joints"] = py::none();
  if (e.hand) {
    d["angles"] = py::array_t<double>(kNumDofs, e.pose.deg.data());
    py::array_t<double> joints({kNumMeshJoints, 3});
    for (int k = 0; k < kNumMeshJoints; ++k) {
      for (int c = 0; c < 3; ++c) joints.mutable_at(k, c) = r.joints[k][c];
    }
    d["joints"] = joints;
  }
  d["camera"] = e.camera;
  d["candidates"] = e.candidates;
  d["widenings"] = e.widenings;
  d["distance"] = e.distance;
  d["confidence"] = e.confidence;
  d["area_ratio"] = e.area_ratio;
  d["latency_us"] = r.latency_us;
  d["note"] = e.note;
  if (r.robot) {
    py::dict robot;
    robot["state"] = SafetyStateName(r.robot->command.state);
    robot["counts"] = r.robot->command.counts;
    robot["mapped"] = r.robot->mapped.counts;
    d["robot"] = robot;
  }
  return d;
}

// The estimator, the hand model and the pipeline of one stream of frame pairs.
class Estimator {
 public:
  Estimator(std::shared_ptr<PoseDatabase> db, const std::pair<Image, Image>& background,
            const std::string& hand, std::array<bool, 2> mirror, const std::string& mapping,
            const std::vector<std::string>& robots, bool refine, double min_confidence,
            bool parallel)
      : db_(std::move(db)),
        hand_(ParseHandedness(hand, "hand")),
        model_(LoadDatabaseHand(db_->header(), DefaultMeshPath(), db_->path())),
        estimator_(*db_, OptionsOf(hand_, mirror, refine, min_confidence, DefaultMeshPath())),
        robot_(RobotSinkOptions{robots, mapping.empty() ? DefaultMappingPath() : mapping}, model_,
               hand_) {
    const std::array<BackgroundModel, 2> models{BackgroundOf(background.first, 0),
                                                BackgroundOf(background.second, 1)};
    if (models[0].size() != models[1].size()) {
      throw InputError("background", "the cameras' backgrounds are of different sizes");
    }
    size_ = models[0].size();
    PipelineOptions o;
    o.parallel = parallel;
    o.hand = hand_;
    pipeline_ = std::make_unique<Pipeline>(models, &estimator_, model_, o);
    pipeline_->AddSink(&robot_);
  }

  py::dict Estimate(const Image& frame0, const Image& frame1, double time_s) {
    StereoFrame input;
    input.index = next_index_++;
    input.time_s = time_s;
    input.images = {MatOf(frame0, "frame0", 3), MatOf(frame1, "frame1", 3)};
    for (int cam = 0; cam < 2; ++cam) {
      if (input.images[cam].size() != size_) {
        throw InputError(fmt::format("frame{}", cam),
                         fmt::format("is {}x{}, the background {}x{}", input.images[cam].cols,
                                     input.images[cam].rows, size_.width, size_.height));
      }
    }
    input.usable = true;
    FrameResult result;
    {
      py::gil_scoped_release unlocked;  // frames are pinned by the caller's arrays
      result = pipeline_->Step(input);
    }
    return ResultDict(result);
  }

  std::pair<py::array, py::array> LastMasks() const {
    const auto& masks = estimator_.last_masks();
    if (masks[0].empty()) throw InputError("last_masks", "no frame pair estimated yet");
    return {ArrayOf(masks[0]), ArrayOf(masks[1])};
  }

  void Reset() { estimator_.Reset(); }

 private:
  std::shared_ptr<PoseDatabase> db_;
  Handedness hand_;
  HandModel model_;
  PoseEstimator estimator_;
  RobotSink robot_;
  std::unique_ptr<Pipeline> pipeline_;
  cv::Size size_;
  long long next_index_ = 0;
};

py::dict DetectPlacementOf(const PoseDatabase& db,
                           const std::vector<std::pair<Image, Image>>& pairs,
                           const std::pair<Image, Image>& background, const std::string& hand) {
  const std::array<BackgroundModel, 2> models{BackgroundOf(background.first, 0),
                                              BackgroundOf(background.second, 1)};
  std::vector<StereoFrame> frames(pairs.size());
  for (size_t i = 0; i < pairs.size(); ++i) {
    frames[i].index = static_cast<long long>(i);
    // In place: `pairs` holds the arrays for the call.
    frames[i].images = {MatOf(pairs[i].first, "frame0", 3), MatOf(pairs[i].second, "frame1", 3)};
    frames[i].usable = frames[i].images[0].size() == models[0].size() &&
                       frames[i].images[1].size() == models[1].size();
  }
  const Handedness handedness = ParseHandedness(hand, "hand");
  const Placement p = DetectPlacement(
      db, OptionsOf(handedness, {false, false}, false, EstimatorOptions{}.min_confidence, ""),
      frames, models);
  const std::array<bool, 2> far_side = CameraFlips(p.mirror, handedness);
  py::dict d;
  d["mirror"] = std::make_pair(far_side[0], far_side[1]);  // as Estimator's `mirror` takes it
  d["decided"] = p.decided;
  d["margin"] = p.margin;
  d["frames"] = p.frames;
  d["description"] = DescribeDetectedPlacement(p);
  return d;
}

}  // namespace

void BindEstimator(py::module_& m) {
  py::class_<Estimator>(m, "Estimator",
                        "handmatch run's estimate for frame pairs you hold: extraction against "
                        "the background, features, search, blend, filter, the 25 joints and "
                        "the Barrett targets (through the mapping and the safety guard).")
      .def(py::init<std::shared_ptr<PoseDatabase>, const std::pair<Image, Image>&,
                    const std::string&, std::array<bool, 2>, const std::string&,
                    const std::vector<std::string>&, bool, double, bool>(),
           py::arg("db"), py::arg("background"), py::kw_only(), py::arg("hand") = "right",
           py::arg("mirror") = std::array<bool, 2>{false, false}, py::arg("mapping") = "",
           py::arg("robots") = std::vector<std::string>{}, py::arg("refine") = false,
           py::arg("min_confidence") = EstimatorOptions{}.min_confidence,
           py::arg("parallel") = false, py::keep_alive<1, 2>(),
           "background: (camera 0, camera 1), each a BGR frame (H, W, 3) or a stack of "
           "hand-free frames (N, H, W, 3). mirror: --mirror0/--mirror1 (see "
           "detect_placement). mapping: a robot mapping file ('' = the bundled fingertip "
           "mapping). robots: outputs as handmatch run's --robot (barrett:DEVICE, "
           "udp:[HOST:]PORT).")
      .def("estimate", &Estimator::Estimate, py::arg("frame0"), py::arg("frame1"), py::arg("time"),
           "One frame pair (BGR (H, W, 3), the backgrounds' size) at `time` seconds: a dict "
           "with the fields of handmatch run's JSON line; angles float64 (21,) in DOF_NAMES "
           "order, joints float64 (25, 3) metres in JOINT_NAMES order (None without a hand).")
      .def("last_masks", &Estimator::LastMasks, "The hand masks of the last pair, uint8 (H, W).")
      .def("reset", &Estimator::Reset, "Forget the previous pose (a new clip).");

  m.def("detect_placement", &DetectPlacementOf, py::arg("db"), py::arg("pairs"),
        py::arg("background"), py::arg("hand") = "right",
        "Which cameras are mirrored, from frame pairs [(frame0, frame1), ...] (handmatch run "
        "looks at its first 20): {mirror, decided, margin, frames, description}; when not "
        "decided, mirror is (False, False).");
}

}  // namespace handpose::python
