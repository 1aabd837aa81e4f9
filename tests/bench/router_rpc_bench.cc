// evr-bench router: PlanChargingRoute and ComputeParetoRoutes over gRPC on loopback with 1, 4
// and 16 calls in flight (throughput, latency, CPU per call), against the same core calls in
// process (the RPC overhead). Client and server share this process, so "CPU per call" over
// gRPC includes the client's share too: the overhead figure is an upper bound.
#include <atomic>
#include <cstdio>
#include <optional>
#include <random>
#include <thread>

#include <grpcpp/grpcpp.h>
#include <sys/resource.h>

#include "proto/router.grpc.pb.h"
#include "router/planner/planner.h"
#include "router/planner/station_distances.h"
#include "router/tools/flags.h"
#include "tests/bench/bench.h"
#include "tests/bench/loopback_router.h"

namespace evr::bench {
namespace {

namespace pb = ::evr::router::v1;

double CpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  const auto s = [](const timeval& t) { return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_usec) / 1e6; };
  return s(u.ru_utime) + s(u.ru_stime);
}

std::vector<std::pair<uint32_t, uint32_t>> Pairs(const RoadNetworkView& n, size_t count) {
  std::vector<bool> is_station(n.node_count(), false);
  for (uint32_t s : n.station_node) is_station[s] = true;
  std::mt19937 rng(42);
  std::uniform_int_distribution<uint32_t> pick(0, n.node_count() - 1);
  std::vector<std::pair<uint32_t, uint32_t>> out;
  while (out.size() < count) {
    const uint32_t a = pick(rng), b = pick(rng);
    if (!is_station[a] && !is_station[b] && a != b) out.emplace_back(a, b);
  }
  return out;
}

constexpr double kBatteryKwh = 40;
constexpr double kDepart = 1'700'000'000;

pb::PlanChargingRouteRequest PlanRpc(std::pair<uint32_t, uint32_t> p) {
  pb::PlanChargingRouteRequest req;
  req.mutable_origin()->set_node(p.first);
  req.mutable_destination()->set_node(p.second);
  req.set_departure_time(kDepart);
  req.mutable_vehicle()->set_battery_kwh(kBatteryKwh);
  return req;
}

pb::ComputeParetoRoutesRequest ParetoRpc(std::pair<uint32_t, uint32_t> p) {
  pb::ComputeParetoRoutesRequest req;
  req.mutable_origin()->set_node(p.first);
  req.mutable_destination()->set_node(p.second);
  return req;
}

struct Result {
  double calls_per_s = 0, p50_ms = 0, p99_ms = 0, cpu_ms_per_call = 0;
  int errors = 0;
};

// `calls` calls spread over `in_flight` client threads, each blocking on one call at a time.
template <typename Fn>
Result RunRpc(int calls, int in_flight, Fn&& one_call) {
  std::vector<std::vector<double>> latencies(static_cast<size_t>(in_flight));
  std::atomic<int> next{0}, errors{0};
  const double cpu0 = CpuSeconds();
  Stopwatch wall;
  std::vector<std::thread> threads;
  for (int t = 0; t < in_flight; ++t) {
    threads.emplace_back([&, t] {
      for (int i = next++; i < calls; i = next++) {
        Stopwatch one;
        if (!one_call(static_cast<size_t>(i))) ++errors;
        latencies[static_cast<size_t>(t)].push_back(one.Seconds() * 1000);
      }
    });
  }
  for (std::thread& t : threads) t.join();
  const double seconds = wall.Seconds();
  std::vector<double> all;
  for (const auto& l : latencies) all.insert(all.end(), l.begin(), l.end());
  Result r;
  r.calls_per_s = calls / seconds;
  r.p50_ms = Percentile(all, 50);
  r.p99_ms = Percentile(all, 99);
  r.cpu_ms_per_call = (CpuSeconds() - cpu0) * 1000 / calls;
  r.errors = errors;
  return r;
}

