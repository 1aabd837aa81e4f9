// Contraction: node ordering by lazy-updated priority, witness searches, shortcuts.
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
};

// Dijkstra on the remaining graph with version-stamped labels, so that a search costs what it
// touches rather than the node count.
class WitnessSearch {
 public:
  explicit WitnessSearch(uint32_t n) : dist_(n, 0), version_(n, 0) {}

  void Run(const std::vector<std::vector<DynArc>>& out, const std::vector<uint8_t>& contracted, uint32_t source,
           uint32_t excluded, uint64_t max_dist, uint32_t settle_limit) {
    ++current_;
    heap_.clear();
    Set(source, 0);
    heap_.emplace_back(0, source);
    uint32_t settled = 0;
    while (!heap_.empty()) {
      std::pop_heap(heap_.begin(), heap_.end(), std::greater<>());
      const auto [d, u] = heap_.back();
      heap_.pop_back();
      if (d > Get(u)) continue;
      if (d > max_dist || ++settled > settle_limit) break;
      for (const DynArc& a : out[u]) {
        if (a.other == excluded || contracted[a.other]) continue;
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
  std::vector<uint32_t> version_;
  uint32_t current_ = 0;
  std::vector<std::pair<uint64_t, uint32_t>> heap_;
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
        deleted_neighbors_(n, 0),
        level_(n, 0),
        witness_(n) {
    for (uint32_t i = 0; i < tails.size(); ++i) {
      unpack_first_.push_back(i);
      unpack_second_.push_back(kNoArc);
      if (tails[i] != heads[i]) AddOrImprove(tails[i], heads[i], weights[i], i);
    }
  }

  ChData Run(ChBuildStats* stats, const ProgressCallback& progress, absl::string_view phase) {
    std::vector<int64_t> priority(n_);
    using Entry = std::pair<int64_t, uint32_t>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue;
    for (uint32_t v = 0; v < n_; ++v) {
      priority[v] = Priority(v);
      queue.emplace(priority[v], v);
      if (v % 4096 == 0) Report(progress, absl::StrCat(phase, " (ordering)"), static_cast<double>(v) / n_);
    }
    std::vector<uint32_t> rank(n_, 0);
    std::vector<std::tuple<uint32_t, uint32_t, uint32_t, uint32_t>> up, down;  // (low node, high node, w, arc)
    uint32_t next_rank = 0;
    const uint32_t report_every = std::max<uint32_t>(1, n_ / 100);
    while (!queue.empty()) {
      const auto [p, v] = queue.top();
      queue.pop();
      if (contracted_[v] || p != priority[v]) continue;
      const int64_t now = Priority(v);
      if (now > p && !queue.empty() && now > queue.top().first) {
        priority[v] = now;
        queue.emplace(now, v);
        continue;
      }
      Simulate(v, /*apply=*/true);
      rank[v] = next_rank++;
      for (const DynArc& a : out_[v]) {
        if (!contracted_[a.other]) up.emplace_back(v, a.other, a.weight, a.ch_arc);
      }
      for (const DynArc& a : in_[v]) {
        if (!contracted_[a.other]) down.emplace_back(v, a.other, a.weight, a.ch_arc);
      }
      contracted_[v] = 1;
      std::vector<uint32_t> neighbours;
      for (const DynArc& a : out_[v]) neighbours.push_back(a.other);
      for (const DynArc& a : in_[v]) neighbours.push_back(a.other);
      std::sort(neighbours.begin(), neighbours.end());
      neighbours.erase(std::unique(neighbours.begin(), neighbours.end()), neighbours.end());
      for (uint32_t u : neighbours) {
        if (contracted_[u]) continue;
        std::erase_if(out_[u], [gone = v](const DynArc& a) { return a.other == gone; });
        std::erase_if(in_[u], [gone = v](const DynArc& a) { return a.other == gone; });
        ++deleted_neighbors_[u];
        level_[u] = std::max(level_[u], level_[v] + 1);
      }
      for (uint32_t u : neighbours) {
        if (contracted_[u]) continue;
        priority[u] = Priority(u);
        queue.emplace(priority[u], u);
      }
      out_[v].clear();
      out_[v].shrink_to_fit();
      in_[v].clear();
      in_[v].shrink_to_fit();
      if (next_rank % report_every == 0) Report(progress, phase, static_cast<double>(next_rank) / n_);
    }
    Report(progress, phase, 1);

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
    to_csr(up, ch.first_up, ch.up_head, ch.up_weight, ch.up_arc);
    to_csr(down, ch.first_down, ch.down_tail, ch.down_weight, ch.down_arc);
    if (stats) {
      stats->shortcuts = shortcuts_;
      stats->up_arcs = ch.up_head.size();
      stats->down_arcs = ch.down_tail.size();
    }
    ch.unpack_first = std::move(unpack_first_);
    ch.unpack_second = std::move(unpack_second_);
    return ch;
  }

 private:
  // Adds u -> x or lowers its weight; false when an arc at least as short exists.
  bool AddOrImprove(uint32_t u, uint32_t x, uint32_t w, uint32_t ch_arc) {
    for (DynArc& a : out_[u]) {
      if (a.other != x) continue;
      if (a.weight <= w) return false;
      a.weight = w;
      a.ch_arc = ch_arc;
      for (DynArc& b : in_[x]) {
        if (b.other == u) {
          b.weight = w;
          b.ch_arc = ch_arc;
        }
      }
      return true;
    }
    out_[u].push_back({x, w, ch_arc});
    in_[x].push_back({u, w, ch_arc});
    return true;
  }

  // Shortcuts that contracting v needs; with apply, also inserts them.
  uint32_t Simulate(uint32_t v, bool apply) {
    uint32_t count = 0;
    // Copies, because inserting shortcuts may grow the neighbours' lists (not v's, but be safe).
    const std::vector<DynArc> ins = in_[v], outs = out_[v];
    for (const DynArc& in : ins) {
      if (contracted_[in.other]) continue;
      uint64_t max_dist = 0;
      for (const DynArc& o : outs) {
        if (o.other != in.other && !contracted_[o.other])
          max_dist = std::max<uint64_t>(max_dist, uint64_t{in.weight} + o.weight);
      }
      if (max_dist == 0) continue;
      witness_.Run(out_, contracted_, in.other, v, max_dist, options_.witness_settle_limit);
      for (const DynArc& o : outs) {
        if (o.other == in.other || contracted_[o.other]) continue;
        const uint64_t via = uint64_t{in.weight} + o.weight;
        if (witness_.Get(o.other) <= via) continue;
        ++count;
        if (apply) {
          const uint32_t id = static_cast<uint32_t>(unpack_first_.size());
          if (AddOrImprove(in.other, o.other, static_cast<uint32_t>(via), id)) {
            unpack_first_.push_back(in.ch_arc);
            unpack_second_.push_back(o.ch_arc);
            ++shortcuts_;
          }
        }
      }
    }
    return count;
  }

  int64_t Priority(uint32_t v) {
    const int64_t added = Simulate(v, false);
    const int64_t removed = static_cast<int64_t>(in_[v].size() + out_[v].size());
    return 2 * added - removed + deleted_neighbors_[v] + level_[v];
  }

  uint32_t n_;
  ChBuildOptions options_;
  std::vector<std::vector<DynArc>> out_, in_;
  std::vector<uint8_t> contracted_;
  std::vector<int64_t> deleted_neighbors_, level_;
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
