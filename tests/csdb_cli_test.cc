// csdb-call, the command-line client the README's examples use, against a loopback server.
#ifdef EVR_CSDB_SERVICE
#include <cstdio>
#include <string>

#include <catch2/catch.hpp>
#include <sys/wait.h>

#include "server/csdb_server.h"

namespace evr::server {
namespace {

struct Result {
  int exit_code;
  std::string out;
};

Result Call(int port, const std::string& args) {
  const std::string cmd = std::string(EVR_CSDB_CALL_BINARY) +
                          " --timeout-s 5 --target 127.0.0.1:" + std::to_string(port) + " " + args + " 2>&1";
  std::FILE* pipe = popen(cmd.c_str(), "r");
  REQUIRE(pipe != nullptr);
  std::string out;
  char buf[4096];
  while (size_t n = std::fread(buf, 1, sizeof buf, pipe)) out.append(buf, n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

TEST_CASE("csdb-call: the README example round trip", "[grpc][cli]") {
  std::vector<csdb::Station> stations(2);
  for (auto& s : stations) s.points.assign(1, csdb::ChargePoint{150});
  csdb::Database db(stations, nullptr);
  REQUIRE(db.Restore().ok());
  auto server = CsdbServer::Start(&db, {"127.0.0.1:0", "tok", "", ""});
  REQUIRE(server.ok());
  const int port = (*server)->port();

  const std::string announce =
      R"('{"vehicle":"car-1","trip":"a","now":1700000000,"stops":[{"index":0,"station":"stations/1","arrival_time":1700000600,"charging_duration":1800}]}')";
  Result r = Call(port, "AnnounceStops " + announce);
  CHECK(r.exit_code == 1);
  CHECK(r.out.find("error 16") != std::string::npos);  // UNAUTHENTICATED without the token
  r = Call(port, "--token tok AnnounceStops " + announce);
  REQUIRE(r.exit_code == 0);
  CHECK(r.out.find(R"("stored":1)") != std::string::npos);
  r = Call(port,
           R"(EstimateWaits '{"now":1700000000,"queries":[{"station":"stations/1","arrival_time":1700001200}]}')");
  REQUIRE(r.exit_code == 0);
  CHECK(r.out.find(R"("wait":1200)") != std::string::npos);
  r = Call(port, R"(EstimateWaits '{"queries":[{"station":"stations/7","arrival_time":1700001200}]}')");
  CHECK(r.exit_code == 1);
  CHECK(r.out.find("error 5") != std::string::npos);  // NOT_FOUND
  CHECK(Call(port, "NoSuchMethod").exit_code == 2);
  CHECK(Call(port, "Ping '{not json'").exit_code == 2);
}

}  // namespace
}  // namespace evr::server
#endif  // EVR_CSDB_SERVICE
