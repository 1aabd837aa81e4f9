// Contraction: node order by priority (level, shortcuts added per arc removed, original arcs
// added per original arc removed), witness searches with a settle limit, shortcuts.
#include "router/precompute/ch_build.h"

#include <algorithm>
#include <chrono>
#include <functional>
#include <numeric>
#include <queue>

#include "absl/strings/str_cat.h"

namespace evr {
namespace {

struct DynArc {
  uint32_t other;
  uint32_t weight;
  uint32_t ch_arc;
  uint32_t hops;  // original arcs this arc stands for
};

// Dijkstra on the remaining graph from one source towards a set of targets, with version-stamped
// labels so that a search costs what it touches rather than the node count. It stops once every
// target is settled, past max_dist, or after settle_limit nodes.
class WitnessSearch {
 public:
  explicit WitnessSearch(uint32_t n) : dist_(n, 0), version_(n, 0), target_(n, 0) {}

  void Begin() {
    ++current_;
    targets_ = 0;
    heap_.clear();
  }
  void AddTarget(uint32_t v) {
    if (target_[v] == current_) return;
    target_[v] = current_;
    ++targets_;
  }
  void Run(const std::vector<std::vector<DynArc>>& out, uint32_t source, uint32_t excluded, uint64_t max_dist,
           uint32_t settle_limit) {
    Set(source, 0);
    heap_.emplace_back(0, source);
    uint32_t settled = 0;
    while (!heap_.empty()) {
      std::pop_heap(heap_.begin(), heap_.end(), std::greater<>());
      const auto [d, u] = heap_.back();
      heap_.pop_back();
      if (d > Get(u)) continue;
      if (d > max_dist || ++settled > settle_limit) break;
      if (target_[u] == current_ && --targets_ == 0) break;
      for (const DynArc& a : out[u]) {
        if (a.other == excluded) continue;
        const uint64_t nd = d + a.weight;
        if (nd < Get(a.other)) {
          Set(a.other, nd);
          heap_.emplace_back(nd, a.other);
          std::push_heap(heap_.begin(), heap_.end(), std::greater<>());
        }
      }
    }
  }
  uint64_t Get(uint32_t v) const { return version_[v] == current_ ? dist_[v] : kInfDistance; }

 private:
  void Set(uint32_t v, uint64_t d) {
    dist_[v] = d;
    version_[v] = current_;
  }
  std::vector<uint64_t> dist_;
  std::vector<uint32_t> version_, target_;
  uint32_t current_ = 0, targets_ = 0;
  std::vector<std::pair<uint64_t, uint32_t>> heap_;
};

// What contracting a node adds: shortcuts and the original arcs they stand for.
struct Added {
  uint64_t shortcuts = 0;
  uint64_t hops = 0;
};

class Contractor {
 public:
  Contractor(uint32_t n, std::span<const uint32_t> tails, std::span<const uint32_t> heads,
             std::span<const uint32_t> weights, const ChBuildOptions& options)
      : n_(n),
        options_(options),
        out_(n),
        in_(n),
        contracted_(n, 0),
        stale_(n, 0),
        level_(n, 0),
        priority_(n, 0),
        witness_(n) {
    for (uint32_t i = 0; i < tails.size(); ++i) {
      unpack_first_.push_back(i);
      unpack_second_.push_back(kNoArc);
      if (tails[i] != heads[i]) AddOrImprove(tails[i], heads[i], weights[i], i, 1);
    }
  }

