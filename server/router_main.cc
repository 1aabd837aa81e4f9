// router-server: Pareto routes and charging-route plans over one prepared data set, over gRPC.

#include <cstdio>
#include <memory>
#include <string>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "router/tools/absl_fmt.h"
#include "server/router_server.h"
#include "server/termination_signals.h"
#include "spdlog/sinks/stdout_color_sinks.h"
#include "spdlog/spdlog.h"

namespace evr {
namespace {

constexpr char kUsage[] = R"(usage:
  router-server --dataset FILE [--listen ADDR] [--csdb ADDR] [--threads N] [--drain-s S]
                [--port-file FILE] [--log-level debug|info|warn|error]

--listen defaults to 127.0.0.1:50051; 127.0.0.1:0 picks a free port (--port-file writes it
there once serving). --csdb is the CSDB plans ask for waits unless a request names another.
--threads is the number of searches run at once (default: one per core); more calls queue.
SIGTERM/SIGINT: health NOT_SERVING, in-flight calls drain for up to --drain-s (default 5) s.
)";

struct Options {
  server::RouterServerOptions server;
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
    } else if (arg == "--dataset") {
      o.server.dataset = value;
    } else if (arg == "--csdb") {
      o.server.csdb = value;
    } else if (arg == "--threads") {
      if (!absl::SimpleAtoi(value, &o.server.threads) || o.server.threads < 1 || o.server.threads > 1024) {
        return absl::InvalidArgumentError("--threads must be a number in [1, 1024]");
      }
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
  if (o.server.dataset.empty()) return absl::InvalidArgumentError("--dataset FILE is required");
  return o;
}

int Run(int argc, char** argv) {
  auto logger = spdlog::stderr_color_mt("router");
  spdlog::set_default_logger(logger);
  absl::StatusOr<Options> options = ParseArgs(argc, argv);
  if (!options.ok()) {
    if (!options.status().message().empty()) spdlog::error("{}", options.status().message());
    std::fputs(kUsage, stderr);
    return options.status().code() == absl::StatusCode::kCancelled ? 0 : 2;
  }
  spdlog::set_level(spdlog::level::from_str(options->log_level));

  const sigset_t signals = server::BlockTerminationSignals();

  absl::StatusOr<std::unique_ptr<server::RouterServer>> server = server::RouterServer::Start(options->server);
  if (!server.ok()) {
    spdlog::error("{}", server.status().message());
    return 1;
  }
  const RoutingData& data = (*server)->data();
  spdlog::info("data set {}: {} nodes, {} arcs, {} stations, {} speed levels{}", options->server.dataset,
               data.network.node_count(), data.network.arc_count(), data.network.station_count(),
               data.level_caps.size(), data.trees.empty() ? ", no station trees" : "");
  spdlog::info("router-server {} listening on {} (port {}), {} search threads, CSDB {}", EVR_VERSION,
               options->server.listen, (*server)->port(), (*server)->service().threads(),
               options->server.csdb.empty() ? std::string("none (requests must name one)") : options->server.csdb);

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
  spdlog::info("stopped cleanly");
  return 0;
}

}  // namespace
}  // namespace evr

int main(int argc, char** argv) { return evr::Run(argc, argv); }
