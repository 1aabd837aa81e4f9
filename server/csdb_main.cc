// csdb-server: the charging station database over gRPC.

#include <chrono>
#include <cstdio>
#include <memory>
#include <string>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "csdb/database.h"
#include "csdb/sqlite_store.h"
#include "router/tools/absl_fmt.h"
#include "server/csdb_server.h"
#include "server/csdb_stations.h"
#include "server/termination_signals.h"
#include "spdlog/sinks/stdout_color_sinks.h"
#include "spdlog/spdlog.h"

namespace evr {
namespace {

constexpr char kUsage[] = R"(usage:
  csdb-server --listen ADDR --store PATH (--dataset FILE | --stations FILE)
              [--station-type fast|normal|all] [--token T] [--tls-cert FILE --tls-key FILE]
              [--sync full|normal] [--drain-s S] [--port-file FILE]
              [--log-level debug|info|warn|error]

--store PATH is a SQLite file (created if absent) or "none" for memory only.
--dataset reads the stations of an evr-prepare data set; --stations a BNetzA register or
id,name,lat,lon,points,kw CSV. Station i of the source is "stations/i".
--listen 127.0.0.1:0 picks a free port; --port-file writes the port there once serving.
)";

struct Options {
  server::CsdbServerOptions server;
  std::string store;
  std::string dataset, stations;
  StationFilter filter;
  bool sync_full = true;
  double drain_s = 5;
  std::string log_level = "info";
  std::string port_file;
};

absl::StatusOr<Options> ParseArgs(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") return absl::CancelledError("");
    if (i + 1 >= argc) return absl::InvalidArgumentError(absl::StrCat(arg, " needs a value"));
    const std::string value = argv[++i];
    if (arg == "--listen") {
      o.server.listen = value;
    } else if (arg == "--store") {
      o.store = value;
    } else if (arg == "--dataset") {
      o.dataset = value;
    } else if (arg == "--stations") {
      o.stations = value;
    } else if (arg == "--station-type") {
      if (value == "fast") o.filter.type = StationFilter::Type::kFast;
      else if (value == "normal") o.filter.type = StationFilter::Type::kNormal;
      else if (value == "all") o.filter.type = StationFilter::Type::kAll;
      else return absl::InvalidArgumentError(absl::StrCat("--station-type must be fast, normal or all, not '", value, "'"));
    } else if (arg == "--token") {
      o.server.token = value;
    } else if (arg == "--tls-cert") {
      o.server.tls_cert_file = value;
    } else if (arg == "--tls-key") {
      o.server.tls_key_file = value;
    } else if (arg == "--sync") {
      if (value != "full" && value != "normal") return absl::InvalidArgumentError("--sync must be full or normal");
      o.sync_full = value == "full";
    } else if (arg == "--drain-s") {
      if (!absl::SimpleAtod(value, &o.drain_s) || !(o.drain_s >= 0 && o.drain_s < 3600)) {
        return absl::InvalidArgumentError("--drain-s must be a number of seconds in [0, 3600)");
      }
    } else if (arg == "--port-file") {
      o.port_file = value;
    } else if (arg == "--log-level") {
      if (spdlog::level::from_str(value) == spdlog::level::off && value != "off") {
        return absl::InvalidArgumentError(absl::StrCat("unknown --log-level '", value, "'"));
      }
      o.log_level = value;
    } else {
      return absl::InvalidArgumentError(absl::StrCat("unknown flag ", arg));
    }
  }
  if (o.store.empty()) return absl::InvalidArgumentError("--store PATH (or --store none) is required");
  if (o.dataset.empty() == o.stations.empty()) {
    return absl::InvalidArgumentError("exactly one of --dataset FILE and --stations FILE is required");
  }
  return o;
}

int Run(int argc, char** argv) {
  auto logger = spdlog::stderr_color_mt("csdb");
  spdlog::set_default_logger(logger);
  absl::StatusOr<Options> options = ParseArgs(argc, argv);
  if (!options.ok()) {
    if (!options.status().message().empty()) spdlog::error("{}", options.status().message());
    std::fputs(kUsage, stderr);
    return options.status().code() == absl::StatusCode::kCancelled ? 0 : 2;
  }
  spdlog::set_level(spdlog::level::from_str(options->log_level));

  const sigset_t signals = server::BlockTerminationSignals();

  absl::StatusOr<std::vector<csdb::Station>> stations =
      options->dataset.empty() ? server::LoadStationsFromFile(options->stations, options->filter)
                               : server::LoadStationsFromDataSet(options->dataset);
  if (!stations.ok()) {
    spdlog::error("stations: {}", stations.status().message());
    return 1;
  }
  spdlog::info("{} stations from {}", stations->size(), options->dataset.empty() ? options->stations : options->dataset);

  std::unique_ptr<csdb::SqliteStore> store;
  if (options->store != "none") {
    absl::StatusOr<std::unique_ptr<csdb::SqliteStore>> opened =
        csdb::SqliteStore::Open(options->store, {options->sync_full});
    if (!opened.ok()) {
      spdlog::error("{}", opened.status().message());
      return 1;
    }
    store = *std::move(opened);
  }
  csdb::Database db(*std::move(stations), store.get());
  const auto restore_start = std::chrono::steady_clock::now();
  if (absl::Status s = db.Restore(); !s.ok()) {
    spdlog::error("restoring from '{}': {}", options->store, s.message());
    return 1;
  }
  spdlog::info("store {}: {} scenarios restored in {:.1f} ms", options->store, db.ListScenarios().size(),
               std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - restore_start).count());

  absl::StatusOr<std::unique_ptr<server::CsdbServer>> server = server::CsdbServer::Start(&db, options->server);
  if (!server.ok()) {
    spdlog::error("{}", server.status().message());
    return 1;
  }
  spdlog::info("csdb-server {} listening on {} (port {}){}{}", EVR_VERSION, options->server.listen, (*server)->port(),
               options->server.token.empty() ? "" : ", writes need a bearer token",
               options->server.tls_cert_file.empty() ? "" : ", TLS");

  if (!options->port_file.empty()) {
    // Written to a temporary name and renamed, so a reader never sees a partial number.
    const std::string tmp = options->port_file + ".tmp";
    if (std::FILE* f = std::fopen(tmp.c_str(), "w")) {
      std::fprintf(f, "%d\n", (*server)->port());
      std::fclose(f);
      std::rename(tmp.c_str(), options->port_file.c_str());
    } else {
      spdlog::warn("cannot write --port-file '{}'", options->port_file);
    }
  }

  const int signal_number = server::WaitForTerminationSignal(signals);
  spdlog::info("signal {}: health NOT_SERVING, draining for up to {} s", signal_number, options->drain_s);
  (*server)->Shutdown(std::chrono::milliseconds(static_cast<int64_t>(options->drain_s * 1000)));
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
