#include "router/precompute/station_table_build.h"

#include <algorithm>
#include <atomic>
#include <mutex>
#include <thread>
#include <tuple>

namespace evr {

StationTableData BuildStationTable(std::span<const StationTreesView> levels, int threads,
                                   const ProgressCallback& progress) {
  const uint32_t stations = levels.empty() ? 0 : levels[0].station_count();
  struct Row {
    std::vector<uint32_t> targets;
    std::vector<uint8_t> bytes;
    std::vector<uint64_t> ends;  // end offset of each target's bytes within `bytes`
  };
  std::vector<Row> rows(stations);
  std::atomic<uint32_t> next{0}, done{0};
  std::mutex progress_mutex;
  auto worker = [&] {
    std::vector<std::tuple<Cost, uint32_t>> points;
    for (uint32_t a = next++; a < stations; a = next++) {
      Row& row = rows[a];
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
  data.first_pair.push_back(0);
  data.first_byte.push_back(0);
  for (Row& row : rows) {
    const uint64_t base = data.bytes.size();
    data.pair_target.insert(data.pair_target.end(), row.targets.begin(), row.targets.end());
    data.bytes.insert(data.bytes.end(), row.bytes.begin(), row.bytes.end());
    for (uint64_t end : row.ends) data.first_byte.push_back(base + end);
    data.first_pair.push_back(static_cast<uint32_t>(data.pair_target.size()));
    row = Row();
  }
  return data;
}

}  // namespace evr
