#include "handpose/matcher/pose_search.h"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <functional>

#include "handpose/core/error.h"

namespace handpose {
namespace {

// Squared Euclidean distance of two 64-cell vectors (the compiler vectorises it).
inline uint32_t SquaredDistance(const uint8_t* a, const uint8_t* b) {
  uint32_t sum = 0;
  for (int i = 0; i < kNumCells; ++i) {
    const int d = static_cast<int>(a[i]) - static_cast<int>(b[i]);
    sum += static_cast<uint32_t>(d * d);
  }
  return sum;
}

using Ranked = std::pair<uint32_t, uint32_t>;  // (squared distance, entry): ties to the lower

// Puts x into `items` (sorted, at most k) when it is among the k smallest;
// false when it is not.
bool KeepNearest(const Ranked& x, size_t k, std::vector<Ranked>* items) {
  if (items->size() == k && x >= items->back()) return false;
  items->insert(std::lower_bound(items->begin(), items->end(), x), x);
  if (items->size() > k) items->pop_back();
  return true;
}

// The first `count` of `items` as neighbours (Euclidean distances).
void IntoNeighbors(const std::vector<Ranked>& items, size_t count, std::vector<Neighbor>* out) {
  out->clear();
  for (size_t i = 0; i < std::min(count, items.size()); ++i) {
    out->push_back({items[i].second, std::sqrt(static_cast<float>(items[i].first))});
  }
}

// The k smallest (distance, entry) pairs seen, kept sorted.
class TopK {
 public:
  explicit TopK(int k) : k_(k) { items_.reserve(k + 1); }
  uint32_t worst() const { return items_.size() < k_ ? UINT32_MAX : items_.back().first; }
  void Add(uint32_t d2, uint32_t entry) { KeepNearest({d2, entry}, k_, &items_); }
  void Clear() { items_.clear(); }
  void Into(std::vector<Neighbor>* out) const { IntoNeighbors(items_, k_, out); }

