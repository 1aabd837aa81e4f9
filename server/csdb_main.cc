// csdb-server: the charging station database over gRPC.

#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "absl/strings/str_cat.h"
#include "csdb/database.h"
#include "csdb/sqlite_store.h"
#include "router/tools/absl_fmt.h"
#include "router/tools/flags.h"
#include "router/tools/token_flags.h"
#include "server/csdb_http.h"
#include "server/csdb_server.h"
#include "server/csdb_stations.h"
#include "server/http_server.h"
#include "server/metrics.h"
#include "server/server_main.h"
#include "spdlog/sinks/stdout_color_sinks.h"
#include "spdlog/spdlog.h"

namespace evr {
namespace {

constexpr char kUsage[] = R"(usage:
  csdb-server --listen ADDR --store PATH (--dataset FILE | --stations FILE)
              [--station-type fast|normal|all] [--token-file FILE [--protect-vehicle-reads]] [--tls-cert FILE --tls-key FILE]
              [--sync full|normal] [--max-queue N] [--drain-s S] [--port-file FILE]
              [--log-level debug|info|warn|error] [--http-listen ADDR [--http-port-file FILE]]
              [--metrics-listen ADDR [--metrics-port-file FILE]]

--store PATH is a SQLite file (created if absent) or "none" for memory only.
--dataset reads the stations of an evr-prepare data set; --stations a BNetzA register or
id,name,lat,lon,points,kw CSV. Station i of the source is "stations/i".
Writes need the bearer token of --token-file FILE or $EVR_TOKEN when one is set (--token T works
too, but shows the token in the process list, with a warning).
--listen 127.0.0.1:0 picks a free port; --port-file writes the port there once serving.
--max-queue bounds the calls in progress at once (default 256; 0: no limit; a write counts until
it is on disk, Watch streams do not count); a call beyond is RESOURCE_EXHAUSTED at once, so that
a burst cannot hold every call past its deadline.
--http-listen also serves the API as HTTP/JSON (POST /v1/waits, GET /v1/stations/{id}, ...; writes
need the same bearer token) and Prometheus metrics (GET /metrics), off by default;
--metrics-listen serves GET /metrics alone.
)";

struct Options {
  server::CsdbServerOptions server;
  server::ServerMainOptions main;
  std::string store;
  std::string dataset, stations;
  StationFilter filter;
  TokenFlags token;
  bool sync_full = true;
};

void AddFlags(Flags& flags, Options& o) {
  flags.String("--store", "PATH", &o.store, "SQLite file (created if absent) or \"none\" (required)");
  flags.String("--dataset", "FILE", &o.dataset, "serve the stations of this evr-prepare data set");
  flags.String("--stations", "FILE", &o.stations, "serve the stations of this register or CSV");
  flags.Value("--station-type", "TYPE", "fast, normal or all (with --stations)", [&o](const std::string& v) {
    if (v == "fast") {
      o.filter.type = StationFilter::Type::kFast;
    } else if (v == "normal") {
      o.filter.type = StationFilter::Type::kNormal;
    } else if (v == "all") {
      o.filter.type = StationFilter::Type::kAll;
    } else {
      return absl::InvalidArgumentError(absl::StrCat("must be fast, normal or all, not '", v, "'"));
    }
    return absl::OkStatus();
  });
  AddTokenFlags(flags, &o.token, "writes must carry");
  flags.Switch("--protect-vehicle-reads", &o.server.protect_vehicle_reads, true,
               "ListVehicleStops and Watch need the token too (they show where a vehicle will be)");
  flags.String("--tls-cert", "FILE", &o.server.tls_cert_file, "TLS certificate (PEM)");
  flags.String("--tls-key", "FILE", &o.server.tls_key_file, "TLS private key (PEM)");
  flags.Value("--max-queue", "N", "calls that may be in progress at once; beyond, RESOURCE_EXHAUSTED (default 256)",
              [&o](const std::string& v) {
                if (!IntIn(&o.server.max_queue, 0, 1'000'000)(v).ok()) {
                  return absl::InvalidArgumentError("must be a number in [0, 1000000]");
                }
                return absl::OkStatus();
              });
  flags.Value("--sync", "full|normal", "SQLite synchronous mode (default full)", [&o](const std::string& v) {
    if (v != "full" && v != "normal") return absl::InvalidArgumentError("must be full or normal");
    o.sync_full = v == "full";
    return absl::OkStatus();
  });
  server::AddServerFlags(flags, &o.server.listen, &o.main);
}

int Run(int argc, char** argv) {
  auto logger = spdlog::stderr_color_mt("csdb");
  spdlog::set_default_logger(logger);
  Options o;
  Flags flags("csdb-server", kUsage);
  AddFlags(flags, o);
  if (std::optional<int> rc = flags.Parse(argc, argv)) return *rc;
  if (o.store.empty()) return flags.UsageError("--store PATH (or --store none) is required");
  if (o.dataset.empty() == o.stations.empty()) {
    return flags.UsageError("exactly one of --dataset FILE and --stations FILE is required");
  }
  spdlog::set_level(spdlog::level::from_str(o.main.log_level));
  absl::StatusOr<std::string> token = ResolveToken(o.token, "csdb-server");
  if (!token.ok()) return flags.UsageError(token.status().message());
  o.server.token = *std::move(token);
  if (o.server.protect_vehicle_reads && o.server.token.empty()) {
    return flags.UsageError("--protect-vehicle-reads needs a token (--token-file FILE or $EVR_TOKEN)");
  }

  const sigset_t signals = server::BlockTerminationSignals();

  ImportIssues issues;
  absl::StatusOr<std::vector<csdb::Station>> stations =
      o.dataset.empty() ? server::LoadStationsFromFile(o.stations, o.filter, &issues)
                        : server::LoadStationsFromDataSet(o.dataset);
  if (issues.count() > 0) spdlog::warn("{}: {} rows left out, the first:", o.stations, issues.count());
  for (const std::string& issue : issues.first_messages()) spdlog::warn("  {}", issue);
  if (!stations.ok()) {
    spdlog::error("stations: {}", stations.status().message());
    return 1;
  }
  spdlog::info("{} stations from {}", stations->size(), o.dataset.empty() ? o.stations : o.dataset);

  server::Metrics metrics("csdb");
  std::unique_ptr<csdb::SqliteStore> store;
  if (o.store != "none") {
    csdb::SqliteOptions store_options;
    store_options.synchronous_full = o.sync_full;
    store_options.on_commit = server::CsdbCommitObserver(metrics);
    absl::StatusOr<std::unique_ptr<csdb::SqliteStore>> opened = csdb::SqliteStore::Open(o.store, store_options);
    if (!opened.ok()) {
      spdlog::error("{}", opened.status().message());
      return 1;
    }
    store = *std::move(opened);
  }
  csdb::Database db(*std::move(stations), store.get());
  const auto restore_start = std::chrono::steady_clock::now();
  if (absl::Status s = db.Restore(); !s.ok()) {
    spdlog::error("restoring from '{}': {}", o.store, s.message());
    return 1;
  }
  spdlog::info("store {}: {} scenarios restored in {:.1f} ms", o.store, db.ListScenarios().size(),
               std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - restore_start).count());

