// Overload over gRPC: with one search worker and a queue of two, a burst of plans gets answers or
// RESOURCE_EXHAUSTED at once (never a call held past its deadline), and the server still answers.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <catch2/catch.hpp>
#include <grpcpp/grpcpp.h>

#include "proto/router.grpc.pb.h"
#include "server/router_server.h"
#include "tests/router_server_fixture.h"

namespace evr::server {
namespace {

namespace pb = ::evr::router::v1;
using testing::DeadlineContext;

TEST_CASE("A burst beyond --max-queue is RESOURCE_EXHAUSTED and the router stays responsive", "[router_server]") {
  EVR_REQUIRE_ROUTER_DATASET(path, "germany", "");
  RouterServerOptions o;
  o.listen = "127.0.0.1:0";
  o.dataset = path;
  o.threads = 1;
  o.max_queue = 2;
  absl::StatusOr<std::unique_ptr<RouterServer>> server = RouterServer::Start(o);
  REQUIRE(server.ok());
  std::shared_ptr<grpc::Channel> channel =
      grpc::CreateChannel("127.0.0.1:" + std::to_string((*server)->port()), grpc::InsecureChannelCredentials());
  std::unique_ptr<pb::Router::Stub> stub = pb::Router::NewStub(channel);
  pb::PlanChargingRouteResponse first;
  REQUIRE(stub->PlanChargingRoute(DeadlineContext().get(), testing::HamburgMunichWithoutWaits(), &first).ok());

  constexpr int kCalls = 48;
  std::mutex mu;
  std::condition_variable cv;
  bool go = false;
  std::atomic<int> ok{0}, exhausted{0}, other{0};
  std::string other_message;
  std::vector<std::thread> clients;
  for (int i = 0; i < kCalls; ++i) {
    clients.emplace_back([&] {
      {
        std::unique_lock<std::mutex> lock(mu);
        cv.wait(lock, [&] { return go; });
      }
      pb::PlanChargingRouteResponse resp;
      const grpc::Status s =
          stub->PlanChargingRoute(DeadlineContext().get(), testing::HamburgMunichWithoutWaits(), &resp);
      if (s.ok()) {
        ok.fetch_add(1);
      } else if (s.error_code() == grpc::StatusCode::RESOURCE_EXHAUSTED) {
        exhausted.fetch_add(1);
        std::lock_guard<std::mutex> lock(mu);
        if (s.error_message().find("--max-queue") == std::string::npos) other_message = s.error_message();
      } else {
        other.fetch_add(1);
        std::lock_guard<std::mutex> lock(mu);
        other_message = s.error_message();
      }
    });
  }
  {
    std::lock_guard<std::mutex> lock(mu);
    go = true;
  }
  cv.notify_all();
  // While the burst runs, calls that need no worker are answered.
  pb::DatasetInfo info;
  CHECK(stub->GetDatasetInfo(DeadlineContext(10'000).get(), pb::GetDatasetInfoRequest(), &info).ok());
  for (std::thread& t : clients) t.join();
  INFO(other_message);
  CHECK(other.load() == 0);
  CHECK(other_message.empty());
  CHECK(ok.load() >= 1);
  CHECK(exhausted.load() >= 1);
  CHECK(ok.load() + exhausted.load() == kCalls);
  CHECK((*server)->service().rejected_calls() == static_cast<uint64_t>(exhausted.load()));

  // After the burst the router plans again, with the same answer.
  pb::PlanChargingRouteResponse after;
  REQUIRE(stub->PlanChargingRoute(DeadlineContext().get(), testing::HamburgMunichWithoutWaits(), &after).ok());
  CHECK(after.totals().total_s() == first.totals().total_s());
}

}  // namespace
}  // namespace evr::server
