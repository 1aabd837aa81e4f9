#include "router/precompute/station_pairs_build.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "router/network/speed_levels.h"
#include "router/precompute/station_rows.h"
#include "router/search/pareto_sweep.h"

namespace evr {
namespace {

// The sets from station `from` to every other station, from one sweep per level.
void SweepRow(const RoadNetworkView& network, std::vector<ParetoSweep>& sweeps, uint32_t from, uint64_t budget,
              StationRow* row, uint64_t* labels, uint64_t* points) {
  for (ParetoSweep& sweep : sweeps) {
    sweep.Run(network.station_node[from], budget);
    *labels += sweep.last_labels();
  }
  std::vector<PairPoint> merged;
  for (uint32_t to = 0; to < network.station_count(); ++to) {
    if (to == from) continue;
    merged.clear();
    for (uint32_t level = 0; level < sweeps.size(); ++level) {
      for (const Cost& c : sweeps[level].CostsAt(network.station_node[to])) merged.push_back({c, level});
    }
    if (merged.empty()) continue;
    // As MergeLevels: by (cost, level), keeping a point only when it needs less energy than
    // every faster one, so ties between levels keep the lower level.
    std::sort(merged.begin(), merged.end());
    size_t kept = 0;
    for (const PairPoint& p : merged) {
      if (kept == 0 || p.cost.energy_mwh < merged[kept - 1].cost.energy_mwh) merged[kept++] = p;
    }
    merged.resize(kept);
    row->targets.push_back(to);
    EncodePairPoints(merged, &row->bytes);
    row->ends.push_back(row->bytes.size());
    *points += kept;
  }
}

}  // namespace

StationPairsData BuildStationPairs(const RoadNetworkView& network, std::span<const float> level_caps,
                                   uint64_t energy_budget_mwh, int threads, StationPairsStats* stats,
                                   const ProgressCallback& progress) {
  const auto start = std::chrono::steady_clock::now();
  const uint32_t stations = network.station_count();
  std::vector<LevelNetwork> levels;
  for (float cap : level_caps) levels.emplace_back(network, cap);
  std::vector<StationRow> rows(stations);
  std::atomic<uint32_t> next{0}, done{0};
  std::atomic<uint64_t> labels{0}, points{0};
  std::mutex progress_mutex;
  auto worker = [&] {
    std::vector<ParetoSweep> sweeps;
    for (const LevelNetwork& level : levels) sweeps.emplace_back(level.view());
    uint64_t my_labels = 0, my_points = 0;
    for (uint32_t a = next++; a < stations; a = next++) {
      SweepRow(network, sweeps, a, energy_budget_mwh, &rows[a], &my_labels, &my_points);
      if (progress) {
        // Read the count under the lock, so that reports from the workers never go backwards.
        std::lock_guard<std::mutex> lock(progress_mutex);
        progress("station pairs", static_cast<double>(++done) / stations);
      }
    }
    labels += my_labels;
    points += my_points;
  };
  std::vector<std::thread> pool;
  for (int i = 1; i < std::max(1, threads); ++i) pool.emplace_back(worker);
  worker();
  for (std::thread& th : pool) th.join();
  Report(progress, "station pairs", 1);

  StationPairsData data;
  // The sweeps cut 32-bit energies just below 2^32 mWh: store what they covered.
  data.budget_mwh = {std::min<uint64_t>(energy_budget_mwh, ParetoSweep::kMaxBudgetMwh)};
  ConcatenateRows(rows, &data);
  if (stats) {
    stats->labels = labels;
    stats->points = points;
    stats->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  return data;
}

}  // namespace evr
