// libFuzzer target: JSON request bodies as the HTTP API takes them (ParseJsonBody), then the call
// itself on in-process servers over the data set $EVR_FUZZ_DATASET: a router (its CSDB the one
// here) and a CSDB with that data set's stations. The first byte picks the request type; the
// rest is the body. Every answer must be a status, never a crash or a hang.
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <string>

#include <grpcpp/grpcpp.h>

#include "proto/csdb.grpc.pb.h"
#include "proto/router.grpc.pb.h"
#include "server/csdb_server.h"
#include "server/csdb_stations.h"
#include "server/http_server.h"
#include "server/router_server.h"
#include "tests/fuzz/fuzz_util.h"

namespace {

namespace csdbpb = ::evr::csdb::v1;
namespace routerpb = ::evr::router::v1;

struct Servers {
  std::unique_ptr<evr::csdb::Database> db;
  std::unique_ptr<evr::server::CsdbServer> csdb;
  std::unique_ptr<evr::server::RouterServer> router;
  std::unique_ptr<csdbpb::Csdb::Stub> csdb_stub;
  std::unique_ptr<routerpb::Router::Stub> router_stub;
};

// Started once; without $EVR_FUZZ_DATASET only the parsing is fuzzed.
Servers* StartServers() {
  const char* path = std::getenv("EVR_FUZZ_DATASET");
  if (path == nullptr) return nullptr;
  auto* s = new Servers;  // lives as long as the process
  absl::StatusOr<std::vector<evr::csdb::Station>> stations = evr::server::LoadStationsFromDataSet(path);
  if (!stations.ok()) std::abort();
  s->db = std::make_unique<evr::csdb::Database>(*std::move(stations), nullptr);
  if (!s->db->Restore().ok()) std::abort();
  auto csdb = evr::server::CsdbServer::Start(s->db.get(), {"127.0.0.1:0", "", "", ""});
  if (!csdb.ok()) std::abort();
  s->csdb = *std::move(csdb);
  evr::server::RouterServerOptions options;
  options.dataset = path;
  options.listen = "127.0.0.1:0";
  options.csdb = "127.0.0.1:" + std::to_string(s->csdb->port());
  options.threads = 1;
  auto router = evr::server::RouterServer::Start(options);
  if (!router.ok()) std::abort();
  s->router = *std::move(router);
  s->csdb_stub = csdbpb::Csdb::NewStub(s->csdb->InProcessChannel());
  s->router_stub = routerpb::Router::NewStub(s->router->InProcessChannel());
  return s;
}

void SetDeadline(grpc::ClientContext* ctx) {
  ctx->set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(20));
}

// Parses `body` as a Request and, with servers, makes the call.
template <typename Request, typename Response, typename Stub, typename Call>
void ParseAndCall(const std::string& body, Stub* stub, Call call) {
  Request req;
  if (!evr::server::ParseJsonBody(body, &req).ok() || stub == nullptr) return;
  grpc::ClientContext ctx;
  SetDeadline(&ctx);
  Response resp;
  (void)(stub->*call)(&ctx, req, &resp);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static Servers* servers = StartServers();
  if (size == 0) return 0;
  const std::string body(evr::fuzz::Text(data + 1, size - 1));
  routerpb::Router::Stub* router = servers != nullptr ? servers->router_stub.get() : nullptr;
  csdbpb::Csdb::Stub* csdb = servers != nullptr ? servers->csdb_stub.get() : nullptr;
  switch (data[0] % 6) {
    case 0:
      ParseAndCall<routerpb::PlanChargingRouteRequest, routerpb::PlanChargingRouteResponse>(
          body, router, &routerpb::Router::Stub::PlanChargingRoute);
      break;
    case 1:
      ParseAndCall<routerpb::ComputeParetoRoutesRequest, routerpb::ComputeParetoRoutesResponse>(
          body, router, &routerpb::Router::Stub::ComputeParetoRoutes);
      break;
    case 2:
      ParseAndCall<csdbpb::EstimateWaitsRequest, csdbpb::EstimateWaitsResponse>(body, csdb,
                                                                                &csdbpb::Csdb::Stub::EstimateWaits);
      break;
    case 3:
      ParseAndCall<csdbpb::AnnounceStopsRequest, csdbpb::AnnounceStopsResponse>(body, csdb,
                                                                                &csdbpb::Csdb::Stub::AnnounceStops);
      break;
    case 4:
      ParseAndCall<csdbpb::GetStationRequest, csdbpb::Station>(body, csdb, &csdbpb::Csdb::Stub::GetStation);
      break;
    default:
      ParseAndCall<csdbpb::EstimateWaitProfilesRequest, csdbpb::EstimateWaitProfilesResponse>(
          body, csdb, &csdbpb::Csdb::Stub::EstimateWaitProfiles);
      break;
  }
  return 0;
}
