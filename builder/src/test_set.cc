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

// The recording conditions: nominal (the database's rig), placed (each camera moved
// up to 15 degrees round the hand, 20% nearer or farther, rolled up to 30 degrees,
// so the forearm enters at other angles), noisy (sensor noise, the lighting 20%
// darker than when the background was taken, a cluttered background).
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
  check(sets, {"natural", "uniform"}, "--sets");
  check(subjects, {"base", "large", "small"}, "--subjects");
  check(conditions, {"nominal", "placed", "noisy"}, "--conditions");
}

int WriteTestSet(const TestSetOptions& o) {
  o.Check();
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(o.out_dir, ec);
  if (!fs::is_directory(o.out_dir)) throw InputError(o.out_dir, "cannot create the folder");
  nlohmann::ordered_json index;
  index["format"] = "handpose-testset";
  index["version"] = 1;
  index["seed"] = o.seed;
  int total = 0, k = 0;
  for (const std::string& set : o.sets) {
    for (const std::string& subject : o.subjects) {
      for (const std::string& condition : o.conditions) {
        ClipOptions clip;
        clip.out_dir = fmt::format("{}/{}-{}-{}", o.out_dir, set, subject, condition);
        fs::create_directories(clip.out_dir, ec);
        clip.mesh_path = o.mesh_path;
        clip.rig_path = o.rig_path;
        clip.shape = Subject(subject);
        clip.motion = set == "natural" ? Motion::kNatural : Motion::kUniform;
        clip.conditions = Conditions(condition);
        clip.seed = o.seed * 1000 + k++;  // a different seed for every clip and set
        clip.frames = o.frames;
        clip.background_frames = o.background_frames;
        clip.frames_per_pose = FramesPerPose(subject);
        WriteTestClip(clip);
        total += o.frames;
        index["clips"].push_back({{"dir", fs::path(clip.out_dir).filename().string()},
                                  {"set", set},
                                  {"subject", subject},
                                  {"condition", condition},
                                  {"seed", clip.seed},
                                  {"frames_per_pose", clip.frames_per_pose},
                                  {"orbit_deg", clip.conditions.orbit_deg},
                                  {"distance_spread", clip.conditions.distance_spread},
                                  {"roll_deg", clip.conditions.roll_deg},
                                  {"noise_sigma", clip.conditions.noise_sigma},
                                  {"brightness", clip.conditions.brightness},
                                  {"clutter", clip.conditions.clutter},
                                  {"frames", o.frames},
                                  {"background_frames", o.background_frames}});
        LogInfo("testset: {} ({} frame pairs)", clip.out_dir, o.frames);
      }
    }
  }
  std::ofstream(o.out_dir + "/testset.json") << index.dump(2) << "\n";
  return total;
}

}  // namespace handpose
