// Refinement beyond the database (issue 13): from the lookup's pose, a
// coordinate descent over the 21 angles that renders the model in both of the
// database's cameras (the CPU SilhouetteRasterizer) and compares the renders'
// upright cutouts with the observed ones on a fine grid (FineCells, through the
// same FeatureExtractor), with a weak pull towards the start. A move redraws
// only the part of the hand it turns over the rest, drawn once for the pose it
// moves from (the same masks as drawing the whole); a finger's move is
// featured in the frame (forearm line, reference point) of the pose it moves
// from, which it leaves where it was, and a kept one is featured again in its
// own: the comparisons are within one frame. The lookup can only
// return poses the database holds; the fit moves between them. docs/matcher.md
// has its figures and what limits it (two outlines admit many hands).
#pragma once

#include <array>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "handpose/features/feature_extractor.h"
#include "handpose/hand/hand_model.h"
#include "handpose/render/silhouette_rasterizer.h"
#include "handpose/rig/camera_rig.h"

namespace handpose {

struct RefineOptions {
  bool enabled = false;  // --refine
  // Fine cells per side of the cutout: finer keeps more of the outline (on the
  // tuning seed, with the first descent, 16, 24 and 32 took 7%, 7% and 10% off
  // the finger error).
  int grid = 32;
  // The renders' resolution, as a fraction of the database's: less is faster
  // and coarser (the cutouts are compared normalised, so any scale compares).
  double scale = 1.0;
  // The descent's step sizes in degrees, largest first; each is swept over the
  // moves up to `sweeps` times. Small steps: the database's start is near, and
  // from 8 or 4 degrees down the fit went astray more often than from 3; a
  // third step of half the second added nothing (tuning seed). After the
  // finger search, 2 sweeps did as well as 4 in less time (tuning seed, 360
  // and 1,440 frame pairs: 5.91 and 6.16 degrees against 5.96 and 6.16).
  std::vector<double> steps_deg{3, 1.5};
  int sweeps = 2;
  // Before the descent, each finger's MCP and PIP flexion (index to little)
  // are set together to the best of a grid of offsets from the start, up to
  // `finger_search_deg` either way in steps of `finger_search_step_deg` (0:
  // no search). The descent's small steps stop in the first valley they
  // meet; a finger the lookup put 10 degrees off is often past one. Tuning
  // seed: 10 and 5 took the finger error from 6.05 to 5.96 (360 frame pairs)
  // and from 6.24 to 6.16 (1,440) for a seventh more time; 5 either way
  // (steps of 5) or 6 (steps of 3) did worse than none, and the thumb's CM
  // and MCP flexion on a grid as well did not help.
  double finger_search_deg = 10;
  double finger_search_step_deg = 5;
  // The pull towards the lookup's pose: this weight x the sum over DOFs of
  // ((angle - start) / unit)^2, in units of the squared fine-cell difference
  // (summed over both cameras' grid x grid cells). It holds the DOFs the
  // outlines barely show (spreads, the palm's arch) where the lookup put them.
  double prior_weight = 0.1;
  // The pull's unit per DOF: the spread (standard deviation) of that angle
  // over the lookup's nearest `prior_neighbours` database entries, within
  // [kMinPullDeg, kMaxPullDeg], so that the angles the neighbours agree on
  // are held more firmly than those they do not (tuning seed, 120 and 360
  // frame pairs: 5.73 -> 5.64 and 6.14 -> 6.05 degrees with 10 against one
  // unit of 10 degrees; 5 and 20 neighbours within 0.04 of 10). Fewer than
  // 2: 10 degrees for every DOF.
  int prior_neighbours = 10;
  std::string mesh_path;  // empty: the bundled mesh (it must be the database's)
  void Check() const;     // throws InputError
};

// The observed side of the fit: one camera's fine cells (empty: not usable).
using FineView = std::vector<float>;

// The pull's angle unit per DOF (RefineOptions::prior_neighbours), degrees.
using PullUnits = std::array<double, kNumDofs>;
inline constexpr double kMinPullDeg = 3, kMaxPullDeg = 30;
// 10 degrees for every DOF.
PullUnits UniformPull();

struct RefineResult {
  std::array<double, kNumDofs> deg{};      // the refined angles
  double cost_before = 0, cost_after = 0;  // the objective at the start and at the end
  // Renders of both cameras (with `parallel`, the second trials thrown away too).
  int evaluations = 0;
};

class PoseRefiner {
 public:
  // `rig`, `shape` and `hand`: the database's (its header), so that the fit
  // renders in the world the database was rendered in.
  PoseRefiner(const RefineOptions& options, const HandModel& model, const CameraRig& rig,
              Handedness hand, const FeatureOptions& features);
  // The observed fine cells of a view whose features are kOk.
  FineView Observe(const cv::Mat& upright, const cv::Rect& cutout) const;
  // From `start` towards the poses whose renders match `observed` (both
  // cameras), pulled towards it in units of `pull`. With `parallel`, two
  // trials render at once on two threads (the second as if the first
  // failed), and one pose alone has a camera a thread: the same answer as
  // without, to the bit.
  RefineResult Refine(const std::array<FineView, 2>& observed, const HandPose& start, bool parallel,
                      const PullUnits& pull = UniformPull());
  const RefineOptions& options() const { return options_; }

