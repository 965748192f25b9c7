#include "handpose/matcher/pose_refiner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "handpose/builder/offscreen_renderer.h"
#include "handpose/builder/synergy_motion.h"
#include "handpose/core/error.h"
#include "handpose/matcher/pose_estimator.h"
#include "small_database.h"
#include "test_paths.h"

namespace handpose {
namespace {

double FingerMae(const HandPose& a, const HandPose& b) {
  double sum = 0;
  for (int d = 0; d < kNumFingerDofs; ++d) sum += std::abs(a.deg[d] - b.deg[d]);
  return sum / kNumFingerDofs;
}

// The refiner's observed views of two masks, as the estimator takes them.
void Observe(const PoseRefiner& refiner, const std::array<cv::Mat, 2>& masks,
             std::array<FineView, 2>* observed) {
  const FeatureExtractor features;
  for (int cam = 0; cam < 2; ++cam) {
    cv::Mat upright;
    cv::Rect cutout;
    ASSERT_TRUE(features.Extract(masks[cam], &upright, &cutout).ok());
    (*observed)[cam] = refiner.Observe(upright, cutout);
  }
}

// The true pose put off by up to 8 degrees a finger DOF: a start near it.
HandPose PutOff(const HandPose& truth, std::mt19937* random) {
  std::uniform_real_distribution<double> offset(-8, 8);
  HandPose start = truth;
  for (int d = 0; d < kNumFingerDofs; ++d) start.deg[d] += offset(*random);
  return start.Clamped();
}

// The small database, and OSMesa masks of poses from the second natural-motion
// model (not the database's generator), as a camera would give them.
class PoseRefinerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    db_ = test::NewSmallDatabase("refiner_small.h5");
    const HandModel model = HandModel::Load(test::MeshPath());
    const CameraRig rig = CameraRig::Load(test::RigPath());
    OffscreenRenderer renderer(320, 240);
    cases_ = new std::vector<Case>();
    PosedMesh mesh;
    for (int k = 0; k < 10; ++k) {
      const HandPose pose = SynergyKeyPose(4242, k);
      model.Pose(pose, Handedness::kRight, &mesh);
      Case c{pose, {}};
      for (int cam = 0; cam < 2; ++cam) {
        renderer.RenderMask(mesh, rig.cameras[cam], &c.masks[cam]);
        c.masks[cam] = c.masks[cam].clone();
      }
      cases_->push_back(c);
    }
  }
  static void TearDownTestSuite() {
    delete cases_;
    delete db_;
  }
  struct Case {
    HandPose truth;
    std::array<cv::Mat, 2> masks;
  };
  static PoseDatabase* db_;
  static std::vector<Case>* cases_;
};
PoseDatabase* PoseRefinerTest::db_ = nullptr;
std::vector<PoseRefinerTest::Case>* PoseRefinerTest::cases_ = nullptr;

TEST_F(PoseRefinerTest, BringsTheLookupCloserToPosesTheDatabaseDoesNotHold) {
  EstimatorOptions lookup_only;
  lookup_only.filter.enabled = false;
  // From the blend of the nearest entries: on this small database the local
  // regression's 48 entries reach poses far apart, and from its start the fit
  // gains less than from the blend's; on the natural database it is the other
  // way round.
  lookup_only.regression.neighbors = 0;
  EstimatorOptions refined = lookup_only;
  refined.refine.enabled = true;
  PoseEstimator a(*db_, lookup_only), b(*db_, refined);
  double before = 0, after = 0;
  int n = 0;
  for (const Case& c : *cases_) {
    const Estimate ea = a.FromMasks(c.masks, 0), eb = b.FromMasks(c.masks, 0);
    ASSERT_TRUE(ea.hand && eb.hand) << ea.note << eb.note;
    EXPECT_GT(eb.fit_evaluations, 1);
    EXPECT_LE(eb.fit_after, eb.fit_before);
    EXPECT_EQ(ea.fit_evaluations, 0);
    before += FingerMae(ea.raw, c.truth);
    after += FingerMae(eb.raw, c.truth);
    ++n;
  }
  before /= n, after /= n;
  // The small database's nearest entries are far from these poses (12 degrees),
  // farther than the descent reaches well: it must still gain (1.7 here).
  EXPECT_LT(after, before - 0.7) << "finger MAE " << before << " -> " << after;
}

