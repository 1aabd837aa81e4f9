// The CSDB's bound on calls in progress (#20 item 5, csdb-server --max-queue): writes the store
// has not yet made durable hold their places, a call beyond the bound is RESOURCE_EXHAUSTED at
// once, and once the store catches up the same call is answered; without the bound it waits.
#ifdef EVR_CSDB_SERVICE
#include <atomic>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

#include <catch2/catch.hpp>
#include <grpcpp/grpcpp.h>

#include "proto/csdb.grpc.pb.h"
#include "server/csdb_server.h"

namespace evr::server {
namespace {

constexpr double kNow = 1'700'000'000;

// A store that, once told to Hold, makes nothing durable until Release: each write stays in
// progress meanwhile.
class HeldStore final : public csdb::Store {
 public:
  absl::StatusOr<Contents> Load() override { return Contents{}; }
  uint64_t Submit(std::vector<csdb::Mutation>) override { return ++tickets_; }
  void WhenDurable(uint64_t, std::function<void(absl::Status)> done) override {
    {
      std::lock_guard<std::mutex> lock(mu_);
      if (holding_) {
        held_.push_back(std::move(done));
        cv_.notify_all();
        return;
      }
    }
    done(absl::OkStatus());  // before Hold (the default scenario Restore writes)
  }
  void Hold() {
    std::lock_guard<std::mutex> lock(mu_);
    holding_ = true;
  }
  absl::Status Close() override { return absl::OkStatus(); }

  // Waits until `n` writes are held (false after 10 s).
  bool WaitHeld(size_t n) {
    std::unique_lock<std::mutex> lock(mu_);
    return cv_.wait_for(lock, std::chrono::seconds(10), [&] { return held_.size() >= n; });
  }
  // Makes every held write durable; their callbacks (and the places they hold) are gone on return.
  void Release() {
    std::vector<std::function<void(absl::Status)>> done;
    {
      std::lock_guard<std::mutex> lock(mu_);
      done.swap(held_);
    }
    for (auto& d : done) d(absl::OkStatus());
  }

 private:
  std::atomic<uint64_t> tickets_{0};
  std::mutex mu_;
  std::condition_variable cv_;
  bool holding_ = false;
  std::vector<std::function<void(absl::Status)>> held_;
};

struct Server {
  HeldStore store;
  csdb::Database db;
  std::unique_ptr<CsdbServer> server;
  std::unique_ptr<csdbpb::Csdb::Stub> stub;

  explicit Server(int max_queue) : db(Stations(), &store) {
    REQUIRE(db.Restore().ok());
    store.Hold();
    CsdbServerOptions options;
    options.listen = "127.0.0.1:0";
    options.max_queue = max_queue;
    auto started = CsdbServer::Start(&db, options);
    REQUIRE(started.ok());
    server = *std::move(started);
    stub = csdbpb::Csdb::NewStub(
        grpc::CreateChannel("127.0.0.1:" + std::to_string(server->port()), grpc::InsecureChannelCredentials()));
  }
  ~Server() { store.Release(); }

  static std::vector<csdb::Station> Stations() {
    std::vector<csdb::Station> out(2);
    for (csdb::Station& s : out) s.points.assign(2, csdb::ChargePoint{150});
    return out;
  }
  static void Deadline(grpc::ClientContext* ctx) {
    ctx->set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(20));
  }
  grpc::Status Announce(const std::string& vehicle) {
    csdbpb::AnnounceStopsRequest req;
    req.set_vehicle(vehicle);
    req.set_trip("trip");
    req.set_now(kNow);
    auto* stop = req.add_stops();
    stop->set_station("stations/0");
    stop->set_arrival_time(kNow + 600);
    stop->set_charging_duration(1200);
    grpc::ClientContext ctx;
    Deadline(&ctx);
    csdbpb::AnnounceStopsResponse resp;
    return stub->AnnounceStops(&ctx, req, &resp);
  }
  grpc::Status GetStation() {
    csdbpb::GetStationRequest req;
    req.set_name("stations/1");
    req.set_now(kNow);
    grpc::ClientContext ctx;
    Deadline(&ctx);
    csdbpb::Station resp;
    return stub->GetStation(&ctx, req, &resp);
  }
};

// Two writes held by the store, each in a thread of its own; joined by the caller.
std::vector<std::thread> HoldTwoWrites(Server& s, std::vector<grpc::Status>* statuses) {
  statuses->assign(2, grpc::Status());
  std::vector<std::thread> writers;
  for (size_t i = 0; i < 2; ++i) {
    writers.emplace_back([&s, statuses, i] { (*statuses)[i] = s.Announce("car" + std::to_string(i)); });
  }
  REQUIRE(s.store.WaitHeld(2));
  return writers;
}

TEST_CASE("CSDB overload: beyond --max-queue calls in progress, RESOURCE_EXHAUSTED at once", "[grpc][overload]") {
  Server s(2);
  std::vector<grpc::Status> writes;
  std::vector<std::thread> writers = HoldTwoWrites(s, &writes);
  const grpc::Status refused = s.GetStation();
  CHECK(refused.error_code() == grpc::StatusCode::RESOURCE_EXHAUSTED);
  CHECK(refused.error_message().find("--max-queue") != std::string::npos);
  CHECK(s.Announce("car9").error_code() == grpc::StatusCode::RESOURCE_EXHAUSTED);
  CHECK(s.server->rejected_calls() == 2);
  s.store.Release();
  for (std::thread& t : writers) t.join();
  CHECK(writes[0].ok());
  CHECK(writes[1].ok());
  // The places are back: the same read is answered.
  CHECK(s.GetStation().ok());
  CHECK(s.server->rejected_calls() == 2);
}

TEST_CASE("CSDB overload: --max-queue 0 refuses nothing", "[grpc][overload]") {
  Server s(0);
  std::vector<grpc::Status> writes;
  std::vector<std::thread> writers = HoldTwoWrites(s, &writes);
  CHECK(s.GetStation().ok());
  s.store.Release();
  for (std::thread& t : writers) t.join();
  CHECK(writes[0].ok());
  CHECK(s.server->rejected_calls() == 0);
}

}  // namespace
}  // namespace evr::server
#endif  // EVR_CSDB_SERVICE
