#include "server/server_main.h"

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <sstream>

#include <pthread.h>

#include "absl/strings/str_cat.h"
#include "spdlog/spdlog.h"

namespace evr::server {

void WritePortFile(const std::string& path, int port) {
  const std::string tmp = path + ".tmp";
  if (std::FILE* f = std::fopen(tmp.c_str(), "w")) {
    std::fprintf(f, "%d\n", port);
    std::fclose(f);
    std::rename(tmp.c_str(), path.c_str());
  } else {
    spdlog::warn("cannot write the port file '{}'", path);
  }
}

void AddServerFlags(Flags& flags, std::string* listen, ServerMainOptions* options) {
  flags.String("--listen", "ADDR", listen, absl::StrCat("host:port to serve on (default ", *listen, ")"));
  flags.Value("--drain-s", "S", "seconds in-flight calls may finish after SIGTERM (default 5)",
              [options](const std::string& v) {
                double s = 0;
                absl::Status status = NumberIn(&s, 0, 3600)(v);
                if (!status.ok() || s >= 3600) {
                  return absl::InvalidArgumentError("must be a number of seconds in [0, 3600)");
                }
                options->drain_s = s;
                return absl::OkStatus();
              });
  flags.String("--port-file", "FILE", &options->port_file, "write the port here once serving");
  flags.String("--http-listen", "ADDR", &options->http_listen,
               "also serve HTTP/JSON and /metrics on host:port (default: off)");
  flags.String("--http-port-file", "FILE", &options->http_port_file, "write the HTTP port here once serving");
  flags.String("--metrics-listen", "ADDR", &options->metrics_listen,
               "serve only GET /metrics on host:port (default: off; --http-listen serves it too)");
  flags.String("--metrics-port-file", "FILE", &options->metrics_port_file, "write the metrics port here once serving");
  flags.Value("--log-level", "LEVEL", "debug, info, warn or error (default info)", [options](const std::string& v) {
    if (spdlog::level::from_str(v) == spdlog::level::off && v != "off") {
      return absl::InvalidArgumentError(absl::StrCat("unknown log level '", v, "'"));
    }
    options->log_level = v;
    return absl::OkStatus();
  });
}

sigset_t BlockTerminationSignals() {
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  return signals;
}

void ServeUntilSignal(const ServerMainOptions& options, const sigset_t& signals, int port,
                      const std::function<void(std::chrono::milliseconds)>& shutdown) {
  if (!options.port_file.empty()) WritePortFile(options.port_file, port);
  int signal_number = 0;
  sigwait(&signals, &signal_number);
  spdlog::info("signal {}: health NOT_SERVING, draining for up to {} s", signal_number, options.drain_s);
  shutdown(std::chrono::milliseconds(static_cast<int64_t>(options.drain_s * 1000)));
}

absl::StatusOr<std::string> ReadWholeFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return absl::NotFoundError(absl::StrCat("cannot read '", path, "'"));
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace evr::server