  ChData Run(ChBuildStats* stats, const ProgressCallback& progress, absl::string_view phase) {
    for (uint32_t v = 0; v < n_; ++v) {
      priority_[v] = Priority(v);
      queue_.emplace(priority_[v], v);
      if (v % 4096 == 0) Report(progress, absl::StrCat(phase, " (ordering)"), static_cast<double>(v) / n_);
    }
    std::vector<uint32_t> rank(n_, 0);
    uint32_t next_rank = 0;
    const uint32_t report_every = std::max<uint32_t>(1, n_ / 100);
    while (!queue_.empty()) {
      const auto [p, v] = queue_.top();
      queue_.pop();
      if (contracted_[v] || p != priority_[v]) continue;
      if (stale_[v]) {
        // Its priority was not refreshed while it had many arcs (see UpdateNeighbours).
        stale_[v] = 0;
        priority_[v] = Priority(v);
        if (!queue_.empty() && priority_[v] > queue_.top().first) {
          queue_.emplace(priority_[v], v);
          continue;
        }
      }
      rank[v] = next_rank++;
      Contract(v);
      if (next_rank % report_every == 0) Report(progress, phase, static_cast<double>(next_rank) / n_);
    }
    Report(progress, phase, 1);
    return Finish(rank, stats);
  }

 private:
  // Inserts v's shortcuts, records its arcs to the (higher) remaining nodes, removes it.
  void Contract(uint32_t v) {
    Simulate(v, /*apply=*/true);
    for (const DynArc& a : out_[v]) up_.emplace_back(v, a.other, a.weight, a.ch_arc);
    for (const DynArc& a : in_[v]) down_.emplace_back(v, a.other, a.weight, a.ch_arc);
    contracted_[v] = 1;
    neighbours_.clear();
    for (const DynArc& a : out_[v]) neighbours_.push_back(a.other);
    for (const DynArc& a : in_[v]) neighbours_.push_back(a.other);
    std::sort(neighbours_.begin(), neighbours_.end());
    neighbours_.erase(std::unique(neighbours_.begin(), neighbours_.end()), neighbours_.end());
    for (uint32_t u : neighbours_) {
      std::erase_if(out_[u], [v](const DynArc& a) { return a.other == v; });
      std::erase_if(in_[u], [v](const DynArc& a) { return a.other == v; });
      level_[u] = std::max(level_[u], level_[v] + 1);
    }
    UpdateNeighbours();
    std::vector<DynArc>().swap(out_[v]);
    std::vector<DynArc>().swap(in_[v]);
  }

  // Refreshes the neighbours' priorities, except of nodes with more in x out arc pairs than
  // eager_update_pairs: those are marked stale and refreshed when they reach the queue's top.
  // Otherwise a node with k neighbours that go first (a star: co-located stations on one road
  // node) costs k^2 per refresh, k times.
  void UpdateNeighbours() {
    for (uint32_t u : neighbours_) {
      if (uint64_t{in_[u].size()} * out_[u].size() > options_.eager_update_pairs) {
        stale_[u] = 1;
        continue;
      }
      stale_[u] = 0;
      const int64_t now = Priority(u);
      if (now == priority_[u]) continue;  // its queue entry stays valid
      priority_[u] = now;
      queue_.emplace(now, u);
    }
  }

  ChData Finish(const std::vector<uint32_t>& rank, ChBuildStats* stats) {
    ChData ch;
    ch.rank = rank;
    ch.order.resize(n_);
    for (uint32_t v = 0; v < n_; ++v) ch.order[rank[v]] = v;
    auto to_csr = [&](auto& arcs, std::vector<uint32_t>& first, std::vector<uint32_t>& other,
                      std::vector<uint32_t>& weight, std::vector<uint32_t>& arc_id) {
      for (auto& [low, high, w, a] : arcs) {
        low = rank[low];
        high = rank[high];
      }
      std::sort(arcs.begin(), arcs.end());
      first.assign(n_ + 1, 0);
      for (const auto& [low, high, w, a] : arcs) {
        ++first[low + 1];
        other.push_back(high);
        weight.push_back(w);
        arc_id.push_back(a);
      }
      std::partial_sum(first.begin(), first.end(), first.begin());
    };
    to_csr(up_, ch.first_up, ch.up_head, ch.up_weight, ch.up_arc);
    to_csr(down_, ch.first_down, ch.down_tail, ch.down_weight, ch.down_arc);
    if (stats) {
      stats->shortcuts = shortcuts_;
      stats->up_arcs = ch.up_head.size();
      stats->down_arcs = ch.down_tail.size();
    }
    ch.unpack_first = std::move(unpack_first_);
    ch.unpack_second = std::move(unpack_second_);
    return ch;
  }