 private:
  size_t k_;
  std::vector<Ranked> items_;
};

// What the rule asks of one query: the screening camera and the stage-2 vectors.
struct Plan {
  int screen = -1;               // camera for stage 1
  bool use[2] = {false, false};  // cameras whose cells stage 2 compares
};

Plan MakePlan(const QueryViews& q, const SearchOptions& o) {
  Plan p;
  const bool ok0 = q[0].status == 0, ok1 = q[1].status == 0;
  if (!ok0 && !ok1) return p;
  p.screen = ok0 && ok1 ? (q[1].hand_area > q[0].hand_area ? 1 : 0) : (ok0 ? 0 : 1);
  const int other = 1 - p.screen;
  if (q[other].status != 0) {
    p.use[p.screen] = true;  // one view only: its own cells
  } else if (o.cells == Stage2Cells::kOtherCamera) {
    p.use[other] = true;
  } else {
    p.use[0] = p.use[1] = true;
  }
  return p;
}

// Stage 2 of one entry; false when the entry lacks a view the plan compares.
// Once the sum passes `bound` (the worst of the k best so far) the entry cannot
// make the k best: the second camera's cells are not read at all, which saves a
// cache miss for most candidates. *d2 is then only a lower bound, which is enough.
inline bool Stage2(const PoseDatabase& db, const QueryViews& q, const Plan& p, uint32_t e,
                   uint32_t bound, uint32_t* d2) {
  for (int cam = 0; cam < 2; ++cam) {
    if (p.use[cam] && db.status(cam)[e] != 0) return false;
  }
  uint32_t sum = 0;
  for (int cam = 0; cam < 2 && sum <= bound; ++cam) {
    if (!p.use[cam]) continue;
    sum += SquaredDistance(db.cells(cam) + static_cast<size_t>(e) * kNumCells, q[cam].cells.data());
  }
  *d2 = sum;
  return true;
}

inline bool Within(const float* p, const std::array<float, 3>& q, const std::array<float, 3>& t) {
  return std::abs(p[0] - q[0]) < t[0] && std::abs(p[1] - q[1]) < t[1] &&
         std::abs(p[2] - q[2]) < t[2];
}

void ExhaustiveStage2(const PoseDatabase& db, const QueryViews& q, const Plan& p, TopK* top) {
  for (uint32_t e = 0; e < db.size(); ++e) {
    uint32_t d2;
    if (Stage2(db, q, p, e, top->worst(), &d2)) top->Add(d2, e);
  }
}

// Every entry ranked (no screening), into *r.
void RankEveryEntry(const PoseDatabase& db, const QueryViews& q, const Plan& p, int k,
                    SearchResult* r) {
  TopK top(k);
  ExhaustiveStage2(db, q, p, &top);
  r->exhaustive = true;
  r->candidates = db.size();
  top.Into(&r->neighbors);
}

// The rule around one way of screening: `screen(t, rank)` calls rank(e) for every
// entry whose proportions are within the thresholds t. Widens as the options say
// and falls back to the exhaustive stage 2.
template <typename Screen>
void TwoStageRule(const PoseDatabase& db, const SearchOptions& o, const QueryViews& q,
                  const Plan& plan, Screen screen, SearchResult* r) {
  TopK top(o.k);
  std::array<float, 3> t = o.thresholds;
  for (int widen = 0;; ++widen) {
    top.Clear();
    r->candidates = 0;
    screen(t, [&](uint32_t e) {
      uint32_t d2;
      if (!Stage2(db, q, plan, e, top.worst(), &d2)) return;
      ++r->candidates;
      top.Add(d2, e);
    });
    if (r->candidates >= static_cast<uint64_t>(o.min_candidates) || widen == o.max_widenings) break;
    r->widenings = widen + 1;
    for (float& x : t) x *= o.widen_factor;
  }
  if (r->candidates == 0) {
    r->widenings = o.max_widenings;
    r->exhaustive = true;
    ExhaustiveStage2(db, q, plan, &top);
  }
  top.Into(&r->neighbors);
}

// The start every search shares: which camera screens, or no hand at all.
bool Begin(const QueryViews& q, const SearchOptions& o, SearchResult* r, Plan* plan) {
  *r = SearchResult{};
  *plan = MakePlan(q, o);
  if (plan->screen < 0) return false;
  r->hand = true;
  r->stage1_camera = plan->screen;
  return true;
}

}  // namespace

void SearchOptions::Check() const {
  if (ef < 1 || ef > 10000) throw InputError("ef", fmt::format("{} is not in [1, 10000]", ef));
  for (float t : thresholds) {
    if (!(t > 0 && t <= 1))
      throw InputError("search thresholds", fmt::format("{} is not in (0, 1]", t));
  }
  if (k < 1 || k > 1000) throw InputError("k", fmt::format("{} is not in [1, 1000]", k));
  if (max_widenings < 0 || max_widenings > 20) {
    throw InputError("max widenings", fmt::format("{} is not in [0, 20]", max_widenings));
  }
  if (min_candidates < 1) throw InputError("min candidates", "must be at least 1");
  if (!(widen_factor > 1 && widen_factor <= 4)) {
    throw InputError("widen factor", fmt::format("{} is not in (1, 4]", widen_factor));
  }
}

TwoStageSearch::TwoStageSearch(const PoseDatabase& db, const SearchOptions& options)
    : db_(db), options_(options) {
  options_.Check();
}

void TwoStageSearch::Search(const QueryViews& q, SearchResult* r) const {
  Plan plan;
  if (!Begin(q, options_, r, &plan)) return;
  const ProportionIndex& index = db_.index(plan.screen);
  const std::array<float, 3>& qp = q[plan.screen].proportions;
  std::vector<uint32_t>& candidates = scratch_;
  const auto screen = [&](const std::array<float, 3>& t, const auto& rank) {
    // First collect the candidates, reading the index in sequence; then rank them,
    // fetching each one's cells ahead of its turn: the cells are scattered over
    // the database and memory latency, not arithmetic, is the cost.
    candidates.clear();
    int lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
      lo[a] = IndexBin(qp[a] - t[a]);
      hi[a] = IndexBin(qp[a] + t[a]);
    }
    for (int i = lo[0]; i <= hi[0]; ++i) {
      for (int j = lo[1]; j <= hi[1]; ++j) {
        // Buckets k = lo..hi of one (i, j) are consecutive in the order: one run.
        const int first = (i * kIndexBins + j) * kIndexBins + lo[2];
        const int last = (i * kIndexBins + j) * kIndexBins + hi[2];
        const uint32_t begin = index.bucket_start[first], end = index.bucket_start[last + 1];
        for (uint32_t pos = begin; pos < end; ++pos) {
          if (Within(index.sorted_proportions + 3 * static_cast<size_t>(pos), qp, t)) {
            candidates.push_back(index.order[pos]);
          }
        }
      }
    }
    constexpr size_t kAhead = 16;
    for (size_t c = 0; c < candidates.size(); ++c) {
      if (c + kAhead < candidates.size()) {
        const size_t ahead = static_cast<size_t>(candidates[c + kAhead]) * kNumCells;
        for (int cam = 0; cam < 2; ++cam) {
          if (plan.use[cam]) __builtin_prefetch(db_.cells(cam) + ahead);
        }
      }
      rank(candidates[c]);
    }
  };
  TwoStageRule(db_, options_, q, plan, screen, r);
}

GraphSearch::GraphSearch(const PoseDatabase& db, const SearchOptions& options)
    : db_(db), options_(options), one_view_(db, options), seen_(db.size(), 0) {
  options_.Check();
  options_.ef = std::max(options_.ef, options_.k);  // the k nearest are among those kept
}

