#include "router/search/station_trees.h"

#include <atomic>
#include <mutex>
#include <thread>

#include "absl/strings/str_cat.h"

namespace evr {

SearchTreeView StationTreesView::Tree(uint32_t t) const {
  const uint32_t n0 = first_node[t], n1 = first_node[t + 1];
  const uint32_t c0 = first_cost[t], c1 = first_cost[t + 1];
  SearchTreeView v;
  v.node_rank = node_rank.subspan(n0, n1 - n0);
  v.first_label = first_label.subspan(n0 + t, n1 - n0 + 1);
  v.cost = cost.subspan(c0, c1 - c0);
  v.parent = parent.subspan(c0, c1 - c0);
  v.arc = arc.subspan(c0, c1 - c0);
  return v;
}

StationTreesView View(const StationTreesData& t) {
  StationTreesView v;
  v.first_node = t.first_node;
  v.first_cost = t.first_cost;
  v.node_rank = t.node_rank;
  v.first_label = t.first_label;
  v.cost = t.cost;
  v.parent = t.parent;
  v.arc = t.arc;
  v.budget_mwh = t.budget_mwh;
  return v;
}

}  // namespace evr
