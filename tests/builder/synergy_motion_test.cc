#include "handpose/builder/synergy_motion.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "handpose/builder/natural_pose_prior.h"

namespace handpose {
namespace {

double Distance(const HandPose& a, const HandPose& b) {
  double d2 = 0;
  for (int d = 0; d < kNumDofs; ++d) d2 += (a.deg[d] - b.deg[d]) * (a.deg[d] - b.deg[d]);
  return std::sqrt(d2);
}

double NearestDistance(const HandPose& q, const std::vector<HandPose>& set) {
  double best = std::numeric_limits<double>::infinity();
  for (const HandPose& p : set) best = std::min(best, Distance(q, p));
  return best;
}

TEST(SynergyMotion, KeyPosesAreRepeatableAndInRange) {
  for (int k = 0; k < 200; ++k) {
    const HandPose p = SynergyKeyPose(7, k);
    EXPECT_EQ(p.deg, SynergyKeyPose(7, k).deg);
    for (int d = 0; d < kNumDofs; ++d) {
      EXPECT_GE(p.deg[d], DofTable()[d].min_deg) << k << " " << DofTable()[d].name;
      EXPECT_LE(p.deg[d], DofTable()[d].max_deg) << k << " " << DofTable()[d].name;
    }
  }
  EXPECT_NE(SynergyKeyPose(7, 0).deg, SynergyKeyPose(8, 0).deg);
}

// The point of the model: its poses lie off the database's prior. A sample of
// the prior stands for the database; poses of the prior drawn apart lie nearer
// to it than the synergy model's do.
TEST(SynergyMotion, PosesLieOutsideTheDatabasePrior) {
  std::vector<HandPose> database;
  for (int i = 0; i < 20000; ++i) database.push_back(SampleNaturalPose(1, i));
  double in_prior = 0, out_of_prior = 0;
  const int n = 300;
  for (int i = 0; i < n; ++i) {
    in_prior += NearestDistance(SampleNaturalPose(2, i), database) / n;
    out_of_prior += NearestDistance(SynergyKeyPose(2, i), database) / n;
  }
  EXPECT_GT(out_of_prior, 1.2 * in_prior) << in_prior << " " << out_of_prior;
}

TEST(SynergyMotion, TransitionsEndAtTheKeysWithFingersOutOfStep) {
  const HandPose a;  // straight
  const HandPose b = HandPose::Parse(
      "index_pip_flexion=90,middle_pip_flexion=90,ring_pip_flexion=90,little_pip_flexion=90,"
      "thumb_ip_flexion=60");
  EXPECT_EQ(SynergyTransition(a, b, 0, 3, 4).deg, a.deg);
  for (int d = 0; d < kNumDofs; ++d) {
    EXPECT_NEAR(SynergyTransition(a, b, 1, 3, 4).deg[d], b.deg[d], 1e-9);
  }
  // Halfway, the effectors are at different shares of their way (delays).
  const HandPose mid = SynergyTransition(a, b, 0.5, 3, 4);
  std::vector<double> shares;
  for (const Dof d : {Dof::kIndexPipFlexion, Dof::kMiddlePipFlexion, Dof::kRingPipFlexion,
                      Dof::kLittlePipFlexion, Dof::kThumbIpFlexion}) {
    const int i = static_cast<int>(d);
    shares.push_back((mid.deg[i] - a.deg[i]) / (b.deg[i] - a.deg[i]));
  }
  ASSERT_GE(shares.size(), 2u);
  EXPECT_GT(*std::max_element(shares.begin(), shares.end()) -
                *std::min_element(shares.begin(), shares.end()),
            0.1);
}

}  // namespace
}  // namespace handpose
