#include "handpose/robot/barrett_mapping.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <set>

#include "handpose/core/error.h"
#include "handpose/core/text_file.h"

namespace handpose {
namespace {

constexpr const char* kFormat = "handpose-robot-mapping";
constexpr int kVersion = 1;
constexpr const char* kFingerKeys[kBarrettFingers] = {"F1", "F2", "F3"};

std::string Where(const std::string& source, const YAML::Node& node, const std::string& key) {
  const YAML::Mark m = node.Mark();
  return m.line >= 0 ? fmt::format("{}:{}: {}", source, m.line + 1, key) : source + ": " + key;
}

template <typename T>
T Get(const YAML::Node& node, const std::string& source, const std::string& key) {
  try {
    return node.as<T>();
  } catch (const YAML::Exception&) {
    throw InputError(Where(source, node, key), "not a valid value");
  }
}

void CheckKeys(const YAML::Node& map, const std::set<std::string>& allowed,
               const std::string& source, const std::string& where) {
  if (!map.IsMap()) throw InputError(Where(source, map, where), "must be a mapping");
  for (const auto& kv : map) {
    const std::string key = kv.first.as<std::string>();
    if (!allowed.contains(key)) {
      throw InputError(Where(source, kv.first, where.empty() ? key : where + "." + key),
                       "unknown key");
    }
  }
}

CountRange ParseRange(const YAML::Node& node, const std::string& source, const std::string& key) {
  if (!node.IsSequence() || node.size() != 2) {
    throw InputError(Where(source, node, key), "must be [min, max] in encoder counts");
  }
  return {Get<int>(node[0], source, key), Get<int>(node[1], source, key)};
}

Finger ParseFinger(const YAML::Node& node, const std::string& source, const std::string& key) {
  const std::string name = Get<std::string>(node, source, key);
  if (const auto f = FingerByName(name)) return *f;
  throw InputError(Where(source, node, key),
                   fmt::format("'{}' is not thumb, index, middle, ring or little", name));
}

}  // namespace

void SafetyOptions::Check(const std::string& source) const {
  if (!(max_finger_speed > 0) || !(max_spread_speed > 0)) {
    throw InputError(source, "safety: speeds must be positive (counts per second)");
  }
  if (!(watchdog_timeout_s > 0) || watchdog_timeout_s > 60) {
    throw InputError(source, "safety.watchdog_timeout_s must be in (0, 60] seconds");
  }
  if (!(min_confidence >= 0 && min_confidence < 1)) {
    throw InputError(source, "safety.min_confidence must be in [0, 1)");
  }
}

void BarrettMapping::Check(const std::string& source) const {
  std::set<int> used;
  for (int f = 0; f < kBarrettFingers; ++f) {
    const FingerMapping& m = fingers[f];
    const std::string key = fmt::format("fingers.{}", kFingerKeys[f]);
    if (!used.insert(static_cast<int>(m.human)).second) {
      throw InputError(source, fmt::format("{}: the {} already drives another robot finger", key,
                                           FingerName(m.human)));
    }
    if (!(m.scale > 0) || m.scale > 10) {
      throw InputError(source, key + ".scale must be in (0, 10]");
    }
    if (m.counts.min < 0 || m.counts.max > spec.finger_max_counts || m.counts.min >= m.counts.max) {
      throw InputError(source, fmt::format("{}.counts must satisfy 0 <= min < max <= {}", key,
                                           spec.finger_max_counts));
    }
  }
  if (spread.counts.min < 0 || spread.counts.max > spec.spread_max_counts ||
      spread.counts.min > spread.counts.max) {
    throw InputError(source, fmt::format("spread.counts must satisfy 0 <= min <= max <= {}",
                                         spec.spread_max_counts));
  }
  if (!std::isfinite(spread.scale) || std::abs(spread.scale) > 20) {
    throw InputError(source, "spread.scale must be within +/-20");
  }
  if (!(spread.fixed_deg >= 0 && spread.fixed_deg <= 180)) {
    throw InputError(source, "spread.fixed_deg must be in [0, 180]");
  }
  safety.Check(source);
}

BarrettMapping BarrettMapping::Load(const std::string& path) {
  return Parse(ReadTextFile(path, "robot mapping"), path);
}

BarrettMapping BarrettMapping::Parse(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw InputError(fmt::format("{}:{}", source, e.mark.line + 1), "not valid YAML: " + e.msg);
  }
  CheckKeys(root, {"format", "version", "robot", "mode", "fingers", "spread", "safety"}, source,
            "");
  if (!root["format"] || Get<std::string>(root["format"], source, "format") != kFormat) {
    throw InputError(source, fmt::format("not a robot mapping (format: {} expected)", kFormat));
  }
  if (!root["version"] || Get<int>(root["version"], source, "version") != kVersion) {
    throw InputError(source, fmt::format("unsupported version (this program reads {})", kVersion));
  }
  if (root["robot"] && Get<std::string>(root["robot"], source, "robot") != "barrett-bh8") {
    throw InputError(Where(source, root["robot"], "robot"), "only barrett-bh8 is known");
  }
  BarrettMapping m;
  if (root["mode"]) {
    const std::string mode = Get<std::string>(root["mode"], source, "mode");
    if (mode == "fingertip") {
      m.mode = MappingMode::kFingertip;
    } else if (mode == "direct") {
      m.mode = MappingMode::kDirect;
    } else {
      throw InputError(Where(source, root["mode"], "mode"), "must be fingertip or direct");
    }
  }
  if (const YAML::Node fingers = root["fingers"]) {
    CheckKeys(fingers, {"F1", "F2", "F3"}, source, "fingers");
    for (int f = 0; f < kBarrettFingers; ++f) {
      const YAML::Node n = fingers[kFingerKeys[f]];
      if (!n) continue;
      const std::string key = fmt::format("fingers.{}", kFingerKeys[f]);
      CheckKeys(n, {"human", "scale", "counts"}, source, key);
      if (n["human"]) m.fingers[f].human = ParseFinger(n["human"], source, key + ".human");
      if (n["scale"]) m.fingers[f].scale = Get<double>(n["scale"], source, key + ".scale");
      if (n["counts"]) m.fingers[f].counts = ParseRange(n["counts"], source, key + ".counts");
    }
  }
  if (const YAML::Node s = root["spread"]) {
    CheckKeys(s, {"source", "scale", "fixed_deg", "counts"}, source, "spread");
    if (s["source"]) {
      const std::string src = Get<std::string>(s["source"], source, "spread.source");
      if (src == "human_spread") {
        m.spread.source = SpreadSource::kHumanSpread;
      } else if (src == "fingertips") {
        m.spread.source = SpreadSource::kFingertips;
      } else if (src == "fixed") {
        m.spread.source = SpreadSource::kFixed;
      } else {
        throw InputError(Where(source, s["source"], "spread.source"),
                         "must be human_spread, fingertips or fixed");
      }
    }
    if (s["scale"]) m.spread.scale = Get<double>(s["scale"], source, "spread.scale");
    if (s["fixed_deg"])
      m.spread.fixed_deg = Get<double>(s["fixed_deg"], source, "spread.fixed_deg");
    if (s["counts"]) m.spread.counts = ParseRange(s["counts"], source, "spread.counts");
  }
  if (const YAML::Node s = root["safety"]) {
    CheckKeys(
        s,
        {"max_finger_speed", "max_spread_speed", "watchdog_timeout_s", "min_confidence", "on_lost"},
        source, "safety");
    SafetyOptions& o = m.safety;
    if (s["max_finger_speed"])
      o.max_finger_speed = Get<double>(s["max_finger_speed"], source, "safety.max_finger_speed");
    if (s["max_spread_speed"])
      o.max_spread_speed = Get<double>(s["max_spread_speed"], source, "safety.max_spread_speed");
    if (s["watchdog_timeout_s"])
      o.watchdog_timeout_s =
          Get<double>(s["watchdog_timeout_s"], source, "safety.watchdog_timeout_s");
    if (s["min_confidence"])
      o.min_confidence = Get<double>(s["min_confidence"], source, "safety.min_confidence");
    if (s["on_lost"]) {
      const std::string v = Get<std::string>(s["on_lost"], source, "safety.on_lost");
      if (v != "hold" && v != "open") {
        throw InputError(Where(source, s["on_lost"], "safety.on_lost"), "must be hold or open");
      }
      o.open_when_lost = v == "open";
    }
  }
  m.Check(source);
  return m;
}

}  // namespace handpose
