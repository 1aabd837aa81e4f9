// Bi-criteria contraction with Pareto witness searches; the expensive top stays as the core.
#include "router/precompute/pareto_ch_build.h"

#include <algorithm>
#include <chrono>
#include <functional>
#include <numeric>
#include <queue>
#include <tuple>

#include "absl/strings/str_cat.h"
#include "router/network/metric.h"

namespace evr {
namespace {

struct DynArc {
  uint32_t other;
  Cost cost;
  uint32_t ch_arc;
};

// Multi-label search on the remaining graph, bounded in cost and in settled labels. The labels
// it settles at the watched nodes are real paths that avoid the node being contracted.
class ParetoWitness {
 public:
  explicit ParetoWitness(uint32_t n) : min_energy_(n, 0), version_(n, 0), watch_(n, 0) {}

  void Watch(uint32_t v) { watch_[v] = current_ + 1; }
  void Run(const std::vector<std::vector<DynArc>>& out, const std::vector<uint8_t>& contracted, uint32_t source,
           uint32_t excluded, Cost bound, uint32_t label_limit) {
    ++current_;
    found_.clear();
    heap_.clear();
    heap_.push_back({0, 0, source});
    uint32_t settled = 0;
    while (!heap_.empty()) {
      std::pop_heap(heap_.begin(), heap_.end(), std::greater<>());
      const auto [t, e, u] = heap_.back();
      heap_.pop_back();
      if (e >= MinEnergy(u)) continue;
      min_energy_[u] = e;
      version_[u] = current_;
      if (watch_[u] == current_) found_.emplace_back(u, Cost{t, e});
      if (++settled > label_limit) break;
      for (const DynArc& a : out[u]) {
        if (a.other == excluded || contracted[a.other]) continue;
        const uint64_t nt = t + a.cost.time_ms, ne = e + a.cost.energy_mwh;
        if (nt > bound.time_ms || ne > bound.energy_mwh || ne >= MinEnergy(a.other)) continue;
        heap_.push_back({nt, ne, a.other});
        std::push_heap(heap_.begin(), heap_.end(), std::greater<>());
      }
    }
  }
  // Whether a settled witness at v is no worse than c in both criteria.
  bool Dominated(uint32_t v, const Cost& c) const {
    for (const auto& [node, cost] : found_) {
      if (node == v && WeaklyDominates(cost, c)) return true;
    }
    return false;
  }

 private:
  uint64_t MinEnergy(uint32_t v) const { return version_[v] == current_ ? min_energy_[v] : kInfDistance; }
  std::vector<uint64_t> min_energy_;
  std::vector<uint32_t> version_;
  std::vector<uint32_t> watch_;
  uint32_t current_ = 0;
  std::vector<std::tuple<uint64_t, uint64_t, uint32_t>> heap_;
  std::vector<std::pair<uint32_t, Cost>> found_;
};

class ParetoContractor {
 public:
  ParetoContractor(const RoadNetworkView& n, const ParetoChBuildOptions& options)
      : n_(n.node_count()),
        options_(options),
        out_(n_),
        in_(n_),
        contracted_(n_, 0),
        deleted_(n_, 0),
        level_(n_, 0),
        witness_(n_) {
    for (uint32_t u = 0; u < n_; ++u) {
      for (uint32_t a = n.first_out[u]; a < n.first_out[u + 1]; ++a) {
        for (uint32_t k = n.first_alternative[a]; k < n.first_alternative[a + 1]; ++k) {
          const uint32_t id = static_cast<uint32_t>(unpack_first_.size());
          unpack_first_.push_back(a);
          unpack_second_.push_back(kNoParetoArc);
          unpack_alternative_.push_back(k);
          if (n.head[a] != u) AddLabel(u, n.head[a], {n.alternative_time_ms[k], n.alternative_energy_mwh[k]}, id);
        }
      }
    }
  }

