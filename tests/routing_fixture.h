#ifndef EVROUTE_TESTS_ROUTING_FIXTURE_H_
#define EVROUTE_TESTS_ROUTING_FIXTURE_H_

// A network drawn in code, prepared as evr-prepare would (CHs, Pareto CH per speed level, station
// trees) and loaded back from a data set file, as the router server sees it.

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "router/precompute/precompute_routing.h"
#include "router/search/pareto_router.h"
#include "router/search/routing_data.h"
#include "router/storage/dataset.h"
#include "router/storage/network_io.h"
#include "router/storage/routing_sections.h"
#include "tests/test_data.h"

namespace evr::testing {

struct PreparedRouting {
  std::unique_ptr<DataSet> dataset;
  RoutingData data;
};

// nullptr when writing or loading fails (the caller REQUIREs it).
inline std::unique_ptr<PreparedRouting> PrepareRouting(const RoadNetwork& network, const std::vector<float>& caps,
                                                       const std::string& name, uint64_t tree_budget_mwh = 100'000'000,
                                                       uint64_t pair_budget_mwh = 0) {
  const std::string path = testing::TempPath("evr_routing_fixture_" + name + ".evr");
  {
    DataSetWriter writer;
    AddNetworkSections(network, &writer);
    RoutingPrecomputeOptions options;
    options.tree_budget_mwh = tree_budget_mwh;
    options.table = false;  // the planner uses trees (or pairs) and the Pareto CH
    options.pair_budget_mwh = pair_budget_mwh;
    PrecomputeRouting(View(network), caps, options, &writer, nullptr);
    if (!writer.Write(path).ok()) return nullptr;
  }
  absl::StatusOr<DataSet> ds = DataSet::Open(path);
  std::filesystem::remove(path);  // mapped: the open file stays valid
  if (!ds.ok()) return nullptr;
  auto f = std::make_unique<PreparedRouting>();
  f->dataset = std::make_unique<DataSet>(*std::move(ds));
  absl::StatusOr<RoutingData> data = LoadRoutingData(*f->dataset);
  if (!data.ok()) return nullptr;
  f->data = *std::move(data);
  return f;
}

// A route set as (cost, level) pairs, for comparing sets from different searches.
inline std::vector<std::pair<Cost, uint32_t>> CostsAndLevels(const std::vector<ParetoRoute>& routes) {
  std::vector<std::pair<Cost, uint32_t>> out;
  for (const ParetoRoute& r : routes) out.emplace_back(r.cost, r.level);
  return out;
}

}  // namespace evr::testing

#endif  // EVROUTE_TESTS_ROUTING_FIXTURE_H_