TEST_F(PoseRefinerTest, FindsThePoseFromAStartNearIt) {
  // The fit as a local method: from the true pose put off by up to 8 degrees a
  // finger DOF, against the OSMesa masks, the CPU renders must lead back
  // towards it: the descent alone 3.4 -> 2.4 degrees here. The finger search
  // first still gains, less (to 3.1): with every DOF off, a finger's grid
  // point that makes up for the others' errors can beat its true angles, and
  // the descent then stays there; from the lookup's starts on the test sets
  // it gains (docs/matcher.md).
  const HandModel model = HandModel::Load(test::MeshPath());
  const CameraRig rig = CameraRig::Load(test::RigPath());
  RefineOptions descent_alone;
  descent_alone.finger_search_deg = 0;
  PoseRefiner descent(descent_alone, model, rig, Handedness::kRight, FeatureOptions{});
  PoseRefiner searched(RefineOptions{}, model, rig, Handedness::kRight, FeatureOptions{});
  std::mt19937 random(7);
  double before = 0, after_descent = 0, after_search = 0;
  for (const Case& c : *cases_) {
    std::array<FineView, 2> observed;
    ASSERT_NO_FATAL_FAILURE(Observe(descent, c.masks, &observed));
    const HandPose start = PutOff(c.truth, &random);
    HandPose refined = start, refined_searched = start;
    refined.deg = descent.Refine(observed, start, /*parallel=*/false).deg;
    refined_searched.deg = searched.Refine(observed, start, /*parallel=*/false).deg;
    before += FingerMae(start, c.truth);
    after_descent += FingerMae(refined, c.truth);
    after_search += FingerMae(refined_searched, c.truth);
  }
  EXPECT_LT(after_descent, 0.8 * before) << "finger MAE " << before << " -> " << after_descent;
  EXPECT_LT(after_search, 0.97 * before) << "finger MAE " << before << " -> " << after_search;
}

TEST_F(PoseRefinerTest, TheFingerSearchReachesFartherThanTheDescent) {
  // The index finger put 10 degrees off at the MCP and the PIP, and a descent
  // that can move each DOF 1.5 degrees: the search's grid (10 degrees either
  // way in steps of 5) holds the true angles, the descent alone cannot get
  // there.
  const HandModel model = HandModel::Load(test::MeshPath());
  const CameraRig rig = CameraRig::Load(test::RigPath());
  RefineOptions short_steps;
  short_steps.steps_deg = {1.5};
  short_steps.sweeps = 1;
  RefineOptions no_search = short_steps;
  no_search.finger_search_deg = 0;
  PoseRefiner with(short_steps, model, rig, Handedness::kRight, FeatureOptions{});
  PoseRefiner without(no_search, model, rig, Handedness::kRight, FeatureOptions{});
  const std::array<int, 2> index{static_cast<int>(Dof::kIndexMcpFlexion),
                                 static_cast<int>(Dof::kIndexPipFlexion)};
  double off_with = 0, off_without = 0;
  int n = 0;
  for (const Case& c : *cases_) {
    std::array<FineView, 2> observed;
    ASSERT_NO_FATAL_FAILURE(Observe(with, c.masks, &observed));
    HandPose start = c.truth;
    for (const int d : index) start.deg[d] += 10;
    start = start.Clamped();
    const RefineResult a = with.Refine(observed, start, /*parallel=*/true);
    const RefineResult b = without.Refine(observed, start, /*parallel=*/true);
    for (const int d : index) {
      off_with += std::abs(a.deg[d] - c.truth.deg[d]);
      off_without += std::abs(b.deg[d] - c.truth.deg[d]);
      ++n;
    }
  }
  off_with /= n, off_without /= n;
  EXPECT_GT(off_without, 6) << "the descent alone came back " << 10 - off_without << " degrees";
  EXPECT_LT(off_with, 4) << "index MCP and PIP " << off_with << " degrees off";
}

TEST_F(PoseRefinerTest, AFirmerPullHoldsItsAnglesNearerTheStart) {
  // The pull's unit per DOF: the DOFs given a small unit (half a degree: a
  // pull 400 times the uniform one's) stay near where the fit started.
  const HandModel model = HandModel::Load(test::MeshPath());
  const CameraRig rig = CameraRig::Load(test::RigPath());
  PoseRefiner refiner(RefineOptions{}, model, rig, Handedness::kRight, FeatureOptions{});
  PullUnits firm_index = UniformPull();
  const std::array<int, 3> index{static_cast<int>(Dof::kIndexMcpFlexion),
                                 static_cast<int>(Dof::kIndexPipFlexion),
                                 static_cast<int>(Dof::kIndexSpread)};
  for (const int d : index) firm_index[d] = 0.5;
  std::mt19937 random(11);
  double moved_uniform = 0, moved_firm = 0;
  for (const Case& c : *cases_) {
    std::array<FineView, 2> observed;
    ASSERT_NO_FATAL_FAILURE(Observe(refiner, c.masks, &observed));
    const HandPose start = PutOff(c.truth, &random);
    const RefineResult uniform = refiner.Refine(observed, start, false);
    const RefineResult firm = refiner.Refine(observed, start, false, firm_index);
    for (const int d : index) {
      moved_uniform += std::abs(uniform.deg[d] - start.deg[d]);
      moved_firm += std::abs(firm.deg[d] - start.deg[d]);
    }
  }
  EXPECT_GT(moved_uniform, 0);
  EXPECT_LT(moved_firm, 0.5 * moved_uniform)
      << "index moved " << moved_uniform << " -> " << moved_firm << " degrees in all";
}

