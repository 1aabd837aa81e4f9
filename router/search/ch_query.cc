// Bidirectional CH query with stall-on-demand, one-to-many, buckets and unpacking.
#include <algorithm>
#include <tuple>

#include "absl/strings/str_cat.h"
#include "router/search/contraction_hierarchy.h"

namespace evr {

ChView View(const ChData& ch) {
  ChView v;
  v.rank = ch.rank;
  v.order = ch.order;
  v.first_up = ch.first_up;
  v.up_head = ch.up_head;
  v.up_weight = ch.up_weight;
  v.up_arc = ch.up_arc;
  v.first_down = ch.first_down;
  v.down_tail = ch.down_tail;
  v.down_weight = ch.down_weight;
  v.down_arc = ch.down_arc;
  v.unpack_first = ch.unpack_first;
  v.unpack_second = ch.unpack_second;
  return v;
}

void ContractionHierarchyQuery::Side::Reset() {
  for (uint32_t r : touched) label[r] = Label{};
  touched.clear();
  heap.Clear();
}

ContractionHierarchyQuery::ContractionHierarchyQuery(const ChView& ch) : ch_(ch) {
  for (Side* s : {&forward_, &backward_}) {
    s->label.assign(ch.node_count(), Label{});
    s->heap = IndexedMinHeap<uint64_t>(ch.node_count());
  }
}

void ContractionHierarchyQuery::Start(Side& side, uint32_t rank) {
  side.Reset();
  side.label[rank] = Label{0, kNoArc};
  side.touched.push_back(rank);
  side.heap.PushOrDecrease(0, rank);
}

uint32_t ContractionHierarchyQuery::SettleNext(Side& side, bool forward) {
  return forward ? Settle<true>(side) : Settle<false>(side);
}

template <bool kForward>
uint32_t ContractionHierarchyQuery::Settle(Side& side) {
  constexpr bool forward = kForward;
  if (side.heap.empty()) return kNoArc;
  const auto [d, r] = side.heap.Pop();
  ++settled_;
  // Stall-on-demand: r is reached shorter through a higher node already in this search, so no
  // shortest path continues upward from r.
  const auto& stall_first = forward ? ch_.first_down : ch_.first_up;
  const auto& stall_other = forward ? ch_.down_tail : ch_.up_head;
  const auto& stall_weight = forward ? ch_.down_weight : ch_.up_weight;
  for (uint32_t i = stall_first[r]; i < stall_first[r + 1]; ++i) {
    const uint64_t via = side.label[stall_other[i]].dist;
    if (via != kInfDistance && via + stall_weight[i] < d) return r;
  }
  const auto& first = forward ? ch_.first_up : ch_.first_down;
  const auto& other = forward ? ch_.up_head : ch_.down_tail;
  const auto& weight = forward ? ch_.up_weight : ch_.down_weight;
  for (uint32_t i = first[r]; i < first[r + 1]; ++i) {
    const uint32_t s = other[i];
    const uint64_t nd = d + weight[i];
    Label& l = side.label[s];
    if (nd < l.dist) {
      if (l.dist == kInfDistance) side.touched.push_back(s);
      l = Label{nd, i};
      side.heap.PushOrDecrease(nd, s);
    }
  }
  return r;
}

uint64_t ContractionHierarchyQuery::Distance(uint32_t source, uint32_t target) {
  settled_ = 0;
  source_rank_ = ch_.rank[source];
  target_rank_ = ch_.rank[target];
  Start(forward_, source_rank_);
  Start(backward_, target_rank_);
  best_ = source == target ? 0 : kInfDistance;
  meeting_ = source == target ? source_rank_ : kNoArc;
  bool forward_turn = true;
  while (true) {
    // A direction whose smallest key reaches the best meeting cannot improve it: it stops, and
    // the other goes on alone.
    const bool f_open = !forward_.heap.empty() && forward_.heap.MinKey() < best_;
    const bool b_open = !backward_.heap.empty() && backward_.heap.MinKey() < best_;
    if (!f_open && !b_open) break;
    const bool forward = f_open && (forward_turn || !b_open);
    forward_turn = !forward_turn;
    Side& side = forward ? forward_ : backward_;
    const Side& other = forward ? backward_ : forward_;
    const uint32_t r = SettleNext(side, forward);
    if (r == kNoArc) continue;
    const uint64_t other_dist = other.label[r].dist;
    if (other_dist != kInfDistance && side.label[r].dist + other_dist < best_) {
      best_ = side.label[r].dist + other_dist;
      meeting_ = r;
    }
  }
  return best_;
}

void ContractionHierarchyQuery::UnpackArc(uint32_t ch_arc, std::vector<uint32_t>* out) const {
  std::vector<uint32_t> stack = {ch_arc};
  while (!stack.empty()) {
    const uint32_t a = stack.back();
    stack.pop_back();
    if (ch_.unpack_second[a] == kNoArc) {
      out->push_back(ch_.unpack_first[a]);
    } else {
      stack.push_back(ch_.unpack_second[a]);
      stack.push_back(ch_.unpack_first[a]);
    }
  }
}

std::vector<uint32_t> ContractionHierarchyQuery::PathDown(const Side& side, bool forward, uint32_t rank) const {
  // A label keeps only the index of the arc it came by; the rank that arc leaves is the one whose
  // slice of the side's graph holds that index (found by binary search, only when a path is asked).
  const auto& first = forward ? ch_.first_up : ch_.first_down;
  const auto& arc = forward ? ch_.up_arc : ch_.down_arc;
  const uint32_t start = forward ? source_rank_ : target_rank_;
  std::vector<uint32_t> ch_arcs;
  for (uint32_t r = rank; r != start && side.label[r].via != kNoArc;) {
    const uint32_t i = side.label[r].via;
    ch_arcs.push_back(arc[i]);
    r = static_cast<uint32_t>(std::upper_bound(first.begin(), first.end(), i) - first.begin() - 1);
  }
  return ch_arcs;
}

std::vector<uint32_t> ContractionHierarchyQuery::PathArcs() const {
  std::vector<uint32_t> arcs;
  if (meeting_ == kNoArc) return arcs;
  std::vector<uint32_t> up = PathDown(forward_, true, meeting_);
  std::reverse(up.begin(), up.end());
  for (uint32_t a : up) UnpackArc(a, &arcs);
  for (uint32_t a : PathDown(backward_, false, meeting_)) UnpackArc(a, &arcs);
  return arcs;
}

void ContractionHierarchyQuery::FullUpward(Side& side, bool forward) {
  while (SettleNext(side, forward) != kNoArc) {
  }
}

uint64_t ContractionHierarchyQuery::MeetPruned(Side& searching, const Side& full, bool forward) {
  uint64_t best = kInfDistance;
  while (!searching.heap.empty() && searching.heap.MinKey() < best) {
    const uint32_t r = SettleNext(searching, forward);
    const uint64_t full_dist = full.label[r].dist;
    if (full_dist != kInfDistance) best = std::min(best, searching.label[r].dist + full_dist);
  }
  return best;
}

std::vector<uint64_t> ContractionHierarchyQuery::OneToMany(uint32_t source, std::span<const uint32_t> targets) {
  settled_ = 0;
  Start(forward_, ch_.rank[source]);
  FullUpward(forward_, true);
  std::vector<uint64_t> result;
  result.reserve(targets.size());
  for (uint32_t t : targets) {
    Start(backward_, ch_.rank[t]);
    result.push_back(MeetPruned(backward_, forward_, false));
  }
  meeting_ = kNoArc;
  return result;
}

std::vector<uint64_t> ContractionHierarchyQuery::ManyToOne(std::span<const uint32_t> sources, uint32_t target) {
  settled_ = 0;
  Start(backward_, ch_.rank[target]);
  FullUpward(backward_, false);
  std::vector<uint64_t> result;
  result.reserve(sources.size());
  for (uint32_t s : sources) {
    Start(forward_, ch_.rank[s]);
    result.push_back(MeetPruned(forward_, backward_, true));
  }
  meeting_ = kNoArc;
  return result;
}

ChBuckets ContractionHierarchyQuery::MakeBuckets(std::span<const uint32_t> ends, bool toward_ends) {
  settled_ = 0;
  ChBuckets b;
  b.toward_ends = toward_ends;
  b.end_count = static_cast<uint32_t>(ends.size());
  // (rank, end, distance) of every node each end's search settles, then grouped by rank. Stalled
  // nodes are kept: their distance can only be too long, and the min over meeting nodes takes the
  // true one at the path's highest node, which no search stalls.
  std::vector<std::tuple<uint32_t, uint32_t, uint64_t>> entries;
  Side& side = toward_ends ? backward_ : forward_;
  for (uint32_t j = 0; j < ends.size(); ++j) {
    Start(side, ch_.rank[ends[j]]);
    FullUpward(side, !toward_ends);
    for (uint32_t r : side.touched) {
      if (side.label[r].dist != kInfDistance) entries.emplace_back(r, j, side.label[r].dist);
    }
  }
  // touched also holds nodes reached but beaten later; their dist is the final tentative one,
  // which is a real path's length, so it never undercuts the true distance either.
  std::sort(entries.begin(), entries.end());
  b.first.assign(ch_.node_count() + 1, 0);
  for (const auto& [r, j, d] : entries) ++b.first[r + 1];
  for (uint32_t r = 0; r < ch_.node_count(); ++r) b.first[r + 1] += b.first[r];
  b.end.reserve(entries.size());
  b.dist.reserve(entries.size());
  for (const auto& [r, j, d] : entries) {
    b.end.push_back(j);
    b.dist.push_back(d);
  }
  meeting_ = kNoArc;
  return b;
}

void ContractionHierarchyQuery::ScanBuckets(uint32_t node, const ChBuckets& buckets, std::span<uint64_t> out) {
  settled_ = 0;
  std::fill(out.begin(), out.end(), kInfDistance);
  Side& side = buckets.toward_ends ? forward_ : backward_;
  Start(side, ch_.rank[node]);
  FullUpward(side, buckets.toward_ends);
  for (uint32_t r : side.touched) {
    const uint64_t d = side.label[r].dist;
    if (d == kInfDistance) continue;
    for (uint32_t i = buckets.first[r]; i < buckets.first[r + 1]; ++i) {
      uint64_t& o = out[buckets.end[i]];
      o = std::min(o, d + buckets.dist[i]);
    }
  }
  meeting_ = kNoArc;
}

std::vector<uint64_t> ContractionHierarchyQuery::OneToAll(uint32_t source) {
  settled_ = 0;
  Start(forward_, ch_.rank[source]);
  FullUpward(forward_, true);
  const uint32_t n = ch_.node_count();
  std::vector<uint64_t> d(n, kInfDistance);
  for (uint32_t r : forward_.touched) d[r] = forward_.label[r].dist;
  // Every shortest path climbs to its highest node and then only descends: each rank takes the
  // best of its upward distance and its higher in-neighbours, which are final by then.
  for (uint32_t r = n; r-- > 0;) {
    for (uint32_t i = ch_.first_down[r]; i < ch_.first_down[r + 1]; ++i) {
      const uint64_t via = d[ch_.down_tail[i]];
      if (via != kInfDistance) d[r] = std::min(d[r], via + ch_.down_weight[i]);
    }
  }
  std::vector<uint64_t> by_node(n);
  for (uint32_t r = 0; r < n; ++r) by_node[ch_.order[r]] = d[r];
  meeting_ = kNoArc;
  return by_node;
}

std::vector<uint64_t> ContractionHierarchyQuery::AllToOne(uint32_t target) {
  settled_ = 0;
  Start(backward_, ch_.rank[target]);
  FullUpward(backward_, false);
  const uint32_t n = ch_.node_count();
  std::vector<uint64_t> d(n, kInfDistance);
  for (uint32_t r : backward_.touched) d[r] = backward_.label[r].dist;
  for (uint32_t r = n; r-- > 0;) {
    for (uint32_t i = ch_.first_up[r]; i < ch_.first_up[r + 1]; ++i) {
      const uint64_t via = d[ch_.up_head[i]];
      if (via != kInfDistance) d[r] = std::min(d[r], via + ch_.up_weight[i]);
    }
  }
  std::vector<uint64_t> by_node(n);
  for (uint32_t r = 0; r < n; ++r) by_node[ch_.order[r]] = d[r];
  meeting_ = kNoArc;
  return by_node;
}

}  // namespace evr
