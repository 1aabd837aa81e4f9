// The CSDB over TLS on loopback, with a self-signed certificate made by openssl at test time:
// the path csdb-server takes for --tls-cert/--tls-key (CsdbServer::Start with both files).
#ifdef EVR_CSDB_SERVICE
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <catch2/catch.hpp>
#include <grpcpp/grpcpp.h>
#include <sys/wait.h>
#include <unistd.h>

#include "proto/csdb.grpc.pb.h"
#include "server/csdb_server.h"

namespace evr::server {
namespace {

constexpr char kOpenssl[] = "/usr/bin/openssl";
constexpr double kNow = 1'700'000'000;

// A temporary directory, removed with everything in it.
class TempDir {
 public:
  TempDir() {
    std::string pattern = (std::filesystem::temp_directory_path() / "csdb-tls-XXXXXX").string();
    REQUIRE(mkdtemp(pattern.data()) != nullptr);
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::string File(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A self-signed certificate for localhost and 127.0.0.1, valid for one day.
void MakeCertificate(const TempDir& dir, const std::string& name) {
  const std::string cmd = std::string(kOpenssl) +
                          " req -x509 -newkey rsa:2048 -nodes -days 1 -subj /CN=localhost"
                          " -addext subjectAltName=DNS:localhost,IP:127.0.0.1 -keyout " +
                          dir.File(name + ".key") + " -out " + dir.File(name + ".crt") + " > " +
                          dir.File(name + ".log") + " 2>&1";
  const int status = std::system(cmd.c_str());
  INFO(Slurp(dir.File(name + ".log")));
  REQUIRE(WIFEXITED(status));
  REQUIRE(WEXITSTATUS(status) == 0);
}

std::vector<csdb::Station> Stations() {
  std::vector<csdb::Station> out(1);
  out[0].points.assign(1, csdb::ChargePoint{150});
  return out;
}

std::unique_ptr<grpc::ClientContext> Ctx(const std::string& token = "") {
  auto ctx = std::make_unique<grpc::ClientContext>();
  ctx->set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
  if (!token.empty()) ctx->AddMetadata("authorization", "Bearer " + token);
  return ctx;
}

std::shared_ptr<grpc::Channel> TlsChannel(int port, const std::string& root_pem) {
  grpc::SslCredentialsOptions ssl;
  ssl.pem_root_certs = root_pem;
  return grpc::CreateChannel("127.0.0.1:" + std::to_string(port), grpc::SslCredentials(ssl));
}

TEST_CASE("TLS: a client trusting the server's certificate talks to it, others cannot", "[grpc][tls]") {
  if (access(kOpenssl, X_OK) != 0) {
    WARN("skipped: " << kOpenssl << " is missing, so no test certificate can be made");
    return;
  }
  TempDir dir;
  MakeCertificate(dir, "server");
  MakeCertificate(dir, "stranger");  // the same subject, another key: not the server's
  csdb::Database db(Stations(), nullptr);
  REQUIRE(db.Restore().ok());
  auto started = CsdbServer::Start(&db, {"127.0.0.1:0", "tok", dir.File("server.crt"), dir.File("server.key")});
  REQUIRE(started.ok());
  const int port = (*started)->port();

  {  // trusted: a write (with the token, which TLS now protects) and a read
    auto stub = csdbpb::Csdb::NewStub(TlsChannel(port, Slurp(dir.File("server.crt"))));
    csdbpb::AnnounceStopsRequest announce;
    announce.set_vehicle("car");
    announce.set_trip("a");
    announce.set_now(kNow);
    auto* stop = announce.add_stops();
    stop->set_station("stations/0");
    stop->set_arrival_time(kNow + 600);
    stop->set_charging_duration(1800);
    csdbpb::AnnounceStopsResponse announced;
    const grpc::Status s = stub->AnnounceStops(Ctx("tok").get(), announce, &announced);
    INFO(s.error_message());
    REQUIRE(s.ok());
    CHECK(announced.stored() == 1);
    csdbpb::EstimateWaitsRequest req;
    req.set_now(kNow);
    auto* q = req.add_queries();
    q->set_station("stations/0");
    q->set_arrival_time(kNow + 1200);
    csdbpb::EstimateWaitsResponse resp;
    REQUIRE(stub->EstimateWaits(Ctx().get(), req, &resp).ok());
    REQUIRE(resp.estimates_size() == 1);
    CHECK(resp.estimates(0).wait() == Approx(1200));
  }
  {  // plaintext against a TLS port
    auto stub = csdbpb::Csdb::NewStub(
        grpc::CreateChannel("127.0.0.1:" + std::to_string(port), grpc::InsecureChannelCredentials()));
    csdbpb::PingResponse resp;
    CHECK(stub->Ping(Ctx().get(), {}, &resp).error_code() == grpc::StatusCode::UNAVAILABLE);
  }
  {  // TLS, but trusting another certificate
    auto stub = csdbpb::Csdb::NewStub(TlsChannel(port, Slurp(dir.File("stranger.crt"))));
    csdbpb::PingResponse resp;
    CHECK(stub->Ping(Ctx().get(), {}, &resp).error_code() == grpc::StatusCode::UNAVAILABLE);
  }
  (*started)->Shutdown(std::chrono::milliseconds(500));
}

TEST_CASE("TLS: bad certificate or key files are refused at start with a message", "[grpc][tls]") {
  if (access(kOpenssl, X_OK) != 0) {
    WARN("skipped: " << kOpenssl << " is missing, so no test certificate can be made");
    return;
  }
  TempDir dir;
  MakeCertificate(dir, "server");
  MakeCertificate(dir, "stranger");
  csdb::Database db(Stations(), nullptr);
  REQUIRE(db.Restore().ok());
  const auto start = [&](const std::string& cert, const std::string& key) {
    return CsdbServer::Start(&db, {"127.0.0.1:0", "", cert, key}).status();
  };
  absl::Status s = start(dir.File("server.crt"), "");
  CHECK(s.code() == absl::StatusCode::kInvalidArgument);
  s = start(dir.File("server.crt"), dir.File("missing.key"));
  CHECK(s.code() == absl::StatusCode::kNotFound);
  CHECK(std::string(s.message()).find("missing.key") != std::string::npos);
  // The files swapped, and a key that does not belong to the certificate.
  s = start(dir.File("server.key"), dir.File("server.crt"));
  CHECK(s.code() == absl::StatusCode::kInvalidArgument);
  CHECK(std::string(s.message()).find("server.key") != std::string::npos);
  s = start(dir.File("server.crt"), dir.File("stranger.key"));
  CHECK_FALSE(s.ok());
  CHECK(std::string(s.message()).find("TLS") != std::string::npos);
}

}  // namespace
}  // namespace evr::server
#endif  // EVR_CSDB_SERVICE
