// The search on a real database, single thread, against the peers a user would
// reach for, on the same features and the same queries.
//   build/bin/bench_search --db DB.h5 [--queries 1000] [--seed 99]
// Queries are natural poses (a seed the database does not use) rendered from both
// cameras of the database's rig. Prints queries per second, the ratio to the
// linear scan of the same rule, agreement (for the graph and hnswlib: recall of
// the exact nearest, at k = 1 and k = 10), and the mean absolute finger-angle
// error of the best entry (which stage-2 cells give better angles).
#ifdef HANDPOSE_WITH_FAISS
#include <faiss/IndexFlat.h>
#include <hnswlib/hnswlib.h>
#include <omp.h>
#endif

#include <fmt/format.h>
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <memory>

#include "handpose/builder/entry_renderer.h"
#include "handpose/builder/natural_pose_prior.h"
#include "handpose/core/cli_main.h"
#include "handpose/core/default_paths.h"
#include "handpose/core/error.h"
#include "handpose/database/cell_index.h"
#include "handpose/matcher/pose_search.h"

using namespace handpose;

namespace {

using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

struct Query {
  QueryViews views;
  HandPose truth;
};

double FingerError(const PoseDatabase& db, uint32_t entry, const HandPose& truth) {
  double sum = 0;
  for (int d = 0; d < kNumFingerDofs; ++d)
    sum += std::abs(db.angles()[entry * kNumDofs + d] - truth.deg[d]);
  return sum / kNumFingerDofs;
}

struct Row {
  std::string name;
  double qps = 0;
  double agreement = -1;  // share of queries whose best entry equals the reference's
  double finger_mae = -1;
  std::string note;
};

void Print(const std::vector<Row>& rows, double baseline_qps) {
  std::printf("%-44s %12s %10s %10s %12s  %s\n", "method", "queries/s", "x linear", "agree",
              "finger MAE", "");
  for (const Row& r : rows) {
    std::printf("%-44s %12.0f %10.2f %10s %12s  %s\n", r.name.c_str(), r.qps, r.qps / baseline_qps,
                r.agreement < 0 ? "-" : fmt::format("{:.1f}%", 100 * r.agreement).c_str(),
                r.finger_mae < 0 ? "-" : fmt::format("{:.2f} deg", r.finger_mae).c_str(),
                r.note.c_str());
  }
}

// The share of the exact 10 nearest entries found, over all queries.
double RecallOfTen(const std::vector<std::vector<uint32_t>>& found,
                   const std::vector<std::vector<uint32_t>>& exact) {
  size_t hits = 0, total = 0;
  for (size_t q = 0; q < found.size(); ++q) {
    for (const uint32_t e : exact[q]) hits += std::count(found[q].begin(), found[q].end(), e);
    total += exact[q].size();
  }
  return total > 0 ? static_cast<double>(hits) / total : 0;
}

}  // namespace

