// evr-bench overload: a burst of plan calls, each with a deadline, from many clients at once
// against a loopback router with and without --max-queue (#20 item 5). Per limit: calls answered
// in time, refused at once (RESOURCE_EXHAUSTED), past their deadline, and the answered calls'
// latency. Without a limit every call waits its turn, so under a long enough burst most pass
// their deadline after holding a place in the queue; with one, the excess is refused at once
// and the rest keep their deadline.
#include <atomic>
#include <cstdio>
#include <optional>
#include <random>
#include <thread>

#include <grpcpp/grpcpp.h>

#include "proto/router.grpc.pb.h"
#include "router/tools/flags.h"
#include "tests/bench/bench.h"
#include "tests/bench/loopback_router.h"

namespace evr::bench {
namespace {

namespace pb = ::evr::router::v1;

struct Counts {
  std::atomic<int> answered{0}, refused{0}, late{0}, other{0};
};

// `clients` threads, each planning random node pairs back to back for `seconds`.
void Burst(pb::Router::Stub* stub, uint32_t nodes, int clients, double seconds, double deadline_s, Counts* counts,
           std::vector<double>* latencies_ms) {
  std::vector<std::vector<double>> latencies(static_cast<size_t>(clients));
  Stopwatch wall;
  std::vector<std::thread> threads;
  for (int c = 0; c < clients; ++c) {
    threads.emplace_back([&, c] {
      std::mt19937 rng(static_cast<uint32_t>(c) + 1);
      std::uniform_int_distribution<uint32_t> pick(0, nodes - 1);
      while (wall.Seconds() < seconds) {
        pb::PlanChargingRouteRequest req;
        req.mutable_origin()->set_node(pick(rng));
        req.mutable_destination()->set_node(pick(rng));
        req.set_departure_time(1'700'000'000);
        req.mutable_vehicle()->set_battery_kwh(40);
        grpc::ClientContext ctx;
        ctx.set_deadline(std::chrono::system_clock::now() +
                         std::chrono::milliseconds(static_cast<int64_t>(deadline_s * 1000)));
        pb::PlanChargingRouteResponse resp;
        Stopwatch one;
        const grpc::Status s = stub->PlanChargingRoute(&ctx, req, &resp);
        if (s.ok() || s.error_code() == grpc::StatusCode::FAILED_PRECONDITION) {
          ++counts->answered;
          latencies[static_cast<size_t>(c)].push_back(one.Seconds() * 1000);
        } else if (s.error_code() == grpc::StatusCode::RESOURCE_EXHAUSTED) {
          ++counts->refused;
          // A refused client backs off briefly, as a client told to retry later would.
          std::this_thread::sleep_for(std::chrono::milliseconds(50));
        } else if (s.error_code() == grpc::StatusCode::DEADLINE_EXCEEDED) {
          ++counts->late;
        } else {
          ++counts->other;
        }
      }
    });
  }
  for (std::thread& t : threads) t.join();
  for (const auto& l : latencies) latencies_ms->insert(latencies_ms->end(), l.begin(), l.end());
}

int OverloadBench(const std::vector<std::string>& args) {
  std::string path;
  int clients = 64, threads = 2, limit = 4;
  double seconds = 30, deadline_s = 5;
  Flags flags("evr-bench overload", BenchUsage("overload"));
  flags.String("--dataset", "FILE", &path, "the data set (required)");
  flags.Value("--clients", "N", "client threads (default 64)", IntIn(&clients, 1, 10'000));
  flags.Value("--threads", "N", "router search workers (default 2)", IntIn(&threads, 1, 1024));
  flags.Value("--max-queue", "N", "the limit compared with none (default 4)", IntIn(&limit, 1, 1'000'000));
  flags.Value("--seconds", "S", "burst length per limit (default 30)", NumberIn(&seconds, 1, 3600));
  flags.Value("--deadline-s", "S", "each call's deadline (default 5)", NumberIn(&deadline_s, 0.01, 600));
  if (std::optional<int> rc = flags.Parse(args)) return *rc;
  if (path.empty()) return flags.UsageError("need --dataset FILE");
  for (const int max_queue : {0, limit}) {
    const std::unique_ptr<server::RouterServer> srv = StartLoopbackRouter(path, threads, max_queue);
    if (!srv) return 1;
    auto stub = pb::Router::NewStub(
        grpc::CreateChannel("127.0.0.1:" + std::to_string(srv->port()), grpc::InsecureChannelCredentials()));
    Counts counts;
    std::vector<double> latencies;
    Burst(stub.get(), srv->data().network.node_count(), clients, seconds, deadline_s, &counts, &latencies);
    const std::string name = "overload max-queue " + std::to_string(max_queue);
    Figure(name + " answered", counts.answered, "calls");
    Figure(name + " answered per s", counts.answered / seconds, "calls/s");
    Figure(name + " refused", counts.refused, "calls");
    Figure(name + " past deadline", counts.late, "calls");
    Figure(name + " other errors", counts.other, "calls");
    Figure(name + " answered p50", Percentile(latencies, 50), "ms");
    Figure(name + " answered p99", Percentile(latencies, 99), "ms");
    srv->Shutdown(std::chrono::milliseconds(1000));
  }
  return 0;
}

EVR_BENCH("overload", "--dataset FILE [--clients N] [--threads N] [--max-queue N] [--seconds S] [--deadline-s S]",
          OverloadBench);

}  // namespace
}  // namespace evr::bench
