#include "csdb/timeline.h"

#include <algorithm>
#include <cassert>
#include <tuple>

namespace evr::csdb {
namespace {

TimeMs Departure(TimeMs start, DurationMs duration) {
  return start >= kNever ? kNever : std::min(start + duration, kNever);
}

}  // namespace

Timeline::Timeline(uint32_t points) : n_(points), initial_(points, 0), scratch_(points, 0) {}

void Timeline::SetFreeTimes(std::span<const TimeMs> free_at) {
  assert(free_at.size() == n_);
  initial_.assign(free_at.begin(), free_at.end());
  std::sort(initial_.begin(), initial_.end());
  Recompute(0, 0);
}

size_t Timeline::Position(TimeMs arrival, uint64_t order) const {
  const auto it = std::lower_bound(arrival_.begin(), arrival_.end(), arrival);
  size_t i = static_cast<size_t>(it - arrival_.begin());
  while (i < arrival_.size() && arrival_[i] == arrival && order_[i] < order) ++i;
  return i;
}

void Timeline::Insert(TimeMs arrival, uint64_t order, DurationMs duration) {
  const size_t i = Position(arrival, order);
  assert(i == arrival_.size() || arrival_[i] != arrival || order_[i] != order);
  const auto at = static_cast<std::ptrdiff_t>(i);
  arrival_.insert(arrival_.begin() + at, arrival);
  order_.insert(order_.begin() + at, order);
  duration_.insert(duration_.begin() + at, duration);
  min_free_.insert(min_free_.begin() + at, 0);
  state_.insert(state_.begin() + at * n_, n_, 0);
  Recompute(i, i + 1);
}

bool Timeline::Erase(TimeMs arrival, uint64_t order) {
  const size_t i = Position(arrival, order);
  if (i == arrival_.size() || arrival_[i] != arrival || order_[i] != order) return false;
  const auto at = static_cast<std::ptrdiff_t>(i);
  arrival_.erase(arrival_.begin() + at);
  order_.erase(order_.begin() + at);
  duration_.erase(duration_.begin() + at);
  min_free_.erase(min_free_.begin() + at);
  state_.erase(state_.begin() + at * n_, state_.begin() + (at + 1) * n_);
  Recompute(i, i);
  return true;
}

void Timeline::InsertMany(std::vector<Stop> stops) {
  if (stops.empty()) return;
  std::vector<Stop> all;
  all.reserve(size() + stops.size());
  for (size_t i = 0; i < size(); ++i) all.push_back({arrival_[i], order_[i], duration_[i]});
  const auto key = [](const Stop& s) { return std::tie(s.arrival, s.order); };
  std::sort(stops.begin(), stops.end(), [&](const Stop& a, const Stop& b) { return key(a) < key(b); });
  std::vector<Stop> merged(all.size() + stops.size());
  std::merge(all.begin(), all.end(), stops.begin(), stops.end(), merged.begin(),
             [&](const Stop& a, const Stop& b) { return key(a) < key(b); });
  size_t first_new = 0;
  while (first_new < all.size() && key(all[first_new]) == key(merged[first_new])) ++first_new;
  arrival_.resize(merged.size());
  order_.resize(merged.size());
  duration_.resize(merged.size());
  for (size_t i = 0; i < merged.size(); ++i) {
    arrival_[i] = merged[i].arrival;
    order_[i] = merged[i].order;
    duration_[i] = merged[i].duration;
  }
  min_free_.resize(merged.size());
  state_.resize(merged.size() * n_);
  Recompute(first_new, merged.size());  // stored states past first_new belong to other prefixes
}

void Timeline::EraseOrdersBelow(uint64_t order_below) {
  size_t out = 0, first_removed = size();
  for (size_t i = 0; i < size(); ++i) {
    if (order_[i] < order_below) {
      first_removed = std::min(first_removed, i);
      continue;
    }
    arrival_[out] = arrival_[i];
    order_[out] = order_[i];
    duration_[out] = duration_[i];
    ++out;
  }
  if (first_removed == size()) return;
  arrival_.resize(out);
  order_.resize(out);
  duration_.resize(out);
  min_free_.resize(out);
  state_.resize(out * n_);
  Recompute(first_removed, out);
}

size_t Timeline::ExpireThrough(TimeMs now) {
  const size_t k = static_cast<size_t>(std::upper_bound(arrival_.begin(), arrival_.end(), now) - arrival_.begin());
  if (k == 0) return 0;
  const auto at = static_cast<std::ptrdiff_t>(k);
  arrival_.erase(arrival_.begin(), arrival_.begin() + at);
  order_.erase(order_.begin(), order_.begin() + at);
  duration_.erase(duration_.begin(), duration_.begin() + at);
  min_free_.erase(min_free_.begin(), min_free_.begin() + at);
  state_.erase(state_.begin(), state_.begin() + at * n_);
  Recompute(0, 0);
  return k;
}

void Timeline::Clear() {
  arrival_.clear();
  order_.clear();
  duration_.clear();
  min_free_.clear();
  state_.clear();
}

void Timeline::Recompute(size_t from, size_t compare_from) {
  if (n_ == 0) return;
  TimeMs* s = scratch_.data();
  const TimeMs* prev = from == 0 ? initial_.data() : &state_[(from - 1) * n_];
  std::copy(prev, prev + n_, s);
  for (size_t i = from; i < arrival_.size(); ++i) {
    const TimeMs a = arrival_[i];
    const TimeMs end = Departure(std::max(a, s[0]), duration_[i]);
    // The soonest-free point takes the stop; keep the multiset sorted.
    uint32_t j = 0;
    while (j + 1 < n_ && s[j + 1] < end) {
      s[j] = s[j + 1];
      ++j;
    }
    s[j] = end;
    for (uint32_t k = 0; k < n_ && s[k] < a; ++k) s[k] = a;
    TimeMs* stored = &state_[i * n_];
    if (i >= compare_from && std::equal(s, s + n_, stored)) return;
    std::copy(s, s + n_, stored);
    min_free_[i] = s[0];
  }
}

TimeMs Timeline::StartTime(TimeMs t) const {
  if (n_ == 0) return kNever;
  const size_t k = static_cast<size_t>(std::lower_bound(arrival_.begin(), arrival_.end(), t) - arrival_.begin());
  const TimeMs free = k == 0 ? initial_[0] : min_free_[k - 1];
  return std::max(t, free);
}

WaitProfile Timeline::Profile(TimeMs until) const {
  WaitProfile p;
  if (n_ == 0 || initial_[0] >= kNever) {
    p.in_service = false;
    p.initial = kNever;
    return p;
  }
  p.initial = initial_[0];
  TimeMs last = p.initial;
  for (size_t k = 0; k < arrival_.size() && arrival_[k] < until; ++k) {
    const TimeMs a = arrival_[k], m = min_free_[k];
    if (m <= a || m == last) continue;
    if (!p.arrivals.empty() && p.arrivals.back() == a) {
      p.starts.back() = m;  // the earlier stop of the same arrival is never the last before a t
    } else {
      p.arrivals.push_back(a);
      p.starts.push_back(m);
    }
    last = m;
  }
  return p;
}

TimeMs WaitProfile::StartTime(TimeMs t) const {
  if (!in_service) return kNever;
  const auto it = std::lower_bound(arrivals.begin(), arrivals.end(), t);
  const TimeMs free = it == arrivals.begin() ? initial : starts[static_cast<size_t>(it - arrivals.begin()) - 1];
  return std::max(t, free);
}

TimeMs ReferenceStartTime(std::span<const TimeMs> free_at, std::span<const Timeline::Stop> stops, TimeMs now,
                          TimeMs t) {
  if (free_at.empty()) return kNever;
  std::vector<Timeline::Stop> used;
  for (const Timeline::Stop& s : stops) {
    if (s.arrival > now && s.arrival < t) used.push_back(s);
  }
  std::sort(used.begin(), used.end(), [](const Timeline::Stop& a, const Timeline::Stop& b) {
    return std::tie(a.arrival, a.order) < std::tie(b.arrival, b.order);
  });
  std::vector<TimeMs> point_free(free_at.begin(), free_at.end());
  for (const Timeline::Stop& s : used) {
    const auto c = std::min_element(point_free.begin(), point_free.end());
    const TimeMs start = std::max(s.arrival, *c);
    *c = start >= kNever ? kNever : std::min(start + s.duration, kNever);
  }
  return std::max(t, *std::min_element(point_free.begin(), point_free.end()));
}

}  // namespace evr::csdb
