// ComputeParetoRoutes between stations over gRPC: looked up in the precomputed station pairs or
// trees within their budget, searched beyond it, costs only or with paths; every answer equal
// to the reference search's set on the Germany skeleton.
#include <cmath>
#include <random>
#include <vector>

#include <catch2/catch.hpp>

#include "router/search/pareto_router.h"
#include "router/search/reference_search.h"
#include "tests/router_server_fixture.h"

namespace evr::server {
namespace {

namespace pb = ::evr::router::v1;
using testing::DeadlineContext;
using testing::InProcessRouter;

// The response's routes as (time ms, energy mWh, level), to compare with a core search's set.
std::vector<std::pair<Cost, uint32_t>> Costs(const pb::ComputeParetoRoutesResponse& resp) {
  std::vector<std::pair<Cost, uint32_t>> out;
  for (const pb::Route& r : resp.routes()) {
    out.emplace_back(Cost{static_cast<uint64_t>(std::llround(r.duration_s() * 1000)),
                          static_cast<uint64_t>(std::llround(r.energy_kwh() * 1e6))},
                     r.speed_level());
  }
  return out;
}

std::vector<std::pair<Cost, uint32_t>> Reference(const RoutingData& data, uint32_t from_station, uint32_t to_station,
                                                 uint64_t budget_mwh) {
  std::vector<LevelNetwork> levels;
  for (float cap : data.level_caps) levels.emplace_back(data.network, cap);
  std::vector<std::pair<Cost, uint32_t>> out;
  for (const ParetoRoute& r : ReferenceParetoRoutes(levels, data.network.station_node[from_station],
                                                    data.network.station_node[to_station], budget_mwh)) {
    out.emplace_back(r.cost, r.level);
  }
  return out;
}

pb::ComputeParetoRoutesRequest StationRequest(uint32_t from, uint32_t to, double budget_kwh, bool costs_only) {
  pb::ComputeParetoRoutesRequest req;
  req.mutable_origin()->set_station("stations/" + std::to_string(from));
  req.mutable_destination()->set_station("stations/" + std::to_string(to));
  if (budget_kwh >= 0) req.set_energy_budget_kwh(budget_kwh);
  req.set_costs_only(costs_only);
  return req;
}

// Random station pairs, distinct ends.
std::vector<std::pair<uint32_t, uint32_t>> StationPairs(uint32_t stations, size_t count, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<uint32_t> pick(0, stations - 1);
  std::vector<std::pair<uint32_t, uint32_t>> out;
  while (out.size() < count) {
    const uint32_t a = pick(rng), b = pick(rng);
    if (a != b) out.emplace_back(a, b);
  }
  return out;
}

// Station pairs (30 kWh) and trees (the default 100 kWh, but cut to 60 here to keep it quick).
TEST_CASE("ComputeParetoRoutes looks station pairs up within the precomputed budget", "[router_server]") {
  EVR_REQUIRE_ROUTER_DATASET(path, "germany", "--tree-budget-kwh 60 --pair-budget-kwh 30");
  InProcessRouter r(path);
  const RoutingData& data = r.data();
  REQUIRE(data.pairs.has_value());
  pb::DatasetInfo info;
  REQUIRE(r.stub->GetDatasetInfo(DeadlineContext().get(), {}, &info).ok());
  CHECK(info.has_station_pairs());
  CHECK(info.station_sets_budget_kwh() == Approx(30));
  size_t joined = 0;
  for (const auto& [a, b] : StationPairs(data.network.station_count(), 40, 3)) {
    for (const double budget_kwh : {30.0, 12.5}) {
      const auto want = Reference(data, a, b, static_cast<uint64_t>(budget_kwh * 1e6));
      pb::ComputeParetoRoutesResponse costs, paths;
      REQUIRE(
          r.stub->ComputeParetoRoutes(DeadlineContext().get(), StationRequest(a, b, budget_kwh, true), &costs).ok());
      CHECK(costs.stats().search() == "station_pairs");
      REQUIRE(Costs(costs) == want);
      for (const pb::Route& route : costs.routes()) CHECK(route.length_m() == 0);
      // With paths the same set, each route's nodes from one station to the other at its cost.
      pb::ComputeParetoRoutesRequest req = StationRequest(a, b, budget_kwh, false);
      req.mutable_geometry()->set_nodes(true);
      REQUIRE(r.stub->ComputeParetoRoutes(DeadlineContext().get(), req, &paths).ok());
      REQUIRE(Costs(paths) == want);
      for (const pb::Route& route : paths.routes()) {
        CHECK(route.length_m() > 0);
        REQUIRE(route.nodes_size() >= 2);
        CHECK(route.nodes(0) == data.network.station_node[a]);
        CHECK(route.nodes(route.nodes_size() - 1) == data.network.station_node[b]);
        CHECK(route.node_time_s(route.node_time_s_size() - 1) == Approx(route.duration_s()));
        CHECK(route.node_energy_kwh(route.node_energy_kwh_size() - 1) == Approx(route.energy_kwh()));
      }
      if (!want.empty()) ++joined;
    }
    // Beyond the pairs' budget (and without one) a search answers, still exactly.
    pb::ComputeParetoRoutesResponse beyond;
    REQUIRE(r.stub->ComputeParetoRoutes(DeadlineContext().get(), StationRequest(a, b, 45, true), &beyond).ok());
    CHECK(beyond.stats().search() != "station_pairs");
    CHECK(Costs(beyond) == Reference(data, a, b, 45'000'000));
  }
  CHECK(joined > 10);  // the pairs were not all out of reach: the lookups returned routes
}

TEST_CASE("ComputeParetoRoutes joins station trees within their budget", "[router_server]") {
  EVR_REQUIRE_ROUTER_DATASET(path, "germany", "--tree-budget-kwh 25 --pair-budget-kwh 0");
  InProcessRouter r(path);
  const RoutingData& data = r.data();
  REQUIRE(!data.pairs.has_value());
  for (const auto& [a, b] : StationPairs(data.network.station_count(), 20, 4)) {
    pb::ComputeParetoRoutesResponse resp;
    REQUIRE(r.stub->ComputeParetoRoutes(DeadlineContext().get(), StationRequest(a, b, 25, true), &resp).ok());
    CHECK(resp.stats().search() == "station_trees");
    CHECK(Costs(resp) == Reference(data, a, b, 25'000'000));
    // No budget: the whole set, searched.
    pb::ComputeParetoRoutesResponse all;
    REQUIRE(r.stub->ComputeParetoRoutes(DeadlineContext().get(), StationRequest(a, b, -1, true), &all).ok());
    CHECK(all.stats().search() != "station_trees");
    CHECK(Costs(all) == Reference(data, a, b, kInfDistance));
  }
}

TEST_CASE("ComputeParetoRoutes with costs_only refuses geometry and leaves lengths out", "[router_server]") {
  EVR_REQUIRE_ROUTER_DATASET(path, "germany", "--tree-budget-kwh 25 --pair-budget-kwh 0");
  InProcessRouter r(path);
  pb::ComputeParetoRoutesRequest req = StationRequest(0, 1, -1, true);
  req.mutable_geometry()->set_polyline(true);
  pb::ComputeParetoRoutesResponse resp;
  const grpc::Status s = r.stub->ComputeParetoRoutes(DeadlineContext().get(), req, &resp);
  CHECK(s.error_code() == grpc::StatusCode::INVALID_ARGUMENT);
  CHECK(s.error_message().find("costs_only") != std::string::npos);
  // Between nodes: the same costs as with paths.
  const RoadNetworkView& n = r.data().network;
  pb::ComputeParetoRoutesRequest nodes;
  nodes.mutable_origin()->set_node(3);
  nodes.mutable_destination()->set_node(n.node_count() - 4);
  pb::ComputeParetoRoutesResponse with_paths, costs;
  REQUIRE(r.stub->ComputeParetoRoutes(DeadlineContext().get(), nodes, &with_paths).ok());
  nodes.set_costs_only(true);
  REQUIRE(r.stub->ComputeParetoRoutes(DeadlineContext().get(), nodes, &costs).ok());
  REQUIRE(!costs.routes().empty());
  CHECK(Costs(costs) == Costs(with_paths));
  CHECK(costs.routes(0).length_m() == 0);
  CHECK(with_paths.routes(0).length_m() > 0);
}

}  // namespace
}  // namespace evr::server