int RouterBench(const std::vector<std::string>& args) {
  std::string path;
  int calls = 200;
  Flags flags("evr-bench router", BenchUsage("router"));
  flags.String("--dataset", "FILE", &path, "the data set (required)");
  flags.Value("--calls", "N", "calls per level (default 200)", IntIn(&calls, 1, 10'000'000));
  if (std::optional<int> rc = flags.Parse(args)) return *rc;
  if (path.empty()) return flags.UsageError("need --dataset FILE [--calls N > 0]");
  const std::unique_ptr<server::RouterServer> started = StartLoopbackRouter(path);
  if (!started) return 1;
  server::RouterServer& srv = *started;
  const RoutingData& data = srv.data();
  const auto pairs = Pairs(data.network, static_cast<size_t>(calls));
  Figure("router threads", srv.service().threads(), "threads");

  // The core in process, as the service calls it (paths unpacked; one thread).
  Planner planner(data, StationDistances::Build(data, 1));
  ParetoRouter router(data);
  double cpu0 = CpuSeconds();
  for (const auto& p : pairs) {
    PlanRequest req;
    req.origin = p.first;
    req.destination = p.second;
    req.departure_s = kDepart;
    req.vehicle = GenericVehicle(kBatteryKwh);
    req.with_paths = true;
    (void)planner.PlanTrip(req, ZeroOracle());
  }
  const double core_plan_ms = (CpuSeconds() - cpu0) * 1000 / calls;
  cpu0 = CpuSeconds();
  for (const auto& p : pairs) (void)router.Routes(p.first, p.second, kInfDistance, 0, true);
  const double core_pareto_ms = (CpuSeconds() - cpu0) * 1000 / calls;
  Figure("router core plan cpu", core_plan_ms, "ms/call");
  Figure("router core pareto cpu", core_pareto_ms, "ms/call");

  auto channel = grpc::CreateChannel("127.0.0.1:" + std::to_string(srv.port()), grpc::InsecureChannelCredentials());
  auto stub = pb::Router::NewStub(channel);
  const auto plan_call = [&](size_t i) {
    grpc::ClientContext ctx;
    pb::PlanChargingRouteResponse resp;
    const grpc::Status s = stub->PlanChargingRoute(&ctx, PlanRpc(pairs[i]), &resp);
    // Unreachable trips (FAILED_PRECONDITION) are answers too.
    return s.ok() || s.error_code() == grpc::StatusCode::FAILED_PRECONDITION;
  };
  const auto pareto_call = [&](size_t i) {
    grpc::ClientContext ctx;
    pb::ComputeParetoRoutesResponse resp;
    return stub->ComputeParetoRoutes(&ctx, ParetoRpc(pairs[i]), &resp).ok();
  };
  (void)RunRpc(std::min(calls, 20), 1, plan_call);  // warm up the channel and the workers
  int failures = 0;
  for (int in_flight : {1, 4, 16}) {
    for (const bool plan : {true, false}) {
      const Result r = plan ? RunRpc(calls, in_flight, plan_call) : RunRpc(calls, in_flight, pareto_call);
      const std::string name = std::string("router ") + (plan ? "plan" : "pareto") + " x" + std::to_string(in_flight);
      Figure(name + " throughput", r.calls_per_s, "calls/s");
      Figure(name + " p50", r.p50_ms, "ms");
      Figure(name + " p99", r.p99_ms, "ms");
      Figure(name + " cpu", r.cpu_ms_per_call, "ms/call");
      const double core = plan ? core_plan_ms : core_pareto_ms;
      Figure(name + " overhead", core > 0 ? (r.cpu_ms_per_call / core - 1) * 100 : 0, "%");
      Figure(name + " errors", r.errors, "calls");
      failures += r.errors;
    }
  }
  srv.Shutdown(std::chrono::milliseconds(1000));
  return failures == 0 ? 0 : 1;
}

EVR_BENCH("router", "--dataset FILE [--calls N]: router gRPC vs core, 1/4/16 calls in flight", RouterBench);

}  // namespace
}  // namespace evr::bench
