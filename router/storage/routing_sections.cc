// Every routing section of a data set (CHs, Pareto CHs, station trees, table and pairs): how each
// is written, read back and checked. The in-memory types live in search/; only their files here.
#include "router/storage/routing_sections.h"

#include <span>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "router/storage/network_io.h"

namespace evr {
namespace {

template <typename Fn>
void ForEachChArray(Fn&& fn, auto& ch) {
  fn("rank", ch.rank);
  fn("order", ch.order);
  fn("first_up", ch.first_up);
  fn("up_head", ch.up_head);
  fn("up_weight", ch.up_weight);
  fn("up_arc", ch.up_arc);
  fn("first_down", ch.first_down);
  fn("down_tail", ch.down_tail);
  fn("down_weight", ch.down_weight);
  fn("down_arc", ch.down_arc);
  fn("unpack_first", ch.unpack_first);
  fn("unpack_second", ch.unpack_second);
}

template <typename Fn>
void ForEachParetoChArray(Fn&& fn, auto& ch) {
  fn("rank", ch.rank);
  fn("order", ch.order);
  fn("core_begin", ch.core_begin);
  fn("first_up", ch.first_up);
  fn("up_head", ch.up_head);
  fn("up_time", ch.up_time);
  fn("up_energy", ch.up_energy);
  fn("up_arc", ch.up_arc);
  fn("first_down", ch.first_down);
  fn("down_tail", ch.down_tail);
  fn("down_time", ch.down_time);
  fn("down_energy", ch.down_energy);
  fn("down_arc", ch.down_arc);
  fn("first_core", ch.first_core);
  fn("core_head", ch.core_head);
  fn("core_time", ch.core_time);
  fn("core_energy", ch.core_energy);
  fn("core_arc", ch.core_arc);
  fn("unpack_first", ch.unpack_first);
  fn("unpack_second", ch.unpack_second);
  fn("unpack_alternative", ch.unpack_alternative);
}

template <typename Fn>
void ForEachTreeArray(Fn&& fn, auto& t) {
  fn("first_node", t.first_node);
  fn("first_cost", t.first_cost);
  fn("node_rank", t.node_rank);
  fn("first_label", t.first_label);
  fn("cost", t.cost);
  fn("parent", t.parent);
  fn("arc", t.arc);
  fn("budget_mwh", t.budget_mwh);
}

template <typename Fn>
void ForEachTableArray(Fn&& fn, auto& t) {
  fn("table.first_pair", t.first_pair);
  fn("table.pair_target", t.pair_target);
  fn("table.first_byte", t.first_byte);
  fn("table.bytes", t.bytes);
}

template <typename Fn>
void ForEachPairsArray(Fn&& fn, auto& p) {
  fn("pairs.first_pair", p.first_pair);
  fn("pairs.pair_target", p.pair_target);
  fn("pairs.first_byte", p.first_byte);
  fn("pairs.bytes", p.bytes);
  fn("pairs.budget_mwh", p.budget_mwh);
}

// CSR offsets into an array of `size` elements: from 0 to `size`, never falling. Checked before
// any loop walks them, so that a corrupt middle offset cannot index past its array.
template <typename T>
std::string CheckOffsets(std::span<const T> first, uint64_t size, absl::string_view what) {
  if (first.empty() || first[0] != 0 || first.back() != size) return absl::StrCat(what, " offsets do not span ", size);
  for (size_t i = 0; i + 1 < first.size(); ++i) {
    if (first[i] > first[i + 1]) return absl::StrCat(what, " offsets fall at ", i);
  }
  return "";
}

// The station table and the station pairs share their index: per station a sorted row of
// target stations, per pair a byte range. The first inconsistency, or empty.
template <typename View>
std::string CheckPairIndex(const View& p, uint32_t station_count) {
  if (p.first_pair.size() != size_t{station_count} + 1) return "pair offsets do not match the stations";
  if (p.first_byte.size() != p.pair_target.size() + 1) return "byte offsets do not match the pairs";
  if (std::string problem = CheckOffsets(p.first_pair, p.pair_target.size(), "pair"); !problem.empty()) return problem;
  if (std::string problem = CheckOffsets(p.first_byte, p.bytes.size(), "byte"); !problem.empty()) return problem;
  for (uint32_t s = 0; s < station_count; ++s) {
    for (uint32_t i = p.first_pair[s]; i < p.first_pair[s + 1]; ++i) {
      if (p.pair_target[i] >= station_count || (i > p.first_pair[s] && p.pair_target[i] <= p.pair_target[i - 1])) {
        return absl::StrCat("targets of station ", s, " out of range or unsorted");
      }
    }
  }
  return "";
}

// The first inconsistency of a station-pairs view, or empty.
std::string CheckStationPairs(const StationPairsView& p, uint32_t station_count) {
  if (p.budget_mwh.size() != 1) return "no budget";
  return CheckPairIndex(p, station_count);
}

// Whether following parents from every label of a tree ends at a root: a corrupt parent could
// make path unpacking loop for ever. Parents are in range already. Linear: each label is walked
// once, marked 1 while on the current walk and 2 once known to end at a root.
bool ParentsEndAtRoots(std::span<const uint32_t> parent, std::vector<uint8_t>* state) {
  state->assign(parent.size(), 0);
  for (uint32_t l = 0; l < parent.size(); ++l) {
    uint32_t x = l;
    while (x != kNoParetoArc && (*state)[x] == 0) {
      (*state)[x] = 1;
      x = parent[x];
    }
    if (x != kNoParetoArc && (*state)[x] == 1) return false;
    for (x = l; x != kNoParetoArc && (*state)[x] == 1; x = parent[x]) (*state)[x] = 2;
  }
  return true;
}

}  // namespace

void AddStationPairsSections(const StationPairsData& pairs, DataSetWriter* writer) {
  AddSections(
      writer, "", [](auto&& fn, const auto& d) { ForEachPairsArray(fn, d); }, pairs);
}

absl::StatusOr<StationPairsView> StationPairsFromDataSet(const DataSet& dataset, uint32_t station_count) {
  StationPairsView view;
  const auto for_each = [](auto&& fn, auto& v) { ForEachPairsArray(fn, v); };
  if (absl::Status status = GetSections(dataset, "", for_each, &view); !status.ok()) return status;
  if (std::string problem = CheckStationPairs(view, station_count); !problem.empty()) {
    return absl::DataLossError(absl::StrCat("station pairs 'pairs.*' are inconsistent: ", problem));
  }
  return view;
}

void AddChSections(const ChData& ch, absl::string_view prefix, DataSetWriter* writer) {
  AddSections(
      writer, absl::StrCat(prefix, "."), [](auto&& fn, const auto& d) { ForEachChArray(fn, d); }, ch);
}

absl::StatusOr<ChView> ChFromDataSet(const DataSet& dataset, absl::string_view prefix) {
  ChView view;
  const auto for_each = [](auto&& fn, auto& v) { ForEachChArray(fn, v); };
  if (absl::Status status = GetSections(dataset, absl::StrCat(prefix, "."), for_each, &view); !status.ok()) {
    return status;
  }
  if (std::string problem = CheckCh(view); !problem.empty()) {
    return absl::DataLossError(absl::StrCat("contraction hierarchy '", prefix, "' is inconsistent: ", problem));
  }
  return view;
}

std::string CheckCh(const ChView& ch) {
  const size_t n = ch.rank.size();
  if (ch.order.size() != n || ch.first_up.size() != n + 1 || ch.first_down.size() != n + 1)
    return "node arrays differ in size";
  if (ch.first_up.back() != ch.up_head.size() || ch.up_weight.size() != ch.up_head.size() ||
      ch.up_arc.size() != ch.up_head.size()) {
    return "upward arrays differ in size";
  }
  if (ch.first_down.back() != ch.down_tail.size() || ch.down_weight.size() != ch.down_tail.size() ||
      ch.down_arc.size() != ch.down_tail.size()) {
    return "downward arrays differ in size";
  }
  if (ch.unpack_first.size() != ch.unpack_second.size()) return "unpack arrays differ in size";
  if (std::string problem = CheckOffsets(ch.first_up, ch.up_head.size(), "upward"); !problem.empty()) return problem;
  if (std::string problem = CheckOffsets(ch.first_down, ch.down_tail.size(), "downward"); !problem.empty()) {
    return problem;
  }
  for (size_t v = 0; v < n; ++v) {
    if (ch.rank[v] >= n || ch.order[ch.rank[v]] != v) return absl::StrCat("rank/order mismatch at node ", v);
  }
  for (size_t r = 0; r < n; ++r) {
    for (uint32_t i = ch.first_up[r]; i < ch.first_up[r + 1]; ++i) {
      if (ch.up_head[i] <= r || ch.up_head[i] >= n || ch.up_arc[i] >= ch.unpack_first.size()) return "bad upward arc";
    }
    for (uint32_t i = ch.first_down[r]; i < ch.first_down[r + 1]; ++i) {
      if (ch.down_tail[i] <= r || ch.down_tail[i] >= n || ch.down_arc[i] >= ch.unpack_first.size()) {
        return "bad downward arc";
      }
    }
  }
  for (size_t i = 0; i < ch.unpack_first.size(); ++i) {
    if (ch.unpack_second[i] != kNoArc && (ch.unpack_first[i] >= i || ch.unpack_second[i] >= i)) {
      return absl::StrCat("shortcut ", i, " refers to a later arc");
    }
  }
  return "";
}

void AddParetoChSections(const ParetoChData& ch, absl::string_view prefix, DataSetWriter* writer) {
  AddSections(
      writer, absl::StrCat(prefix, "."), [](auto&& fn, const auto& d) { ForEachParetoChArray(fn, d); }, ch);
}

absl::StatusOr<ParetoChView> ParetoChFromDataSet(const DataSet& dataset, absl::string_view prefix) {
  ParetoChView view;
  const auto for_each = [](auto&& fn, auto& v) { ForEachParetoChArray(fn, v); };
  if (absl::Status status = GetSections(dataset, absl::StrCat(prefix, "."), for_each, &view); !status.ok()) {
    return status;
  }
  if (std::string problem = CheckParetoCh(view); !problem.empty()) {
    return absl::DataLossError(absl::StrCat("Pareto CH '", prefix, "' is inconsistent: ", problem));
  }
  return view;
}

std::string CheckParetoCh(const ParetoChView& ch) {
  const size_t n = ch.rank.size();
  if (ch.order.size() != n || ch.core_begin.size() != 1 || ch.core_begin[0] > n) return "node arrays differ in size";
  for (size_t v = 0; v < n; ++v) {
    if (ch.rank[v] >= n || ch.order[ch.rank[v]] != v) return absl::StrCat("rank/order mismatch at node ", v);
  }
  const size_t arcs = ch.unpack_first.size();
  if (ch.unpack_second.size() != arcs || ch.unpack_alternative.size() != arcs) return "unpack arrays differ in size";
  struct Graph {
    const char* name;
    std::span<const uint32_t> first, other, time, energy, arc;
    bool upward;
  };
  for (const Graph& g :
       {Graph{"up", ch.first_up, ch.up_head, ch.up_time, ch.up_energy, ch.up_arc, true},
        Graph{"down", ch.first_down, ch.down_tail, ch.down_time, ch.down_energy, ch.down_arc, true},
        Graph{"core", ch.first_core, ch.core_head, ch.core_time, ch.core_energy, ch.core_arc, false}}) {
    if (g.first.size() != n + 1 || g.first.back() != g.other.size() || g.time.size() != g.other.size() ||
        g.energy.size() != g.other.size() || g.arc.size() != g.other.size()) {
      return absl::StrCat(g.name, " arrays differ in size");
    }
    if (std::string problem = CheckOffsets(g.first, g.other.size(), g.name); !problem.empty()) return problem;
    for (size_t r = 0; r < n; ++r) {
      for (uint32_t i = g.first[r]; i < g.first[r + 1]; ++i) {
        if (g.other[i] >= n || g.arc[i] >= arcs || (g.upward && g.other[i] <= r)) {
          return absl::StrCat("bad ", g.name, " arc at rank ", r);
        }
        if (!g.upward && (r < ch.core_begin[0] || g.other[i] < ch.core_begin[0])) return "core arc outside the core";
      }
    }
  }
  for (size_t i = 0; i < arcs; ++i) {
    if (ch.unpack_second[i] != kNoParetoArc && (ch.unpack_first[i] >= i || ch.unpack_second[i] >= i)) {
      return absl::StrCat("shortcut ", i, " refers to a later arc");
    }
  }
  return "";
}

void AddStationTreesSections(const StationTreesData& trees, absl::string_view prefix, DataSetWriter* writer) {
  AddSections(
      writer, absl::StrCat(prefix, "."), [](auto&& fn, const auto& d) { ForEachTreeArray(fn, d); }, trees);
}

absl::StatusOr<StationTreesView> StationTreesFromDataSet(const DataSet& dataset, absl::string_view prefix) {
  StationTreesView view;
  const auto for_each = [](auto&& fn, auto& v) { ForEachTreeArray(fn, v); };
  if (absl::Status status = GetSections(dataset, absl::StrCat(prefix, "."), for_each, &view); !status.ok()) {
    return status;
  }
  const size_t trees = view.first_node.empty() ? 0 : view.first_node.size() - 1;
  if (view.first_cost.size() != trees + 1 || trees % 2 != 0 || view.budget_mwh.size() != 1 ||
      view.first_node.back() != view.node_rank.size() || view.first_cost.back() != view.cost.size() ||
      view.first_label.size() != view.node_rank.size() + trees || view.parent.size() != view.cost.size() ||
      view.arc.size() != view.cost.size()) {
    return absl::DataLossError(absl::StrCat("station trees '", prefix, "' are inconsistent"));
  }
  std::string problem = CheckOffsets(view.first_node, view.node_rank.size(), "node");
  if (problem.empty()) problem = CheckOffsets(view.first_cost, view.cost.size(), "label");
  if (!problem.empty()) {
    return absl::DataLossError(absl::StrCat("station trees '", prefix, "' are inconsistent: ", problem));
  }
  return view;
}

void AddStationTableSections(const StationTableData& table, DataSetWriter* writer) {
  AddSections(
      writer, "", [](auto&& fn, const auto& d) { ForEachTableArray(fn, d); }, table);
}

absl::StatusOr<StationTableView> StationTableFromDataSet(const DataSet& dataset, uint32_t station_count) {
  StationTableView view;
  const auto for_each = [](auto&& fn, auto& v) { ForEachTableArray(fn, v); };
  if (absl::Status status = GetSections(dataset, "", for_each, &view); !status.ok()) {
    return status;
  }
  if (std::string problem = CheckPairIndex(view, station_count); !problem.empty()) {
    return absl::DataLossError(absl::StrCat("station table 'table.*' is inconsistent: ", problem));
  }
  return view;
}

std::string CheckParetoChAgainstNetwork(const ParetoChView& ch, const RoadNetworkView& network) {
  if (ch.node_count() != network.node_count()) return "node count differs from the network's";
  const uint32_t alternatives = network.first_alternative.empty() ? 0 : network.first_alternative.back();
  for (size_t i = 0; i < ch.unpack_first.size(); ++i) {
    if (ch.unpack_second[i] != kNoParetoArc) continue;
    if (ch.unpack_first[i] >= network.arc_count() || ch.unpack_alternative[i] >= alternatives) {
      return absl::StrCat("arc ", i, " names a network arc or alternative that does not exist");
    }
  }
  return "";
}

std::string CheckStationTrees(const StationTreesView& trees, const ParetoChView& ch) {
  const size_t count = trees.first_node.empty() ? 0 : trees.first_node.size() - 1;
  std::vector<uint8_t> state;  // ParentsEndAtRoots' marks, reused from tree to tree
  for (size_t t = 0; t < count; ++t) {
    const uint32_t n0 = trees.first_node[t], n1 = trees.first_node[t + 1];
    const uint32_t c0 = trees.first_cost[t], c1 = trees.first_cost[t + 1];
    if (n1 < n0 || c1 < c0) return absl::StrCat("tree ", t, ": offsets fall");
    const uint32_t labels = c1 - c0;
    // Each tree's first_label holds n1 - n0 + 1 local offsets, starting at n0 + t.
    const size_t f0 = size_t{n0} + t;
    if (trees.first_label[f0] != 0 || trees.first_label[f0 + n1 - n0] != labels) {
      return absl::StrCat("tree ", t, ": label offsets do not span its labels");
    }
    for (uint32_t k = n0; k < n1; ++k) {
      if (trees.node_rank[k] >= ch.node_count() || (k > n0 && trees.node_rank[k] <= trees.node_rank[k - 1])) {
        return absl::StrCat("tree ", t, ": node ranks out of range or unsorted");
      }
      if (trees.first_label[f0 + k - n0 + 1] < trees.first_label[f0 + k - n0]) {
        return absl::StrCat("tree ", t, ": label offsets fall");
      }
    }
    for (uint32_t c = c0; c < c1; ++c) {
      if ((trees.parent[c] != kNoParetoArc && trees.parent[c] >= labels) ||
          (trees.arc[c] != kNoParetoArc && trees.arc[c] >= ch.unpack_first.size())) {
        return absl::StrCat("tree ", t, ": label ", c - c0, " has a parent or arc out of range");
      }
    }
    if (!ParentsEndAtRoots(trees.parent.subspan(c0, labels), &state)) return absl::StrCat("tree ", t, ": parents loop");
  }
  return "";
}

absl::StatusOr<RoutingData> LoadRoutingData(const DataSet& dataset) {
  RoutingData data;
  absl::StatusOr<RoadNetworkView> network = NetworkFromDataSet(dataset);
  if (!network.ok()) return network.status();
  data.network = *network;
  absl::StatusOr<std::span<const float>> caps = dataset.Get<float>("network.speed_levels");
  if (!caps.ok()) return caps.status();
  data.level_caps.assign(caps->begin(), caps->end());
  for (auto [prefix, ch] : {std::pair{"ch.time", &data.ch_time}, std::pair{"ch.energy", &data.ch_energy}}) {
    absl::StatusOr<ChView> view = ChFromDataSet(dataset, prefix);
    if (!view.ok()) return view.status();
    if (view->node_count() != data.network.node_count()) {
      return absl::DataLossError(absl::StrCat(prefix, " does not match the network"));
    }
    *ch = *view;
  }
  for (size_t level = 0; level < data.level_caps.size(); ++level) {
    absl::StatusOr<ParetoChView> pch = ParetoChFromDataSet(dataset, absl::StrCat("pch.", level));
    if (!pch.ok()) return pch.status();
    if (std::string problem = CheckParetoChAgainstNetwork(*pch, data.network); !problem.empty()) {
      return absl::DataLossError(absl::StrCat("Pareto CH 'pch.", level, "' is inconsistent: ", problem));
    }
    data.pareto_ch.push_back(*pch);
    const std::string trees = absl::StrCat("trees.", level);
    if (dataset.Has(absl::StrCat(trees, ".first_node"))) {
      absl::StatusOr<StationTreesView> view = StationTreesFromDataSet(dataset, trees);
      if (!view.ok()) return view.status();
      if (view->station_count() != data.network.station_count()) {
        return absl::DataLossError(absl::StrCat(trees, " does not match the stations"));
      }
      if (std::string problem = CheckStationTrees(*view, *pch); !problem.empty()) {
        return absl::DataLossError(absl::StrCat("station trees '", trees, "' are inconsistent: ", problem));
      }
      data.trees.push_back(*view);
    }
  }
  if (dataset.Has("pairs.first_pair")) {
    absl::StatusOr<StationPairsView> pairs = StationPairsFromDataSet(dataset, data.network.station_count());
    if (!pairs.ok()) return pairs.status();
    data.pairs = *pairs;
  }
  if (dataset.Has("table.first_pair")) {
    absl::StatusOr<StationTableView> table = StationTableFromDataSet(dataset, data.network.station_count());
    if (!table.ok()) return table.status();
    data.table = *table;
  }
  return data;
}

}  // namespace evr