 private:
  // A move of the descent: DOF `a` by the step and, for a coupled move, DOF `b`
  // by `b_sign` x the step; `group` indexes groups_.
  struct Move {
    int a, b, b_sign, group;
  };
  // The vertices that the moves of a group turn (one finger's, or the whole
  // hand's for the wrist's); the triangles (vertex indices, three a triangle)
  // with one of them and those without; the groups whose still triangles its
  // moves turn; the groups that turn every vertex it turns (itself included).
  struct MoveGroup {
    std::vector<uint32_t> vertices;
    std::vector<uint32_t> moving, still;
    std::vector<uint32_t> moving_vertices;  // every vertex of the moving triangles
    std::vector<int> unsettles;
    std::vector<int> carried_by;
    // A finger's: its trials are featured in the frame of the pose they move
    // from (current_frames_), the forearm and palm being where they were.
    bool keeps_frame = false;
  };
  // One camera's renderer and buffers.
  struct CameraWork {
    SilhouetteRasterizer rasterizer;
    cv::Mat mask, upright;
    cv::Rect content;  // a box that holds every set pixel of `mask`
    HandFrame frame;   // the frame `mask` was featured in
    FineView fine;
    // When `mask` is a group's still part (drawn_group; -1: not) as of
    // still_version_ drawn_version, and over it that group's moving part,
    // which set the pixels of `moving` only: the next trial of the group
    // puts back that box alone.
    int drawn_group = -1;
    uint64_t drawn_version = 0;
    cv::Rect moving;
  };
  // What one trial renders into; two, so that two trials can run at once.
  struct Lane {
    PosedMesh mesh;  // the pose being tried
    std::array<CameraWork, 2> work;
  };
  // A trial of the descent: move `move` by `sign` x the step, to `pose`;
  // `at_limit` when the joint limits leave the pose as it is (a failure
  // without a render); once rendered, its cost and the lane it is in.
  struct Trial {
    int move, sign;
    HandPose pose;
    bool at_limit;
    double cost;
    int lane;
  };
  // moves_ and groups_ from the model's skinning (once; the mesh's order is the model's).
  void BuildMoves();
  // finger_grids_ and search_offsets_ from moves_ and the options (once).
  void BuildFingerSearch();
  // The objective of `pose`: the fine cells' squared differences over both
  // cameras plus the pull towards `start`; +infinity when a render has no hand.
  // `group` >= 0: `pose` differs from the current one by a move of that group,
  // so only its moving triangles are drawn anew (over still_). With
  // `cameras_apart`, the two cameras on two threads (a trial alone).
  double Cost(const HandPose& pose, const HandPose& start, int group, Lane* lane,
              bool cameras_apart = false);
  double Prior(const HandPose& pose, const HandPose& start) const;  // the pull towards `start`
  // One camera's squared difference of the render of lane->mesh (or +infinity).
  double ViewCost(int cam, int group, Lane* lane);
  // The squared difference of w->mask's fine cells from the observed ones, in
  // `frame`, or (null) in the mask's own, then w->frame (+infinity: no hand).
  double MaskCost(int cam, const HandFrame* frame, CameraWork* w);
  // The objective of the kept trial in `lane` (its pose `pose`) in its own
  // frames (into the lane's CameraWork::frame); the cameras as in Cost.
  double Reframe(const HandPose& pose, const HandPose& start, Lane* lane, bool cameras_apart);
  // Draws the group's still triangles at the current pose into still_[cam].
  void DrawStill(int group, int cam, SilhouetteRasterizer* rasterizer);
  // A coordinate descent at one step size: sweeps over the moves, up to
  // options_.sweeps while anything moved.
  void Descend(double step, const HandPose& start, bool parallel, HandPose* pose, double* best);
  // The descent's next trials in order from trial `next` of a sweep (move
  // next / 2, + then -), as many as `lanes`, as if each failed; skips the moves
  // no kept move changed since they failed (failed_at, kept_at: Descend's).
  void NextTrials(int next, int lanes, double step, const HandPose& pose,
                  const std::vector<int>& failed_at, const std::vector<int>& kept_at);
  // RefineOptions::finger_search_deg's grid, finger after finger, from `pose`.
  void SearchFingers(const HandPose& start, bool parallel, HandPose* pose, double* best);
  // Makes `trial` (of a move of `group`, rendered last in `lane` at `cost`)
  // the current pose: its frames, its mesh, the still parts it unsettles.
  // With `parallel`, its cameras are featured on two threads.
  void Keep(const HandPose& trial, double cost, int group, const HandPose& start, Lane* lane,
            bool parallel, HandPose* pose, double* best);
  // Renders the trials (those not at a limit) into their costs, on as many
  // threads; with `parallel`, a trial alone has its cameras on two.
  void RenderTrials(const HandPose& start, bool parallel);

  RefineOptions options_;
  const HandModel& model_;
  CameraRig rig_;
  Handedness hand_;
  FeatureExtractor features_;
  PosedMesh current_mesh_;                   // the pose the moves start from
  std::array<HandFrame, 2> current_frames_;  // and its frames, per camera
  std::array<Lane, 2> lanes_;
  std::vector<Trial> trials_;  // NextTrials's
  std::vector<Move> moves_;
  std::vector<MoveGroup> groups_;
  // SearchFingers's: per finger, its group and its MCP and PIP DOFs; the
  // grid's offsets (MCP, PIP) in degrees, but the origin.
  struct FingerGrid {
    int group, mcp, pip;
  };
  std::vector<FingerGrid> finger_grids_;
  std::vector<std::pair<double, double>> search_offsets_;
  // Per camera and group: its still triangles drawn at the current pose, when
  // still_current_[group], and the box of their pixels.
  std::array<std::vector<cv::Mat>, 2> still_;
  std::array<std::vector<cv::Rect>, 2> still_content_;
  std::array<std::vector<uint64_t>, 2> still_version_;  // DrawStill's calls, per still_ image
  std::vector<bool> still_current_;
  const std::array<FineView, 2>* observed_ = nullptr;  // during Refine
  PullUnits pull_{};                                   // during Refine
  int evaluations_ = 0;
};

}  // namespace handpose
