#include "handpose/matcher/pose_refiner.h"

#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <string>

#include "handpose/core/error.h"
#include "handpose/features/fine_cells.h"

namespace handpose {
namespace {

// The single and coupled moves, as (a, b, b_sign). Two views cannot tell some
// joints apart (a finger bent at the MCP or at the PIP, the thumb's joints from
// the side), so moving one alone climbs out of a valley that moving both
// follows: on the tuning seed the coupled moves took the fit from 7% to 12% off
// the finger error. The wrist's flexion coupled with the index and middle MCPs
// was kept in under 0.2% of its trials, redraws the whole hand, and without it
// the fit was as accurate and a fifth quicker (tuning seed). Ordered a part of
// the hand after another, so that fewer still parts are redrawn, the fit was
// hardly quicker and a little less accurate.
std::vector<std::array<int, 3>> MoveDofs() {
  std::vector<std::array<int, 3>> moves;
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
  return moves;
}

// The part of the hand a DOF belongs to: the first word of the joint it turns
// ("thumb", "index", ..., "wrist", "forearm").
std::string PartOf(int dof) {
  const std::string joint = DofTable()[dof].joint;
  return joint.substr(0, joint.find('-'));
}

}  // namespace

PullUnits UniformPull() {
  PullUnits units;
  units.fill(10.0);
  return units;
}

void RefineOptions::Check() const {
  if (grid < 2 || grid > 128) throw InputError("--refine-grid", "must be in [2, 128]");
  if (steps_deg.empty()) throw InputError("--refine-steps", "needs at least one step");
  for (double s : steps_deg) {
    if (!(s > 0 && s <= 45)) throw InputError("--refine-steps", "steps must be in (0, 45] degrees");
  }
  if (sweeps < 1) throw InputError("--refine-sweeps", "must be at least 1");
  if (!(scale >= 0.25 && scale <= 1)) throw InputError("--refine-scale", "must be in [0.25, 1]");
  if (!(prior_weight >= 0)) throw InputError("--refine-prior", "must not be negative");
  if (prior_neighbours < 0) {
    throw InputError("--refine-prior-neighbours", "must not be negative");
  }
  if (!(finger_search_deg >= 0 && finger_search_deg <= 45)) {
    throw InputError("--refine-finger-search", "must be in [0, 45] degrees");
  }
  if (finger_search_deg > 0 &&
      !(finger_search_step_deg > 0 && finger_search_deg / finger_search_step_deg <= 10)) {
    throw InputError("--refine-finger-search-step",
                     "must be positive, and the search at most 10 steps either way");
  }
}

PoseRefiner::PoseRefiner(const RefineOptions& options, const HandModel& model, const CameraRig& rig,
                         Handedness hand, const FeatureOptions& features)
    : options_(options), model_(model), rig_(rig), hand_(hand), features_(features) {
  options_.Check();
  for (PinholeCamera& c : rig_.cameras) c = Scaled(c, options_.scale);
  BuildMoves();
  BuildFingerSearch();
}

void PoseRefiner::BuildMoves() {
  PosedMesh mesh;
  model_.Pose(HandPose{}, hand_, &mesh);  // the triangles, in the order every pose has them
  std::map<std::string, int> group_of_part;
  std::vector<std::vector<bool>> group_vertices;  // per group: the vertices its moves turn
  for (const auto& [a, b, b_sign] : MoveDofs()) {
    const std::string part = PartOf(a);
    HANDPOSE_CHECK(b < 0 || PartOf(b) == part);  // a coupled move stays in one part
    const auto [it, added] = group_of_part.emplace(part, static_cast<int>(group_vertices.size()));
    if (added) {
      std::vector<bool> moved(mesh.positions.size(), false);
      for (int d = 0; d < kNumDofs; ++d) {
        if (PartOf(d) != part) continue;
        const std::vector<bool> by_d = model_.VerticesMovedBy(static_cast<Dof>(d));
        for (size_t v = 0; v < moved.size(); ++v) moved[v] = moved[v] || by_d[v];
      }
      group_vertices.push_back(moved);
    }
    moves_.push_back({a, b, b_sign, it->second});
  }
  groups_.resize(group_vertices.size());
  for (const auto& [part, g] : group_of_part) {
    groups_[g].keeps_frame = part != "wrist" && part != "forearm";
  }
  for (size_t g = 0; g < groups_.size(); ++g) {
    const std::vector<bool>& moved = group_vertices[g];
    for (size_t v = 0; v < moved.size(); ++v) {
      if (moved[v]) groups_[g].vertices.push_back(static_cast<uint32_t>(v));
    }
    std::vector<bool> drawn(moved.size(), false);  // a vertex of a moving triangle
    for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
      const uint32_t* tri = &mesh.indices[t];
      const bool moves = moved[tri[0]] || moved[tri[1]] || moved[tri[2]];
      std::vector<uint32_t>& part = moves ? groups_[g].moving : groups_[g].still;
      part.insert(part.end(), tri, tri + 3);
      if (moves) drawn[tri[0]] = drawn[tri[1]] = drawn[tri[2]] = true;
    }
    for (size_t v = 0; v < drawn.size(); ++v) {
      if (drawn[v]) groups_[g].moving_vertices.push_back(static_cast<uint32_t>(v));
    }
  }
  // Group h's still triangles are unsettled by g's moves when g turns one of
  // their vertices; g carries h when it turns every vertex h turns.
  for (size_t g = 0; g < groups_.size(); ++g) {
    const auto turned_by_g = [&](uint32_t v) { return group_vertices[g][v]; };
    for (size_t h = 0; h < groups_.size(); ++h) {
      const MoveGroup& other = groups_[h];
      if (std::any_of(other.still.begin(), other.still.end(), turned_by_g))
        groups_[g].unsettles.push_back(static_cast<int>(h));
      if (std::all_of(other.vertices.begin(), other.vertices.end(), turned_by_g))
        groups_[h].carried_by.push_back(static_cast<int>(g));
    }
  }
  for (int cam = 0; cam < 2; ++cam) {  // still_current_: at Refine
    still_[cam].resize(groups_.size());
    still_content_[cam].resize(groups_.size());
    still_version_[cam].assign(groups_.size(), 0);
  }
}

