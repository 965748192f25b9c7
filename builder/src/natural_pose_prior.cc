#include "handpose/builder/natural_pose_prior.h"

#include <algorithm>
#include <cmath>

#include "counter_random.h"
#include "handpose/hand/fingers.h"

namespace handpose {
namespace {

double Clamp01(double x) { return std::clamp(x, 0.0, 1.0); }

}  // namespace

HandPose SampleNaturalPose(uint64_t seed, uint64_t index, double decoupling) {
  CounterRandom r(seed, index);
  HandPose p;
  const double closure = r.Uniform();
  // Correlated finger deviations along the hand.
  double z[4];
  z[0] = r.Normal();
  z[1] = 0.6 * z[0] + 0.8 * r.Normal();
  z[2] = 0.7 * z[1] + 0.714 * r.Normal();
  z[3] = 0.8 * z[2] + 0.6 * r.Normal();
  double flex[4];
  for (int f = 0; f < 4; ++f) flex[f] = Clamp01(closure + 0.18 * z[f]);
  if (r.Uniform() < 0.3) {  // one finger leaves the others
    const int f = static_cast<int>(r.Uniform() * 4) % 4;
    flex[f] = r.Uniform();
  }
  // MCP and PIP apart (the hook grip: MCP straight, PIP bent; the flat
  // grip: the reverse), by a share of the hand common to its fingers and a
  // share of each finger's own, drawn only when asked so that a prior
  // without it gives the poses it always gave.
  double apart[4] = {0, 0, 0, 0};
  if (decoupling > 0) {
    const double common = r.Normal();
    for (double& a : apart) a = decoupling * (0.7 * common + 0.7 * r.Normal());
  }
  const double spread_max[4] = {18, 8, 15, 25};
  const double openness = 1.0 - (flex[0] + flex[1] + flex[2] + flex[3]) / 4.0;
  const double spread_amount = r.Uniform();
  for (int f = 0; f < 4; ++f) {
    const Finger finger = static_cast<Finger>(f + 1);
    const auto flexion = FlexionDofs(finger);  // MCP, PIP
    p[flexion[0]] = 90.0 * Clamp01(flex[f] + apart[f] + 0.08 * r.Normal()) - 5.0;
    p[flexion[1]] = 105.0 * Clamp01(flex[f] - apart[f] + 0.08 * r.Normal());
    p[SpreadDof(finger)] =
        spread_max[f] * Clamp01(openness * spread_amount + 0.1 * r.Normal()) + 3.0 * r.Normal();
  }
  p[Dof::kPalmArch] = 30.0 * Clamp01(0.5 * (flex[2] + flex[3]) + 0.15 * r.Normal());
  // Thumb along its path from extended (t = 0) to opposed and flexed (t = 1).
  const double t = r.Uniform() < 0.4 ? Clamp01(flex[0] + 0.15 * r.Normal()) : r.Uniform();
  p[Dof::kThumbCmFlexion] = -10.0 + 45.0 * t + 6.0 * r.Normal();
  p[Dof::kThumbCmAbduction] = 5.0 + 30.0 * t + 6.0 * r.Normal();
  // The thumb abducts off its path too (an "L" of thumb and index), when asked.
  if (decoupling > 0) p[Dof::kThumbCmAbduction] += 100.0 * decoupling * r.Normal();
  p[Dof::kThumbOpposition] = 35.0 * t + 6.0 * r.Normal();
  p[Dof::kThumbMcpFlexion] = 45.0 * Clamp01(t + 0.15 * r.Normal());
  p[Dof::kThumbIpFlexion] = 65.0 * Clamp01(t + 0.2 * r.Normal()) - 5.0;
  p[Dof::kWristFlexion] = 25.0 * r.Normal();
  p[Dof::kWristDeviation] = 5.0 + 10.0 * r.Normal();
  const DofInfo& rot = DofTable()[static_cast<int>(Dof::kForearmRotation)];
  p[Dof::kForearmRotation] = r.Uniform(rot.min_deg, rot.max_deg);
  return p.Clamped();
}

HandPose SampleUniformPose(uint64_t seed, uint64_t index) {
  CounterRandom r(seed, index);
  HandPose p;
  for (int d = 0; d < kNumDofs; ++d)
    p.deg[d] = r.Uniform(DofTable()[d].min_deg, DofTable()[d].max_deg);
  return p;
}

}  // namespace handpose
