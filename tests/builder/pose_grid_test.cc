#include "handpose/builder/pose_grid.h"

#include <gtest/gtest.h>

#include <cmath>

#include "handpose/builder/natural_pose_prior.h"
#include "handpose/core/error.h"
#include "test_paths.h"

namespace handpose {
namespace {

std::string GridPath(const char* name) {
  return std::string(HANDPOSE_MODELS_DIR) + "/grids/" + name;
}

TEST(PoseGrid, BundledGridsHaveTheDocumentedSizes) {
  const PoseGrid paper = PoseGrid::Load(GridPath("paper.yaml"));
  EXPECT_EQ(paper.size(), 771456u);  // the paper: 772,576; the issue: 770,000 +/- 5,000
  ASSERT_EQ(paper.patterns().size(), 2u);
  EXPECT_EQ(paper.patterns()[0].size(), 376320u);  // basic
  EXPECT_EQ(paper.patterns()[1].size(), 395136u);  // additional
  EXPECT_EQ(PoseGrid::Load(GridPath("natural.yaml")).size(), 771456u);
  EXPECT_EQ(PoseGrid::Load(GridPath("mixed.yaml")).size(), 771456u);
  const PoseGrid small = PoseGrid::Load(GridPath("small.yaml"));
  EXPECT_GE(small.size(), 2000u);
  EXPECT_LE(small.size(), 10000u);
}

TEST(PoseGrid, LastAxisVariesFastestAndLinkedDofsMoveTogether) {
  const PoseGrid g = PoseGrid::Parse(R"(
patterns:
  - name: a
    fixed: {thumb_cm_flexion: 10}
    axes:
      - {wrist_flexion: [-20, 20]}
      - {index_mcp_flexion: {from: 0, to: 90, stages: 4}, index_pip_flexion: [0, 10, 20, 30]}
  - name: b
    sample: natural
    count: 5
    seed: 3
)",
                                     "test");
  ASSERT_EQ(g.size(), 8u + 5u);
  const HandPose p5 = g.PoseAt(5);  // wrist stage 1, index stage 1
  EXPECT_DOUBLE_EQ(p5[Dof::kWristFlexion], 20);
  EXPECT_DOUBLE_EQ(p5[Dof::kIndexMcpFlexion], 30);
  EXPECT_DOUBLE_EQ(p5[Dof::kIndexPipFlexion], 10);
  EXPECT_DOUBLE_EQ(p5[Dof::kThumbCmFlexion], 10);
  EXPECT_EQ(g.PoseAt(8).deg, SampleNaturalPose(3, 0).deg);
  EXPECT_EQ(g.PoseAt(12).deg, SampleNaturalPose(3, 4).deg);
}

TEST(PoseGrid, NaturalSamplesTakeTheirDecoupling) {
  const PoseGrid g = PoseGrid::Parse(
      "patterns:\n  - {name: a, sample: natural, count: 3, seed: 3, decoupling: 0.15}\n", "test");
  EXPECT_EQ(g.PoseAt(2).deg, SampleNaturalPose(3, 2, 0.15).deg);
  EXPECT_NE(g.PoseAt(2).deg, SampleNaturalPose(3, 2).deg);
}

TEST(PoseGrid, BadGridsNameTheLine) {
  const auto error = [](const std::string& text) {
    try {
      PoseGrid::Parse(text, "g.yaml");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string head = "patterns:\n  - name: p\n    axes:\n";
  EXPECT_EQ(error(head + "      - {index_pop: [1, 2]}\n"),
            "g.yaml: line 4: unknown DOF 'index_pop'");
  EXPECT_NE(error(head + "      - {wrist_flexion: {from: 20, to: -20, stages: 3}}\n")
                .find("line 4: inverted range"),
            std::string::npos);
  EXPECT_NE(error(head + "      - {wrist_flexion: []}\n").find("line 4: empty list"),
            std::string::npos);
  EXPECT_NE(error(head + "      - {wrist_flexion: [0, 500]}\n").find("outside its range"),
            std::string::npos);
  EXPECT_NE(error(head + "      - {wrist_flexion: [0, 5], index_spread: [1]}\n")
                .find("same number of stages"),
            std::string::npos);
  EXPECT_NE(error("patterns:\n  - name: s\n    sample: natural\n    count: 0\n")
                .find("line 4: pattern 's' yields 0 poses"),
            std::string::npos);
  EXPECT_NE(
      error("patterns:\n  - name: s\n    smaple: natural\n").find("line 3: unknown key 'smaple'"),
      std::string::npos);
  EXPECT_NE(error("patterns:\n  - {sample: uniform, count: 3, decoupling: 0.1}\n")
                .find("line 2: decoupling belongs to natural samples"),
            std::string::npos);
  EXPECT_NE(error("patterns:\n  - {sample: natural, count: 3, decoupling: -0.1}\n")
                .find("line 2: decoupling is a share of the closure, from 0 to 1"),
            std::string::npos);
  EXPECT_NE(error(head + "      - {wrist_flexion: [0, 5]}\n    decoupling: 0.1\n")
                .find("count, seed and decoupling belong to samples"),
            std::string::npos);
  EXPECT_NE(error("patterns: [\n").find("g.yaml: line"), std::string::npos);
  EXPECT_THROW(PoseGrid::Load("/nonexistent/grid.yaml"), InputError);
}

double Correlation(bool natural, Dof a, Dof b, double decoupling = 0) {
  double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
  const int n = 5000;
  for (int i = 0; i < n; ++i) {
    const HandPose p = natural ? SampleNaturalPose(9, i, decoupling) : SampleUniformPose(9, i);
    sa += p[a], sb += p[b], saa += p[a] * p[a], sbb += p[b] * p[b], sab += p[a] * p[b];
  }
  const double ca = saa / n - (sa / n) * (sa / n), cb = sbb / n - (sb / n) * (sb / n);
  return (sab / n - (sa / n) * (sb / n)) / std::sqrt(ca * cb);
}

TEST(PoseGrid, SizesAreCheckedNeverWrapped) {
  const auto error = [](const std::string& text, uint64_t max_poses = kDefaultMaxGridPoses) {
    try {
      PoseGrid::Parse(text, "g.yaml", max_poses);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  // 2 x (2^63 - 1) + 3 poses once wrapped round to 1.
  EXPECT_NE(error("patterns:\n"
                  "  - {name: a, sample: natural, count: 9223372036854775807}\n"
                  "  - {name: b, sample: natural, count: 9223372036854775807}\n"
                  "  - {name: c, sample: natural, count: 3}\n")
                .find("g.yaml: line 2: pattern 'a' has more than 100000000 poses"),
            std::string::npos);
  const std::string four_axes =
      "patterns:\n  - name: p\n    axes:\n"
      "      - {index_pip_flexion: {from: 0, to: 90, stages: 100000}}\n"
      "      - {middle_pip_flexion: {from: 0, to: 90, stages: 100000}}\n"
      "      - {ring_pip_flexion: {from: 0, to: 90, stages: 100000}}\n"
      "      - {little_pip_flexion: {from: 0, to: 90, stages: 100000}}\n";
  EXPECT_NE(error(four_axes).find("line 5: pattern 'p' yields more than"), std::string::npos);
  EXPECT_NE(error(four_axes, (1ull << 32) - 1).find("yields more than 4294967295"),
            std::string::npos);  // 10^20 is more than any limit, never a wrapped count
  EXPECT_NE(error("patterns:\n  - axes:\n      - {index_pip_flexion: "
                  "{from: 0, to: 90, stages: 2000000000}}\n")
                .find("2000000000 stages are more than"),
            std::string::npos);
  EXPECT_EQ(error("patterns:\n  - {sample: natural, count: 100}\n", 100), "");
  EXPECT_NE(error("patterns:\n  - {sample: natural, count: 101}\n", 100), "");
}

TEST(NaturalPosePrior, NeighbouringFingersMoveTogetherAndStayInRange) {
  EXPECT_GT(Correlation(true, Dof::kRingMcpFlexion, Dof::kLittleMcpFlexion), 0.6);
  EXPECT_GT(Correlation(true, Dof::kIndexPipFlexion, Dof::kMiddlePipFlexion), 0.4);
  EXPECT_LT(std::abs(Correlation(false, Dof::kRingMcpFlexion, Dof::kLittleMcpFlexion)), 0.05);
  for (int i = 0; i < 2000; ++i) {
    const HandPose p = SampleNaturalPose(1, i);
    EXPECT_EQ(p.Clamped().deg, p.deg);
    EXPECT_EQ(SampleNaturalPose(1, i).deg, p.deg);  // a function of (seed, index)
  }
  EXPECT_NE(SampleNaturalPose(1, 0).deg, SampleNaturalPose(2, 0).deg);
}

// The share of poses whose index finger hooks (MCP straight, PIP bent) or lies
// flat (MCP bent, PIP straight): grips a real hand makes.
double HookedOrFlat(double decoupling) {
  int n = 0;
  const int poses = 5000;
  for (int i = 0; i < poses; ++i) {
    const HandPose p = SampleNaturalPose(4, i, decoupling);
    const double mcp = p[Dof::kIndexMcpFlexion], pip = p[Dof::kIndexPipFlexion];
    n += (mcp < 20 && pip > 50) || (mcp > 60 && pip < 30);
  }
  return static_cast<double>(n) / poses;
}

TEST(NaturalPosePrior, DecouplingHooksAndFlattensFingers) {
  EXPECT_LT(HookedOrFlat(0), 0.005);  // MCP and PIP follow the closure together
  EXPECT_GT(HookedOrFlat(0.15), 0.04);
  EXPECT_GT(HookedOrFlat(0.25), HookedOrFlat(0.15));
}

TEST(NaturalPosePrior, DecouplingLetsTheThumbAbductOffItsPath) {
  // Abduction and opposition both follow the thumb's path.
  EXPECT_GT(Correlation(true, Dof::kThumbCmAbduction, Dof::kThumbOpposition), 0.65);
  EXPECT_LT(Correlation(true, Dof::kThumbCmAbduction, Dof::kThumbOpposition, 0.15), 0.55);
}

}  // namespace
}  // namespace handpose
