#ifndef EVROUTE_TESTS_BENCH_ROUTING_DATASET_H_
#define EVROUTE_TESTS_BENCH_ROUTING_DATASET_H_

#include <cstdio>
#include <memory>
#include <string>

#include "router/search/routing_data.h"
#include "router/storage/dataset.h"
#include "router/storage/routing_sections.h"

namespace evr::bench {

// A mapped data set and the routing views into it, kept together so the views stay valid.
struct LoadedRouting {
  DataSet dataset;
  RoutingData data;
};

// Opens the data set of a benchmark family's --dataset flag; prints what is wrong and returns
// null when it is missing or cannot be loaded.
inline std::unique_ptr<LoadedRouting> OpenRouting(const std::string& path, const char* family) {
  if (path.empty()) {
    std::fprintf(stderr, "evr-bench %s: need --dataset FILE\n", family);
    return nullptr;
  }
  absl::StatusOr<DataSet> ds = DataSet::Open(path);
  if (!ds.ok()) {
    std::fprintf(stderr, "%s\n", std::string(ds.status().message()).c_str());
    return nullptr;
  }
  auto loaded = std::unique_ptr<LoadedRouting>(new LoadedRouting{*std::move(ds), {}});
  absl::StatusOr<RoutingData> data = LoadRoutingData(loaded->dataset);
  if (!data.ok()) {
    std::fprintf(stderr, "%s\n", std::string(data.status().message()).c_str());
    return nullptr;
  }
  loaded->data = *std::move(data);
  return loaded;
}

}  // namespace evr::bench

#endif  // EVROUTE_TESTS_BENCH_ROUTING_DATASET_H_
