#include "handpose/hand/hand_pose.h"

#include <fmt/format.h>
#include <algorithm>
#include <cstdlib>

#include "handpose/core/error.h"

namespace handpose {

const std::array<DofInfo, kNumDofs>& DofTable() {
  // Ranges are active ranges of motion from the hand-surgery literature, narrowed
  // where the mesh's skinning breaks down visibly (it has no knuckle geometry for
  // hyperextension past about 20 degrees).
  static const std::array<DofInfo, kNumDofs> table = {{
      {"thumb_cm_flexion", "thumb-metacarpal", "metacarpal flexion axis", -20, 40,
       "thumb swings across the palm towards the little finger"},
      {"thumb_cm_abduction", "thumb-metacarpal", "metacarpal abduction axis", -10, 45,
       "thumb moves out of the palm plane, away from the index"},
      {"thumb_opposition", "thumb-metacarpal", "metacarpal long axis", -10, 40,
       "metacarpal pronates so the thumb pad turns towards the fingers"},
      {"thumb_mcp_flexion", "thumb-phalanx-proximal", "flexion axis", -10, 60,
       "thumb MCP bends towards the palm"},
      {"thumb_ip_flexion", "thumb-phalanx-distal", "flexion axis", -15, 80,
       "thumb IP bends towards the palm"},
      {"index_mcp_flexion", "index-finger-phalanx-proximal", "flexion axis", -20, 90,
       "index MCP bends towards the palm"},
      {"index_pip_flexion", "index-finger-phalanx-intermediate", "flexion axis", 0, 110,
       "index PIP bends (DIP follows at 2/3)"},
      {"index_spread", "index-finger-phalanx-proximal", "abduction axis", -15, 20,
       "index moves away from the middle finger (radially)"},
      {"middle_mcp_flexion", "middle-finger-phalanx-proximal", "flexion axis", -20, 90,
       "middle MCP bends towards the palm"},
      {"middle_pip_flexion", "middle-finger-phalanx-intermediate", "flexion axis", 0, 110,
       "middle PIP bends (DIP follows at 2/3)"},
      {"middle_spread", "middle-finger-phalanx-proximal", "abduction axis", -15, 15,
       "middle finger moves radially, towards the index"},
      {"ring_mcp_flexion", "ring-finger-phalanx-proximal", "flexion axis", -20, 90,
       "ring MCP bends towards the palm"},
      {"ring_pip_flexion", "ring-finger-phalanx-intermediate", "flexion axis", 0, 110,
       "ring PIP bends (DIP follows at 2/3)"},
      {"ring_spread", "ring-finger-phalanx-proximal", "abduction axis", -15, 20,
       "ring finger moves away from the middle finger (ulnarly)"},
      {"little_mcp_flexion", "pinky-finger-phalanx-proximal", "flexion axis", -20, 90,
       "little MCP bends towards the palm"},
      {"little_pip_flexion", "pinky-finger-phalanx-intermediate", "flexion axis", 0, 110,
       "little PIP bends (DIP follows at 2/3)"},
      {"little_spread", "pinky-finger-phalanx-proximal", "abduction axis", -15, 30,
       "little finger moves away from the ring finger (ulnarly)"},
      {"palm_arch", "pinky-finger-metacarpal", "flexion axis", 0, 30,
       "palm cups: little metacarpal flexes, ring metacarpal half as much"},
      {"wrist_flexion", "wrist", "hand frame X", -70, 80,
       "hand bends towards the palm (negative: extension)"},
      {"wrist_deviation", "wrist", "hand frame Z", -20, 35,
       "hand deviates towards the little finger (ulnar; negative: radial)"},
      {"forearm_rotation", "forearm", "hand frame -Y", -90, 90,
       "forearm pronates: for a right hand the palm turns towards the little-finger side camera"},
  }};
  return table;
}

int DofIndex(std::string_view name) {
  const auto& table = DofTable();
  for (int i = 0; i < kNumDofs; ++i) {
    if (name == table[i].name) return i;
  }
  return -1;
}

HandPose HandPose::Clamped() const {
  HandPose out = *this;
  const auto& table = DofTable();
  for (int i = 0; i < kNumDofs; ++i) {
    out.deg[i] = std::clamp(deg[i], table[i].min_deg, table[i].max_deg);
  }
  return out;
}

HandPose HandPose::Parse(std::string_view text, const std::string& source) {
  HandPose pose;
  size_t start = 0;
  while (start < text.size()) {
    size_t end = text.find(',', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view item = text.substr(start, end - start);
    start = end + 1;
    while (!item.empty() && item.front() == ' ') item.remove_prefix(1);
    while (!item.empty() && item.back() == ' ') item.remove_suffix(1);
    if (item.empty()) continue;
    const size_t eq = item.find('=');
    if (eq == std::string_view::npos) {
      throw InputError(source, fmt::format("'{}' is not name=degrees", item));
    }
    const std::string_view name = item.substr(0, eq);
    const int index = DofIndex(name);
    if (index < 0) throw InputError(source, fmt::format("unknown DOF '{}'", name));
    const std::string value(item.substr(eq + 1));
    char* parse_end = nullptr;
    const double deg = std::strtod(value.c_str(), &parse_end);
    if (value.empty() || parse_end != value.c_str() + value.size()) {
      throw InputError(source, fmt::format("'{}' is not a number of degrees for {}", value, name));
    }
    const DofInfo& info = DofTable()[index];
    if (!(deg >= info.min_deg && deg <= info.max_deg)) {
      throw InputError(source, fmt::format("{} = {} is outside its range [{}, {}]", info.name,
                                           value, info.min_deg, info.max_deg));
    }
    pose.deg[index] = deg;
  }
  return pose;
}

std::string HandPose::ToString() const {
  std::string out;
  const auto& table = DofTable();
  for (int i = 0; i < kNumDofs; ++i) {
    if (deg[i] == 0) continue;
    if (!out.empty()) out += ',';
    out += fmt::format("{}={:g}", table[i].name, deg[i]);
  }
  return out;
}

}  // namespace handpose