  ParetoChData Run(ParetoChBuildStats* stats, const ProgressCallback& progress) {
    const std::string phase = "pareto contraction";
    std::vector<int64_t> priority(n_);
    using Entry = std::pair<int64_t, uint32_t>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue;
    for (uint32_t v = 0; v < n_; ++v) {
      priority[v] = Priority(v);
      queue.emplace(priority[v], v);
    }
    const uint32_t min_core = static_cast<uint32_t>(options_.min_core_fraction * n_);
    std::vector<uint32_t> rank(n_, 0);
    std::vector<std::tuple<uint32_t, uint32_t, Cost, uint32_t>> up, down;
    uint32_t next_rank = 0;
    const uint32_t report_every = std::max<uint32_t>(1, n_ / 100);
    while (!queue.empty() && n_ - next_rank > min_core) {
      const auto [p, v] = queue.top();
      queue.pop();
      if (contracted_[v] || p != priority[v]) continue;
      const int64_t now = Priority(v);
      if (now > p && !queue.empty() && now > queue.top().first) {
        priority[v] = now;
        queue.emplace(now, v);
        continue;
      }
      const double remaining = static_cast<double>(n_ - next_rank);
      if (last_added_ > options_.max_shortcut_labels ||
          2.0 * static_cast<double>(live_labels_) / remaining > options_.max_core_average_degree) {
        break;  // the cheapest node is expensive, or the rest is dense: it is the core
      }
      Simulate(v, /*apply=*/true);
      rank[v] = next_rank++;
      for (const DynArc& a : out_[v]) up.emplace_back(v, a.other, a.cost, a.ch_arc);
      for (const DynArc& a : in_[v]) down.emplace_back(v, a.other, a.cost, a.ch_arc);
      contracted_[v] = 1;
      std::vector<uint32_t> neighbours;
      for (const DynArc& a : out_[v]) neighbours.push_back(a.other);
      for (const DynArc& a : in_[v]) neighbours.push_back(a.other);
      std::sort(neighbours.begin(), neighbours.end());
      neighbours.erase(std::unique(neighbours.begin(), neighbours.end()), neighbours.end());
      live_labels_ -= out_[v].size() + in_[v].size();
      for (uint32_t u : neighbours) {
        std::erase_if(out_[u], [gone = v](const DynArc& a) { return a.other == gone; });
        std::erase_if(in_[u], [gone = v](const DynArc& a) { return a.other == gone; });
        ++deleted_[u];
        level_[u] = std::max(level_[u], level_[v] + 1);
      }
      // Neighbours are re-queued with their known priority change only (one more deleted
      // neighbour); their witness searches run when they come to the top (lazy update), which at
      // the dense top of the hierarchy saves most of the contraction time.
      for (uint32_t u : neighbours) {
        priority[u] += 1;
        queue.emplace(priority[u], u);
      }
      std::vector<DynArc>().swap(out_[v]);
      std::vector<DynArc>().swap(in_[v]);
      if (next_rank % report_every == 0) Report(progress, phase, static_cast<double>(next_rank) / n_);
    }
    Report(progress, phase, 1);

    ParetoChData ch;
    ch.core_begin = {next_rank};
    std::vector<std::tuple<uint32_t, uint32_t, Cost, uint32_t>> core;
    for (uint32_t v = 0; v < n_; ++v) {
      if (contracted_[v]) continue;
      rank[v] = next_rank++;
      for (const DynArc& a : out_[v]) core.emplace_back(v, a.other, a.cost, a.ch_arc);
    }
    ch.rank = rank;
    ch.order.resize(n_);
    for (uint32_t v = 0; v < n_; ++v) ch.order[rank[v]] = v;
    auto to_csr = [&](auto& arcs, std::vector<uint32_t>& first, std::vector<uint32_t>& other,
                      std::vector<uint32_t>& time, std::vector<uint32_t>& energy, std::vector<uint32_t>& arc_id) {
      for (auto& [at, to, cost, a] : arcs) {
        at = rank[at];
        to = rank[to];
      }
      std::sort(arcs.begin(), arcs.end(), [](const auto& x, const auto& y) {
        return std::tie(std::get<0>(x), std::get<1>(x), std::get<2>(x)) <
               std::tie(std::get<0>(y), std::get<1>(y), std::get<2>(y));
      });
      first.assign(n_ + 1, 0);
      for (const auto& [at, to, cost, a] : arcs) {
        ++first[at + 1];
        other.push_back(to);
        time.push_back(static_cast<uint32_t>(cost.time_ms));
        energy.push_back(static_cast<uint32_t>(cost.energy_mwh));
        arc_id.push_back(a);
      }
      std::partial_sum(first.begin(), first.end(), first.begin());
    };
    to_csr(up, ch.first_up, ch.up_head, ch.up_time, ch.up_energy, ch.up_arc);
    to_csr(down, ch.first_down, ch.down_tail, ch.down_time, ch.down_energy, ch.down_arc);
    to_csr(core, ch.first_core, ch.core_head, ch.core_time, ch.core_energy, ch.core_arc);
    if (stats) {
      stats->shortcut_labels = shortcut_labels_;
      stats->core_nodes = n_ - ch.core_begin[0];
      stats->core_arcs = ch.core_head.size();
      stats->up_arcs = ch.up_head.size();
      stats->down_arcs = ch.down_tail.size();
    }
    ch.unpack_first = std::move(unpack_first_);
    ch.unpack_second = std::move(unpack_second_);
    ch.unpack_alternative = std::move(unpack_alternative_);
    return ch;
  }

