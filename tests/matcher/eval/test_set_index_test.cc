#include "handpose/eval/test_set_index.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "handpose/core/error.h"
#include "test_paths.h"

namespace handpose {
namespace {

// A test set folder whose testset.json holds `text` (none when null).
std::string TestSet(const std::string& name, const char* text) {
  const std::string dir = test::TempPath(name);
  std::filesystem::create_directories(dir);
  if (text != nullptr) std::ofstream(dir + "/testset.json") << text;
  return dir;
}

// The error's message, which must name the index file.
std::string ErrorOf(const std::string& dir) {
  try {
    ReadTestSetIndex(dir);
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(dir + "/testset.json"), std::string::npos) << e.what();
    return e.what();
  }
  ADD_FAILURE() << dir << ": no error";
  return "";
}

TEST(TestSetIndex, ReadsTheClipsInOrder) {
  const std::string dir = TestSet("good", R"({"format": "handpose-testset", "version": 1,
    "clips": [{"dir": "synergy-base-nominal", "set": "synergy", "subject": "base",
               "condition": "nominal", "background_frames": 12},
              {"dir": "handfree-base-photo", "set": "handfree"}]})");
  const std::vector<TestSetClip> clips = ReadTestSetIndex(dir);
  ASSERT_EQ(clips.size(), 2u);
  EXPECT_EQ(clips[0].dir, "synergy-base-nominal");
  EXPECT_EQ(clips[0].subject, "base");
  EXPECT_EQ(clips[0].condition, "nominal");
  EXPECT_EQ(clips[0].background_frames, 12);
  EXPECT_EQ(clips[1].set, "handfree");
  EXPECT_EQ(clips[1].background_frames, 10);  // handdb testset's before it was recorded
}

TEST(TestSetIndex, RefusesWhatIsNoTestSetWithALineNamingTheFile) {
  EXPECT_NE(ErrorOf(TestSet("missing", nullptr)).find("cannot open"), std::string::npos);
  EXPECT_NE(ErrorOf(TestSet("truncated", R"({"format": "handpose-tes)")).find("not JSON"),
            std::string::npos);
  EXPECT_NE(ErrorOf(TestSet("other", R"({"format": "handpose-rig", "clips": []})"))
                .find("not a handpose test set index"),
            std::string::npos);
  EXPECT_NE(
      ErrorOf(TestSet("empty", R"({"format": "handpose-testset", "clips": []})")).find("no clips"),
      std::string::npos);
  EXPECT_NE(ErrorOf(TestSet("nodir", R"({"format": "handpose-testset", "clips": [{"set": "x"}]})"))
                .find("without its folder"),
            std::string::npos);
  EXPECT_NE(ErrorOf(TestSet("badframes", R"({"format": "handpose-testset",
              "clips": [{"dir": "a", "background_frames": "ten"}]})"))
                .find("background_frames"),
            std::string::npos);
}

}  // namespace
}  // namespace handpose
