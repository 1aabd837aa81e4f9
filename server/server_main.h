#ifndef EVROUTE_SERVER_SERVER_MAIN_H_
#define EVROUTE_SERVER_SERVER_MAIN_H_

// What the two server mains (router-server, csdb-server) share: the listen / port-file / drain /
// log-level flags, and serving until SIGTERM or SIGINT.
#include <chrono>
#include <functional>
#include <string>

#include <signal.h>

#include "absl/status/statusor.h"
#include "router/tools/flags.h"

namespace evr::server {

struct ServerMainOptions {
  double drain_s = 5;
  std::string port_file;
  std::string log_level = "info";
  // HTTP/JSON beside gRPC: off unless --http-listen names an address.
  std::string http_listen;
  std::string http_port_file;
  // /metrics alone, for a server without --http-listen (or on a port of its own).
  std::string metrics_listen;
  std::string metrics_port_file;
};

// Adds --listen (into *listen, whose value is the default), --drain-s, --port-file, --log-level,
// --http-listen, --http-port-file, --metrics-listen and --metrics-port-file.
void AddServerFlags(Flags& flags, std::string* listen, ServerMainOptions* options);

// Writes `port` to `path` (a temporary name renamed, so a reader never sees a partial number).
void WritePortFile(const std::string& path, int port);

// The whole file (TLS keys, web pages); NOT_FOUND naming it when it cannot be read.
absl::StatusOr<std::string> ReadWholeFile(const std::string& path);

// Blocks SIGINT and SIGTERM in the calling thread and every thread it starts afterwards, so that
// only ServeUntilSignal sees them (OSRM's way). Call it before any thread starts.
sigset_t BlockTerminationSignals();

// Once a server listens on `port`: writes --port-file, waits for one of `signals`, then calls
// `shutdown` with the --drain-s deadline (health NOT_SERVING, in-flight calls drain).
void ServeUntilSignal(const ServerMainOptions& options, const sigset_t& signals, int port,
                      const std::function<void(std::chrono::milliseconds)>& shutdown);

}  // namespace evr::server

#endif  // EVROUTE_SERVER_SERVER_MAIN_H_