void PoseRefiner::BuildFingerSearch() {
  const auto group_of = [&](Dof dof) {
    const auto m = std::find_if(moves_.begin(), moves_.end(),
                                [&](const Move& move) { return move.a == static_cast<int>(dof); });
    return m->group;  // every DOF has a single move
  };
  for (const auto& [mcp, pip] : {std::pair{Dof::kIndexMcpFlexion, Dof::kIndexPipFlexion},
                                 std::pair{Dof::kMiddleMcpFlexion, Dof::kMiddlePipFlexion},
                                 std::pair{Dof::kRingMcpFlexion, Dof::kRingPipFlexion},
                                 std::pair{Dof::kLittleMcpFlexion, Dof::kLittlePipFlexion}}) {
    finger_grids_.push_back({group_of(mcp), static_cast<int>(mcp), static_cast<int>(pip)});
  }
  const double reach = options_.finger_search_deg, step = options_.finger_search_step_deg;
  const int n = reach > 0 ? static_cast<int>(std::floor(reach / step + 1e-9)) : 0;
  for (int i = -n; i <= n; ++i) {
    for (int j = -n; j <= n; ++j) {
      if (i != 0 || j != 0) search_offsets_.push_back({j * step, i * step});
    }
  }
}

FineView PoseRefiner::Observe(const cv::Mat& upright, const cv::Rect& cutout) const {
  FineView fine;
  FineCells(upright, cutout, options_.grid, &fine);
  return fine;
}

