// Segments, strongly connected components and chain compression of the work graph.
#include <algorithm>
#include <cmath>
#include <numeric>
#include <span>

#include "router/build/work_graph.h"

namespace evr::internal {
namespace {

constexpr uint32_t kNone = ~uint32_t{0};

// CSR over the arcs of a work graph, by tail (out) or by head (in).
struct Adjacency {
  std::vector<uint32_t> first;
  std::vector<uint32_t> arc;

  Adjacency(const WorkGraph& g, bool by_tail) : first(g.coords.size() + 1, 0), arc(g.arcs.size()) {
    for (const WorkArc& a : g.arcs) ++first[(by_tail ? a.tail : a.head) + 1];
    std::partial_sum(first.begin(), first.end(), first.begin());
    std::vector<uint32_t> fill(first.begin(), first.end() - 1);
    for (uint32_t i = 0; i < g.arcs.size(); ++i) {
      const WorkArc& a = g.arcs[i];
      arc[fill[by_tail ? a.tail : a.head]++] = i;
    }
  }
  std::span<const uint32_t> of(uint32_t v) const { return {arc.data() + first[v], arc.data() + first[v + 1]}; }
};

bool SameRoad(const WorkArc& a, const WorkArc& b) { return a.road_class == b.road_class && a.speed_kmh == b.speed_kmh; }

}  // namespace

WorkGraph MakeSegments(const RoadInput& input) {
  WorkGraph g;
  g.coords = input.node_coords;
  std::vector<double> lengths;
  for (const RoadInput::Way& way : input.ways) {
    const uint32_t* nodes = input.way_nodes.data() + way.first_node;
    lengths.assign(way.node_count - 1, 0.0);
    double total = 0;
    for (uint32_t i = 0; i + 1 < way.node_count; ++i) {
      lengths[i] = HaversineM(g.coords[nodes[i]], g.coords[nodes[i + 1]]);
      total += lengths[i];
    }
    if (std::isfinite(way.length_m) && way.length_m > 0) {
      for (double& l : lengths)
        l = total > 0 ? l * way.length_m / total : way.length_m / static_cast<double>(lengths.size());
    }
    for (uint32_t i = 0; i + 1 < way.node_count; ++i) {
      const uint32_t u = nodes[i], v = nodes[i + 1];
      if (u == v) continue;
      WorkArc arc{u, v, lengths[i], way.speed_kmh, way.road_class, 0, 0};
      if (way.direction != Direction::kBackward) g.arcs.push_back(arc);
      if (way.direction != Direction::kForward) {
        std::swap(arc.tail, arc.head);
        g.arcs.push_back(arc);
      }
    }
  }
  return g;
}

int64_t KeepLargestScc(WorkGraph* graph, uint32_t* kept_nodes) {
  const uint32_t n = static_cast<uint32_t>(graph->coords.size());
  const Adjacency out(*graph, /*by_tail=*/true);
  // Iterative Tarjan: recursion would overflow on long road chains.
  std::vector<uint32_t> index(n, kNone), low(n, 0), component(n, kNone);
  std::vector<uint8_t> on_stack(n, 0);
  std::vector<uint32_t> stack;
  std::vector<std::pair<uint32_t, uint32_t>> calls;  // node, next out position
  std::vector<uint32_t> component_size;
  uint32_t counter = 0;
  for (uint32_t s = 0; s < n; ++s) {
    if (index[s] != kNone || out.first[s] == out.first[s + 1]) continue;
    index[s] = low[s] = counter++;
    stack.push_back(s);
    on_stack[s] = 1;
    calls.emplace_back(s, out.first[s]);
    while (!calls.empty()) {
      auto& [v, pos] = calls.back();
      if (pos < out.first[v + 1]) {
        const uint32_t w = graph->arcs[out.arc[pos++]].head;
        if (index[w] == kNone) {
          index[w] = low[w] = counter++;
          stack.push_back(w);
          on_stack[w] = 1;
          calls.emplace_back(w, out.first[w]);
        } else if (on_stack[w]) {
          low[v] = std::min(low[v], index[w]);
        }
        continue;
      }
      const uint32_t done = v;
      calls.pop_back();
      if (low[done] == index[done]) {
        const uint32_t id = static_cast<uint32_t>(component_size.size());
        uint32_t size = 0, w = 0;
        do {
          w = stack.back();
          stack.pop_back();
          on_stack[w] = 0;
          component[w] = id;
          ++size;
        } while (w != done);
        component_size.push_back(size);
      }
      if (!calls.empty()) low[calls.back().first] = std::min(low[calls.back().first], low[done]);
    }
  }
  *kept_nodes = 0;
  if (component_size.empty()) {
    graph->arcs.clear();
    return 0;
  }
  const uint32_t largest =
      static_cast<uint32_t>(std::max_element(component_size.begin(), component_size.end()) - component_size.begin());
  *kept_nodes = component_size[largest];
  std::erase_if(graph->arcs,
                [&](const WorkArc& a) { return component[a.tail] != largest || component[a.head] != largest; });
  return static_cast<int64_t>(component_size.size());
}

void CompressChains(WorkGraph* graph) {
  WorkGraph& g = *graph;
  const uint32_t n = static_cast<uint32_t>(g.coords.size());
  const Adjacency out(g, true), in(g, false);

  // through[v]: v only continues one road (one-way or both ways) and can become geometry.
  std::vector<uint8_t> through(n, 0);
  for (uint32_t v = 0; v < n; ++v) {
    std::span<const uint32_t> ins = in.of(v), outs = out.of(v);
    if (ins.size() == 1 && outs.size() == 1) {
      const WorkArc &a = g.arcs[ins[0]], &b = g.arcs[outs[0]];
      through[v] = a.tail != v && b.head != v && a.tail != b.head && SameRoad(a, b);
    } else if (ins.size() == 2 && outs.size() == 2) {
      const WorkArc &i0 = g.arcs[ins[0]], &i1 = g.arcs[ins[1]];
      const WorkArc &o0 = g.arcs[outs[0]], &o1 = g.arcs[outs[1]];
      const uint32_t a = i0.tail, b = i1.tail;
      if (a == b || a == v || b == v) continue;
      // Pair each incoming arc with the outgoing one that leaves towards the other neighbour.
      const WorkArc* to_b = o0.head == b ? &o0 : (o1.head == b ? &o1 : nullptr);
      const WorkArc* to_a = o0.head == a ? &o0 : (o1.head == a ? &o1 : nullptr);
      through[v] = to_a != nullptr && to_b != nullptr && to_a != to_b && SameRoad(i0, *to_b) && SameRoad(i1, *to_a);
    }
  }

  std::vector<uint8_t> visited(g.arcs.size(), 0);
  std::vector<WorkArc> merged;
  std::vector<uint32_t> geometry;
  auto walk = [&](uint32_t first_arc) {
    visited[first_arc] = 1;
    WorkArc result = g.arcs[first_arc];
    result.geometry_first = static_cast<uint32_t>(geometry.size());
    uint32_t current = first_arc;
    while (through[g.arcs[current].head]) {
      const uint32_t v = g.arcs[current].head, came_from = g.arcs[current].tail;
      uint32_t next = kNone;
      for (uint32_t o : out.of(v)) {
        if (g.arcs[o].head != came_from || out.of(v).size() == 1) next = o;
      }
      if (next == kNone || visited[next]) break;  // closed a ring back to its start
      visited[next] = 1;
      geometry.push_back(v);
      result.length_m += g.arcs[next].length_m;
      current = next;
    }
    result.head = g.arcs[current].head;
    result.geometry_count = static_cast<uint32_t>(geometry.size()) - result.geometry_first;
    merged.push_back(result);
  };
  for (uint32_t a = 0; a < g.arcs.size(); ++a) {
    if (!through[g.arcs[a].tail]) walk(a);
  }
  // What is left are rings made only of through nodes: cut each at one node.
  for (uint32_t a = 0; a < g.arcs.size(); ++a) {
    if (visited[a]) continue;
    const uint32_t cut = g.arcs[a].tail;
    through[cut] = 0;
    for (uint32_t o : out.of(cut)) {
      if (!visited[o]) walk(o);
    }
  }
  g.arcs = std::move(merged);
  g.geometry = std::move(geometry);
}

}  // namespace evr::internal