  o.server.metrics = &metrics;
  absl::StatusOr<std::unique_ptr<server::CsdbServer>> server = server::CsdbServer::Start(&db, o.server);
  if (!server.ok()) {
    spdlog::error("{}", server.status().message());
    return 1;
  }
  spdlog::info("csdb-server {} listening on {} (port {}){}{}", ProgramVersion(), o.server.listen, (*server)->port(),
               o.server.token.empty() ? "" : ", writes need a bearer token",
               o.server.tls_cert_file.empty() ? "" : ", TLS");

  server::CsdbServer& csdb = **server;
  absl::StatusOr<server::HttpServers> http = server::StartHttpServers(
      o.main, {"", 16 << 20, /*cors=*/true}, &metrics,
      [&](server::HttpServer& h) {
        server::AddCsdbRoutes(h, csdb.InProcessChannel());
        return absl::OkStatus();
      },
      server::AddCsdbGauges(metrics, db));
  if (!http.ok()) {
    spdlog::error("{}", http.status().message());
    return 1;
  }
  server::ServeUntilSignal(o.main, signals, csdb.port(), [&](std::chrono::milliseconds drain) {
    http->Stop();  // first: its calls go through gRPC, which must still serve them while they drain
    csdb.Shutdown(drain);
  });
  if (store) {
    if (absl::Status s = store->Close(); !s.ok()) {
      spdlog::error("closing the store: {}", s.message());
      return 1;
    }
  }
  spdlog::info("stopped cleanly");
  return 0;
}

}  // namespace
}  // namespace evr

int main(int argc, char** argv) { return evr::Run(argc, argv); }
