// evr-bench dataset: what it costs to open a prepared data set (map + verify every checksum), and
// then to check every routing section's indices as the servers do at load (LoadRoutingData).
#include <cstdio>
#include <optional>

#include "router/storage/dataset.h"
#include "router/storage/network_io.h"
#include "router/storage/routing_sections.h"
#include "router/tools/flags.h"
#include "tests/bench/bench.h"

namespace evr::bench {
namespace {

int BenchDataset(const std::vector<std::string>& args) {
  std::string path;
  Flags flags("evr-bench dataset", BenchUsage("dataset"));
  flags.String("--dataset", "FILE", &path, "the data set to open (required)");
  if (std::optional<int> rc = flags.Parse(args)) return *rc;
  if (path.empty()) return flags.UsageError("need --dataset FILE");
  constexpr int kRuns = 5;
  std::vector<double> open_ms, check_ms;
  uint64_t bytes = 0, arcs = 0, nodes = 0;
  for (int i = 0; i < kRuns; ++i) {
    Stopwatch watch;
    absl::StatusOr<DataSet> ds = DataSet::Open(path);
    if (!ds.ok()) {
      std::fprintf(stderr, "%s\n", std::string(ds.status().message()).c_str());
      return 1;
    }
    absl::StatusOr<RoadNetworkView> view = NetworkFromDataSet(*ds);
    if (!view.ok()) return 1;
    open_ms.push_back(watch.Seconds() * 1000);
    Stopwatch check;
    if (absl::StatusOr<RoutingData> data = LoadRoutingData(*ds); !data.ok()) {
      std::fprintf(stderr, "%s\n", std::string(data.status().message()).c_str());
      return 1;
    }
    check_ms.push_back(check.Seconds() * 1000);
    bytes = ds->file_size();
    arcs = view->arc_count();
    nodes = view->node_count();
  }
  Figure("dataset bytes", static_cast<double>(bytes), "B");
  Figure("dataset nodes", static_cast<double>(nodes), "");
  Figure("dataset arcs", static_cast<double>(arcs), "");
  Figure("dataset bytes per arc", static_cast<double>(bytes) / static_cast<double>(std::max<uint64_t>(arcs, 1)), "B");
  Figure("dataset open median", Percentile(open_ms, 50), "ms");
  Figure("dataset routing checks median", Percentile(check_ms, 50), "ms");
  Figure("peak rss", PeakRssBytes() / 1e6, "MB");
  return 0;
}

EVR_BENCH("dataset", "--dataset FILE", BenchDataset);

}  // namespace
}  // namespace evr::bench
