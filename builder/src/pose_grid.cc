#include "handpose/builder/pose_grid.h"

#include <yaml-cpp/yaml.h>

#include <fmt/format.h>
#include <algorithm>
#include <set>

#include "handpose/builder/natural_pose_prior.h"
#include "handpose/core/error.h"
#include "handpose/core/text_file.h"

namespace handpose {
namespace {

int Line(const YAML::Node& n) { return n.Mark().line + 1; }

[[noreturn]] void Fail(const std::string& source, const YAML::Node& at, const std::string& what) {
  throw InputError(source, fmt::format("line {}: {}", Line(at), what));
}

void CheckKeys(const YAML::Node& map, const std::set<std::string>& allowed,
               const std::string& source, const char* what) {
  for (const auto& kv : map) {
    const std::string key = kv.first.as<std::string>();
    if (!allowed.count(key))
      Fail(source, kv.first, fmt::format("unknown key '{}' in {}", key, what));
  }
}

int RequireDof(const YAML::Node& key, const std::string& source) {
  const std::string name = key.as<std::string>();
  const int d = DofIndex(name);
  if (d < 0) Fail(source, key, fmt::format("unknown DOF '{}'", name));
  return d;
}

void CheckInRange(int dof, double v, const YAML::Node& at, const std::string& source) {
  const DofInfo& info = DofTable()[dof];
  if (!(v >= info.min_deg - 1e-9 && v <= info.max_deg + 1e-9)) {
    Fail(source, at,
         fmt::format("{} = {} is outside its range [{}, {}]", info.name, v, info.min_deg,
                     info.max_deg));
  }
}

[[noreturn]] void TooMany(const std::string& source, const YAML::Node& at, const std::string& what,
                          uint64_t max_poses) {
  Fail(source, at,
       fmt::format("{} more than {} poses, the limit (--max-poses raises it)", what, max_poses));
}

std::vector<double> ReadStages(int dof, const YAML::Node& spec, const std::string& source,
                               uint64_t max_poses) {
  std::vector<double> values;
  if (spec.IsSequence()) {
    if (spec.size() == 0)
      Fail(source, spec, fmt::format("empty list for {}", DofTable()[dof].name));
    for (const auto& v : spec) values.push_back(v.as<double>());
  } else if (spec.IsMap()) {
    CheckKeys(spec, {"from", "to", "stages"}, source, "a range");
    if (!spec["from"] || !spec["to"] || !spec["stages"]) {
      Fail(source, spec, "a range needs from, to and stages");
    }
    const double from = spec["from"].as<double>(), to = spec["to"].as<double>();
    const long long stages = spec["stages"].as<long long>();
    if (stages < 1) Fail(source, spec, fmt::format("{} stages: need at least 1", stages));
    if (static_cast<uint64_t>(stages) > max_poses) {
      TooMany(source, spec["stages"], fmt::format("{} stages are", stages), max_poses);
    }
    if (from > to) Fail(source, spec, fmt::format("inverted range from {} to {}", from, to));
    if (stages > 1 && from == to) Fail(source, spec, "empty range: from equals to");
    for (long long k = 0; k < stages; ++k) {
      values.push_back(stages == 1 ? from : from + (to - from) * k / (stages - 1));
    }
  } else {
    Fail(source, spec, "stages must be a list of degrees or {from, to, stages}");
  }
  for (double v : values) CheckInRange(dof, v, spec, source);
  return values;
}

}  // namespace

uint64_t GridPattern::size() const {
  if (!sample.empty()) return count;
  uint64_t n = 1;
  for (const GridAxis& a : axes) n *= a.stages();
  return n;
}

HandPose GridPattern::PoseAt(uint64_t local) const {
  if (sample == "natural") return SampleNaturalPose(seed, local, decoupling);
  if (sample == "uniform") return SampleUniformPose(seed, local);
  HandPose pose = fixed;
  for (size_t a = axes.size(); a-- > 0;) {
    const GridAxis& axis = axes[a];
    const size_t stage = local % axis.stages();
    local /= axis.stages();
    for (size_t k = 0; k < axis.dofs.size(); ++k) pose.deg[axis.dofs[k]] = axis.values[k][stage];
  }
  return pose;
}

PoseGrid PoseGrid::Parse(const std::string& text, const std::string& source, uint64_t max_poses) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(source, fmt::format("line {}: {}", e.mark.line + 1, e.msg));
  }
  PoseGrid grid;
  grid.text_ = text;
  try {
    if (!root.IsMap()) throw InputError(source, "a grid file is a YAML map with 'patterns'");
    CheckKeys(root, {"format", "version", "patterns"}, source, "the grid");
    if (root["format"] && root["format"].as<std::string>() != "handpose-grid") {
      Fail(source, root["format"], "format must be handpose-grid");
    }
    if (root["version"] && root["version"].as<int>() != 1) {
      Fail(source, root["version"], "this program reads grid version 1");
    }
    const YAML::Node patterns = root["patterns"];
    if (!patterns || !patterns.IsSequence() || patterns.size() == 0) {
      throw InputError(source, "the grid has no 'patterns' list");
    }
    std::set<std::string> names;
    for (const YAML::Node& p : patterns) {
      GridPattern pattern;
      pattern.line = Line(p);
      if (!p.IsMap()) Fail(source, p, "a pattern is a map");
      CheckKeys(p, {"name", "fixed", "axes", "sample", "count", "seed", "decoupling"}, source,
                "a pattern");
      pattern.name =
          p["name"] ? p["name"].as<std::string>() : fmt::format("pattern{}", names.size());
      if (!names.insert(pattern.name).second) {
        Fail(source, p, fmt::format("two patterns are named '{}'", pattern.name));
      }
      if (p["sample"]) {
        pattern.sample = p["sample"].as<std::string>();
        if (pattern.sample != "natural" && pattern.sample != "uniform") {
          Fail(source, p["sample"],
               fmt::format("unknown prior '{}' (natural or uniform)", pattern.sample));
        }
        if (p["axes"] || p["fixed"]) Fail(source, p, "a sample has no axes or fixed values");
        if (!p["count"]) Fail(source, p, "a sample needs a count");
        const long long count = p["count"].as<long long>();
        if (count <= 0)
          Fail(source, p["count"],
               fmt::format("pattern '{}' yields {} poses", pattern.name, count));
        pattern.count = static_cast<uint64_t>(count);
        if (pattern.count > max_poses) {
          TooMany(source, p["count"], fmt::format("pattern '{}' has", pattern.name), max_poses);
        }
        pattern.seed = p["seed"] ? p["seed"].as<uint64_t>() : 0;
        if (const YAML::Node d = p["decoupling"]) {
          if (pattern.sample != "natural") Fail(source, d, "decoupling belongs to natural samples");
          pattern.decoupling = d.as<double>();
          if (!(pattern.decoupling >= 0 && pattern.decoupling <= 1)) {
            Fail(source, d, "decoupling is a share of the closure, from 0 to 1");
          }
        }
      } else {
        if (p["count"] || p["seed"] || p["decoupling"]) {
          Fail(source, p, "count, seed and decoupling belong to samples");
        }
        if (const YAML::Node fixed = p["fixed"]) {
          if (!fixed.IsMap()) Fail(source, fixed, "fixed is a map of DOF: degrees");
          for (const auto& kv : fixed) {
            const int d = RequireDof(kv.first, source);
            pattern.fixed.deg[d] = kv.second.as<double>();
            CheckInRange(d, pattern.fixed.deg[d], kv.second, source);
          }
        }
        const YAML::Node axes = p["axes"];
        if (!axes || !axes.IsSequence() || axes.size() == 0) {
          Fail(source, p, fmt::format("pattern '{}' has no axes (and is no sample)", pattern.name));
        }
        std::set<int> used;
        for (const YAML::Node& a : axes) {
          if (!a.IsMap() || a.size() == 0) Fail(source, a, "an axis is a map of DOF: stages");
          GridAxis axis;
          for (const auto& kv : a) {
            const int d = RequireDof(kv.first, source);
            if (!used.insert(d).second) {
              Fail(source, kv.first, fmt::format("{} is on two axes", DofTable()[d].name));
            }
            axis.dofs.push_back(d);
            axis.values.push_back(ReadStages(d, kv.second, source, max_poses));
            if (axis.values.back().size() != axis.values.front().size()) {
              Fail(source, kv.second,
                   fmt::format("linked DOFs need the same number of stages ({} has {}, {} has {})",
                               DofTable()[axis.dofs.front()].name, axis.values.front().size(),
                               DofTable()[d].name, axis.values.back().size()));
            }
          }
          // Checked: the product of the stages must not pass the limit (nor wrap).
          uint64_t poses = axis.stages();
          for (const GridAxis& before : pattern.axes) {
            if (__builtin_mul_overflow(poses, before.stages(), &poses) || poses > max_poses) {
              TooMany(source, a, fmt::format("pattern '{}' yields", pattern.name), max_poses);
            }
          }
          if (poses > max_poses) {
            TooMany(source, a, fmt::format("pattern '{}' yields", pattern.name), max_poses);
          }
          pattern.axes.push_back(std::move(axis));
        }
      }
      if (pattern.size() == 0)
        Fail(source, p, fmt::format("pattern '{}' yields no poses", pattern.name));
      if (pattern.size() > max_poses - grid.total_) {
        TooMany(source, p, "the grid yields", max_poses);
      }
      grid.first_.push_back(grid.total_);
      grid.total_ += pattern.size();
      grid.patterns_.push_back(std::move(pattern));
    }
  } catch (const YAML::Exception& e) {
    throw InputError(source, fmt::format("line {}: {}", e.mark.line + 1, e.msg));
  }
  return grid;
}

PoseGrid PoseGrid::Load(const std::string& path, uint64_t max_poses) {
  return Parse(ReadTextFile(path, "grid"), path, max_poses);
}

HandPose PoseGrid::PoseAt(uint64_t index) const {
  HANDPOSE_CHECK(index < total_);
  const size_t p = static_cast<size_t>(std::upper_bound(first_.begin(), first_.end(), index) -
                                       first_.begin() - 1);
  return patterns_[p].PoseAt(index - first_[p]);
}

}  // namespace handpose
