// evr-bench pareto-rpc: ComputeParetoRoutes over gRPC on loopback (costs only, one call in
// flight) between random station pairs and between random nodes, against the reference search
// on the same pairs: latency medians and p99, the speedup, and every set compared.
#include <cmath>
#include <cstdio>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <grpcpp/grpcpp.h>

#include "proto/router.grpc.pb.h"
#include "router/base/geo.h"
#include "router/search/pareto_router.h"
#include "router/tools/flags.h"
#include "tests/bench/bench.h"
#include "tests/bench/loopback_router.h"

namespace evr::bench {
namespace {

namespace pb = ::evr::router::v1;

struct Options {
  std::string dataset;
  int station_pairs = 100, node_pairs = 0;
  double min_km = 50, max_km = 400, node_min_km = 200, node_max_km = 400, budget_kwh = 40;
  bool reference = true;
};

using Set = std::vector<std::pair<Cost, uint32_t>>;

Set FromResponse(const pb::ComputeParetoRoutesResponse& resp) {
  Set out;
  for (const pb::Route& r : resp.routes()) {
    out.emplace_back(Cost{static_cast<uint64_t>(std::llround(r.duration_s() * 1000)),
                          static_cast<uint64_t>(std::llround(r.energy_kwh() * 1e6))},
                     r.speed_level());
  }
  return out;
}

double Km(const RoadNetworkView& n, uint32_t a, uint32_t b) {
  return HaversineM(FromFixed(n.node_coord[a]), FromFixed(n.node_coord[b])) / 1000;
}

// Random pairs whose ends lie min..max km apart as the crow flies; stations (ends are station
// ids) or road nodes. Station pairs must be joined within the budget (the lookup finds routes):
// those are the pairs the table is for.
std::vector<std::pair<uint32_t, uint32_t>> DrawPairs(const RoutingData& data, bool stations, const Options& o,
                                                     uint64_t budget_mwh) {
  const RoadNetworkView& n = data.network;
  const uint32_t range = stations ? n.station_count() : n.node_count();
  const size_t count = static_cast<size_t>(stations ? o.station_pairs : o.node_pairs);
  const double lo = stations ? o.min_km : o.node_min_km, hi = stations ? o.max_km : o.node_max_km;
  std::mt19937 rng(stations ? 42 : 43);
  std::uniform_int_distribution<uint32_t> pick(0, range - 1);
  ParetoRouter router(data);
  std::vector<std::pair<uint32_t, uint32_t>> out;
  for (size_t tries = 0; out.size() < count && tries < 1'000'000; ++tries) {
    const uint32_t a = pick(rng), b = pick(rng);
    const uint32_t na = stations ? n.station_node[a] : a, nb = stations ? n.station_node[b] : b;
    const double km = Km(n, na, nb);
    if (a == b || km < lo || km > hi) continue;
    if (stations && router.StationRoutes(a, b, false, budget_mwh).empty()) continue;
    out.emplace_back(a, b);
  }
  return out;
}

pb::ComputeParetoRoutesRequest Request(bool stations, std::pair<uint32_t, uint32_t> p, const Options& o) {
  pb::ComputeParetoRoutesRequest req;
  if (stations) {
    req.mutable_origin()->set_station("stations/" + std::to_string(p.first));
    req.mutable_destination()->set_station("stations/" + std::to_string(p.second));
    req.set_energy_budget_kwh(o.budget_kwh);
  } else {
    req.mutable_origin()->set_node(p.first);
    req.mutable_destination()->set_node(p.second);
  }
  req.set_costs_only(true);
  return req;
}

// One group of pairs: the calls, then (optionally) the reference on each, with figures under
// `name`. Returns the sets unlike the reference's (or calls that failed).
int RunGroup(const std::string& name, bool stations, const Options& o, const RoutingData& data,
             pb::Router::Stub& stub) {
  const uint64_t budget_mwh = stations ? static_cast<uint64_t>(o.budget_kwh * 1e6) : kInfDistance;
  const std::vector<std::pair<uint32_t, uint32_t>> pairs = DrawPairs(data, stations, o, budget_mwh);
  Figure(name + " pairs", static_cast<double>(pairs.size()), "pairs");
  std::vector<LevelNetwork> levels;
  for (float cap : data.level_caps) levels.emplace_back(data.network, cap);
  std::vector<double> rpc_ms, server_ms, reference_ms, reference_cpu_ms, routes;
  int failures = 0, unlike = 0;
  std::string searches;
  if (!pairs.empty()) {  // the channel's connection and the server's first touch of the data set
    grpc::ClientContext ctx;
    pb::ComputeParetoRoutesResponse resp;
    (void)stub.ComputeParetoRoutes(&ctx, Request(stations, pairs[0], o), &resp);
  }
  for (size_t i = 0; i < pairs.size(); ++i) {
    grpc::ClientContext ctx;
    pb::ComputeParetoRoutesResponse resp;
    Stopwatch call;
    const grpc::Status s = stub.ComputeParetoRoutes(&ctx, Request(stations, pairs[i], o), &resp);
    rpc_ms.push_back(call.Seconds() * 1000);
    if (!s.ok()) {
      std::fprintf(stderr, "%s %zu: %s\n", name.c_str(), i, s.error_message().c_str());
      ++failures;
      continue;
    }
    server_ms.push_back(resp.stats().search_ms());
    routes.push_back(resp.routes_size());
    if (searches.find(resp.stats().search()) == std::string::npos) searches += resp.stats().search() + " ";
    if (!o.reference) continue;
    const uint32_t a = stations ? data.network.station_node[pairs[i].first] : pairs[i].first;
    const uint32_t b = stations ? data.network.station_node[pairs[i].second] : pairs[i].second;
    Stopwatch ref;
    ThreadCpuStopwatch ref_cpu;
    Set want;
    for (const ParetoRoute& r : ReferenceParetoRoutes(levels, a, b, budget_mwh)) want.emplace_back(r.cost, r.level);
    reference_cpu_ms.push_back(ref_cpu.Seconds() * 1000);
    reference_ms.push_back(ref.Seconds() * 1000);
    unlike += want == FromResponse(resp) ? 0 : 1;
    std::fprintf(stderr, "%s %zu/%zu: %.0f km, %d routes, rpc %.3f ms, reference %.0f ms\n", name.c_str(), i + 1,
                 pairs.size(), Km(data.network, a, b), resp.routes_size(), rpc_ms.back(), reference_ms.back());
  }
  std::fprintf(stderr, "%s answered by: %s\n", name.c_str(), searches.c_str());
  Figure(name + " rpc median", Percentile(rpc_ms, 50), "ms");
  Figure(name + " rpc p99", Percentile(rpc_ms, 99), "ms");
  Figure(name + " server search median", Percentile(server_ms, 50), "ms");
  Figure(name + " server search p99", Percentile(server_ms, 99), "ms");
  Figure(name + " routes median", Percentile(routes, 50), "routes");
  Figure(name + " routes max", Percentile(routes, 100), "routes");
  if (o.reference && !reference_ms.empty()) {
    Figure(name + " reference median", Percentile(reference_ms, 50), "ms");
    Figure(name + " reference p99", Percentile(reference_ms, 99), "ms");
    Figure(name + " reference cpu median", Percentile(reference_cpu_ms, 50), "ms");
    Figure(name + " speedup (medians, rpc vs reference)", Percentile(reference_ms, 50) / Percentile(rpc_ms, 50), "x");
    Figure(name + " sets unlike the reference", unlike, "pairs");
  }
  Figure(name + " failed calls", failures, "calls");
  return unlike + failures;
}

int ParetoRpcBench(const std::vector<std::string>& args) {
  Options o;
  bool no_reference = false;
  Flags flags("evr-bench pareto-rpc", BenchUsage("pareto-rpc"));
  flags.String("--dataset", "FILE", &o.dataset, "the data set (required)");
  flags.Value("--pairs", "N", "station pairs (default 100)", IntIn(&o.station_pairs, 0, 1'000'000));
  flags.Value("--min-km", "KM", "station pairs at least this far apart (default 50)", NumberIn(&o.min_km, 0, 1e5));
  flags.Value("--max-km", "KM", "and at most (default 400)", NumberIn(&o.max_km, 0, 1e5));
  flags.Value("--budget-kwh", "KWH", "station pairs' energy budget (default 40)", NumberIn(&o.budget_kwh, 0, 1e4));
  flags.Value("--node-pairs", "N", "node pairs, no budget (default 0)", IntIn(&o.node_pairs, 0, 1'000'000));
  flags.Value("--node-min-km", "KM", "node pairs at least (default 200)", NumberIn(&o.node_min_km, 0, 1e5));
  flags.Value("--node-max-km", "KM", "and at most (default 400)", NumberIn(&o.node_max_km, 0, 1e5));
  flags.Switch("--no-reference", &no_reference, true, "skip the reference search (latency only)");
  if (std::optional<int> rc = flags.Parse(args)) return *rc;
  if (o.dataset.empty()) return flags.UsageError("need --dataset FILE");
  o.reference = !no_reference;
  const std::unique_ptr<server::RouterServer> started = StartLoopbackRouter(o.dataset, 1);
  if (!started) return 1;
  server::RouterServer& srv = *started;
  const RoutingData& data = srv.data();
  Figure("station sets budget", static_cast<double>(StationSetsBudget(data)) / 1e6, "kWh");
  auto stub = pb::Router::NewStub(
      grpc::CreateChannel("127.0.0.1:" + std::to_string(srv.port()), grpc::InsecureChannelCredentials()));
  int bad = 0;
  if (o.station_pairs > 0) bad += RunGroup("pareto rpc station pairs", true, o, data, *stub);
  if (o.node_pairs > 0) bad += RunGroup("pareto rpc node pairs", false, o, data, *stub);
  srv.Shutdown(std::chrono::milliseconds(1000));
  return bad == 0 ? 0 : 1;
}

EVR_BENCH("pareto-rpc",
          "--dataset FILE [--pairs N] [--min-km KM] [--max-km KM] [--budget-kwh KWH] [--node-pairs N] "
          "[--node-min-km KM] [--node-max-km KM] [--no-reference]: ComputeParetoRoutes over gRPC vs the reference",
          ParetoRpcBench);

}  // namespace
}  // namespace evr::bench