 private:
  // Adds cost c on u -> x unless an existing one is no worse; drops those it dominates.
  bool AddLabel(uint32_t u, uint32_t x, Cost c, uint32_t ch_arc) {
    for (const DynArc& a : out_[u]) {
      if (a.other == x && WeaklyDominates(a.cost, c)) return false;
    }
    auto dominated = [&](uint32_t other, const DynArc& a) { return a.other == other && WeaklyDominates(c, a.cost); };
    const uint64_t removed =
        static_cast<uint64_t>(std::erase_if(out_[u], [&](const DynArc& a) { return dominated(x, a); }));
    std::erase_if(in_[x], [&](const DynArc& a) { return dominated(u, a); });
    out_[u].push_back({x, c, ch_arc});
    in_[x].push_back({u, c, ch_arc});
    live_labels_ = live_labels_ + 1 - removed;
    return true;
  }

  uint32_t Simulate(uint32_t v, bool apply) {
    uint32_t count = 0;
    const std::vector<DynArc> ins = in_[v], outs = out_[v];
    std::vector<uint32_t> sources;
    for (const DynArc& a : ins) sources.push_back(a.other);
    std::sort(sources.begin(), sources.end());
    sources.erase(std::unique(sources.begin(), sources.end()), sources.end());
    struct Candidate {
      uint32_t to;
      Cost cost;
      uint32_t first, second;
    };
    std::vector<Candidate> candidates;
    for (uint32_t u : sources) {
      candidates.clear();
      Cost bound{0, 0};
      for (const DynArc& in : ins) {
        if (in.other != u) continue;
        for (const DynArc& o : outs) {
          if (o.other == u) continue;
          const Cost c = in.cost + o.cost;
          candidates.push_back({o.other, c, in.ch_arc, o.ch_arc});
          bound = {std::max(bound.time_ms, c.time_ms), std::max(bound.energy_mwh, c.energy_mwh)};
        }
      }
      if (candidates.empty()) continue;
      // Pareto-filter per target, then let the witness search test what is left.
      std::sort(candidates.begin(), candidates.end(),
                [](const Candidate& a, const Candidate& b) { return std::tie(a.to, a.cost) < std::tie(b.to, b.cost); });
      std::vector<Candidate> kept;
      for (const Candidate& c : candidates) {
        if (!kept.empty() && kept.back().to == c.to && kept.back().cost.energy_mwh <= c.cost.energy_mwh) continue;
        kept.push_back(c);
      }
      for (const Candidate& c : kept) witness_.Watch(c.to);
      witness_.Run(out_, contracted_, u, v, bound, options_.witness_label_limit);
      for (const Candidate& c : kept) {
        if (witness_.Dominated(c.to, c.cost)) continue;
        ++count;
        if (!apply) continue;
        const uint32_t id = static_cast<uint32_t>(unpack_first_.size());
        if (AddLabel(u, c.to, c.cost, id)) {
          unpack_first_.push_back(c.first);
          unpack_second_.push_back(c.second);
          unpack_alternative_.push_back(0);
          ++shortcut_labels_;
        }
      }
    }
    return count;
  }

  int64_t Priority(uint32_t v) {
    last_added_ = Simulate(v, false);
    const int64_t removed = static_cast<int64_t>(in_[v].size() + out_[v].size());
    return 2 * static_cast<int64_t>(last_added_) - removed + deleted_[v] + level_[v];
  }

  uint32_t n_;
  ParetoChBuildOptions options_;
  std::vector<std::vector<DynArc>> out_, in_;
  std::vector<uint8_t> contracted_;
  std::vector<int64_t> deleted_, level_;
  ParetoWitness witness_;
  std::vector<uint32_t> unpack_first_, unpack_second_, unpack_alternative_;
  uint64_t shortcut_labels_ = 0;
  uint64_t live_labels_ = 0;  // arc labels between uncontracted nodes
  uint32_t last_added_ = 0;
};

}  // namespace

ParetoChData BuildParetoCh(const RoadNetworkView& network, const ParetoChBuildOptions& options,
                           ParetoChBuildStats* stats, const ProgressCallback& progress) {
  const auto start = std::chrono::steady_clock::now();
  ParetoContractor contractor(network, options);
  ParetoChData ch = contractor.Run(stats, progress);
  if (stats) stats->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return ch;
}

}  // namespace evr
