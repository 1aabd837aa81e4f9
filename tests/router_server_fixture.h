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

#include <catch2/catch.hpp>
#include <grpcpp/grpcpp.h>
#include <unistd.h>

#include "proto/router.grpc.pb.h"
#include "server/router_server.h"
#include "tests/test_data.h"

namespace evr::server::testing {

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
  const std::optional<std::string> stations =
      evr::testing::DataFile("charging/bnetza-ladesaeulenregister-2022-01-01.csv");
  const std::optional<std::string> roads = evr::testing::DataFile(
      name == "germany" ? "roads/de-etisplus-impact-graph.graphml" : "osm/heidelberg-ors.osm.pbf");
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

inline std::unique_ptr<grpc::ClientContext> DeadlineContext(int timeout_ms = 60'000) {
  auto ctx = std::make_unique<grpc::ClientContext>();
  ctx->set_deadline(std::chrono::system_clock::now() + std::chrono::milliseconds(timeout_ms));
  return ctx;
}

struct InProcessRouter {
  std::unique_ptr<RouterServer> server;
  std::unique_ptr<router::v1::Router::Stub> stub;

  explicit InProcessRouter(const std::string& dataset, int threads = 2) {
    RouterServerOptions o;
    o.listen = "127.0.0.1:0";
    o.dataset = dataset;
    o.threads = threads;
    auto started = RouterServer::Start(o);
    REQUIRE(started.ok());
    server = *std::move(started);
    stub = router::v1::Router::NewStub(
        grpc::CreateChannel("127.0.0.1:" + std::to_string(server->port()), grpc::InsecureChannelCredentials()));
  }
  const RoutingData& data() const { return server->data(); }
};

}  // namespace evr::server::testing

#endif  // EVROUTE_TESTS_ROUTER_SERVER_FIXTURE_H_
