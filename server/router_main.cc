// router-server: Pareto routes and charging-route plans over one prepared data set, over gRPC.

#include <chrono>
#include <memory>
#include <optional>
#include <string>

#include "absl/strings/ascii.h"
#include "absl/strings/str_split.h"
#include "router/tools/absl_fmt.h"
#include "router/tools/flags.h"
#include "server/router_server.h"
#include "server/server_main.h"
#include "spdlog/sinks/stdout_color_sinks.h"
#include "spdlog/spdlog.h"

namespace evr {
namespace {

constexpr char kUsage[] = R"(usage:
  router-server --dataset FILE [--listen ADDR] [--csdb ADDR] [--csdb-allow ADDR,...] [--threads N]
                [--drain-s S] [--port-file FILE] [--log-level debug|info|warn|error]

--listen defaults to 127.0.0.1:50051; 127.0.0.1:0 picks a free port (--port-file writes it
there once serving). --csdb is the CSDB plans ask for waits; a request may name another only if
it is on --csdb-allow (any other csdb.address is PERMISSION_DENIED: the router dials nothing else).
--threads is the number of searches run at once (default: one per core); more calls queue.
SIGTERM/SIGINT: health NOT_SERVING, in-flight calls drain for up to --drain-s (default 5) s.
)";

struct Options {
  server::RouterServerOptions server;
  server::ServerMainOptions main;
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
  server::AddServerFlags(flags, &options.server.listen, &options.main);
  if (std::optional<int> rc = flags.Parse(argc, argv)) return *rc;
  if (options.server.dataset.empty()) return flags.UsageError("--dataset FILE is required");
  spdlog::set_level(spdlog::level::from_str(options.main.log_level));

  const sigset_t signals = server::BlockTerminationSignals();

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
  server::ServeUntilSignal(options.main, signals, (*server)->port(),
                           [&](std::chrono::milliseconds drain) { (*server)->Shutdown(drain); });
  spdlog::info("stopped cleanly");
  return 0;
}

}  // namespace
}  // namespace evr

int main(int argc, char** argv) { return evr::Run(argc, argv); }
