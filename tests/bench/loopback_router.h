#ifndef EVROUTE_TESTS_BENCH_LOOPBACK_ROUTER_H_
#define EVROUTE_TESTS_BENCH_LOOPBACK_ROUTER_H_

#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "server/router_server.h"

namespace evr::bench {

// A router server in this process on a free loopback port over `dataset` (`threads` workers and
// `max_queue`, or the server's defaults); nullptr, with the reason on stderr, when it cannot start.
inline std::unique_ptr<server::RouterServer> StartLoopbackRouter(const std::string& dataset,
                                                                 std::optional<int> threads = std::nullopt,
                                                                 std::optional<int> max_queue = std::nullopt) {
  server::RouterServerOptions options;
  options.listen = "127.0.0.1:0";
  options.dataset = dataset;
  if (threads.has_value()) options.threads = *threads;
  if (max_queue.has_value()) options.max_queue = *max_queue;
  absl::StatusOr<std::unique_ptr<server::RouterServer>> started = server::RouterServer::Start(options);
  if (!started.ok()) {
    std::fprintf(stderr, "%s\n", std::string(started.status().message()).c_str());
    return nullptr;
  }
  return *std::move(started);
}

}  // namespace evr::bench

#endif  // EVROUTE_TESTS_BENCH_LOOPBACK_ROUTER_H_
