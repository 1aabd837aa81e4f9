// router-server: Pareto routes and charging-route plans over one prepared data set, over gRPC.

#include <chrono>
#include <memory>
#include <optional>
#include <string>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "router/tools/absl_fmt.h"
#include "router/tools/flags.h"
#include "server/http_server.h"
#include "server/metrics.h"
#include "server/router_http.h"
#include "server/router_server.h"
#include "server/server_main.h"
#include "spdlog/sinks/stdout_color_sinks.h"
#include "spdlog/spdlog.h"

namespace evr {
namespace {

constexpr char kUsage[] = R"(usage:
  router-server --dataset FILE [--listen ADDR] [--csdb ADDR] [--csdb-allow ADDR,...] [--threads N]
                [--max-queue N]
                [--drain-s S] [--port-file FILE] [--log-level debug|info|warn|error]
                [--http-listen ADDR [--http-port-file FILE] [--web-dir DIR] [--leaflet-dir DIR]
                 [--map-csdb-url URL]]
                [--metrics-listen ADDR [--metrics-port-file FILE]]

--listen defaults to 127.0.0.1:50051; 127.0.0.1:0 picks a free port (--port-file writes it
there once serving). --csdb is the CSDB plans ask for waits; a request may name another only if
it is on --csdb-allow (any other csdb.address is PERMISSION_DENIED: the router dials nothing else).
--threads is the number of searches run at once (default: one per core); more calls queue, up to
--max-queue (default 256; 0: no limit), and a plan or Pareto call beyond that is RESOURCE_EXHAUSTED
at once, so that a burst cannot hold every queued call past its deadline.
SIGTERM/SIGINT: health NOT_SERVING, in-flight calls drain for up to --drain-s (default 5) s.
--http-listen also serves the API as HTTP/JSON (POST /v1/plan, POST /v1/pareto, GET /v1/dataset),
Prometheus metrics (GET /metrics) and the map page (GET /), off by default; --metrics-listen
serves GET /metrics alone.
)";

struct Options {
  server::RouterServerOptions server;
  server::ServerMainOptions main;
  server::RouterHttpOptions http{server::DefaultWebDir(), server::kDefaultLeafletDir, ""};
};

int Run(int argc, char** argv) {
  auto logger = spdlog::stderr_color_mt("router");
  spdlog::set_default_logger(logger);
  Options options;
  Flags flags("router-server", kUsage);
  flags.String("--dataset", "FILE", &options.server.dataset, "the evr-prepare data set to serve (required)");
  flags.String("--csdb", "ADDR", &options.server.csdb, "the CSDB plans ask for waits");
  flags.Repeated("--csdb-allow", "ADDR,...", "further CSDBs requests may name (repeatable; default none)",
                 [&](const std::string& v) {
                   for (absl::string_view a : absl::StrSplit(v, ',', absl::SkipWhitespace())) {
                     options.server.csdb_allow.emplace_back(absl::StripAsciiWhitespace(a));
                   }
                   return absl::OkStatus();
                 });
  flags.Value("--threads", "N", "searches run at once (default: one per core)", [&](const std::string& v) {
    if (!IntIn(&options.server.threads, 1, 1024)(v).ok()) {
      return absl::InvalidArgumentError("must be a number in [1, 1024]");
    }
    return absl::OkStatus();
  });
  flags.Value("--max-queue", "N", "searches that may wait for a worker; beyond, RESOURCE_EXHAUSTED (default 256)",
              [&](const std::string& v) {
                if (!IntIn(&options.server.max_queue, 0, 1'000'000)(v).ok()) {
                  return absl::InvalidArgumentError("must be a number in [0, 1000000]");
                }
                return absl::OkStatus();
              });
  flags.String("--web-dir", "DIR", &options.http.web_dir,
               absl::StrCat("the map page's files (default ", options.http.web_dir, ")"));
  flags.String("--map-csdb-url", "URL", &options.http.map_csdb_url,
               "the CSDB's HTTP API as the map page's browser reaches it (colours stations by wait)");
  flags.String("--leaflet-dir", "DIR", &options.http.leaflet_dir,
               absl::StrCat("Leaflet's files (default ", options.http.leaflet_dir, ", Debian's libjs-leaflet)"));
  server::AddServerFlags(flags, &options.server.listen, &options.main);
  if (std::optional<int> rc = flags.Parse(argc, argv)) return *rc;
  if (options.server.dataset.empty()) return flags.UsageError("--dataset FILE is required");
  spdlog::set_level(spdlog::level::from_str(options.main.log_level));

  const sigset_t signals = server::BlockTerminationSignals();

  server::Metrics metrics("router");
  options.server.metrics = &metrics;
  absl::StatusOr<std::unique_ptr<server::RouterServer>> server = server::RouterServer::Start(options.server);
  if (!server.ok()) {
    spdlog::error("{}", server.status().message());
    return 1;
  }
  const RoutingData& data = (*server)->data();
  spdlog::info("data set {}: {} nodes, {} arcs, {} stations, {} speed levels{}", options.server.dataset,
               data.network.node_count(), data.network.arc_count(), data.network.station_count(),
               data.level_caps.size(), data.trees.empty() ? ", no station trees" : "");
  spdlog::info("router-server {} listening on {} (port {}), {} search threads, CSDB {}", ProgramVersion(),
               options.server.listen, (*server)->port(), (*server)->service().threads(),
               options.server.csdb.empty() ? std::string("none (requests must name one)") : options.server.csdb);
  server::RouterServer& router = **server;
  absl::StatusOr<server::HttpServers> http = server::StartHttpServers(
      options.main, {"", 4 << 20, false}, &metrics,
      [&](server::HttpServer& h) {
        return server::AddRouterRoutes(h, router.InProcessChannel(), router.data(), options.http);
      },
      server::AddRouterGauges(metrics, router.InProcessChannel(), router.service()));
  if (!http.ok()) {
    spdlog::error("{}", http.status().message());
    return 1;
  }
  server::ServeUntilSignal(options.main, signals, router.port(), [&](std::chrono::milliseconds drain) {
    http->Stop();  // first: its calls go through gRPC, which must still serve them while they drain
    router.Shutdown(drain);
  });
  spdlog::info("stopped cleanly");
  return 0;
}

}  // namespace
}  // namespace evr

int main(int argc, char** argv) { return evr::Run(argc, argv); }
