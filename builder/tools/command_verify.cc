// handdb verify DB.h5 [--sample K | --all]: check every dataset's checksum and
// value, then re-render entries and compare their features with the stored ones.
#include <cmath>
#include <cstdio>
#include <numeric>
#include <random>
#include <vector>

#include "commands.h"
#include "handpose/builder/entry_renderer.h"
#include "handpose/core/default_paths.h"
#include "handpose/database/pose_database.h"

namespace handpose::cli {
namespace {

struct VerifyArgs {
  std::string db;
  uint64_t sample = 100;
  bool all = false;
  uint64_t seed = 1;
  std::string mesh = DefaultMeshPath();
};

// `k` distinct entry numbers below `n` (all of them when k >= n), ascending.
std::vector<uint64_t> DistinctSample(uint64_t n, uint64_t k, uint64_t seed) {
  std::vector<uint64_t> picked;
  if (k >= n) {
    picked.resize(n);
    std::iota(picked.begin(), picked.end(), 0);
    return picked;
  }
  // Selection sampling (Knuth's algorithm S): each entry in turn, with the
  // probability that keeps exactly k.
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  for (uint64_t i = 0; i < n && picked.size() < k; ++i) {
    if (u(rng) * static_cast<double>(n - i) < static_cast<double>(k - picked.size())) {
      picked.push_back(i);
    }
  }
  return picked;
}

bool SameView(const StoredView& a, const StoredView& b) {
  // Bit-identical: the builder renders the stored (float) pose, so a re-render
  // of the same mesh, rig and version reproduces every pixel.
  return a.status == b.status && a.cells == b.cells && a.hand_area == b.hand_area &&
         a.proportions == b.proportions;
}

}  // namespace

Action AddVerifyCommand(CLI::App& app) {
  auto args = std::make_shared<VerifyArgs>();
  CLI::App* cmd = app.add_subcommand(
      "verify",
      "check the checksums and values, re-render entries and compare their features (exit 1 on "
      "any difference)");
  cmd->add_option("db", args->db, "database")->required();
  auto* sample = cmd->add_option("--sample", args->sample, "distinct random entries to re-render")
                     ->capture_default_str();
  cmd->add_flag("--all", args->all, "re-render every entry")->excludes(sample);
  cmd->add_option("--seed", args->seed, "which entries")->capture_default_str();
  cmd->add_option("--mesh", args->mesh, "the mesh the database was built from")
      ->capture_default_str();
  return [args]() {
    const PoseDatabase db = PoseDatabase::Open(args->db, PoseDatabase::Access::kMapOrRead,
                                               PoseDatabase::Content::kLater);
    const std::vector<std::string> problems = db.ContentProblems(20);
    for (const std::string& p : problems) std::printf("%s: %s\n", db.path().c_str(), p.c_str());
    std::printf("checked the checksums and values of %s: %s\n", db.path().c_str(),
                problems.empty() ? "ok" : "DAMAGED");
    BuildContext context = ContextFromHeader(db.header(), args->mesh, db.path());
    EntryRenderer renderer(*context.model, context.rig, context.extractor, context.hand);
    const std::vector<uint64_t> entries =
        DistinctSample(db.size(), args->all ? db.size() : args->sample, args->seed);
    uint64_t mismatched = 0;
    for (const uint64_t i : entries) {
      const DatabaseEntry stored = db.Entry(i);
      const DatabaseEntry fresh = renderer.Render(db.Pose(i));
      for (int cam = 0; cam < 2; ++cam) {
        const StoredView &a = stored.views[cam], &b = fresh.views[cam];
        if (SameView(a, b)) continue;
        if (++mismatched <= 5) {
          std::printf(
              "entry %llu camera %d: stored status %d area %u R %.4f %.4f %.4f, "
              "rendered status %d area %u R %.4f %.4f %.4f\n",
              static_cast<unsigned long long>(i), cam, a.status, a.hand_area, a.proportions[0],
              a.proportions[1], a.proportions[2], b.status, b.hand_area, b.proportions[0],
              b.proportions[1], b.proportions[2]);
        }
      }
    }
    std::printf("re-rendered %zu distinct entries of %s: %llu views differ\n", entries.size(),
                db.path().c_str(), static_cast<unsigned long long>(mismatched));
    return problems.empty() && mismatched == 0 ? kExitOk : kExitDifferences;
  };
}

}  // namespace handpose::cli
