// handdb verify DB.h5 [--sample K]: re-render K random entries and check their features.
#include <cmath>
#include <cstdio>
#include <random>

#include "commands.h"
#include "handpose/builder/entry_renderer.h"
#include "handpose/core/default_paths.h"
#include "handpose/database/pose_database.h"

namespace handpose::cli {
namespace {

struct VerifyArgs {
  std::string db;
  int sample = 100;
  uint64_t seed = 1;
  std::string mesh = DefaultMeshPath();
};

}  // namespace

Action AddVerifyCommand(CLI::App& app) {
  auto args = std::make_shared<VerifyArgs>();
  CLI::App* cmd = app.add_subcommand(
      "verify", "re-render random entries and check their stored features (exit 1 on a mismatch)");
  cmd->add_option("db", args->db, "database")->required();
  cmd->add_option("--sample", args->sample, "entries to check")->capture_default_str();
  cmd->add_option("--seed", args->seed, "which entries")->capture_default_str();
  cmd->add_option("--mesh", args->mesh, "the mesh the database was built from")
      ->capture_default_str();
  return [args]() {
    const PoseDatabase db = PoseDatabase::Open(args->db);
    BuildContext context = ContextFromHeader(db.header(), args->mesh, db.path());
    EntryRenderer renderer(*context.model, context.rig, context.extractor, context.hand);
    std::mt19937_64 rng(args->seed);
    int checked = 0, mismatched = 0;
    for (int s = 0; s < args->sample && db.size() > 0; ++s) {
      const uint64_t i = rng() % db.size();
      const DatabaseEntry stored = db.Entry(i);
      const DatabaseEntry fresh = renderer.Render(db.Pose(i));
      ++checked;
      for (int cam = 0; cam < 2; ++cam) {
        const StoredView &a = stored.views[cam], &b = fresh.views[cam];
        bool same = a.status == b.status && a.cells == b.cells && a.hand_area == b.hand_area;
        for (int k = 0; k < kNumProportions; ++k) {
          same = same && std::abs(a.proportions[k] - b.proportions[k]) <= 1e-6f;
        }
        if (!same) {
          ++mismatched;
          if (mismatched <= 5) {
            std::printf(
                "entry %llu camera %d: stored status %d area %u R %.4f %.4f %.4f, "
                "rendered status %d area %u R %.4f %.4f %.4f\n",
                static_cast<unsigned long long>(i), cam, a.status, a.hand_area, a.proportions[0],
                a.proportions[1], a.proportions[2], b.status, b.hand_area, b.proportions[0],
                b.proportions[1], b.proportions[2]);
          }
        }
      }
    }
    std::printf("verified %d entries of %s: %d views differ\n", checked, db.path().c_str(),
                mismatched);
    return mismatched == 0 ? 0 : 1;
  };
}

}  // namespace handpose::cli
