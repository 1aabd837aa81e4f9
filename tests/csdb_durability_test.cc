// Durability: csdb-server is killed with SIGKILL while clients write; after a restart every
// acknowledged write is there and the estimates are the same.
#ifdef EVR_CSDB_SERVICE
#include <atomic>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <thread>

#include <catch2/catch.hpp>
#include <fcntl.h>
#include <grpcpp/grpcpp.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include "csdb/database.h"
#include "proto/csdb.grpc.pb.h"

extern char** environ;

namespace evr::server {
namespace {

namespace fs = std::filesystem;
namespace csdbpb = ::evr::csdb::v1;

constexpr double kNow = 1'700'000'000;
constexpr uint32_t kStations = 5;
constexpr uint32_t kPoints = 2;

struct Paths {
  fs::path dir = fs::temp_directory_path() / ("evr_csdb_kill_" + std::to_string(getpid()));
  std::string store = (dir / "csdb.db").string();
  std::string stations = (dir / "stations.csv").string();
  std::string log = (dir / "server.log").string();
  Paths() {
    fs::remove_all(dir);
    fs::create_directories(dir);
    std::ofstream csv(stations);
    csv << "id,name,lat,lon,points,kw\n";
    for (uint32_t i = 0; i < kStations; ++i)
      csv << "s" << i << ",Station " << i << ",49." << i << ",8.5," << kPoints << ",150\n";
  }
  ~Paths() { fs::remove_all(dir); }
};

class ServerProcess {
 public:
  explicit ServerProcess(const Paths& paths) {
    const std::string port_file = (paths.dir / ("port" + std::to_string(++starts_))).string();
    std::vector<std::string> args = {
        EVR_CSDB_SERVER_BINARY, "--listen",    "127.0.0.1:0", "--store",   paths.store, "--stations",
        paths.stations,         "--port-file", port_file,     "--drain-s", "1"};
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 2, paths.log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    REQUIRE(posix_spawn(&pid_, argv[0], &actions, nullptr, argv.data(), environ) == 0);
    posix_spawn_file_actions_destroy(&actions);
    for (int i = 0; i < 200 && !fs::exists(port_file); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    REQUIRE(fs::exists(port_file));
    int port = 0;
    std::ifstream(port_file) >> port;
    REQUIRE(port > 0);
    stub_ = csdbpb::Csdb::NewStub(
        grpc::CreateChannel("127.0.0.1:" + std::to_string(port), grpc::InsecureChannelCredentials()));
  }
  ~ServerProcess() {
    if (pid_ > 0) Stop(SIGKILL);
  }
  csdbpb::Csdb::Stub& stub() { return *stub_; }
  // Returns the exit status as waitpid reports it.
  int Stop(int signal) {
    kill(pid_, signal);
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
    return status;
  }

 private:
  static inline int starts_ = 0;
  pid_t pid_ = -1;
  std::unique_ptr<csdbpb::Csdb::Stub> stub_;
};

std::unique_ptr<grpc::ClientContext> Ctx() {
  auto ctx = std::make_unique<grpc::ClientContext>();
  ctx->set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(5));
  return ctx;
}

struct Write {
  std::string vehicle;
  uint32_t station;
  double arrival, duration;
};

Write Planned(int thread, int i) {
  // Arrivals distinct across all writes, so that the order of equal arrivals plays no part.
  return {"v" + std::to_string(thread) + "-" + std::to_string(i), static_cast<uint32_t>(thread + i) % kStations,
          kNow + 60 + thread * 1000.0 + i * 1.5, 600 + (i % 7) * 120.0};
}

csdbpb::AnnounceStopsRequest Request(const Write& w) {
  csdbpb::AnnounceStopsRequest req;
  req.set_vehicle(w.vehicle);
  req.set_trip("t");
  req.set_now(kNow);
  auto* s = req.add_stops();
  s->set_station("stations/" + std::to_string(w.station));
  s->set_arrival_time(w.arrival);
  s->set_charging_duration(w.duration);
  return req;
}

std::vector<double> Estimates(csdbpb::Csdb::Stub& stub) {
  csdbpb::EstimateWaitsRequest req;
  req.set_now(kNow);
  for (uint32_t s = 0; s < kStations; ++s) {
    for (double t = kNow; t < kNow + 3 * 3600; t += 97) {
      auto* q = req.add_queries();
      q->set_station("stations/" + std::to_string(s));
      q->set_arrival_time(t);
    }
  }
  csdbpb::EstimateWaitsResponse resp;
  REQUIRE(stub.EstimateWaits(Ctx().get(), req, &resp).ok());
  std::vector<double> out;
  for (const auto& e : resp.estimates()) out.push_back(e.charge_start_time());
  return out;
}

TEST_CASE("Durability: SIGKILL during writes loses no acknowledged write", "[durability]") {
  Paths paths;
  constexpr int kThreads = 8, kPerThread = 400;
  std::vector<Write> acked;
  std::mutex acked_mu;
  {
    ServerProcess server(paths);
    std::atomic<int> count{0}, finished{0};
    std::vector<std::thread> writers;
    for (int t = 0; t < kThreads; ++t) {
      writers.emplace_back([&, t] {
        for (int i = 0; i < kPerThread; ++i) {
          const Write w = Planned(t, i);
          csdbpb::AnnounceStopsResponse resp;
          if (!server.stub().AnnounceStops(Ctx().get(), Request(w), &resp).ok()) break;  // server gone
          std::lock_guard<std::mutex> lock(acked_mu);
          acked.push_back(w);
          ++count;
        }
        ++finished;
      });
    }
    // Until 300 writes are in, or every writer stopped (a server that died early: the checks
    // below then fail, rather than this loop waiting for ever).
    while (count < 300 && finished < kThreads) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    const int status = server.Stop(SIGKILL);  // writes are in flight here
    for (auto& w : writers) w.join();
    CHECK(WIFSIGNALED(status));
  }
  INFO(acked.size() << " writes acknowledged before the kill");
  REQUIRE(acked.size() >= 300);
  REQUIRE(acked.size() < static_cast<size_t>(kThreads * kPerThread));  // the kill did interrupt the writers

  std::vector<double> first;
  {
    ServerProcess server(paths);
    for (const Write& w : acked) {
      csdbpb::ListVehicleStopsRequest req;
      req.set_vehicle(w.vehicle);
      csdbpb::ListVehicleStopsResponse resp;
      REQUIRE(server.stub().ListVehicleStops(Ctx().get(), req, &resp).ok());
      REQUIRE(resp.stops_size() == 1);
      CHECK(resp.stops(0).stop().arrival_time() == w.arrival);
      CHECK(resp.stops(0).stop().charging_duration() == w.duration);
      CHECK(resp.stops(0).stop().station() == "stations/" + std::to_string(w.station));
    }
    // The restored estimates equal those of a fresh in-process CSDB fed with every stop the
    // server has (the acknowledged ones and any that were in flight and made it).
    std::vector<csdb::Station> stations(kStations);
    for (auto& s : stations) s.points.assign(kPoints, csdb::ChargePoint{150});
    csdb::Database reference(stations, nullptr);
    REQUIRE(reference.Restore().ok());
    for (int t = 0; t < kThreads; ++t) {
      for (int i = 0; i < kPerThread; ++i) {
        const Write w = Planned(t, i);
        csdbpb::ListVehicleStopsRequest req;
        req.set_vehicle(w.vehicle);
        csdbpb::ListVehicleStopsResponse resp;
        REQUIRE(server.stub().ListVehicleStops(Ctx().get(), req, &resp).ok());
        if (resp.stops_size() == 0) continue;
        const std::vector<csdb::StopSpec> spec = {{0, csdb::StationId(w.station),
                                                   static_cast<csdb::TimeMs>(w.arrival * 1000),
                                                   static_cast<csdb::DurationMs>(w.duration * 1000)}};
        csdb::AnnounceResult r;
        REQUIRE(reference
                    .AnnounceStops(csdb::kDefaultScenario, w.vehicle, "t", spec, false,
                                   static_cast<csdb::TimeMs>(kNow * 1000), &r)
                    .ok());
      }
    }
    first = Estimates(server.stub());
    std::vector<csdb::EstimateQuery> queries;
    for (uint32_t s = 0; s < kStations; ++s) {
      for (double t = kNow; t < kNow + 3 * 3600; t += 97)
        queries.push_back({csdb::StationId(s), static_cast<csdb::TimeMs>(t * 1000)});
    }
    std::vector<csdb::Estimate> expected;
    REQUIRE(
        reference
            .EstimateWaits(csdb::kDefaultScenario, queries, false, static_cast<csdb::TimeMs>(kNow * 1000), &expected)
            .ok());
    REQUIRE(expected.size() == first.size());
    int differ = 0, waits = 0;
    for (size_t i = 0; i < first.size(); ++i) {
      if (csdb::ToSeconds(expected[i].start) != first[i]) ++differ;
      if (expected[i].wait > 0) ++waits;
    }
    CHECK(differ == 0);
    CHECK(waits > 0);
    server.Stop(SIGKILL);
  }
  {
    ServerProcess server(paths);
    CHECK(Estimates(server.stub()) == first);
    const int status = server.Stop(SIGTERM);  // clean shutdown
    CHECK(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 0);
  }
}

}  // namespace
}  // namespace evr::server
#endif  // EVR_CSDB_SERVICE
