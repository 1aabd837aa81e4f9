#ifndef EVROUTE_TESTS_CSDB_SERVER_FIXTURE_H_
#define EVROUTE_TESTS_CSDB_SERVER_FIXTURE_H_

// A real CsdbServer in process on a loopback port, over a data set's stations, for the router
// server's tests that need waits from a CSDB.
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <catch2/catch.hpp>
#include <grpcpp/grpcpp.h>

#include "csdb/database.h"
#include "proto/csdb.grpc.pb.h"
#include "server/csdb_oracle.h"
#include "server/csdb_server.h"
#include "server/csdb_stations.h"

namespace evr::testing {

struct InProcessCsdb {
  std::unique_ptr<csdb::Database> db;
  std::unique_ptr<evr::server::CsdbServer> server;
  std::unique_ptr<csdb::v1::Csdb::Stub> stub;
  std::string address;

  explicit InProcessCsdb(const std::string& dataset) {
    absl::StatusOr<std::vector<csdb::Station>> stations = evr::server::LoadStationsFromDataSet(dataset);
    REQUIRE(stations.ok());
    db = std::make_unique<csdb::Database>(*std::move(stations), nullptr);
    REQUIRE(db->Restore().ok());
    auto started = evr::server::CsdbServer::Start(db.get(), {"127.0.0.1:0", "", "", ""});
    REQUIRE(started.ok());
    server = *std::move(started);
    address = "127.0.0.1:" + std::to_string(server->port());
    // As the router server's channels: wait profiles may exceed gRPC's default 4 MB.
    grpc::ChannelArguments args;
    args.SetMaxReceiveMessageSize(evr::server::CsdbChannels::kMaxReceiveBytes);
    stub = csdb::v1::Csdb::NewStub(grpc::CreateCustomChannel(address, grpc::InsecureChannelCredentials(), args));
  }
};

}  // namespace evr::testing

#endif  // EVROUTE_TESTS_CSDB_SERVER_FIXTURE_H_