  // Adds u -> x or lowers its weight; false when an arc at least as short exists.
  bool AddOrImprove(uint32_t u, uint32_t x, uint32_t w, uint32_t ch_arc, uint32_t hops) {
    for (DynArc& a : out_[u]) {
      if (a.other != x) continue;
      if (a.weight <= w) return false;
      a = {x, w, ch_arc, hops};
      for (DynArc& b : in_[x]) {
        if (b.other == u) b = {u, w, ch_arc, hops};
      }
      return true;
    }
    out_[u].push_back({x, w, ch_arc, hops});
    in_[x].push_back({u, w, ch_arc, hops});
    return true;
  }

  // Shortcuts that contracting v needs; with apply, also inserts them. Inserting changes only the
  // neighbours' lists (a shortcut never starts or ends at v), so iterating v's lists is safe.
  Added Simulate(uint32_t v, bool apply) {
    Added added;
    for (const DynArc& in : in_[v]) {
      witness_.Begin();
      uint64_t max_dist = 0;
      bool any = false;
      for (const DynArc& o : out_[v]) {
        if (o.other == in.other) continue;
        any = true;
        max_dist = std::max<uint64_t>(max_dist, uint64_t{in.weight} + o.weight);
        witness_.AddTarget(o.other);
      }
      if (!any) continue;
      witness_.Run(out_, in.other, v, max_dist, apply ? options_.witness_settle_limit : options_.priority_settle_limit);
      for (const DynArc& o : out_[v]) {
        if (o.other == in.other) continue;
        const uint64_t via = uint64_t{in.weight} + o.weight;
        if (witness_.Get(o.other) <= via) continue;
        ++added.shortcuts;
        added.hops += in.hops + o.hops;
        if (!apply) continue;
        const uint32_t id = static_cast<uint32_t>(unpack_first_.size());
        if (AddOrImprove(in.other, o.other, static_cast<uint32_t>(via), id, in.hops + o.hops)) {
          unpack_first_.push_back(in.ch_arc);
          unpack_second_.push_back(o.ch_arc);
          ++shortcuts_;
        }
      }
    }
    return added;
  }

  // Lower goes first. The ratios prefer nodes whose shortcuts replace as many arcs (and original
  // arcs) as they add, the level spreads contraction evenly over the graph.
  int64_t Priority(uint32_t v) {
    const Added added = Simulate(v, false);
    uint64_t removed = 1 + in_[v].size() + out_[v].size(), removed_hops = 1;
    for (const DynArc& a : in_[v]) removed_hops += a.hops;
    for (const DynArc& a : out_[v]) removed_hops += a.hops;
    return static_cast<int64_t>(1000 * uint64_t{level_[v]} + 1000 * added.shortcuts / removed +
                                1000 * added.hops / removed_hops);
  }

  using Entry = std::pair<int64_t, uint32_t>;
  uint32_t n_;
  ChBuildOptions options_;
  std::vector<std::vector<DynArc>> out_, in_;
  std::vector<uint8_t> contracted_, stale_;
  std::vector<uint32_t> level_;
  std::vector<int64_t> priority_;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue_;
  std::vector<uint32_t> neighbours_;
  std::vector<std::tuple<uint32_t, uint32_t, uint32_t, uint32_t>> up_, down_;  // (low node, high node, w, arc)
  WitnessSearch witness_;
  std::vector<uint32_t> unpack_first_, unpack_second_;
  uint64_t shortcuts_ = 0;
};

}  // namespace

ChData BuildContractionHierarchy(uint32_t node_count, std::span<const uint32_t> tails, std::span<const uint32_t> heads,
                                 std::span<const uint32_t> weights, const ChBuildOptions& options, ChBuildStats* stats,
                                 const ProgressCallback& progress, absl::string_view phase) {
  const auto start = std::chrono::steady_clock::now();
  Contractor contractor(node_count, tails, heads, weights, options);
  ChData ch = contractor.Run(stats, progress, phase);
  if (stats) stats->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return ch;
}

}  // namespace evr