#ifdef HANDPOSE_WITH_FAISS
// The peers search the same 128 cells (both cameras) of the entries with both views.
template <typename Agree>
void RunPeers(const PoseDatabase& db, const std::vector<Query>& queries,
              const std::vector<uint32_t>& exact_best,
              const std::vector<std::vector<uint32_t>>& exact_ten, Agree agree,
              std::vector<Row>* out) {
  std::vector<Row>& rows = *out;
  std::vector<uint32_t> ids;
  std::vector<float> data;
  for (uint32_t e = 0; e < db.size(); ++e) {
    if (db.status(0)[e] != 0 || db.status(1)[e] != 0) continue;
    ids.push_back(e);
    for (int cam = 0; cam < 2; ++cam) {
      for (int k = 0; k < kNumCells; ++k) data.push_back(db.cells(cam)[e * kNumCells + k]);
    }
  }
  std::vector<float> qdata;
  for (const Query& q : queries) {
    for (int cam = 0; cam < 2; ++cam) {
      for (int k = 0; k < kNumCells; ++k) qdata.push_back(q.views[cam].cells[k]);
    }
  }
  const int dim = 2 * kNumCells;
  faiss::IndexFlatL2 flat(dim);
  flat.add(ids.size(), data.data());
  std::vector<float> dist(1);
  std::vector<faiss::Index::idx_t> label(1);
  std::vector<uint32_t> faiss_best(queries.size());
  auto t0 = Clock::now();
  for (size_t q = 0; q < queries.size(); ++q) {
    flat.search(1, qdata.data() + q * dim, 1, dist.data(), label.data());
    faiss_best[q] = ids[label[0]];
  }
  double mae = 0;
  for (size_t q = 0; q < queries.size(); ++q)
    mae += FingerError(db, faiss_best[q], queries[q].truth);
  rows.push_back({"FAISS IndexFlatL2, 128 cells, 1 query at a time", queries.size() / Seconds(t0),
                  agree(faiss_best, exact_best), mae / queries.size(),
                  "agreement with the exact scan"});

  hnswlib::L2Space space(dim);
  t0 = Clock::now();
  hnswlib::HierarchicalNSW<float> hnsw(&space, ids.size(), 16, 200, 1);
  for (size_t i = 0; i < ids.size(); ++i) hnsw.addPoint(data.data() + i * dim, i);
  const double build_s = Seconds(t0);
  // The smallest ef (of a doubling series) that reaches 0.99 recall of the exact best.
  int ef = 16;
  std::vector<uint32_t> hnsw_best(queries.size());
  double recall = 0, qps = 0;
  for (; ef <= 4096; ef *= 2) {
    hnsw.setEf(ef);
    t0 = Clock::now();
    for (size_t q = 0; q < queries.size(); ++q) {
      auto top = hnsw.searchKnn(qdata.data() + q * dim, 1);
      hnsw_best[q] = ids[top.top().second];
    }
    qps = queries.size() / Seconds(t0);
    recall = agree(hnsw_best, exact_best);
    if (recall >= 0.99) break;
  }
  mae = 0;
  for (size_t q = 0; q < queries.size(); ++q)
    mae += FingerError(db, hnsw_best[q], queries[q].truth);
  rows.push_back({fmt::format("hnswlib M=16 ef={}, k=1", ef), qps, recall, mae / queries.size(),
                  fmt::format("recall of the exact best; index built in {:.0f} s, {:.0f} MB",
                              build_s, ids.size() * (dim * 4.0 + 16 * 2 * 4 + 8) / 1e6)});
  // k = 10: the smallest ef whose recall of the exact 10 reaches 0.99.
  for (ef = 16; ef <= 4096; ef *= 2) {
    hnsw.setEf(ef);
    std::vector<std::vector<uint32_t>> found(queries.size());
    t0 = Clock::now();
    for (size_t q = 0; q < queries.size(); ++q) {
      auto top = hnsw.searchKnn(qdata.data() + q * dim, 10);
      for (; !top.empty(); top.pop()) found[q].push_back(ids[top.top().second]);
    }
    qps = queries.size() / Seconds(t0);
    recall = RecallOfTen(found, exact_ten);
    if (recall >= 0.99) break;
  }
  rows.push_back({fmt::format("hnswlib M=16 ef={}, k=10", ef), qps, recall, -1,
                  "recall of the exact 10 nearest"});
}
#endif

