#include "handpose/database/database_format.h"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <ctime>

#include "handpose/core/error.h"

namespace handpose {

HandModel LoadDatabaseHand(const DatabaseHeader& header, const std::string& mesh_path,
                           const std::string& db_path) {
  HandModel model =
      HandModel::Load(mesh_path, HandShape::FromJson(header.hand_shape, db_path + " (hand_shape)"));
  if (model.mesh_digest() != header.mesh_digest) {
    throw InputError(db_path, fmt::format("built from mesh {}, but {} is {}; pass --mesh",
                                          header.mesh_digest, mesh_path, model.mesh_digest()));
  }
  return model;
}

Handedness DatabaseHandedness(const DatabaseHeader& header) {
  return header.handedness == "left" ? Handedness::kLeft : Handedness::kRight;
}

StoredView StoredView::From(const HandFeatures& f) {
  StoredView v;
  v.status = static_cast<uint8_t>(f.status);
  if (f.ok()) {
    v.proportions = f.proportions;
    v.cells = f.QuantizedCells();
    v.hand_area = static_cast<uint32_t>(f.hand_area);
  }
  return v;
}

std::string CreationTimeUtc() {
  std::time_t t = std::time(nullptr);
  if (const char* epoch = std::getenv("SOURCE_DATE_EPOCH")) t = std::strtoll(epoch, nullptr, 10);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buffer;
}

int IndexBin(float proportion) {
  const int bin = static_cast<int>(std::floor(proportion * kIndexBins));
  return std::clamp(bin, 0, kIndexBins - 1);
}

int IndexBucket(const std::array<float, kNumProportions>& p) {
  return (IndexBin(p[0]) * kIndexBins + IndexBin(p[1])) * kIndexBins + IndexBin(p[2]);
}

std::vector<std::string> HeaderDifferences(const DatabaseHeader& a, const DatabaseHeader& b,
                                           bool ignore_shard) {
  std::vector<std::string> out;
  const auto field = [&](const char* name, const std::string& x, const std::string& y) {
    if (x == y) return;
    const auto shorten = [](const std::string& s) {
      std::string one_line = s.substr(0, 60);
      for (char& c : one_line) c = c == '\n' ? ' ' : c;
      return s.size() > 60 ? one_line + "..." : one_line;
    };
    out.push_back(fmt::format("{}: {} | {}", name, shorten(x), shorten(y)));
  };
  field("grid_spec", a.grid_spec, b.grid_spec);
  field("mesh_digest", a.mesh_digest, b.mesh_digest);
  field("hand_shape", a.hand_shape, b.hand_shape);
  field("handedness", a.handedness, b.handedness);
  field("rig", a.rig, b.rig);
  field("image_size", fmt::format("{}x{}", a.image_width, a.image_height),
        fmt::format("{}x{}", b.image_width, b.image_height));
  field("feature_params", a.feature_params, b.feature_params);
  field("builder_version", a.builder_version, b.builder_version);
  if (!ignore_shard) {
    const auto shard = [](const std::optional<ShardInfo>& s) {
      return s ? fmt::format("{}/{} from {} of {}", s->index, s->count, s->first_entry,
                             s->grid_entries)
               : std::string("none");
    };
    field("shard", shard(a.shard), shard(b.shard));
  }
  return out;
}

}  // namespace handpose
