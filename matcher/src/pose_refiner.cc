#include "handpose/matcher/pose_refiner.h"

#include <tbb/parallel_invoke.h>

#include <limits>

#include "handpose/core/error.h"
#include "handpose/features/fine_cells.h"

namespace handpose {
namespace {

constexpr double kPriorScaleDeg = 10.0;  // the prior's angle unit (RefineOptions::prior_weight)

// A move of the descent: DOF `a` by the step and, for a coupled move, DOF `b`
// by `b_sign` x the step. Two views cannot tell some joints apart (a finger bent
// at the MCP or at the PIP, a flexed wrist or flexed knuckles, from the side),
// so moving one alone climbs out of a valley that moving both follows: on the
// tuning seed the coupled moves took the fit from 7% to 12% off the finger error.
struct Move {
  int a, b, b_sign;
};

std::vector<Move> Moves() {
  std::vector<Move> moves;
  for (int d = 0; d < kNumDofs; ++d) moves.push_back({d, -1, 0});
  const auto coupled = [&](Dof a, Dof b) {
    for (const int sign : {1, -1})
      moves.push_back({static_cast<int>(a), static_cast<int>(b), sign});
  };
  coupled(Dof::kIndexMcpFlexion, Dof::kIndexPipFlexion);
  coupled(Dof::kMiddleMcpFlexion, Dof::kMiddlePipFlexion);
  coupled(Dof::kRingMcpFlexion, Dof::kRingPipFlexion);
  coupled(Dof::kLittleMcpFlexion, Dof::kLittlePipFlexion);
  coupled(Dof::kThumbMcpFlexion, Dof::kThumbIpFlexion);
  coupled(Dof::kThumbCmFlexion, Dof::kThumbMcpFlexion);
  coupled(Dof::kWristFlexion, Dof::kIndexMcpFlexion);
  coupled(Dof::kWristFlexion, Dof::kMiddleMcpFlexion);
  return moves;
}

}  // namespace

void RefineOptions::Check() const {
  if (grid < 2 || grid > 128) throw InputError("--refine-grid", "must be in [2, 128]");
  if (steps_deg.empty()) throw InputError("--refine-steps", "needs at least one step");
  for (double s : steps_deg) {
    if (!(s > 0 && s <= 45)) throw InputError("--refine-steps", "steps must be in (0, 45] degrees");
  }
  if (sweeps < 1) throw InputError("--refine-sweeps", "must be at least 1");
  if (!(scale >= 0.25 && scale <= 1)) throw InputError("--refine-scale", "must be in [0.25, 1]");
  if (!(prior_weight >= 0)) throw InputError("--refine-prior", "must not be negative");
}

PoseRefiner::PoseRefiner(const RefineOptions& options, const HandModel& model, const CameraRig& rig,
                         Handedness hand, const FeatureOptions& features)
    : options_(options), model_(model), rig_(rig), hand_(hand), features_(features) {
  options_.Check();
  for (PinholeCamera& c : rig_.cameras) c = Scaled(c, options_.scale);
}

FineView PoseRefiner::Observe(const cv::Mat& upright, const cv::Rect& cutout) const {
  FineView fine;
  FineCells(upright, cutout, options_.grid, &fine);
  return fine;
}

double PoseRefiner::ViewCost(int cam) {
  CameraWork& w = work_[cam];
  w.rasterizer.Render(mesh_, rig_.cameras[cam], &w.mask);
  cv::Rect cutout;
  if (!features_.Extract(w.mask, &w.upright, &cutout).ok()) {
    return std::numeric_limits<double>::infinity();
  }
  FineCells(w.upright, cutout, options_.grid, &w.fine);
  const FineView& seen = (*observed_)[cam];
  double sum = 0;
  for (size_t i = 0; i < seen.size(); ++i) {
    const double d = w.fine[i] - seen[i];
    sum += d * d;
  }
  return sum;
}

double PoseRefiner::Cost(const HandPose& pose, const HandPose& start, bool parallel) {
  ++evaluations_;
  model_.Pose(pose, hand_, &mesh_);
  std::array<double, 2> view{};
  if (parallel) {
    tbb::parallel_invoke([&] { view[0] = ViewCost(0); }, [&] { view[1] = ViewCost(1); });
  } else {
    view = {ViewCost(0), ViewCost(1)};
  }
  double prior = 0;
  for (int d = 0; d < kNumDofs; ++d) {
    const double z = (pose.deg[d] - start.deg[d]) / kPriorScaleDeg;
    prior += z * z;
  }
  return view[0] + view[1] + options_.prior_weight * prior;
}

RefineResult PoseRefiner::Refine(const std::array<FineView, 2>& observed, const HandPose& from,
                                 bool parallel) {
  HANDPOSE_CHECK(observed[0].size() == observed[1].size() &&
                 observed[0].size() == static_cast<size_t>(options_.grid * options_.grid));
  observed_ = &observed;
  evaluations_ = 0;
  RefineResult r;
  const HandPose start = from.Clamped();
  double best = Cost(start, start, parallel);
  r.cost_before = best;
  HandPose pose = start;
  // Coordinate descent, first improvement: each move is made by +step or
  // -step when that lowers the objective; a step is swept again while anything
  // moved.
  static const std::vector<Move> kMoves = Moves();
  for (const double step : options_.steps_deg) {
    for (int sweep = 0; sweep < options_.sweeps; ++sweep) {
      bool moved = false;
      for (const Move& m : kMoves) {
        for (const double signed_step : {step, -step}) {
          HandPose trial = pose;
          trial.deg[m.a] += signed_step;
          if (m.b >= 0) trial.deg[m.b] += m.b_sign * signed_step;
          trial = trial.Clamped();
          if (trial.deg == pose.deg) continue;  // at the limits
          const double cost = Cost(trial, start, parallel);
          if (cost < best) {
            best = cost;
            pose = trial;
            moved = true;
            break;
          }
        }
      }
      if (!moved) break;
    }
  }
  observed_ = nullptr;
  r.deg = pose.deg;
  r.cost_after = best;
  r.evaluations = evaluations_;
  return r;
}

}  // namespace handpose
