// evr-bench csdb: waiting-time estimates in process and over gRPC on loopback, announce
// throughput in memory and durable (SQLite, group commit).
#include <atomic>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <optional>
#include <random>
#include <thread>

#include <grpcpp/grpcpp.h>

#include "csdb/database.h"
#include "csdb/plugs.h"
#include "csdb/sqlite_store.h"
#include "proto/csdb.grpc.pb.h"
#include "router/tools/flags.h"
#include "server/csdb_server.h"
#include "tests/bench/bench.h"

namespace evr::bench {
namespace {

namespace csdbpb = ::evr::csdb::v1;
using csdb::kMsPerMinute;
using csdb::TimeMs;

constexpr TimeMs kNowMs = 1'700'000'000'000;

std::vector<csdb::Station> MakeStations(uint32_t count) {
  std::vector<csdb::Station> out(count);
  std::mt19937 rng(1);
  for (auto& s : out) s.points.assign(1 + rng() % 6, csdb::ChargePoint{150});
  return out;
}

// `stops` planned stops spread over the stations within 12 hours, plus statistics everywhere.
void Fill(csdb::Database* db, uint32_t stations, int stops) {
  std::mt19937_64 rng(2);
  for (int i = 0; i < stops; ++i) {
    const std::vector<csdb::StopSpec> spec = {{0, csdb::StationId(static_cast<uint32_t>(rng() % stations)),
                                               kNowMs + static_cast<TimeMs>(rng() % (12 * 3'600'000)) + 1,
                                               static_cast<TimeMs>(15 + rng() % 45) * kMsPerMinute}};
    csdb::AnnounceResult r;
    (void)db->AnnounceStops(csdb::kDefaultScenario, "v" + std::to_string(i), "t", spec, false, kNowMs, &r);
  }
  // 20 % utilization at every station and hour.
  std::string csv(csdb::kStatisticsCsvHeader);
  for (uint32_t s = 0; s < stations; ++s) {
    for (int h = 0; h < 24; ++h) csv += std::to_string(s) + ",*," + std::to_string(h) + ",0.2\n";
  }
  size_t rows = 0;
  (void)db->ImportStatistics(csdb::kDefaultScenario, csv, kNowMs, &rows);
}

std::vector<csdb::EstimateQuery> RandomQueries(uint32_t stations, size_t n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<csdb::EstimateQuery> q(n);
  for (auto& e : q)
    e = {csdb::StationId(static_cast<uint32_t>(rng() % stations)),
         kNowMs + static_cast<TimeMs>(rng() % (12 * 3'600'000))};
  return q;
}

// `suffix` non-empty: a variant, only the estimate rates are printed (with the suffix).
void InProcess(uint32_t stations, int stops, double seconds, const std::string& suffix = "") {
  csdb::Database db(MakeStations(stations), nullptr);
  (void)db.Restore();
  Stopwatch fill;
  Fill(&db, stations, stops);
  if (suffix.empty()) Figure("in-process announces per second", stops / fill.Seconds(), "1/s");
  const std::vector<csdb::EstimateQuery> queries = RandomQueries(stations, 1000, 3);
  std::vector<csdb::Estimate> out;
  for (bool stats : {false, true}) {
    (void)db.EstimateWaits(csdb::kDefaultScenario, queries, stats, kNowMs, &out);  // warm: statistical stops
    Stopwatch watch;
    size_t done = 0;
    while (watch.Seconds() < seconds) {
      for (int i = 0; i < 100; ++i) (void)db.EstimateWaits(csdb::kDefaultScenario, queries, stats, kNowMs, &out);
      done += 100 * queries.size();
    }
    const double rate = static_cast<double>(done) / watch.Seconds();
    Figure("estimates per second per core" + std::string(stats ? " (with statistics)" : "") + suffix, rate, "1/s");
  }
  if (!suffix.empty()) return;
  size_t wait_nonzero = 0;
  (void)db.EstimateWaits(csdb::kDefaultScenario, queries, true, kNowMs, &out);
  for (const auto& e : out) wait_nonzero += e.wait > 0;
  Figure("planned stops", stops, "");
  Figure("stations", stations, "");
  Figure("queries that wait (with statistics)",
         100.0 * static_cast<double>(wait_nonzero) / static_cast<double>(out.size()), "%");
}

// Plugs (issue #18): stations of CCS points and one CHAdeMO point, a fifth of the stops announced
// by CHAdeMO cars; estimate rates for a car taking every point (the Timeline where no CHAdeMO
// stop restricts a station, the per-point simulation elsewhere), a CHAdeMO car and a CCS car.
void InProcessPlugs(uint32_t stations, int stops, double seconds) {
  constexpr csdb::Connectors kCcs = 2, kChademo = 4;
  std::vector<csdb::Station> table(stations);
  std::mt19937 rng(1);
  for (auto& s : table)
    s.points = csdb::PointsOfGroups({{kCcs, 150, 1 + static_cast<uint32_t>(rng() % 5)}, {kChademo, 50, 1}});
  csdb::Database db(std::move(table), nullptr);
  (void)db.Restore();
  std::mt19937_64 r(2);
  for (int i = 0; i < stops; ++i) {
    const std::vector<csdb::StopSpec> spec = {{0, csdb::StationId(static_cast<uint32_t>(r() % stations)),
                                               kNowMs + static_cast<TimeMs>(r() % (12 * 3'600'000)) + 1,
                                               static_cast<TimeMs>(15 + r() % 45) * kMsPerMinute,
                                               i % 5 == 0 ? kChademo : csdb::kAnyConnectors}};
    csdb::AnnounceResult result;
    (void)db.AnnounceStops(csdb::kDefaultScenario, "v" + std::to_string(i), "t", spec, false, kNowMs, &result);
  }
  for (const auto& [car, name] :
       {std::pair<csdb::Connectors, const char*>{csdb::kAnyConnectors, "any"}, {kChademo, "CHAdeMO"}, {kCcs, "CCS"}}) {
    std::vector<csdb::EstimateQuery> queries = RandomQueries(stations, 1000, 3);
    for (auto& q : queries) q.connectors = car;
    std::vector<csdb::Estimate> out;
    Stopwatch watch;
    size_t done = 0;
    while (watch.Seconds() < seconds) {
      for (int i = 0; i < 10; ++i) (void)db.EstimateWaits(csdb::kDefaultScenario, queries, false, kNowMs, &out);
      done += 10 * queries.size();
    }
    Figure(std::string("estimates per second per core (plugs, a car taking ") + name + ")",
           static_cast<double>(done) / watch.Seconds(), "1/s");
  }
  // What the router asks per plan: every station's profile for 12 h, with 20 % statistics.
  std::string csv(csdb::kStatisticsCsvHeader);
  for (uint32_t st = 0; st < stations; ++st) {
    for (int h = 0; h < 24; ++h) csv += std::to_string(st) + ",*," + std::to_string(h) + ",0.2\n";
  }
  size_t rows = 0;
  (void)db.ImportStatistics(csdb::kDefaultScenario, csv, kNowMs, &rows);
  for (const auto& [car, name] :
       {std::pair<csdb::Connectors, const char*>{csdb::kAnyConnectors, "any"}, {kChademo, "CHAdeMO"}}) {
    std::vector<csdb::WaitProfile> profiles;
    (void)db.EstimateWaitProfiles(csdb::kDefaultScenario, {}, true, kNowMs, kNowMs + 12 * 3'600'000, &profiles, car);
    Stopwatch watch;
    int calls = 0;
    while (watch.Seconds() < seconds) {
      (void)db.EstimateWaitProfiles(csdb::kDefaultScenario, {}, true, kNowMs, kNowMs + 12 * 3'600'000, &profiles, car);
      ++calls;
    }
    Figure(std::string("ms per all-station 12 h profile call with statistics (plugs, a car taking ") + name + ")",
           1000.0 * watch.Seconds() / calls, "ms");
  }
}

// A closed loop of `in_flight` callback calls for `seconds`; returns calls/s and fills latencies (ms).
template <typename Issue>
double Loop(int in_flight, double seconds, Issue issue, std::vector<double>* latencies_ms) {
  std::mutex mu;
  std::condition_variable cv;
  int active = in_flight;
  std::atomic<long> calls{0};
  std::atomic<bool> failed{false};
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  std::vector<std::vector<double>> per_slot(static_cast<size_t>(in_flight));
  std::function<void(int)> next = [&](int slot) {
    if (std::chrono::steady_clock::now() >= end || failed) {
      std::lock_guard<std::mutex> lock(mu);
      if (--active == 0) cv.notify_all();
      return;
    }
    const auto start = std::chrono::steady_clock::now();
    issue([&, slot, start](const grpc::Status& s) {
      if (!s.ok()) {
        std::fprintf(stderr, "call failed: %s\n", s.error_message().c_str());
        failed = true;
      }
      per_slot[static_cast<size_t>(slot)].push_back(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
      ++calls;
      next(slot);
    });
  };
  Stopwatch watch;
  for (int i = 0; i < in_flight; ++i) next(i);
  std::unique_lock<std::mutex> lock(mu);
  cv.wait(lock, [&] { return active == 0; });
  const double elapsed = watch.Seconds();
  for (auto& v : per_slot) latencies_ms->insert(latencies_ms->end(), v.begin(), v.end());
  return static_cast<double>(calls) / elapsed;
}

struct Call {
  grpc::ClientContext ctx;
};

void Grpc(uint32_t stations, int stops, double seconds, const std::string& store_path) {
  std::unique_ptr<csdb::SqliteStore> store;
  if (!store_path.empty()) {
    for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(store_path + suffix);
    store = *csdb::SqliteStore::Open(store_path);
  }
  csdb::Database db(MakeStations(stations), store.get());
  (void)db.Restore();
  if (store_path.empty()) Fill(&db, stations, stops);
  auto server = *server::CsdbServer::Start(&db, {"127.0.0.1:0", "", "", ""});
  auto channel = grpc::CreateChannel("127.0.0.1:" + std::to_string(server->port()), grpc::InsecureChannelCredentials());
  auto stub = csdbpb::Csdb::NewStub(channel);
  std::atomic<uint64_t> seq{0};
  std::mt19937_64 rng(5);
  std::mutex rng_mu;

  auto ping = [&](std::function<void(const grpc::Status&)> done) {
    auto* c = new Call;
    auto* req = new csdbpb::PingRequest;
    auto* resp = new csdbpb::PingResponse;
    stub->async()->Ping(&c->ctx, req, resp, [c, req, resp, done](grpc::Status s) {
      delete c;
      delete req;
      delete resp;
      done(s);
    });
  };
  auto estimate = [&](std::function<void(const grpc::Status&)> done) {
    auto* c = new Call;
    auto* req = new csdbpb::EstimateWaitsRequest;
    auto* resp = new csdbpb::EstimateWaitsResponse;
    req->set_now(csdb::ToSeconds(kNowMs));
    auto* q = req->add_queries();
    {
      std::lock_guard<std::mutex> lock(rng_mu);
      q->set_station("stations/" + std::to_string(rng() % stations));
      q->set_arrival_time(csdb::ToSeconds(kNowMs + static_cast<TimeMs>(rng() % (12 * 3'600'000))));
    }
    stub->async()->EstimateWaits(&c->ctx, req, resp, [c, req, resp, done](grpc::Status s) {
      delete c;
      delete req;
      delete resp;
      done(s);
    });
  };
  auto announce = [&](std::function<void(const grpc::Status&)> done) {
    auto* c = new Call;
    auto* req = new csdbpb::AnnounceStopsRequest;
    auto* resp = new csdbpb::AnnounceStopsResponse;
    const uint64_t i = seq++;
    req->set_now(csdb::ToSeconds(kNowMs));
    req->set_vehicle("bench" + std::to_string(i));
    req->set_trip("t");
    auto* s = req->add_stops();
    s->set_station("stations/" + std::to_string(i % stations));
    s->set_arrival_time(csdb::ToSeconds(kNowMs + 60'000 + static_cast<TimeMs>(i % 36'000'000)));
    s->set_charging_duration(1800);
    stub->async()->AnnounceStops(&c->ctx, req, resp, [c, req, resp, done](grpc::Status st) {
      delete c;
      delete req;
      delete resp;
      done(st);
    });
  };

  const std::string prefix = store_path.empty() ? "grpc " : "grpc durable ";
  double echo16 = 0, estimate16 = 0, announce16 = 0;
  for (int in_flight : {1, 16}) {
    const std::string suffix = " (" + std::to_string(in_flight) + " in flight)";
    std::vector<double> lat;
    if (store_path.empty()) {
      const double echo = Loop(in_flight, seconds, ping, &lat);
      Figure("grpc echo calls per second" + suffix, echo, "1/s");
      Figure("grpc echo p50 latency" + suffix, Percentile(lat, 50), "ms");
      Figure("grpc echo p99 latency" + suffix, Percentile(lat, 99), "ms");
      lat.clear();
      const double est = Loop(in_flight, seconds, estimate, &lat);
      Figure("grpc estimate calls per second" + suffix, est, "1/s");
      Figure("grpc estimate p50 latency" + suffix, Percentile(lat, 50), "ms");
      Figure("grpc estimate p99 latency" + suffix, Percentile(lat, 99), "ms");
      if (in_flight == 16) {
        echo16 = echo;
        estimate16 = est;
      }
      lat.clear();
    }
    const double ann = Loop(in_flight, seconds, announce, &lat);
    if (in_flight == 16) announce16 = ann;
    Figure(prefix + "announce calls per second" + suffix, ann, "1/s");
    Figure(prefix + "announce p50 latency" + suffix, Percentile(lat, 50), "ms");
    Figure(prefix + "announce p99 latency" + suffix, Percentile(lat, 99), "ms");
  }
  if (store_path.empty()) {
    Figure("grpc estimate calls per second", estimate16, "1/s");
    Figure("grpc estimate / echo throughput (16 in flight)", estimate16 / echo16, "");
    Figure("grpc announce / echo throughput (16 in flight)", announce16 / echo16, "");
  } else {
    Figure("durable announces per second", announce16, "1/s");  // over gRPC, 16 in flight, SQLite FULL
    Figure("durable store transactions", static_cast<double>(store->transactions()), "");
  }
  server->Shutdown(std::chrono::milliseconds(500));
}

// Durable announces in process: `threads` writers, each waiting for its write to be on disk.
void DurableInProcess(const std::string& path, int threads, double seconds) {
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(path + suffix);
  auto store = *csdb::SqliteStore::Open(path);
  csdb::Database db(MakeStations(100), store.get());
  (void)db.Restore();
  std::atomic<long> done{0};
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  std::vector<std::thread> pool;
  Stopwatch watch;
  for (int t = 0; t < threads; ++t) {
    pool.emplace_back([&, t] {
      for (long i = 0; std::chrono::steady_clock::now() < end; ++i) {
        const std::vector<csdb::StopSpec> spec = {
            {0, csdb::StationId(static_cast<uint32_t>(i % 100)), kNowMs + 60'000 + i * 1000, 1'800'000}};
        csdb::AnnounceResult r;
        auto w = db.AnnounceStops(csdb::kDefaultScenario, "t" + std::to_string(t), std::to_string(i), spec, false,
                                  kNowMs, &r);
        if (w.ok() && store->Wait(w->ticket).ok()) ++done;
      }
    });
  }
  for (auto& th : pool) th.join();
  Figure("in-process durable announces per second (" + std::to_string(threads) + " writers)",
         static_cast<double>(done) / watch.Seconds(), "1/s");
  Figure("in-process durable writes per transaction",
         static_cast<double>(done) / static_cast<double>(store->transactions()), "");
}

int BenchCsdb(const std::vector<std::string>& args) {
  uint32_t stations = 1000;
  int stops = 10000;
  double seconds = 2;
  std::string store = (std::filesystem::temp_directory_path() / "evr-bench-csdb.db").string();
  Flags flags("evr-bench csdb", BenchUsage("csdb"));
  flags.Value("--stations", "N", "stations (default 1000)", IntIn(&stations, 1, 10'000'000));
  flags.Value("--stops", "N", "announced stops (default 10000)", IntIn(&stops, 1, 100'000'000));
  flags.Value("--seconds", "S", "length of each run (default 2)", NumberIn(&seconds, 0, 3600));
  flags.String("--store", "FILE", &store, "SQLite file of the durable runs");
  if (std::optional<int> rc = flags.Parse(args)) return *rc;
  Figure("cores", std::thread::hardware_concurrency(), "");
  InProcess(stations, stops, seconds);
  InProcess(1, stops, seconds, " (all stops at one station)");
  InProcessPlugs(stations, stops, seconds);
  DurableInProcess(store, 16, seconds);
  Grpc(stations, stops, seconds, "");
  Grpc(stations, stops, seconds, store);
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(store + suffix);
  Figure("peak rss", PeakRssBytes() / 1e6, "MB");
  return 0;
}

EVR_BENCH("csdb", "[--stations N] [--stops N] [--seconds S] [--store FILE]", BenchCsdb);

}  // namespace
}  // namespace evr::bench
