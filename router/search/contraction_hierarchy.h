#ifndef EVROUTE_ROUTER_SEARCH_CONTRACTION_HIERARCHY_H_
#define EVROUTE_ROUTER_SEARCH_CONTRACTION_HIERARCHY_H_

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "router/base/indexed_heap.h"
#include "router/base/progress.h"
#include "router/network/metric.h"

namespace evr {

// A single-criterion contraction hierarchy (Geisberger et al.), RoutingKit's split: this is the
// immutable index, built once and saved in the data set; ContractionHierarchyQuery below is the
// per-thread query object. BuildContractionHierarchy (precompute/ch_build.h) makes it;
// storage/routing_sections.h reads and writes it.
//
// Searches run in rank space (node ids renumbered by contraction order). The upward graph holds,
// for each rank r, the arcs r -> s with s > r; the downward graph holds, for each rank r, the
// original-direction arcs s -> r with s > r (what the backward search walks up).
// Every CH arc is an original arc or a shortcut of two lower CH arcs, for path unpacking.
struct ChData {
  std::vector<uint32_t> rank;   // node -> rank
  std::vector<uint32_t> order;  // rank -> node
  std::vector<uint32_t> first_up, up_head, up_weight, up_arc;
  std::vector<uint32_t> first_down, down_tail, down_weight, down_arc;
  // CH arc i: original arc unpack_first[i] when unpack_second[i] is kNoArc, else the shortcut of
  // CH arcs unpack_first[i] then unpack_second[i].
  std::vector<uint32_t> unpack_first, unpack_second;
};

struct ChView {
  std::span<const uint32_t> rank, order;
  std::span<const uint32_t> first_up, up_head, up_weight, up_arc;
  std::span<const uint32_t> first_down, down_tail, down_weight, down_arc;
  std::span<const uint32_t> unpack_first, unpack_second;
  uint32_t node_count() const { return static_cast<uint32_t>(rank.size()); }
};

inline constexpr uint32_t kNoArc = ~uint32_t{0};

ChView View(const ChData& ch);
// Upward search spaces of a fixed set of nodes ("ends"), as buckets by rank: bucket r holds
// (end, distance) for every end whose search reached r (Knopp et al., many-to-many). Made once by
// ContractionHierarchyQuery::MakeBuckets; immutable, so threads share one.
struct ChBuckets {
  bool toward_ends = true;  // backward searches from the ends: distances node -> end
  uint32_t end_count = 0;
  std::vector<uint32_t> first;  // rank count + 1, into end / dist
  std::vector<uint32_t> end;
  std::vector<uint64_t> dist;
};

// Per-thread query state; reuse one object for many queries.
class ContractionHierarchyQuery {
 public:
  explicit ContractionHierarchyQuery(const ChView& ch);

  // Shortest distance source -> target (nodes), kInfDistance when unreachable.
  uint64_t Distance(uint32_t source, uint32_t target);
  // The original arcs of the last Distance() query's path, source to target.
  std::vector<uint32_t> PathArcs() const;

  // Distances from one source to many targets (or from many sources to one target): one full
  // upward search from the single end, then one pruned search per other end.
  std::vector<uint64_t> OneToMany(uint32_t source, std::span<const uint32_t> targets);
  std::vector<uint64_t> ManyToOne(std::span<const uint32_t> sources, uint32_t target);

  // Distances from one node to all (or from all to one), indexed by node, by PHAST (Delling et
  // al.): the upward search from the one end, then a single sweep over all ranks from the top
  // down. O(n + m) with sequential memory access: cheaper than OneToMany/ManyToOne once the other
  // ends number more than about node_count / 64.
  std::vector<uint64_t> OneToAll(uint32_t source);
  std::vector<uint64_t> AllToOne(uint32_t target);

  // Buckets of `ends`: with toward_ends their backward upward searches (for distances from any
  // node to the ends), else their forward ones (from the ends to any node).
  ChBuckets MakeBuckets(std::span<const uint32_t> ends, bool toward_ends);
  // Distances between `node` and every end of `buckets` (node -> end when toward_ends, else
  // end -> node): one upward search from `node` that scans the buckets it meets. `out` gets one
  // distance per end (kInfDistance when unreachable). The same as OneToMany/ManyToOne.
  void ScanBuckets(uint32_t node, const ChBuckets& buckets, std::span<uint64_t> out);

  // Settled nodes of the last query (both directions), for benchmarks.
  uint64_t last_settled() const { return settled_; }

 private:
  // One search direction. Its tentative distance and the arc it came by share one slot, so that
  // an improving relax writes one cache line; the heap holds each rank once (decrease-key), which
  // together made the query ~25 % faster than three arrays and a lazy binary heap (README).
  struct Label {
    uint64_t dist = kInfDistance;
    uint32_t via = kNoArc;  // index of the arc into this rank in the side's graph; kNoArc at start
  };
  struct Side {
    std::vector<Label> label;
    std::vector<uint32_t> touched;
    IndexedMinHeap<uint64_t> heap;
    void Reset();
  };
  void Start(Side& side, uint32_t rank);
  // Settles one rank of `side`; `forward` picks the graph. Returns the rank, or kNoArc if empty.
  uint32_t SettleNext(Side& side, bool forward);
  template <bool kForward>
  uint32_t Settle(Side& side);  // SettleNext with the graph picked at compile time
  void FullUpward(Side& side, bool forward);
  uint64_t MeetPruned(Side& searching, const Side& full, bool forward);
  void UnpackArc(uint32_t ch_arc, std::vector<uint32_t>* out) const;
  // The CH arcs of `side`'s search from its start up to `rank`, from `rank` down.
  std::vector<uint32_t> PathDown(const Side& side, bool forward, uint32_t rank) const;

  ChView ch_;
  Side forward_, backward_;
  uint64_t best_ = kInfDistance;
  uint32_t meeting_ = kNoArc;
  uint32_t source_rank_ = 0, target_rank_ = 0;
  uint64_t settled_ = 0;
};

}  // namespace evr

#endif  // EVROUTE_ROUTER_SEARCH_CONTRACTION_HIERARCHY_H_
