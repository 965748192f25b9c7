#include "handpose/builder/database_builder.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/parallel_pipeline.h>
#include <opencv2/core.hpp>

#include <fmt/format.h>
#include <chrono>
#include <filesystem>
#include <memory>
#include <thread>
#include <vector>

#include "build_journal.h"
#include "handpose/builder/entry_renderer.h"
#include "handpose/builder/pose_grid.h"
#include "handpose/builder/progress_bar.h"
#include "handpose/core/error.h"
#include "handpose/core/fnv1a.h"
#include "handpose/core/log.h"
#include "handpose/database/pose_database_writer.h"
#include "handpose/features/feature_extractor.h"
#include "handpose/rig/camera_rig.h"
#include "handpose/version.h"

namespace handpose {
namespace {

struct Block {
  uint64_t first = 0;  // global grid index of entries[0]
  std::vector<DatabaseEntry> entries;
  uint64_t failed_views = 0;
};

}  // namespace

void BuildOptions::Check() const {
  if (grid_path.empty()) throw InputError("--grid", "a grid file is required");
  if (out_path.empty()) throw InputError("--out", "an output path is required");
  if (shard_count < 1 || shard_index < 0 || shard_index >= shard_count) {
    throw InputError("--shard", fmt::format("{}/{} is not a shard (I/N with 0 <= I < N)",
                                            shard_index, shard_count));
  }
  if (threads < 0) throw InputError("--threads", "must be 0 (all cores) or more");
  if (block_size < 1 || block_size > (1 << 20)) throw InputError("--block", "must be 1 .. 2^20");
  if (max_poses < 1 || max_poses >= (1ull << 32)) {
    throw InputError("--max-poses", "must be 1 .. 2^32 - 1 (the format's limit)");
  }
  shape.Check();
}

void ShardRange(uint64_t total, int index, int count, uint64_t* first, uint64_t* last) {
  *first = total * static_cast<uint64_t>(index) / static_cast<uint64_t>(count);
  *last = total * static_cast<uint64_t>(index + 1) / static_cast<uint64_t>(count);
}

namespace {

DatabaseHeader MakeHeader(const BuildOptions& options, const PoseGrid& grid, const HandModel& model,
                          const CameraRig& rig, const FeatureExtractor& extractor, uint64_t first) {
  DatabaseHeader header;
  header.grid_spec = grid.text();
  header.mesh_digest = model.mesh_digest();
  header.hand_shape = options.shape.ToJson();
  header.handedness = HandednessName(options.hand);
  header.rig = rig.ToYaml();
  header.image_width = rig.cameras[0].width;
  header.image_height = rig.cameras[0].height;
  header.feature_params = extractor.options().ToJson();
  header.builder_version = HANDPOSE_VERSION;
  if (options.shard_count > 1) {
    header.shard = ShardInfo{options.shard_index, options.shard_count, first, grid.size()};
  }
  return header;
}

// What identifies the build a journal belongs to.
uint64_t BuildDigest(const DatabaseHeader& header, uint64_t first, uint64_t last, int block_size) {
  uint64_t digest = Fnv1a64(header.grid_spec);
  for (const std::string& part :
       {header.mesh_digest, header.hand_shape, header.handedness, header.rig, header.feature_params,
        header.builder_version, fmt::format("{}:{}:{}", first, last, block_size)}) {
    digest = Fnv1a64(part, digest);
  }
  return digest;
}

// What the render stage needs, for the entries [first, first + n) of the grid.
struct RenderJob {
  const PoseGrid& grid;
  const HandModel& model;
  const CameraRig& rig;
  const FeatureExtractor& extractor;
  uint64_t first;
  uint64_t n;
};

// Renders the entries the journal does not have yet, in parallel, appending
// whole blocks in grid order, until done or *stop.
void RenderIntoJournal(const BuildOptions& options, const RenderJob& job,
                       const std::atomic<bool>* stop, internal::BuildJournal* journal,
                       BuildResult* result) {
  const uint64_t first = job.first, n = job.n;
  // One OSMesa context per TBB worker; each context rasterises on its own thread.
  cv::setNumThreads(1);
  const int threads = options.threads > 0 ? options.threads : tbb::info::default_concurrency();
  tbb::global_control parallelism(tbb::global_control::max_allowed_parallelism, threads);
  // What one worker thread owns: its OSMesa context and scratch buffers.
  tbb::enumerable_thread_specific<std::unique_ptr<EntryRenderer>> workers;

  std::unique_ptr<ProgressBar> progress;
  if (options.progress)
    progress = std::make_unique<ProgressBar>(n, "entries", journal->completed());
  uint64_t next = journal->completed();
  tbb::parallel_pipeline(
      static_cast<size_t>(2 * threads),
      tbb::make_filter<void, std::shared_ptr<Block>>(
          tbb::filter_mode::serial_in_order,
          [&](tbb::flow_control& fc) -> std::shared_ptr<Block> {
            if (next >= n || (stop != nullptr && stop->load())) {
              fc.stop();
              return nullptr;
            }
            auto block = std::make_shared<Block>();
            block->first = first + next;
            block->entries.resize(std::min<uint64_t>(options.block_size, n - next));
            next += block->entries.size();
            return block;
          }) &
          tbb::make_filter<std::shared_ptr<Block>, std::shared_ptr<Block>>(
              tbb::filter_mode::parallel,
              [&](std::shared_ptr<Block> block) {
                std::unique_ptr<EntryRenderer>& w = workers.local();
                if (!w)
                  w = std::make_unique<EntryRenderer>(job.model, job.rig, job.extractor,
                                                      options.hand);
                for (size_t i = 0; i < block->entries.size(); ++i) {
                  DatabaseEntry& e = block->entries[i];
                  e = w->Render(job.grid.PoseAt(block->first + i));
                  for (const StoredView& v : e.views) block->failed_views += v.status != 0;
                }
                return block;
              }) &
          tbb::make_filter<std::shared_ptr<Block>, void>(
              tbb::filter_mode::serial_in_order, [&](std::shared_ptr<Block> block) {
                journal->Append(block->entries.data(), block->entries.size());
                result->failed_views += block->failed_views;
                if (progress) progress->Update(journal->completed());
              }));
  if (progress) progress->Finish();
}

// Everything is in the journal: write the database and put it in place.
void WriteFromJournal(const BuildOptions& options, DatabaseHeader header, uint64_t n,
                      internal::BuildJournal* journal) {
  header.created_utc = CreationTimeUtc();
  // The cell index takes about half a minute for 771k entries, after the bar.
  if (options.progress) LogInfo("writing {} and its indexes", options.out_path);
  PoseDatabaseWriter writer(options.out_path, header, n);
  std::vector<DatabaseEntry> buffer;
  for (uint64_t done = 0; done < n;) {
    buffer.resize(std::min<uint64_t>(options.block_size * 16ull, n - done));
    journal->Read(done, buffer.size(), buffer.data());
    writer.Append(buffer);
    done += buffer.size();
  }
  writer.Finish();
  journal->Remove();
}

}  // namespace

BuildResult BuildDatabase(const BuildOptions& options, const std::atomic<bool>* stop) {
  options.Check();
  const PoseGrid grid = PoseGrid::Load(options.grid_path, options.max_poses);
  const HandModel model = HandModel::Load(options.mesh_path, options.shape);
  const CameraRig rig = CameraRig::Load(options.rig_path);
  const FeatureExtractor extractor;
  uint64_t first = 0, last = 0;
  ShardRange(grid.size(), options.shard_index, options.shard_count, &first, &last);
  const uint64_t n = last - first;
  if (n == 0) throw InputError(options.grid_path, "this shard of the grid has no entries");
  const DatabaseHeader header = MakeHeader(options, grid, model, rig, extractor, first);
  // Before any rendering, and before a journal exists: the output can be
  // written, and the disk has room for the rest of the journal and the database
  // (both exist at the end).
  const std::string journal_path = options.out_path + ".journal";
  std::error_code ec;
  const uint64_t journal_now = options.resume ? std::filesystem::file_size(journal_path, ec) : 0;
  const uint64_t journal_bytes = internal::BuildJournal::Bytes(n, options.block_size);
  CheckDatabaseOutput(options.out_path, n, header,
                      journal_bytes - std::min(journal_bytes, ec ? 0 : journal_now));
  internal::BuildJournal journal(journal_path, BuildDigest(header, first, last, options.block_size),
                                 n, options.block_size, options.resume);

  BuildResult result;
  result.entries = n;
  result.resumed_from = journal.completed();
  result.damaged_from = journal.damaged_from();

  const auto t0 = std::chrono::steady_clock::now();
  RenderIntoJournal(options, {grid, model, rig, extractor, first, n}, stop, &journal, &result);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (journal.completed() < n) {
    result.interrupted = true;
    return result;
  }
  WriteFromJournal(options, header, n, &journal);
  return result;
}

}  // namespace handpose
