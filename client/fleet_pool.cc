#include "client/fleet_pool.h"

#include <algorithm>
#include <cmath>

#include "client/fleet_api.h"

namespace evr::fleet {

TaskPool::TaskPool(int threads) {
  const int n = std::max(1, threads);
  workers_.reserve(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) workers_.emplace_back([this] { Work(); });
}

TaskPool::~TaskPool() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  work_cv_.notify_all();
  for (std::thread& t : workers_) t.join();
}

void TaskPool::Run(std::vector<std::function<void()>> tasks) {
  if (tasks.empty()) return;
  std::unique_lock<std::mutex> lock(mu_);
  for (auto& t : tasks) queue_.push_back(std::move(t));
  work_cv_.notify_all();
  done_cv_.wait(lock, [this] { return queue_.empty() && running_ == 0; });
}

void TaskPool::Work() {
  std::unique_lock<std::mutex> lock(mu_);
  for (;;) {
    work_cv_.wait(lock, [this] { return stop_ || !queue_.empty(); });
    if (stop_ && queue_.empty()) return;
    std::function<void()> task = std::move(queue_.front());
    queue_.pop_front();
    ++running_;
    lock.unlock();
    task();
    lock.lock();
    --running_;
    if (queue_.empty() && running_ == 0) done_cv_.notify_all();
  }
}

// LatencyRecorder lives here too: both are the fleet's small shared machinery.
void LatencyRecorder::Record(const std::string& method, double ms, bool ok) {
  std::lock_guard<std::mutex> lock(mu_);
  Samples& s = by_method_[method];
  s.ms.push_back(ms);
  if (!ok) ++s.errors;
  ++total_;
}

uint64_t LatencyRecorder::total_calls() const {
  std::lock_guard<std::mutex> lock(mu_);
  return total_;
}

namespace {
// Nearest-rank percentile of sorted samples.
double Rank(const std::vector<double>& sorted, double percentile) {
  if (sorted.empty()) return 0;
  const double rank = std::ceil(percentile / 100.0 * static_cast<double>(sorted.size()));
  const size_t i = rank < 1 ? 0 : static_cast<size_t>(rank) - 1;
  return sorted[std::min(i, sorted.size() - 1)];
}
}  // namespace

std::vector<LatencyRecorder::Summary> LatencyRecorder::Summaries() const {
  std::lock_guard<std::mutex> lock(mu_);
  std::vector<Summary> out;
  for (const auto& [method, s] : by_method_) {
    std::vector<double> sorted = s.ms;
    std::sort(sorted.begin(), sorted.end());
    Summary m;
    m.method = method;
    m.calls = sorted.size();
    m.errors = s.errors;
    m.p50_ms = Rank(sorted, 50);
    m.p90_ms = Rank(sorted, 90);
    m.p99_ms = Rank(sorted, 99);
    m.max_ms = sorted.empty() ? 0 : sorted.back();
    double sum = 0;
    for (double v : sorted) sum += v;
    m.mean_ms = sorted.empty() ? 0 : sum / static_cast<double>(sorted.size());
    m.histogram.assign(kHistogramUpperMs.size() + 1, 0);
    for (double v : sorted) {
      const auto bucket = std::lower_bound(kHistogramUpperMs.begin(), kHistogramUpperMs.end(), v);
      ++m.histogram[static_cast<size_t>(bucket - kHistogramUpperMs.begin())];
    }
    out.push_back(m);
  }
  return out;
}

}  // namespace evr::fleet
