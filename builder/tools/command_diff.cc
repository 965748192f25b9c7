// handdb diff A.h5 B.h5 [--tolerance T]: exit 0 when equal, 1 when different, 2 on error.
#include <cmath>
#include <cstdio>

#include "commands.h"
#include "handpose/core/error.h"
#include "handpose/database/pose_database.h"

namespace handpose::cli {
namespace {

struct DiffArgs {
  std::string a, b;
  double tolerance = 0;
  int show = 5;
};

// The largest difference between two entries over angles, proportions and cells
// (cells in their stored units, 1/255), or -1 when a status differs.
double EntryDifference(const DatabaseEntry& x, const DatabaseEntry& y) {
  double worst = 0;
  for (int d = 0; d < kNumDofs; ++d)
    worst = std::max(worst, std::abs(double(x.angles[d]) - y.angles[d]));
  for (int cam = 0; cam < 2; ++cam) {
    const StoredView &u = x.views[cam], &v = y.views[cam];
    if (u.status != v.status) return -1;
    for (int k = 0; k < kNumProportions; ++k) {
      worst = std::max(worst, std::abs(double(u.proportions[k]) - v.proportions[k]));
    }
    for (int k = 0; k < kNumCells; ++k)
      worst = std::max(worst, std::abs(double(u.cells[k]) - v.cells[k]));
    worst = std::max(worst, std::abs(double(u.hand_area) - v.hand_area));
  }
  return worst;
}

void PrintEntry(const char* label, const DatabaseEntry& e) {
  std::printf("    %s angles", label);
  for (float a : e.angles) std::printf(" %.2f", a);
  for (int cam = 0; cam < 2; ++cam) {
    const StoredView& v = e.views[cam];
    std::printf("\n    %s camera%d status %d proportions %.4f %.4f %.4f area %u cells", label, cam,
                v.status, v.proportions[0], v.proportions[1], v.proportions[2], v.hand_area);
    for (int k = 0; k < 8; ++k) std::printf(" %d", v.cells[k]);
    std::printf(" ...");
  }
  std::printf("\n");
}

}  // namespace

Action AddDiffCommand(CLI::App& app) {
  auto args = std::make_shared<DiffArgs>();
  CLI::App* cmd = app.add_subcommand(
      "diff", "compare two databases: exit 0 when equal, 1 when different, 2 on error");
  cmd->add_option("a", args->a, "first database")->required();
  cmd->add_option("b", args->b, "second database")->required();
  cmd->add_option("--tolerance", args->tolerance,
                  "largest difference taken as equal (degrees, ratio, 1/255 cell units, pixels)")
      ->capture_default_str();
  cmd->add_option("--show", args->show, "differing entries to print")->capture_default_str();
  return [args]() {
    const PoseDatabase a = PoseDatabase::Open(args->a);
    const PoseDatabase b = PoseDatabase::Open(args->b);
    bool different = false;
    for (const std::string& line : HeaderDifferences(a.header(), b.header())) {
      std::printf("attribute %s\n", line.c_str());
      different = true;
    }
    if (a.size() != b.size()) {
      std::printf("entries: %llu | %llu\n", static_cast<unsigned long long>(a.size()),
                  static_cast<unsigned long long>(b.size()));
      different = true;
    }
    const uint64_t n = std::min(a.size(), b.size());
    uint64_t differing = 0;
    for (uint64_t i = 0; i < n; ++i) {
      const DatabaseEntry x = a.Entry(i), y = b.Entry(i);
      const double d = EntryDifference(x, y);
      if (d >= 0 && d <= args->tolerance) continue;
      if (static_cast<int>(differing) < args->show) {
        std::printf("entry %llu differs (%s)\n", static_cast<unsigned long long>(i),
                    d < 0 ? "status" : ("by " + std::to_string(d)).c_str());
        PrintEntry("A", x);
        PrintEntry("B", y);
      }
      ++differing;
    }
    if (differing > 0) {
      std::printf("%llu of %llu entries differ beyond %g\n",
                  static_cast<unsigned long long>(differing), static_cast<unsigned long long>(n),
                  args->tolerance);
      different = true;
    }
    std::printf("%s\n", different ? "different" : "equal");
    return different ? 1 : 0;
  };
}

}  // namespace handpose::cli
