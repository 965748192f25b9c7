#include "handpose/rgbd/skin_classifier.h"

#include <gtest/gtest.h>

namespace handpose {
namespace {

// Lit skin of the three rendered tones, and a blue shirt (R, G, B).
constexpr uint8_t kLight[3] = {200, 150, 120}, kDark[3] = {80, 52, 36}, kBlue[3] = {40, 60, 150};

TEST(SkinRules, ThePapersRulesFindLightSkinOnly) {
  EXPECT_TRUE(SunlightRule(kLight[0], kLight[1], kLight[2]));
  EXPECT_TRUE(HueRule(ToHsv(kLight[0], kLight[1], kLight[2])));
  // The paper's stated weakness: dark skin fails rule 5 (R > 95).
  EXPECT_FALSE(SunlightRule(kDark[0], kDark[1], kDark[2]));
  EXPECT_FALSE(ArtificialRule(kDark[0], kDark[1], kDark[2]));
  EXPECT_FALSE(SunlightRule(kBlue[0], kBlue[1], kBlue[2]));
  EXPECT_FALSE(HueRule(ToHsv(kBlue[0], kBlue[1], kBlue[2])));
  // Eq. 8 on a pure red and a pure blue.
  EXPECT_NEAR(ToHsv(255, 0, 0).h, 0, 1e-4);
  EXPECT_NEAR(ToHsv(0, 0, 255).h, 240, 1e-4);
}

TEST(SkinClassifier, AdaptiveModeLearnsDarkSkinThePaperMisses) {
  SkinClassifier paper(SkinMode::kPaper), adaptive(SkinMode::kAdaptive);
  EXPECT_FALSE(paper.IsSkin(kDark[0], kDark[1], kDark[2]));
  EXPECT_TRUE(adaptive.IsSkin(kDark[0], kDark[1], kDark[2]));  // rule 7 proposes it
  // A confirmed dark hand: its colours, a little varied.
  std::vector<Hsv> hand;
  for (int i = 0; i < 400; ++i)
    hand.push_back(ToHsv(static_cast<uint8_t>(70 + i % 25), static_cast<uint8_t>(46 + i % 15),
                         static_cast<uint8_t>(32 + i % 9)));
  for (int i = 0; i < SkinClassifier::kEvery; ++i) adaptive.Learn(hand);
  ASSERT_TRUE(adaptive.learned());
  EXPECT_TRUE(adaptive.IsSkin(kDark[0], kDark[1], kDark[2]));
  EXPECT_FALSE(adaptive.IsSkin(kBlue[0], kBlue[1], kBlue[2]));
  // Much brighter than the learned hand: outside its brightness band.
  EXPECT_FALSE(adaptive.IsSkin(250, 190, 160));
  adaptive.Forget();
  EXPECT_FALSE(adaptive.learned());
}

}  // namespace
}  // namespace handpose