double PoseRefiner::ViewCost(int cam, int group, Lane* lane) {
  CameraWork& w = lane->work[cam];
  const PinholeCamera& camera = rig_.cameras[cam];
  if (group < 0) {
    w.content = w.rasterizer.Render(lane->mesh, camera, &w.mask);
    w.drawn_group = -1;
  } else {
    // The still part over what the last trial drew, then the moving part:
    // only the boxes they set are cleared, copied and read; when the last
    // trial drew this same still part, only its moving part's box is put back.
    const cv::Rect& still = still_content_[cam][group];
    const cv::Mat& still_mask = still_[cam][group];
    if (w.mask.rows != camera.height || w.mask.cols != camera.width) {
      w.mask = cv::Mat::zeros(camera.height, camera.width, CV_8UC1);
      w.drawn_group = -1;
    }
    if (w.drawn_group == group && w.drawn_version == still_version_[cam][group]) {
      if (!w.moving.empty()) {
        cv::Mat into = w.mask(w.moving);
        still_mask(w.moving).copyTo(into);
      }
    } else {
      if (!w.content.empty()) w.mask(w.content).setTo(0);
      if (!still.empty()) {
        cv::Mat into = w.mask(still);
        still_mask(still).copyTo(into);
      }
    }
    const MoveGroup& g = groups_[group];
    w.moving = w.rasterizer.Draw(lane->mesh, g.moving, camera, &w.mask, &g.moving_vertices);
    w.content = still | w.moving;
    w.drawn_group = group;
    w.drawn_version = still_version_[cam][group];
  }
  const bool keeps_frame = group >= 0 && groups_[group].keeps_frame;
  return MaskCost(cam, keeps_frame ? &current_frames_[cam] : nullptr, &w);
}

double PoseRefiner::MaskCost(int cam, const HandFrame* frame, CameraWork* work) {
  CameraWork& w = *work;
  cv::Rect cutout;
  const HandFeatures f =
      frame != nullptr
          ? features_.ExtractInFrame(w.mask, *frame, &w.upright, &cutout, w.content, false)
          : features_.Extract(w.mask, &w.upright, &cutout, w.content, &w.frame, false);
  if (!f.ok()) return std::numeric_limits<double>::infinity();
  FineCells(w.upright, cutout, options_.grid, &w.fine);
  const FineView& seen = (*observed_)[cam];
  double sum = 0;
  for (size_t i = 0; i < seen.size(); ++i) {
    const double d = w.fine[i] - seen[i];
    sum += d * d;
  }
  return sum;
}

namespace {

// f(0) and f(1), the two cameras' work, on two threads when `apart`.
template <typename F>
void ForCameras(bool apart, const F& f) {
  if (apart) {
    tbb::parallel_invoke([&] { f(0); }, [&] { f(1); });
  } else {
    f(0);
    f(1);
  }
}

}  // namespace

double PoseRefiner::Cost(const HandPose& pose, const HandPose& start, int group, Lane* lane,
                         bool cameras_apart) {
  if (group < 0) {
    model_.Pose(pose, hand_, &lane->mesh);
  } else {
    lane->mesh.positions = current_mesh_.positions;
    model_.PosePositions(pose, hand_, groups_[group].vertices, &lane->mesh);
  }
  std::array<double, 2> view{};
  ForCameras(cameras_apart, [&](int cam) { view[cam] = ViewCost(cam, group, lane); });
  return view[0] + view[1] + Prior(pose, start);
}

double PoseRefiner::Prior(const HandPose& pose, const HandPose& start) const {
  double sum = 0;
  for (int d = 0; d < kNumDofs; ++d) {
    const double z = (pose.deg[d] - start.deg[d]) / pull_[d];
    sum += z * z;
  }
  return options_.prior_weight * sum;
}

double PoseRefiner::Reframe(const HandPose& pose, const HandPose& start, Lane* lane,
                            bool cameras_apart) {
  std::array<double, 2> view{};
  ForCameras(cameras_apart, [&](int cam) { view[cam] = MaskCost(cam, nullptr, &lane->work[cam]); });
  double cost = Prior(pose, start);
  for (const double v : view) cost += v;
  return cost;
}

void PoseRefiner::DrawStill(int group, int cam, SilhouetteRasterizer* rasterizer) {
  const PinholeCamera& camera = rig_.cameras[cam];
  cv::Mat& still = still_[cam][group];
  still.create(camera.height, camera.width, CV_8UC1);
  still.setTo(0);
  still_content_[cam][group] =
      rasterizer->Draw(current_mesh_, groups_[group].still, camera, &still);
  ++still_version_[cam][group];
}