int main(int argc, char** argv) {
  CLI::App app{"bench_search: the two-stage search against its peers"};
  std::string db_path, mesh = DefaultMeshPath();
  int num_queries = 1000;
  uint64_t seed = 99;
  bool peers = true;
  float threshold = SearchOptions{}.thresholds[0];
  bool load = false;
  int min_candidates = SearchOptions{}.min_candidates;
  app.add_option("--db", db_path, "database")->required();
  app.add_option("--queries", num_queries)->capture_default_str();
  app.add_option("--seed", seed)->capture_default_str();
  app.add_option("--mesh", mesh)->capture_default_str();
  app.add_flag("!--no-peers", peers, "skip FAISS and hnswlib");
  app.add_flag("--load", load, "read the database into (huge-page) memory instead of mapping it");
  app.add_option("--min-candidates", min_candidates)->capture_default_str();
  app.add_option("--threshold", threshold, "stage-1 threshold on each proportion")
      ->capture_default_str();
  return cli::RunProgram("bench_search", app, argc, argv, [&] {
#ifdef HANDPOSE_WITH_FAISS
    omp_set_num_threads(1);
#endif
    const auto t_open = Clock::now();
    const PoseDatabase db =
        PoseDatabase::Open(db_path, load ? PoseDatabase::Access::kRead : PoseDatabase::Access::kMap,
                           PoseDatabase::Content::kLater);
    const double open_ms = 1e3 * Seconds(t_open);
    const auto t_check = Clock::now();
    db.CheckContent();
    const double check_ms = 1e3 * Seconds(t_check);
    std::printf(
        "database %s: %llu entries, %s (structure and index bounds checked) in %.1f ms; "
        "checksums and values checked in %.1f ms more\n",
        db_path.c_str(), static_cast<unsigned long long>(db.size()),
        load ? "read into memory" : "mapped", open_ms, check_ms);

    {  // The index's build cost, and that it is the same bytes as the stored one.
      const auto t_index = Clock::now();
      const CellIndexArrays a =
          BuildCellIndex(db.cells(0), db.cells(1), db.status(0), db.status(1), db.size());
      const double index_s = Seconds(t_index);
      const CellIndex& stored = db.cell_index();
      const bool same =
          std::equal(a.fine.begin(), a.fine.end(), stored.fine) &&
          std::equal(a.list_entries.begin(), a.list_entries.end(), stored.list_entries) &&
          std::equal(a.neighbors.begin(), a.neighbors.end(), stored.neighbors);
      std::printf(
          "cell index rebuilt from the cells in %.1f s (one thread), %s the stored one; "
          "%.0f MB mapped (graph, lists, centroids)\n",
          index_s, same ? "identical to" : "DIFFERENT from",
          (a.neighbors.size() * 4.0 + a.list_entries.size() * 4.0 + a.fine.size()) / 1e6);
    }

    BuildContext context = ContextFromHeader(db.header(), mesh, db_path);
    EntryRenderer renderer(*context.model, context.rig, context.extractor, context.hand);
    std::vector<Query> queries;
    for (int i = 0; i < num_queries; ++i) {
      const HandPose pose = SampleNaturalPose(seed, i);
      const DatabaseEntry e = renderer.Render(pose);
      if (e.views[0].status != 0 && e.views[1].status != 0) continue;
      queries.push_back({e.views, pose});
    }
    std::printf("%zu queries: natural poses (seed %llu) rendered from the database's rig\n\n",
                queries.size(), static_cast<unsigned long long>(seed));

    std::vector<Row> rows;
    const auto run = [&](const std::string& name, const PoseSearch& search,
                         std::vector<uint32_t>* best, double min_seconds = 1.0) {
      std::vector<uint32_t> out(queries.size());
      SearchResult r;
      double mae = 0, candidates = 0;
      const auto t0 = Clock::now();
      size_t done = 0;
      do {  // at least one pass, and at least min_seconds
        for (size_t q = 0; q < queries.size(); ++q) {
          search.Search(queries[q].views, &r);
          out[q] = r.neighbors.empty() ? UINT32_MAX : r.neighbors[0].entry;
          candidates += r.candidates;
          ++done;
        }
      } while (Seconds(t0) < min_seconds);
      const double qps = done / Seconds(t0);
      for (size_t q = 0; q < queries.size(); ++q) mae += FingerError(db, out[q], queries[q].truth);
      rows.push_back({name, qps, -1, mae / queries.size(),
                      fmt::format("{:.0f} candidates a query", candidates / done)});
      if (best) *best = out;
      return out;
    };
    const auto agree = [&](const std::vector<uint32_t>& a, const std::vector<uint32_t>& b) {
      size_t same = 0;
      for (size_t q = 0; q < a.size(); ++q) same += a[q] == b[q];
      return static_cast<double>(same) / a.size();
    };

    SearchOptions both;
    both.k = 1;
    both.thresholds = {threshold, threshold, threshold};
    both.min_candidates = min_candidates;
    SearchOptions other = both;
    other.cells = Stage2Cells::kOtherCamera;
    std::vector<uint32_t> linear_best, index_best, exact_best;
    run("linear scan, two-stage rule, both cameras", LinearTwoStageSearch(db, both), &linear_best,
        0);
    const double baseline = rows.back().qps;
    run("index, two-stage rule, both cameras", TwoStageSearch(db, both), &index_best);
    rows.back().agreement = agree(index_best, linear_best);
    rows.back().note += "; agreement with the linear scan";
    std::vector<uint32_t> other_best;
    run("index, two-stage rule, other camera (paper)", TwoStageSearch(db, other), &other_best);
    run("exact scan, 128 cells, no stage 1", ExhaustiveSearch(db, both), &exact_best, 0);
    // The exact 10 nearest, for the recall at k = 10.
    SearchOptions ten = both;
    ten.k = 10;
    std::vector<std::vector<uint32_t>> exact_ten(queries.size());
    {
      const ExhaustiveSearch exact(db, ten);
      SearchResult r;
      for (size_t q = 0; q < queries.size(); ++q) {
        exact.Search(queries[q].views, &r);
        for (const Neighbor& n : r.neighbors) exact_ten[q].push_back(n.entry);
      }
    }
    // The cell index's graph at a series of ef, for k = 1 and k = 10.
    for (const int ef : {16, 24, 32, 48, 64, 96}) {
      SearchOptions g = both;
      g.ef = ef;
      std::vector<uint32_t> best;
      run(fmt::format("graph (cell index) ef={}, k=1{}", ef,
                      ef == SearchOptions{}.ef ? " (default ef)" : ""),
          GraphSearch(db, g), &best);
      rows.back().agreement = agree(best, exact_best);
      rows.back().note += "; recall of the exact best";
      g.k = 10;
      const GraphSearch search(db, g);
      std::vector<std::vector<uint32_t>> found(queries.size());
      SearchResult r;
      const auto t0 = Clock::now();
      for (size_t q = 0; q < queries.size(); ++q) {
        search.Search(queries[q].views, &r);
        for (const Neighbor& n : r.neighbors) found[q].push_back(n.entry);
      }
      rows.push_back({fmt::format("graph (cell index) ef={}, k=10", ef),
                      queries.size() / Seconds(t0), RecallOfTen(found, exact_ten), -1,
                      "recall of the exact 10 nearest"});
    }

    if (peers) {
#ifdef HANDPOSE_WITH_FAISS
      RunPeers(db, queries, exact_best, exact_ten, agree, &rows);
#else
      std::printf("(FAISS and hnswlib not built in: configure with -DHANDPOSE_WITH_FAISS=ON)\n");
#endif
    }
    Print(rows, baseline);
    return 0;
  });
}
