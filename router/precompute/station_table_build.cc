#include "router/precompute/station_table_build.h"

#include <algorithm>
#include <atomic>
#include <mutex>
#include <thread>
#include <tuple>

#include "router/precompute/station_rows.h"

namespace evr {

StationTableData BuildStationTable(std::span<const StationTreesView> levels, int threads,
                                   const ProgressCallback& progress) {
  const uint32_t stations = levels.empty() ? 0 : levels[0].station_count();
  std::vector<StationRow> rows(stations);
  std::atomic<uint32_t> next{0}, done{0};
  std::mutex progress_mutex;
  auto worker = [&] {
    std::vector<std::tuple<Cost, uint32_t>> points;
    for (uint32_t a = next++; a < stations; a = next++) {
      StationRow& row = rows[a];
      for (uint32_t b = 0; b < stations; ++b) {
        if (a == b) continue;
        points.clear();
        for (uint32_t level = 0; level < levels.size(); ++level) {
          const StationTreesView& t = levels[level];
          for (const Cost& c : CombineTrees(t.Forward(a), t.Backward(b), t.budget())) points.emplace_back(c, level);
        }
        if (points.empty()) continue;
        row.targets.push_back(b);
        EncodeTableLabels(RoundForTable(points), &row.bytes);
        row.ends.push_back(row.bytes.size());
      }
      if (progress && ++done % 16 == 0) {
        // Read the count under the lock, so that reports from both workers never go backwards.
        std::lock_guard<std::mutex> lock(progress_mutex);
        progress("station table", static_cast<double>(done.load()) / stations);
      }
    }
  };
  std::vector<std::thread> pool;
  for (int i = 0; i < std::max(1, threads); ++i) pool.emplace_back(worker);
  for (std::thread& th : pool) th.join();
  Report(progress, "station table", 1);

  StationTableData data;
  ConcatenateRows(rows, &data);
  return data;
}

}  // namespace evr