void PoseRefiner::NextTrials(int next, int lanes, double step, const HandPose& pose,
                             const std::vector<int>& failed_at, const std::vector<int>& kept_at) {
  trials_.clear();
  for (int k = next;
       k < 2 * static_cast<int>(moves_.size()) && static_cast<int>(trials_.size()) < lanes; ++k) {
    const int i = k / 2, sign = k % 2 == 0 ? 1 : -1;
    const Move& m = moves_[i];
    const std::vector<int>& carriers = groups_[m.group].carried_by;
    if (sign > 0 && failed_at[i] >= 0 && std::none_of(carriers.begin(), carriers.end(), [&](int h) {
          return kept_at[h] > failed_at[i];
        })) {
      ++k;  // and its - trial
      continue;
    }
    HandPose trial = pose;
    trial.deg[m.a] += sign * step;
    if (m.b >= 0) trial.deg[m.b] += m.b_sign * sign * step;
    trial = trial.Clamped();
    trials_.push_back({i, sign, trial, trial.deg == pose.deg, 0.0, -1});
  }
}

void PoseRefiner::RenderTrials(const HandPose& start, bool parallel) {
  std::array<Trial*, 2> rendered{};
  int n = 0;
  for (Trial& t : trials_) {
    if (t.at_limit) continue;
    t.lane = n;
    rendered[n++] = &t;
  }
  evaluations_ += n;
  const auto group = [&](int i) { return moves_[rendered[i]->move].group; };
  // Each lane first draws its group's still part where it is not of the
  // current pose; two trials of one group (a move's + and -) share it, then
  // drawn a camera a thread.
  std::array<bool, 2> settle{};
  for (int i = 0; i < n; ++i)
    settle[i] = !still_current_[group(i)] && (i == 0 || group(1) != group(0));
  if (n == 2 && settle[0] && group(0) == group(1)) {
    tbb::parallel_invoke([&] { DrawStill(group(0), 0, &lanes_[0].work[0].rasterizer); },
                         [&] { DrawStill(group(0), 1, &lanes_[1].work[1].rasterizer); });
    settle[0] = false;
  }
  // A trial alone (its pair at a limit, or the sweep's last) has its cameras
  // on the two threads.
  const bool apart = parallel && n == 1;
  const auto render = [&](int i) {
    Lane& lane = lanes_[i];
    if (settle[i]) {
      ForCameras(apart, [&](int cam) { DrawStill(group(i), cam, &lane.work[cam].rasterizer); });
    }
    rendered[i]->cost = Cost(rendered[i]->pose, start, group(i), &lane, apart);
  };
  if (n == 2) {
    tbb::parallel_invoke([&] { render(0); }, [&] { render(1); });
  } else if (n == 1) {
    render(0);
  }
  // Here, not in the lanes: the flags are bits of one vector.
  for (int i = 0; i < n; ++i) still_current_[group(i)] = true;
}

void PoseRefiner::Descend(double step, const HandPose& start, bool parallel, HandPose* pose,
                          double* best) {
  // First improvement: each move is made by +step or -step when that lowers
  // the objective. A move that failed both ways is tried again only once a
  // move that carries what it turns was kept (of its own part of the hand, or
  // of the wrist or forearm): until then the outline it changes is as it was
  // (but for other parts in front of it and the cutout's normalisation). On
  // the tuning seed retrying every move every sweep cost 1.7 times as many
  // renders for about the same error. On a clock of the trials' outcomes:
  // when each move last failed (-1: not yet), when a move of each group was kept.
  std::vector<int> failed_at(moves_.size(), -1), kept_at(groups_.size(), -1);
  int clock = 0;
  const int lanes = parallel ? 2 : 1;
  for (int sweep = 0; sweep < options_.sweeps; ++sweep) {
    bool moved = false;
    int next = 0;  // the sweep's next trial: move next / 2, + when even
    for (NextTrials(next, lanes, step, *pose, failed_at, kept_at); !trials_.empty();
         NextTrials(next, lanes, step, *pose, failed_at, kept_at)) {
      RenderTrials(start, parallel);
      // In order, up to the first that is kept: those after it were tried
      // from a pose that is no longer the current one.
      for (const Trial& t : trials_) {
        next = 2 * t.move + (t.sign > 0 ? 1 : 2);
        const int group = moves_[t.move].group;
        if (!t.at_limit && t.cost < *best) {
          Keep(t.pose, t.cost, group, start, &lanes_[t.lane], parallel, pose, best);
          kept_at[group] = ++clock;
          failed_at[t.move] = -1;
          moved = true;
          next = 2 * t.move + 2;
          break;
        }
        if (t.sign < 0) failed_at[t.move] = ++clock;
      }
    }
    if (!moved) break;
  }
}