TEST_F(PoseRefinerTest, TwoThreadsGiveTheAnswerOfOne) {
  // With `parallel` a second trial renders while the first does, as if the
  // first failed; what the descent keeps must be what one thread keeps.
  const HandModel model = HandModel::Load(test::MeshPath());
  const CameraRig rig = CameraRig::Load(test::RigPath());
  PoseRefiner one(RefineOptions{}, model, rig, Handedness::kRight, FeatureOptions{});
  PoseRefiner two(RefineOptions{}, model, rig, Handedness::kRight, FeatureOptions{});
  std::mt19937 random(11);
  std::uniform_real_distribution<double> offset(-10, 10);
  int extra_renders = 0;
  for (const Case& c : *cases_) {
    std::array<FineView, 2> observed;
    ASSERT_NO_FATAL_FAILURE(Observe(one, c.masks, &observed));
    HandPose start = c.truth;
    for (int d = 0; d < kNumDofs; ++d) start.deg[d] += offset(random);
    const RefineResult a = one.Refine(observed, start, /*parallel=*/false);
    const RefineResult b = two.Refine(observed, start, /*parallel=*/true);
    EXPECT_EQ(a.cost_after, b.cost_after);
    for (int d = 0; d < kNumDofs; ++d) EXPECT_EQ(a.deg[d], b.deg[d]) << DofTable()[d].name;
    extra_renders += b.evaluations - a.evaluations;
  }
  // The second trial is wasted when the first is kept, a few percent of them.
  EXPECT_GT(extra_renders, 0);
}

TEST_F(PoseRefinerTest, ARenderOfTheStartIsAFixedPoint) {
  // Observed = the refiner's own render of the start: nothing can do better.
  const HandModel model = HandModel::Load(test::MeshPath());
  const CameraRig rig = CameraRig::Load(test::RigPath());
  PoseRefiner refiner(RefineOptions{}, model, rig, Handedness::kRight, FeatureOptions{});
  const HandPose start = cases_->front().truth;
  PosedMesh mesh;
  model.Pose(start, Handedness::kRight, &mesh);
  const FeatureExtractor features;
  std::array<FineView, 2> observed;
  SilhouetteRasterizer rasterizer;
  for (int cam = 0; cam < 2; ++cam) {
    cv::Mat mask, upright;
    cv::Rect cutout;
    rasterizer.Render(mesh, rig.cameras[cam], &mask);
    ASSERT_TRUE(features.Extract(mask, &upright, &cutout).ok());
    observed[cam] = refiner.Observe(upright, cutout);
  }
  const RefineResult r = refiner.Refine(observed, start, /*parallel=*/true);
  EXPECT_EQ(r.cost_before, 0.0);
  EXPECT_EQ(r.cost_after, 0.0);
  for (int d = 0; d < kNumDofs; ++d) EXPECT_DOUBLE_EQ(r.deg[d], start.Clamped().deg[d]) << d;
}

TEST_F(PoseRefinerTest, RefusesAMeshThatIsNotTheDatabases) {
  EstimatorOptions o;
  o.refine.enabled = true;
  o.refine.mesh_path = std::string(HANDPOSE_MODELS_DIR) + "/webxr-generic-hand/left.glb";
  EXPECT_THROW(PoseEstimator(*db_, o), InputError);
  o.refine.mesh_path.clear();
  o.refine.grid = 1;
  EXPECT_THROW(PoseEstimator(*db_, o), InputError);
  o.refine.grid = 32;
  o.refine.scale = 0.1;
  EXPECT_THROW(PoseEstimator(*db_, o), InputError);
  o.refine.scale = 1;
  o.refine.finger_search_step_deg = 0.5;  // 20 steps either way
  EXPECT_THROW(PoseEstimator(*db_, o), InputError);
  o.refine.finger_search_step_deg = 5;
  o.refine.finger_search_deg = -1;
  EXPECT_THROW(PoseEstimator(*db_, o), InputError);
}

}  // namespace
}  // namespace handpose