void GraphSearch::Measure(const uint8_t* query, const uint32_t* entries, int count,
                          SearchResult* r) const {
  // In three passes, so that the memory reads of a pass overlap rather than
  // wait one after another: the marks, then the cells of the entries not yet
  // measured, then the distances. An entry number beyond the database only
  // comes from a damaged file (CheckContent reports it): skipped, never read.
  const uint32_t n = static_cast<uint32_t>(seen_.size());
  for (int j = 0; j < count; ++j) {
    if (entries[j] < n) __builtin_prefetch(&seen_[entries[j]]);
  }
  fresh_.clear();
  for (int j = 0; j < count; ++j) {
    const uint32_t e = entries[j];
    if (e >= n || seen_[e] == query_number_) continue;
    seen_[e] = query_number_;
    fresh_.push_back(e);
    __builtin_prefetch(db_.cells(0) + size_t{e} * kNumCells);
    __builtin_prefetch(db_.cells(1) + size_t{e} * kNumCells);
  }
  const size_t ef = static_cast<size_t>(options_.ef);
  for (const uint32_t e : fresh_) {
    const Ranked d{CellDistance(query, db_.cells(0) + size_t{e} * kNumCells,
                                db_.cells(1) + size_t{e} * kNumCells),
                   e};
    if (!KeepNearest(d, ef, &nearest_)) continue;
    frontier_.push_back(d);
    std::push_heap(frontier_.begin(), frontier_.end(), std::greater<>());
  }
  r->candidates += fresh_.size();
}

void GraphSearch::Search(const QueryViews& q, SearchResult* r) const {
  Plan plan;
  if (!Begin(q, options_, r, &plan)) return;
  if (!plan.use[0] || !plan.use[1]) {
    one_view_.Search(q, r);
    return;
  }
  std::array<uint8_t, kQueryCells> query;
  std::copy(q[0].cells.begin(), q[0].cells.end(), query.begin());
  std::copy(q[1].cells.begin(), q[1].cells.end(), query.begin() + kNumCells);
  if (++query_number_ == 0) {  // the counter wrapped: forget every mark
    std::fill(seen_.begin(), seen_.end(), 0);
    query_number_ = 1;
  }
  nearest_.clear();
  frontier_.clear();
  const CellIndex& index = db_.cell_index();
  // The start: the nearest list that holds entries (in a small database many
  // lists are empty); with none near, every entry.
  constexpr int kStartCoarseProbes = 2, kStartLists = 8;
  NearestLists(index, query.data(), kStartCoarseProbes, kStartLists, &lists_);
  for (size_t i = 0; i < lists_.size() && nearest_.empty(); ++i) {
    const uint32_t first = index.list_start[lists_[i]], last = index.list_start[lists_[i] + 1];
    Measure(query.data(), index.list_entries + first, static_cast<int>(last - first), r);
  }
  if (nearest_.empty()) {
    RankEveryEntry(db_, q, plan, options_.k, r);
    return;
  }
  const size_t ef = static_cast<size_t>(options_.ef);
  while (!frontier_.empty()) {
    std::pop_heap(frontier_.begin(), frontier_.end(), std::greater<>());
    const Ranked next = frontier_.back();
    frontier_.pop_back();
    if (nearest_.size() == ef && next > nearest_.back()) break;
    // The likely next one's neighbour list, read while this one's are measured.
    if (!frontier_.empty()) {
      __builtin_prefetch(index.neighbors + size_t{frontier_.front().second} * kGraphDegree);
    }
    Measure(query.data(), index.neighbors + size_t{next.second} * kGraphDegree, kGraphDegree, r);
  }
  IntoNeighbors(nearest_, options_.k, &r->neighbors);
}

std::unique_ptr<PoseSearch> MakeSearch(const PoseDatabase& db, const SearchOptions& options) {
  switch (options.method) {
    case SearchMethod::kPaper:
      return std::make_unique<TwoStageSearch>(db, options);
    case SearchMethod::kExact:
      return std::make_unique<ExhaustiveSearch>(db, options);
    case SearchMethod::kGraph:
      break;
  }
  return std::make_unique<GraphSearch>(db, options);
}

LinearTwoStageSearch::LinearTwoStageSearch(const PoseDatabase& db, const SearchOptions& options)
    : db_(db), options_(options) {
  options_.Check();
}

void LinearTwoStageSearch::Search(const QueryViews& q, SearchResult* r) const {
  Plan plan;
  if (!Begin(q, options_, r, &plan)) return;
  const float* props = db_.proportions(plan.screen);
  const uint8_t* status = db_.status(plan.screen);
  const std::array<float, 3>& qp = q[plan.screen].proportions;
  const auto screen = [&](const std::array<float, 3>& t, const auto& rank) {
    for (uint32_t e = 0; e < db_.size(); ++e) {
      if (status[e] == 0 && Within(props + 3 * static_cast<size_t>(e), qp, t)) rank(e);
    }
  };
  TwoStageRule(db_, options_, q, plan, screen, r);
}

ExhaustiveSearch::ExhaustiveSearch(const PoseDatabase& db, const SearchOptions& options)
    : db_(db), options_(options) {
  options_.Check();
}

void ExhaustiveSearch::Search(const QueryViews& q, SearchResult* r) const {
  Plan plan;
  if (!Begin(q, options_, r, &plan)) return;
  RankEveryEntry(db_, q, plan, options_.k, r);
}

}  // namespace handpose
