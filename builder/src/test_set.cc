#include "handpose/builder/test_set.h"

#include <nlohmann/json.hpp>

#include <fmt/format.h>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "handpose/builder/test_clip.h"
#include "handpose/core/error.h"
#include "handpose/core/log.h"

namespace handpose {
namespace {

// The three "subjects" of the paper's evaluation, from the one mesh.
HandShape Subject(const std::string& name) {
  HandShape s;
  if (name == "large") {  // an athletic man's hand: 1.15x, broader
    s.scale = 1.15;
    s.palm_breadth = 1.08;
    s.finger_thickness = 1.1;
  } else if (name == "small") {  // a small hand, slimmer fingers
    s.scale = 0.88;
    s.finger_thickness = 0.85;
  }
  return s;
}

// The subjects' skin, light to dark.
SkinTone SkinOf(const std::string& subject) {
  return subject == "large"   ? SkinTone::kDark
         : subject == "small" ? SkinTone::kMedium
                              : SkinTone::kLight;
}

const std::vector<std::string>& AllSets() {
  // New sets go last: a clip's seed comes from its set's place here.
  static const std::vector<std::string> v = {"natural", "uniform", "handfree", "synergy"};
  return v;
}
const std::vector<std::string>& AllSubjects() {
  static const std::vector<std::string> v = {"base", "large", "small"};
  return v;
}
const std::vector<std::string>& AllConditions() {
  static const std::vector<std::string> v = {"nominal", "placed", "noisy",  "clutter",
                                             "photo",   "shadow", "webcam", "sleeve"};
  return v;
}

int IndexIn(const std::vector<std::string>& v, const std::string& x) {
  return static_cast<int>(std::find(v.begin(), v.end(), x) - v.begin());
}

// The recording conditions (docs/matcher.md has the table):
//  nominal: the database's rig; placed: each camera moved up to 15 degrees round
//  the hand, 20% nearer or farther, rolled up to 30 degrees; noisy: sensor noise,
//  the lighting 20% darker than when the background was taken, a few shapes on
//  the background; clutter: a cluttered room with skin-like hues and texture
//  behind the hand; photo: a photograph; shadow: the hand's shadow on the
//  background and a warmer, 15% darker light; webcam: shot and read noise, JPEG
//  at quality 75, motion blur, auto exposure and white balance drifting 12%;
//  sleeve: a cloth sleeve over the forearm.
ClipConditions Conditions(const std::string& name) {
  ClipConditions c;
  if (name == "placed") {
    c.orbit_deg = 15;
    c.distance_spread = 0.2;
    c.roll_deg = 30;
  } else if (name == "noisy") {
    c.noise_sigma = 6;
    c.brightness = 0.8;
    c.clutter = true;
  } else if (name == "clutter") {
    c.backdrop = Backdrop::kClutter;
    c.noise_sigma = 3;
  } else if (name == "photo") {
    c.backdrop = Backdrop::kPhoto;
    c.noise_sigma = 3;
  } else if (name == "shadow") {
    c.shadow = true;
    c.brightness = 0.85;
    c.white_balance = {0.92, 1.0, 1.08};
  } else if (name == "webcam") {
    c.noise_sigma = 3;
    c.shot_noise = 0.6;
    c.jpeg_quality = 75;
    c.motion_blur = true;
    c.drift = 0.12;
  } else if (name == "sleeve") {
    c.sleeve = true;
  }
  return c;
}

// Slow and fast motion: frames between key poses, by subject.
int FramesPerPose(const std::string& subject) {
  return subject == "large" ? 10 : subject == "small" ? 30 : 20;
}

}  // namespace

void TestSetOptions::Check() const {
  namespace fs = std::filesystem;
  if (out_dir.empty()) throw InputError("--out", "an output folder is required");
  if (frames < 1) throw InputError("--frames", "must be positive");
  const auto check = [](const std::vector<std::string>& v, std::vector<std::string> allowed,
                        const char* what) {
    if (v.empty()) throw InputError(what, "empty");
    for (const auto& x : v) {
      if (std::find(allowed.begin(), allowed.end(), x) == allowed.end()) {
        throw InputError(what, fmt::format("unknown '{}'", x));
      }
    }
  };
  check(sets, AllSets(), "--sets");
  check(subjects, AllSubjects(), "--subjects");
  check(conditions, AllConditions(), "--conditions");
}

int WriteTestSet(const TestSetOptions& o) {
  o.Check();
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(o.out_dir, ec);
  if (!fs::is_directory(o.out_dir)) throw InputError(o.out_dir, "cannot create the folder");
  nlohmann::ordered_json index;
  index["format"] = "handpose-testset";
  index["version"] = 2;  // 2: ground-truth masks, hand-free clips, the conditions in full
  index["seed"] = o.seed;
  int total = 0;
  for (const std::string& set : o.sets) {
    for (const std::string& subject : o.subjects) {
      // Hand-free clips (the lighting changing, an object crossing) need no subjects.
      if (set == "handfree" && subject != o.subjects.front()) continue;
      for (const std::string& condition : o.conditions) {
        ClipOptions clip;
        clip.out_dir = fmt::format("{}/{}-{}-{}", o.out_dir, set, subject, condition);
        fs::create_directories(clip.out_dir, ec);
        clip.mesh_path = o.mesh_path;
        clip.rig_path = o.rig_path;
        clip.shape = Subject(subject);
        clip.motion = set == "handfree" ? Motion::kNatural : MotionNamed(set);
        clip.conditions = Conditions(condition);
        clip.conditions.skin = SkinOf(subject);
        if (set == "handfree") {
          clip.script = {"away"};
          clip.conditions.moving_object = true;
          clip.conditions.drift = std::max(clip.conditions.drift, 0.15);
        }
        // A seed of its own for every clip, the same whichever clips are chosen.
        clip.seed = o.seed * 1000 +
                    (IndexIn(AllSets(), set) * 3 + IndexIn(AllSubjects(), subject)) * 16 +
                    IndexIn(AllConditions(), condition);
        clip.frames = o.frames;
        clip.background_frames = o.background_frames;
        clip.frames_per_pose = FramesPerPose(subject);
        WriteTestClip(clip);
        total += set == "handfree" ? 0 : o.frames;
        nlohmann::ordered_json entry = {{"dir", fs::path(clip.out_dir).filename().string()},
                                        {"set", set},
                                        {"subject", subject},
                                        {"condition", condition},
                                        {"seed", clip.seed},
                                        {"frames_per_pose", clip.frames_per_pose},
                                        {"frames", o.frames},
                                        {"background_frames", o.background_frames}};
        entry["conditions"] = ConditionsJson(clip.conditions);
        index["clips"].push_back(entry);
        LogInfo("testset: {} ({} frame pairs)", clip.out_dir, o.frames);
      }
    }
  }
  std::ofstream(o.out_dir + "/testset.json") << index.dump(2) << "\n";
  return total;
}

}  // namespace handpose