void PoseRefiner::Keep(const HandPose& trial, double cost, int group, const HandPose& start,
                       Lane* lane, bool parallel, HandPose* pose, double* best) {
  // A finger's trial was costed in the frame of the pose it moved from: the
  // next ones compare with the kept pose in its own.
  *best = groups_[group].keeps_frame ? Reframe(trial, start, lane, parallel) : cost;
  for (int cam = 0; cam < 2; ++cam) current_frames_[cam] = lane->work[cam].frame;
  *pose = trial;
  std::swap(current_mesh_.positions, lane->mesh.positions);
  for (const int h : groups_[group].unsettles) still_current_[h] = false;
}

void PoseRefiner::SearchFingers(const HandPose& start, bool parallel, HandPose* pose,
                                double* best) {
  std::vector<HandPose> trials;
  std::vector<double> costs;
  for (const FingerGrid& finger : finger_grids_) {
    trials.clear();
    for (const auto& [mcp, pip] : search_offsets_) {
      HandPose trial = *pose;
      trial.deg[finger.mcp] += mcp;
      trial.deg[finger.pip] += pip;
      trial = trial.Clamped();
      if (trial.deg != pose->deg) trials.push_back(trial);
    }
    if (trials.empty()) continue;
    if (!still_current_[finger.group]) {
      ForCameras(parallel,
                 [&](int cam) { DrawStill(finger.group, cam, &lanes_[0].work[cam].rasterizer); });
      still_current_[finger.group] = true;
    }
    // Two at a time on two threads, each in its own lane: the costs do not
    // depend on the lane, so the one chosen (the first of the lowest) does
    // not either. A trial alone (the last of an odd number) has its cameras
    // on the two threads.
    costs.assign(trials.size(), 0);
    const auto cost = [&](size_t i, Lane* lane, bool cameras_apart) {
      costs[i] = Cost(trials[i], start, finger.group, lane, cameras_apart);
    };
    for (size_t i = 0; i < trials.size(); i += parallel ? 2 : 1) {
      if (parallel && i + 1 < trials.size()) {
        tbb::parallel_invoke([&] { cost(i, &lanes_[0], false); },
                             [&] { cost(i + 1, &lanes_[1], false); });
      } else {
        cost(i, &lanes_[0], parallel);
      }
    }
    evaluations_ += static_cast<int>(trials.size());
    const size_t chosen = std::min_element(costs.begin(), costs.end()) - costs.begin();
    if (!(costs[chosen] < *best)) continue;
    // Drawn again, as the lane's last render was another trial.
    Cost(trials[chosen], start, finger.group, &lanes_[0], parallel);
    ++evaluations_;
    Keep(trials[chosen], costs[chosen], finger.group, start, &lanes_[0], parallel, pose, best);
  }
}

RefineResult PoseRefiner::Refine(const std::array<FineView, 2>& observed, const HandPose& from,
                                 bool parallel, const PullUnits& pull) {
  HANDPOSE_CHECK(observed[0].size() == observed[1].size() &&
                 observed[0].size() == static_cast<size_t>(options_.grid * options_.grid));
  observed_ = &observed;
  pull_ = pull;
  evaluations_ = 0;
  still_current_.assign(groups_.size(), false);
  RefineResult r;
  const HandPose start = from.Clamped();
  double best = Cost(start, start, -1, &lanes_[0], parallel);
  for (int cam = 0; cam < 2; ++cam) current_frames_[cam] = lanes_[0].work[cam].frame;
  evaluations_ = 1;
  current_mesh_ = lanes_[0].mesh;
  r.cost_before = best;
  HandPose pose = start;
  if (!search_offsets_.empty()) SearchFingers(start, parallel, &pose, &best);
  for (const double step : options_.steps_deg) Descend(step, start, parallel, &pose, &best);
  observed_ = nullptr;
  r.deg = pose.deg;
  r.cost_after = best;
  r.evaluations = evaluations_;
  return r;
}

}  // namespace handpose
