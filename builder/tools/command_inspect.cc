// handdb inspect DB.h5 [--entry K [--picture P.png]]: what a database holds.
#include <opencv2/imgproc.hpp>

#include <fmt/format.h>
#include <cmath>
#include <cstdio>

#include "commands.h"
#include "handpose/builder/entry_renderer.h"
#include "handpose/builder/pose_grid.h"
#include "handpose/core/default_paths.h"
#include "handpose/core/error.h"
#include "handpose/core/image_io.h"
#include "handpose/database/pose_database.h"

namespace handpose::cli {
namespace {

struct InspectArgs {
  std::string db;
  long long entry = -1;
  std::string picture;
  bool layout = false;
  std::string mesh = DefaultMeshPath();
};

struct Stats {
  double sum = 0, sum2 = 0, lo = 1e300, hi = -1e300;
  uint64_t n = 0;
  void Add(double v) {
    sum += v, sum2 += v * v, ++n;
    lo = std::min(lo, v), hi = std::max(hi, v);
  }
  std::string Text(const char* f = "{:.3f}") const {
    if (n == 0) return "-";
    const double mean = sum / n, sd = std::sqrt(std::max(0.0, sum2 / n - mean * mean));
    return fmt::format(fmt::runtime(std::string(f) + " +- " + f + "  [" + f + ", " + f + "]"), mean,
                       sd, lo, hi);
  }
};

void PrintSummary(const PoseDatabase& db) {
  const DatabaseHeader& h = db.header();
  std::printf("database     %s (%s)\n", db.path().c_str(), db.mapped() ? "memory-mapped" : "read");
  std::printf("format       %s version %d, builder %s, created %s\n", kDatabaseFormatName,
              kDatabaseFormatVersion, h.builder_version.c_str(), h.created_utc.c_str());
  std::printf("entries      %llu\n", static_cast<unsigned long long>(db.size()));
  if (h.shard) {
    std::printf("shard        %d of %d: entries %llu.. of %llu\n", h.shard->index, h.shard->count,
                static_cast<unsigned long long>(h.shard->first_entry),
                static_cast<unsigned long long>(h.shard->grid_entries));
  }
  std::printf("mesh         %s, %s hand, shape %s\n", h.mesh_digest.c_str(), h.handedness.c_str(),
              h.hand_shape.c_str());
  std::printf("images       %dx%d\n", h.image_width, h.image_height);
  try {
    const PoseGrid grid = PoseGrid::Parse(h.grid_spec, "grid_spec");
    std::printf("grid         %llu poses:", static_cast<unsigned long long>(grid.size()));
    for (const GridPattern& p : grid.patterns()) {
      std::printf(" %s (%s, %llu)", p.name.c_str(), p.sample.empty() ? "grid" : p.sample.c_str(),
                  static_cast<unsigned long long>(p.size()));
    }
    std::printf("\n");
  } catch (const InputError& e) {
    std::printf("grid         (unreadable: %s)\n", e.what());
  }
  try {
    const CameraRig rig = CameraRig::Parse(h.rig, "rig");
    for (int c = 0; c < 2; ++c) {
      const PinholeCamera& cam = rig.cameras[c];
      const Eigen::Vector3d pos = cam.camera_from_hand.inverse().translation();
      std::printf("camera %d     '%s' at (%.3f, %.3f, %.3f) m, f = %.1f/%.1f px\n", c,
                  cam.name.c_str(), pos.x(), pos.y(), pos.z(), cam.fx, cam.fy);
    }
  } catch (const InputError& e) {
    std::printf("rig          (unreadable: %s)\n", e.what());
  }
  std::printf("DOF ranges   (degrees: mean +- sd [min, max])\n");
  for (int d = 0; d < kNumDofs; ++d) {
    Stats s;
    for (uint64_t i = 0; i < db.size(); ++i) s.Add(db.angles()[i * kNumDofs + d]);
    std::printf("  %-20s %s\n", DofTable()[d].name, s.Text("{:.1f}").c_str());
  }
  for (int cam = 0; cam < 2; ++cam) {
    uint64_t status[3] = {0, 0, 0};
    Stats props[3], area, cells;
    for (uint64_t i = 0; i < db.size(); ++i) {
      const uint8_t st = db.status(cam)[i];
      ++status[std::min<int>(st, 2)];
      if (st != 0) continue;
      for (int k = 0; k < 3; ++k) props[k].Add(db.proportions(cam)[i * 3 + k]);
      area.Add(db.hand_area(cam)[i]);
      double mean_cell = 0;
      for (int k = 0; k < kNumCells; ++k) mean_cell += db.cells(cam)[i * kNumCells + k];
      cells.Add(mean_cell / kNumCells / 255.0);
    }
    std::printf("camera %d     ok %llu, no hand %llu, too small %llu\n", cam,
                static_cast<unsigned long long>(status[0]),
                static_cast<unsigned long long>(status[1]),
                static_cast<unsigned long long>(status[2]));
    std::printf("  R_tall        %s\n  R_topheavy    %s\n  R_rightbiased %s\n",
                props[0].Text().c_str(), props[1].Text().c_str(), props[2].Text().c_str());
    std::printf("  hand area     %s px\n  cell fill     %s\n", area.Text("{:.0f}").c_str(),
                cells.Text().c_str());
  }
}

// Each camera: its silhouette beside the entry's 8x8 cells (grey = fraction).
void WriteEntryPicture(const PoseDatabase& db, uint64_t k, const std::string& mesh,
                       const std::string& out) {
  BuildContext context = ContextFromHeader(db.header(), mesh, db.path());
  EntryRenderer renderer(*context.model, context.rig, context.extractor, context.hand);
  std::array<cv::Mat, 2> masks;
  renderer.Render(db.Pose(k), &masks);
  const DatabaseEntry e = db.Entry(k);
  std::vector<cv::Mat> rows;
  for (int cam = 0; cam < 2; ++cam) {
    cv::Mat view;
    cv::cvtColor(masks[cam], view, cv::COLOR_GRAY2BGR);
    cv::putText(view, fmt::format("entry {} camera {}", k, cam), {5, 15}, cv::FONT_HERSHEY_SIMPLEX,
                0.45, {0, 200, 255}, 1);
    const int side = view.rows;
    cv::Mat grid(side, side, CV_8UC3, cv::Scalar(40, 40, 40));
    const int cell = side / kCellGrid;
    for (int i = 0; i < kCellGrid; ++i) {
      for (int j = 0; j < kCellGrid; ++j) {
        const int v = e.views[cam].cells[i * kCellGrid + j];
        cv::rectangle(grid, cv::Rect(j * cell + 1, i * cell + 1, cell - 2, cell - 2),
                      cv::Scalar(v, v, v), cv::FILLED);
      }
    }
    cv::Mat row;
    cv::hconcat(view, grid, row);
    rows.push_back(row);
  }
  cv::Mat picture;
  cv::vconcat(rows, picture);
  WriteImage(out, picture);
  std::printf("picture      %s\n", out.c_str());
}

void PrintEntry(const PoseDatabase& db, uint64_t k) {
  const DatabaseEntry e = db.Entry(k);
  std::printf("entry %llu\n", static_cast<unsigned long long>(k));
  for (int d = 0; d < kNumDofs; ++d)
    std::printf("  %-20s %8.2f deg\n", DofTable()[d].name, e.angles[d]);
  for (int cam = 0; cam < 2; ++cam) {
    const StoredView& v = e.views[cam];
    std::printf(
        "  camera %d: status %d, R_tall %.4f, R_topheavy %.4f, R_rightbiased %.4f, hand area %u\n",
        cam, v.status, v.proportions[0], v.proportions[1], v.proportions[2], v.hand_area);
    for (int i = 0; i < kCellGrid; ++i) {
      std::printf("   ");
      for (int j = 0; j < kCellGrid; ++j) std::printf(" %3d", v.cells[i * kCellGrid + j]);
      std::printf("\n");
    }
  }
}

}  // namespace

Action AddInspectCommand(CLI::App& app) {
  auto args = std::make_shared<InspectArgs>();
  CLI::App* cmd = app.add_subcommand("inspect", "summarise a database, or show one entry");
  cmd->add_option("db", args->db, "database")->required();
  cmd->add_option("--entry", args->entry, "print entry K and write a PNG of its views and cells");
  cmd->add_option("--picture", args->picture, "PNG for --entry (default entry_K.png)");
  cmd->add_option("--mesh", args->mesh, "the mesh the database was built from")
      ->capture_default_str();
  cmd->add_flag("--layout", args->layout,
                "list where each dataset lies in the file (offset, bytes, checksum)");
  return [args]() {
    const PoseDatabase db = PoseDatabase::Open(args->db);
    if (args->layout) {
      std::printf("%-32s %12s %12s  %s\n", "dataset", "offset", "bytes", "checksum");
      for (const DatasetInfo& d : db.Datasets()) {
        std::printf("%-32s %12llu %12llu  %s\n", d.path.c_str(),
                    static_cast<unsigned long long>(d.offset),
                    static_cast<unsigned long long>(d.bytes), d.checksum.c_str());
      }
      return kExitOk;
    }
    if (args->entry < 0) {
      PrintSummary(db);
      return kExitOk;
    }
    if (static_cast<uint64_t>(args->entry) >= db.size()) {
      throw InputError("--entry",
                       fmt::format("{} is past the last entry ({})", args->entry, db.size() - 1));
    }
    PrintEntry(db, args->entry);
    WriteEntryPicture(
        db, args->entry, args->mesh,
        args->picture.empty() ? fmt::format("entry_{}.png", args->entry) : args->picture);
    return kExitOk;
  };
}

}  // namespace handpose::cli
