#include "handpose/eval/test_set_index.h"

#include <nlohmann/json.hpp>

#include <fstream>

#include "handpose/core/error.h"

namespace handpose {

std::vector<TestSetClip> ReadTestSetIndex(const std::string& testset_dir) {
  const std::string path = testset_dir + "/testset.json";
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot open (is this a folder written by handdb testset?)");
  const nlohmann::json index = nlohmann::json::parse(in, nullptr, false);
  if (index.is_discarded()) throw InputError(path, "not JSON");
  if (!index.is_object() || index.value("format", "") != "handpose-testset" ||
      !index.contains("clips") || !index["clips"].is_array()) {
    throw InputError(path, "not a handpose test set index");
  }
  if (index["clips"].empty()) throw InputError(path, "the test set has no clips");
  std::vector<TestSetClip> clips;
  for (const nlohmann::json& c : index["clips"]) {
    const auto text = [&](const char* key) {
      return c.contains(key) && c[key].is_string() ? c[key].get<std::string>() : std::string();
    };
    TestSetClip clip{text("dir"), text("set"), text("subject"), text("condition")};
    const nlohmann::json frames =
        c.is_object() ? c.value("background_frames", nlohmann::json(10)) : nlohmann::json();
    if (clip.dir.empty() || !frames.is_number_integer() || frames.get<int>() < 1) {
      throw InputError(path, "a clip without its folder (dir) or background_frames");
    }
    clip.background_frames = frames.get<int>();
    clips.push_back(std::move(clip));
  }
  return clips;
}

}  // namespace handpose
