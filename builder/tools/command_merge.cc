// handdb merge --out DB.h5 SHARD.h5...: join the shards of a split build.
#include <fmt/format.h>
#include <algorithm>

#include "commands.h"
#include "handpose/core/error.h"
#include "handpose/database/pose_database.h"
#include "handpose/database/pose_database_writer.h"

namespace handpose::cli {
namespace {

struct MergeArgs {
  std::string out;
  std::vector<std::string> shards;
};

}  // namespace

Action AddMergeCommand(CLI::App& app) {
  auto args = std::make_shared<MergeArgs>();
  CLI::App* cmd = app.add_subcommand(
      "merge", "join the shards of a build (handdb build --shard I/N) into one database");
  cmd->add_option("--out", args->out, "database to write")->required();
  cmd->add_option("shards", args->shards, "the shard databases, in any order")->required();
  return [args]() {
    std::vector<PoseDatabase> shards;
    for (const std::string& path : args->shards) {
      shards.push_back(PoseDatabase::Open(path));
      if (!shards.back().header().shard)
        throw InputError(path, "not a shard (no shard attributes)");
    }
    std::sort(shards.begin(), shards.end(), [](const PoseDatabase& a, const PoseDatabase& b) {
      return a.header().shard->index < b.header().shard->index;
    });
    const ShardInfo& first = *shards[0].header().shard;
    if (static_cast<int>(shards.size()) != first.count) {
      throw InputError(shards[0].path(), fmt::format("is one of {} shards, but {} were given",
                                                     first.count, shards.size()));
    }
    uint64_t expected = 0;
    for (size_t i = 0; i < shards.size(); ++i) {
      const PoseDatabase& s = shards[i];
      const ShardInfo& info = *s.header().shard;
      const std::vector<std::string> diff =
          HeaderDifferences(s.header(), shards[0].header(), /*ignore_shard=*/true);
      if (!diff.empty()) {
        throw InputError(s.path(),
                         "is from another build than " + shards[0].path() + " (" + diff[0] + ")");
      }
      if (info.index != static_cast<int>(i) || info.count != first.count ||
          info.first_entry != expected || info.grid_entries != first.grid_entries) {
        throw InputError(s.path(), fmt::format("shard {}/{} does not continue at entry {}",
                                               info.index, info.count, expected));
      }
      expected += s.size();
    }
    if (expected != first.grid_entries) {
      throw InputError(shards.back().path(), fmt::format("the shards hold {} of {} entries",
                                                         expected, first.grid_entries));
    }
    DatabaseHeader header = shards[0].header();
    header.shard.reset();
    header.created_utc = CreationTimeUtc();
    CheckDatabaseOutput(args->out, expected, header);
    PoseDatabaseWriter writer(args->out, header, expected);
    std::vector<DatabaseEntry> block;
    for (const PoseDatabase& s : shards) {
      for (uint64_t i = 0; i < s.size();) {
        block.clear();
        for (; i < s.size() && block.size() < 16384; ++i) block.push_back(s.Entry(i));
        writer.Append(block);
      }
    }
    writer.Finish();
    std::printf("wrote %s: %llu entries from %zu shards\n", args->out.c_str(),
                static_cast<unsigned long long>(expected), shards.size());
    return kExitOk;
  };
}

}  // namespace handpose::cli
