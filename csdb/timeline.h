#ifndef EVROUTE_CSDB_TIMELINE_H_
#define EVROUTE_CSDB_TIMELINE_H_

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "csdb/time.h"

namespace evr::csdb {

// The function t -> t_start(t) of one station for every arrival t <= `until`, in a form a client
// can evaluate without the CSDB: t_start(t) = max(t, v), where v is starts[j] of the last j with
// arrivals[j] < t, or `initial` when there is none. It holds the breakpoints of the timeline
// (after stop k the soonest free time is M_k, non-decreasing in k) minus those that change
// nothing: where M_k <= a_k (the station is free then, and since M is non-decreasing an earlier
// value gives max(t, v) = t as well), where M_k equals the value before, and where a later stop
// has the same arrival. So `arrivals` is strictly increasing and `starts` increasing.
struct WaitProfile {
  bool in_service = true;  // false: no charge point in service, t_start is kNever at every t
  TimeMs initial = 0;      // free time before any stop (0: free)
  std::vector<TimeMs> arrivals;
  std::vector<TimeMs> starts;

  // t_start(t) as Timeline::StartTime gives it, for t <= the `until` the profile was made for.
  TimeMs StartTime(TimeMs t) const;
  bool operator==(const WaitProfile&) const = default;
};

// One charging station's future, as the paper's estimation defines it, kept ready for queries.
//
// Stops (planned or statistical) are processed in arrival order, ties broken by `order`; each goes
// to the charge point free soonest: start = max(arrival, min_c free_c), that point is then free at
// start + duration. A query for arrival t sees the stops with arrival < t and answers
// t_start(t) = max(t, min_c free_c(t)).
//
// The state after every stop (the sorted multiset of the points' free times, clamped to that
// stop's arrival because earlier values can no longer matter) is stored, so a query is one binary
// search: O(log P). A change re-simulates from the changed position only until the new state
// equals the stored one; from there on nothing differs.
class Timeline {
 public:
  explicit Timeline(uint32_t points = 0);

  uint32_t points() const { return n_; }
  size_t size() const { return arrival_.size(); }
  // kNever when empty.
  TimeMs first_arrival() const { return arrival_.empty() ? kNever : arrival_.front(); }

  // When each point is free now (0 or any past time: free; kNever: out of service).
  // `free_at.size()` must equal points().
  void SetFreeTimes(std::span<const TimeMs> free_at);

  // (arrival, order) must be unique; Insert of an existing pair is a bug.
  void Insert(TimeMs arrival, uint64_t order, DurationMs duration);
  // False when there is no such stop.
  bool Erase(TimeMs arrival, uint64_t order);

  struct Stop {
    TimeMs arrival;
    uint64_t order;
    DurationMs duration;
  };
  // Stop i in (arrival, order) order, i < size().
  Stop stop(size_t i) const { return {arrival_[i], order_[i], duration_[i]}; }
  // Inserts many at once (one re-simulation); `stops` need not be sorted.
  void InsertMany(std::vector<Stop> stops);
  // Removes every stop whose order is below `order_below` (one re-simulation).
  void EraseOrdersBelow(uint64_t order_below);
  // Drops stops with arrival <= now: the paper counts only stops with t0 < t_arr. Returns how many.
  size_t ExpireThrough(TimeMs now);
  void Clear();

  // t_start for an arrival at t (kNever when no point is in service).
  TimeMs StartTime(TimeMs t) const;
  // StartTime for every t <= until (the stops with arrival < until), compressed.
  WaitProfile Profile(TimeMs until) const;

 private:
  size_t Position(TimeMs arrival, uint64_t order) const;
  // Re-simulates stops from `from`; for stops at or after `compare_from` it stops as soon as the
  // new state equals the stored one.
  void Recompute(size_t from, size_t compare_from);

  uint32_t n_;
  std::vector<TimeMs> initial_;  // sorted free times before any stop
  std::vector<TimeMs> arrival_;
  std::vector<uint64_t> order_;
  std::vector<DurationMs> duration_;
  std::vector<TimeMs> min_free_;  // min of the state after stop i (what a query needs)
  std::vector<TimeMs> state_;     // n_ values per stop, sorted
  std::vector<TimeMs> scratch_;
};

// The paper's procedure run from scratch, with point identities and no shortcuts: the reference
// the incremental Timeline is tested against. Stops with arrival <= now or >= t are ignored.
TimeMs ReferenceStartTime(std::span<const TimeMs> free_at, std::span<const Timeline::Stop> stops, TimeMs now, TimeMs t);

}  // namespace evr::csdb

#endif  // EVROUTE_CSDB_TIMELINE_H_
