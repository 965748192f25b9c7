#include "handpose/builder/synergy_motion.h"

#include <algorithm>
#include <array>
#include <string>
#include <utility>
#include <vector>

#include "counter_random.h"
#include "handpose/hand/fingers.h"

namespace handpose {
namespace {

// Streams apart from the key poses' (the same seed gives unrelated draws).
constexpr uint64_t kLetterStream = 0x5A17'0001, kDelayStream = 0x5A17'0002;

// The long fingers, index to little.
Finger LongFinger(int f) { return static_cast<Finger>(f + 1); }

// American fingerspelling, as this hand model can hold it (R's crossed fingers
// and the moving letters J and Z left out). Unnamed DOFs stay at 0: straight.
const std::vector<std::pair<const char*, const char*>>& Letters() {
  static const std::vector<std::pair<const char*, const char*>> letters = {
      {"A",
       "index_mcp_flexion=85,index_pip_flexion=100,middle_mcp_flexion=85,"
       "middle_pip_flexion=100,ring_mcp_flexion=85,ring_pip_flexion=100,"
       "little_mcp_flexion=85,little_pip_flexion=100,thumb_cm_abduction=5,"
       "thumb_cm_flexion=-5,palm_arch=10"},
      {"B", "thumb_cm_flexion=30,thumb_opposition=35,thumb_mcp_flexion=45,thumb_ip_flexion=30"},
      {"C",
       "index_mcp_flexion=35,index_pip_flexion=50,middle_mcp_flexion=35,"
       "middle_pip_flexion=50,ring_mcp_flexion=35,ring_pip_flexion=50,"
       "little_mcp_flexion=35,little_pip_flexion=50,thumb_cm_abduction=35,"
       "thumb_opposition=20,thumb_mcp_flexion=15,thumb_ip_flexion=20,palm_arch=15"},
      {"D",
       "middle_mcp_flexion=60,middle_pip_flexion=75,ring_mcp_flexion=65,"
       "ring_pip_flexion=75,little_mcp_flexion=70,little_pip_flexion=75,"
       "thumb_cm_flexion=25,thumb_opposition=35,thumb_mcp_flexion=30,thumb_ip_flexion=25"},
      {"E",
       "index_mcp_flexion=25,index_pip_flexion=105,middle_mcp_flexion=25,"
       "middle_pip_flexion=105,ring_mcp_flexion=25,ring_pip_flexion=105,"
       "little_mcp_flexion=25,little_pip_flexion=105,thumb_cm_flexion=35,"
       "thumb_opposition=30,thumb_mcp_flexion=50,thumb_ip_flexion=60"},
      {"F",
       "index_mcp_flexion=50,index_pip_flexion=65,middle_spread=-5,ring_spread=8,"
       "little_spread=18,thumb_cm_flexion=25,thumb_opposition=30,thumb_mcp_flexion=30,"
       "thumb_ip_flexion=25"},
      {"I",
       "index_mcp_flexion=85,index_pip_flexion=100,middle_mcp_flexion=85,"
       "middle_pip_flexion=100,ring_mcp_flexion=85,ring_pip_flexion=100,little_spread=5,"
       "thumb_cm_flexion=30,thumb_opposition=25,thumb_mcp_flexion=40,thumb_ip_flexion=35"},
      {"O",
       "index_mcp_flexion=45,index_pip_flexion=60,middle_mcp_flexion=45,"
       "middle_pip_flexion=60,ring_mcp_flexion=45,ring_pip_flexion=60,"
       "little_mcp_flexion=45,little_pip_flexion=60,thumb_cm_flexion=25,"
       "thumb_cm_abduction=25,thumb_opposition=35,thumb_mcp_flexion=25,thumb_ip_flexion=30,"
       "palm_arch=20"},
      {"S",
       "index_mcp_flexion=90,index_pip_flexion=105,middle_mcp_flexion=90,"
       "middle_pip_flexion=105,ring_mcp_flexion=90,ring_pip_flexion=105,"
       "little_mcp_flexion=90,little_pip_flexion=105,thumb_cm_flexion=35,"
       "thumb_opposition=30,thumb_mcp_flexion=35,thumb_ip_flexion=15,palm_arch=15"},
      {"U",
       "ring_mcp_flexion=85,ring_pip_flexion=100,little_mcp_flexion=85,"
       "little_pip_flexion=100,index_spread=-3,middle_spread=-3,thumb_cm_flexion=30,"
       "thumb_opposition=30,thumb_mcp_flexion=40,thumb_ip_flexion=35"},
      {"V",
       "ring_mcp_flexion=85,ring_pip_flexion=100,little_mcp_flexion=85,"
       "little_pip_flexion=100,index_spread=14,middle_spread=-10,thumb_cm_flexion=30,"
       "thumb_opposition=30,thumb_mcp_flexion=40,thumb_ip_flexion=35"},
      {"W",
       "little_mcp_flexion=80,little_pip_flexion=100,index_spread=12,ring_spread=12,"
       "thumb_cm_flexion=35,thumb_opposition=35,thumb_mcp_flexion=40,thumb_ip_flexion=40"},
      {"X",
       "index_mcp_flexion=10,index_pip_flexion=85,middle_mcp_flexion=85,"
       "middle_pip_flexion=100,ring_mcp_flexion=85,ring_pip_flexion=100,"
       "little_mcp_flexion=85,little_pip_flexion=100,thumb_cm_flexion=25,"
       "thumb_opposition=25,thumb_mcp_flexion=35,thumb_ip_flexion=30"},
      {"Y",
       "index_mcp_flexion=85,index_pip_flexion=100,middle_mcp_flexion=85,"
       "middle_pip_flexion=100,ring_mcp_flexion=85,ring_pip_flexion=100,little_spread=25,"
       "thumb_cm_abduction=40,thumb_cm_flexion=-15"},
  };
  return letters;
}

HandPose SynergyPose(uint64_t seed, int k) {
  CounterRandom r(seed, static_cast<uint64_t>(k));
  const double s1 = r.Uniform(-1, 1);             // closure about the rest posture
  const double s2 = 0.5 * r.Normal();             // PIP against MCP
  const double s3 = 0.4 * r.Normal();             // the little-finger side against the index side
  const double closes[4] = {0.8, 1.0, 1.1, 1.2};  // S1's weight per finger
  const double side[4] = {-1.0, -1.0 / 3, 1.0 / 3, 1.0};  // S3's
  const double spread_open[4] = {12, 4, 10, 20};
  const double open = 0.5 * (1 - s1) * r.Uniform(0.3, 1.0);
  HandPose p;
  for (int f = 0; f < 4; ++f) {
    const auto flexion = FlexionDofs(LongFinger(f));  // MCP, PIP
    p[flexion[0]] = 30 + 45 * s1 * closes[f] - 25 * s2 + 30 * s3 * side[f] + 5 * r.Normal();
    p[flexion[1]] = 35 + 50 * s1 * closes[f] + 35 * s2 + 25 * s3 * side[f] + 5 * r.Normal();
    p[SpreadDof(LongFinger(f))] = spread_open[f] * open + 3 * r.Normal();
  }
  p[Dof::kPalmArch] = 10 + 12 * s1 + 8 * s3 + 4 * r.Normal();
  p[Dof::kThumbCmFlexion] = 10 + 20 * s1 - 10 * s2 + 5 * r.Normal();
  p[Dof::kThumbCmAbduction] = 20 - 10 * s1 + 10 * s2 + 5 * r.Normal();
  p[Dof::kThumbOpposition] = 15 + 15 * s1 - 12 * s3 + 5 * r.Normal();
  p[Dof::kThumbMcpFlexion] = 15 + 20 * s1 + 6 * r.Normal();
  p[Dof::kThumbIpFlexion] = 20 + 25 * s1 + 10 * s2 + 8 * r.Normal();
  p[Dof::kWristFlexion] = r.Uniform(-40, 50);
  p[Dof::kWristDeviation] = r.Uniform(-10, 25);
  p[Dof::kForearmRotation] = 35 * r.Normal();
  return p.Clamped();
}

// The minimum-jerk profile: position 0 to 1 with zero speed and acceleration at both ends.
double MinimumJerk(double t) { return t * t * t * (10 - 15 * t + 6 * t * t); }

// The effector each DOF belongs to: 0-3 the fingers, 4 the thumb, 5 the palm's
// arch, 6 the wrist and forearm.
int EffectorOf(int dof) {
  const Dof d = static_cast<Dof>(dof);
  for (int f = 0; f < 4; ++f) {
    const auto flexion = FlexionDofs(LongFinger(f));
    if (d == flexion[0] || d == flexion[1] || d == SpreadDof(LongFinger(f))) return f;
  }
  if (dof < static_cast<int>(Dof::kIndexMcpFlexion)) return 4;
  return d == Dof::kPalmArch ? 5 : 6;
}

}  // namespace

HandPose SynergyKeyPose(uint64_t seed, int k) {
  HandPose p = SynergyPose(seed, k);
  if (k % 4 != 3) return p;
  CounterRandom r(seed ^ kLetterStream, static_cast<uint64_t>(k));
  const auto& letter = Letters()[r.Next() % Letters().size()];
  HandPose shape = HandPose::Parse(letter.second, letter.first);
  for (int d = kNumFingerDofs; d < kNumDofs; ++d) shape.deg[d] = p.deg[d];  // the arm's as drawn
  return shape;
}

HandPose SynergyTransition(const HandPose& a, const HandPose& b, double t, uint64_t seed, int k) {
  constexpr int kEffectors = 7;
  constexpr double kDuration = 0.6, kMaxDelay = 1.0 - kDuration;
  CounterRandom r(seed ^ kDelayStream, static_cast<uint64_t>(k));
  std::array<double, kEffectors> delay;
  for (double& d : delay) d = r.Uniform(0, kMaxDelay);
  HandPose p;
  for (int d = 0; d < kNumDofs; ++d) {
    const double local = std::clamp((t - delay[EffectorOf(d)]) / kDuration, 0.0, 1.0);
    p.deg[d] = a.deg[d] + MinimumJerk(local) * (b.deg[d] - a.deg[d]);
  }
  return p;
}

}  // namespace handpose
