// The pose database file format, version 3. docs/database-format.md is the
// specification; these are its names and sizes in code.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "handpose/features/hand_features.h"
#include "handpose/hand/hand_model.h"
#include "handpose/hand/hand_pose.h"
#include "handpose/rig/camera_rig.h"

namespace handpose {

inline constexpr const char* kDatabaseFormatName = "handpose-pose-database";
// 2: every dataset carries the checksum of its bytes. 3: the cell index.
inline constexpr int kDatabaseFormatVersion = 3;

// The proportion index: each camera's entries bucketed on a grid of
// kIndexBins^3 cells over its three proportions, so that stage 1 of the search
// visits a few buckets instead of every entry.
inline constexpr int kIndexBins = 64;
inline constexpr int kIndexBuckets = kIndexBins * kIndexBins * kIndexBins;
// The bucket of a view's proportions.
int IndexBucket(const std::array<float, kNumProportions>& proportions);
int IndexBin(float proportion);

// A shard holds entries [first_entry, first_entry + num_entries) of a grid of
// grid_entries poses; `handdb merge` joins shards into the whole database.
struct ShardInfo {
  int index = 0;
  int count = 1;
  uint64_t first_entry = 0;
  uint64_t grid_entries = 0;
};

// Root attributes: what the database was built from.
struct DatabaseHeader {
  std::string grid_spec;    // the grid file's text
  std::string mesh_digest;  // HandModel::mesh_digest()
  std::string hand_shape;   // JSON of HandShape
  std::string handedness = "right";
  std::string rig;  // CameraRig::ToYaml()
  int image_width = 320;
  int image_height = 240;
  std::string feature_params;  // FeatureOptions::ToJson()
  std::string builder_version;
  std::string created_utc;         // ISO 8601; SOURCE_DATE_EPOCH fixes it for reproducible files
  std::optional<ShardInfo> shard;  // only in a shard of a split build
};

// One camera's view of one entry, as stored.
struct StoredView {
  std::array<float, kNumProportions> proportions{};
  std::array<uint8_t, kNumCells> cells{};  // round(255 * foreground fraction)
  uint32_t hand_area = 0;                  // foreground pixels in the cutout
  uint8_t status = 0;                      // FeatureStatus

  static StoredView From(const HandFeatures& f);
};

struct DatabaseEntry {
  std::array<float, kNumDofs> angles{};  // degrees, DofTable() order
  std::array<StoredView, CameraRig::kNumCameras> views;
};

// The hand a database was rendered with: the mesh at `mesh_path` (it must be
// the one the header names) in the header's hand shape. Throws InputError
// naming `db_path`.
HandModel LoadDatabaseHand(const DatabaseHeader& header, const std::string& mesh_path,
                           const std::string& db_path);
Handedness DatabaseHandedness(const DatabaseHeader& header);

// The current time as ISO 8601 UTC, or SOURCE_DATE_EPOCH's when that is set.
std::string CreationTimeUtc();

// The root attributes that differ, as "name: a | b" lines; created_utc is left out
// (two builds of the same input differ only there), and so is the shard when
// `ignore_shard`.
std::vector<std::string> HeaderDifferences(const DatabaseHeader& a, const DatabaseHeader& b,
                                           bool ignore_shard = false);

}  // namespace handpose
