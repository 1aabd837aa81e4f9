#ifndef EVROUTE_ROUTER_SEARCH_PARETO_CH_H_
#define EVROUTE_ROUTER_SEARCH_PARETO_CH_H_

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "router/base/interrupt.h"
#include "router/base/pareto.h"
#include "router/network/metric.h"
#include "router/network/road_network.h"

namespace evr {

// A bi-criteria (time, energy) contraction hierarchy with an uncontracted core (the paper's
// multi-criteria CH). Shortcuts carry every Pareto-optimal cost of the paths they stand for, one
// CH arc per cost, so that searches see parallel arcs and nothing else. Contraction stops where
// it gets expensive; the remaining top-ranked nodes form the core, searched with all arcs
// between them. Immutable; ParetoChQuery is the per-thread query object. BuildParetoCh
// (precompute/pareto_ch_build.h) makes it; storage/routing_sections.h reads and writes it.
struct ParetoChData {
  std::vector<uint32_t> rank, order;  // node <-> rank; ranks >= core_begin are the core
  std::vector<uint32_t> core_begin;   // one value
  // Upward arcs r -> s (s > r), downward arcs s -> r (s > r) stored at r, core arcs between core nodes.
  std::vector<uint32_t> first_up, up_head, up_time, up_energy, up_arc;
  std::vector<uint32_t> first_down, down_tail, down_time, down_energy, down_arc;
  std::vector<uint32_t> first_core, core_head, core_time, core_energy, core_arc;
  // CH arc i: network arc unpack_first[i] at alternative unpack_alternative[i] when
  // unpack_second[i] is kNoParetoArc, else the concatenation of CH arcs first then second.
  std::vector<uint32_t> unpack_first, unpack_second, unpack_alternative;
};

struct ParetoChView {
  std::span<const uint32_t> rank, order, core_begin;
  std::span<const uint32_t> first_up, up_head, up_time, up_energy, up_arc;
  std::span<const uint32_t> first_down, down_tail, down_time, down_energy, down_arc;
  std::span<const uint32_t> first_core, core_head, core_time, core_energy, core_arc;
  std::span<const uint32_t> unpack_first, unpack_second, unpack_alternative;
  uint32_t node_count() const { return static_cast<uint32_t>(rank.size()); }
  uint32_t core_first_rank() const { return core_begin.empty() ? node_count() : core_begin[0]; }
};

inline constexpr uint32_t kNoParetoArc = ~uint32_t{0};

ParetoChView View(const ParetoChData& ch);
// The labels one search settled at one node: what station trees store and the sumset query
// combines. Nodes are ranks; `parent` indexes the same tree (kNoParetoArc at the root) and `arc`
// is the CH arc into the label's node.
struct SearchTree {
  std::vector<uint32_t> node_rank;    // sorted ascending, one entry per node with labels
  std::vector<uint32_t> first_label;  // node_rank.size() + 1
  std::vector<Cost> cost;
  std::vector<uint32_t> parent;
  std::vector<uint32_t> arc;
};

// A tree in place: over a SearchTree, or over one tree of the station trees in a data set.
struct SearchTreeView {
  std::span<const uint32_t> node_rank, first_label;
  std::span<const Cost> cost;
  std::span<const uint32_t> parent, arc;
};
inline SearchTreeView View(const SearchTree& t) { return {t.node_rank, t.first_label, t.cost, t.parent, t.arc}; }

class ParetoChQuery {
 public:
  explicit ParetoChQuery(const ParetoChView& ch);

  // Every Pareto-optimal (time, energy) source -> target with energy <= budget, sorted by time.
  // epsilon > 0: an epsilon-Pareto subset (every exact point is (1 + epsilon)-covered).
  std::vector<Cost> Run(uint32_t source, uint32_t target, uint64_t energy_budget_mwh = kInfDistance,
                        double epsilon = 0);
  // The (arc, alternative) steps of result i of the last Run().
  std::vector<PathStep> Path(size_t i) const;

  // Search spaces: forward (upward + core) from a node, backward (upward in reverse) to a node.
  SearchTree ForwardTree(uint32_t source, uint64_t energy_budget_mwh);
  SearchTree BackwardTree(uint32_t target, uint64_t energy_budget_mwh);

  uint64_t last_labels() const { return labels_settled_; }

  // Polled during searches; once it reports a stop, searches end early with what they have and
  // interrupted() returns its status until the next Run. nullptr (the default): never stops.
  void set_interrupt(const Interrupt* interrupt) { interrupt_ = interrupt; }
  const absl::Status& interrupted() const { return interrupted_; }

 private:
  struct Label {
    Cost cost;
    uint32_t rank;
    uint32_t parent;
    uint32_t arc;
  };
  // Martins search from `rank`; forward uses up + core arcs, backward down arcs. With a target
  // tree, forward labels are pruned against the results found so far.
  void Search(uint32_t rank, bool forward, uint64_t budget, double epsilon, const SearchTree* meet);
  SearchTree CollectTree() const;

  ParetoChView ch_;
  std::vector<Label> labels_;
  std::vector<std::vector<uint32_t>> settled_;  // per rank: settled label indices (lexicographic)
  std::vector<uint32_t> touched_;
  std::vector<uint64_t> min_energy_;
  // Results of the last Run: cost, forward label, backward tree label.
  struct Result {
    Cost cost;
    uint32_t forward_label;
    uint32_t backward_label;
  };
  std::vector<Result> results_;
  SearchTree backward_tree_;
  std::vector<uint32_t> tree_index_of_rank_;  // rank -> node index in backward_tree_, or ~0
  uint64_t labels_settled_ = 0;
  const Interrupt* interrupt_ = nullptr;
  absl::Status interrupted_;
};

// The (arc, alternative) steps of the path to/from the root of `tree` ending at `label`;
// forward trees give root -> node, backward trees node -> root.
std::vector<PathStep> UnpackTreePath(const ParetoChView& ch, const SearchTreeView& tree, uint32_t label, bool forward);

// Pareto set of forward ⊕ backward over their common nodes (the paper's sumset query), with
// energy <= budget. With `origins`, also which labels (forward, backward) make each result.
std::vector<Cost> CombineTrees(const SearchTreeView& forward, const SearchTreeView& backward,
                               uint64_t energy_budget_mwh,
                               std::vector<std::pair<uint32_t, uint32_t>>* origins = nullptr);

}  // namespace evr

#endif  // EVROUTE_ROUTER_SEARCH_PARETO_CH_H_
