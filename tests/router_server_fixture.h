#ifndef EVROUTE_TESTS_ROUTER_SERVER_FIXTURE_H_
#define EVROUTE_TESTS_ROUTER_SERVER_FIXTURE_H_

// A router server in process on loopback (port 0) over a data set evr-prepare makes from
// EVR_DATA_DIR's inputs, for the server's end-to-end tests.

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <catch2/catch.hpp>
#include <grpcpp/grpcpp.h>
#include <unistd.h>

#include "proto/router.grpc.pb.h"
#include "server/router_server.h"
#include "tests/test_data.h"

namespace evr::testing {

#ifdef EVR_PREPARE_BINARY  // defined by the tests that prepare real data sets
// The Germany skeleton ("germany") or Heidelberg ("heidelberg") prepared once per process and
// per extra evr-prepare flags; empty when the inputs are missing. Removed at exit.
inline std::string PreparedRouterDataSet(const std::string& name, const std::string& extra_flags = "") {
  struct Files {
    std::map<std::string, std::string> paths;
    ~Files() {
      for (const auto& [key, path] : paths) {
        if (!path.empty()) std::filesystem::remove(path);
      }
    }
  };
  static Files files;
  const std::string key = name + " " + extra_flags;
  if (auto it = files.paths.find(key); it != files.paths.end()) return it->second;
  const std::optional<std::string> stations = DataFile("charging/bnetza-ladesaeulenregister-2022-01-01.csv");
  const std::optional<std::string> roads =
      DataFile(name == "germany" ? "roads/de-etisplus-impact-graph.graphml" : "osm/heidelberg-ors.osm.pbf");
  std::string path;
  if (stations && roads) {
    path = (std::filesystem::temp_directory_path() /
            ("evr_router_fixture_" + name + "_" + std::to_string(files.paths.size()) + "_" +
             std::to_string(::getpid()) + ".evr"))
               .string();
    const std::string cmd = std::string(EVR_PREPARE_BINARY) + " --roads '" + *roads + "' --stations '" + *stations +
                            "' --max-snap-km 2 --no-progress --log-level warn" +
                            (name == "germany" ? " --profile autobahn " : " ") + extra_flags + " --out '" + path +
                            "' >/dev/null";
    if (std::system(cmd.c_str()) != 0) path.clear();
  }
  files.paths[key] = path;
  return path;
}

// Binds `var` to the prepared data set, or warns and returns from the test when its inputs are
// missing.
#define EVR_REQUIRE_ROUTER_DATASET(var, name, extra_flags)                          \
  const std::string var = ::evr::testing::PreparedRouterDataSet(name, extra_flags); \
  if (var.empty()) {                                                                \
    WARN("skipped: the " << name << " inputs are not under EVR_DATA_DIR");          \
    return;                                                                         \
  }

#endif  // EVR_PREPARE_BINARY

inline std::unique_ptr<grpc::ClientContext> DeadlineContext(int timeout_ms = 60'000) {
  auto ctx = std::make_unique<grpc::ClientContext>();
  ctx->set_deadline(std::chrono::system_clock::now() + std::chrono::milliseconds(timeout_ms));
  return ctx;
}

struct InProcessRouter {
  std::unique_ptr<server::RouterServer> server;
  std::shared_ptr<grpc::Channel> channel;
  std::unique_ptr<router::v1::Router::Stub> stub;

  explicit InProcessRouter(const std::string& dataset, const std::string& csdb = "", int threads = 2,
                           std::vector<std::string> csdb_allow = {}) {
    server::RouterServerOptions o;
    o.listen = "127.0.0.1:0";
    o.dataset = dataset;
    o.csdb = csdb;
    o.csdb_allow = std::move(csdb_allow);
    o.threads = threads;
    auto started = server::RouterServer::Start(o);
    REQUIRE(started.ok());
    server = *std::move(started);
    channel = grpc::CreateChannel("127.0.0.1:" + std::to_string(server->port()), grpc::InsecureChannelCredentials());
    stub = router::v1::Router::NewStub(channel);
  }
  const RoutingData& data() const { return server->data(); }
};

// Hamburg -> Munich with a 40 kWh battery at a fixed departure, without waits.
inline router::v1::PlanChargingRouteRequest HamburgMunichWithoutWaits() {
  router::v1::PlanChargingRouteRequest req;
  req.mutable_origin()->mutable_location()->set_lat(53.55);
  req.mutable_origin()->mutable_location()->set_lng(9.99);
  req.mutable_destination()->mutable_location()->set_lat(48.14);
  req.mutable_destination()->mutable_location()->set_lng(11.58);
  req.set_departure_time(1'700'000'000);
  req.mutable_vehicle()->set_battery_kwh(40);
  req.mutable_csdb()->set_enabled(false);
  return req;
}

}  // namespace evr::testing

#endif  // EVROUTE_TESTS_ROUTER_SERVER_FIXTURE_H_
