#ifndef EVROUTE_SERVER_HTTP_SERVER_H_
#define EVROUTE_SERVER_HTTP_SERVER_H_

// HTTP/JSON beside gRPC (issue #17): a small route table over cpp-httplib (Debian's
// libcpp-httplib-dev, so that no HTTP is parsed by hand here), Prometheus metrics of every call,
// JSON error bodies for every failure and the protobuf JSON mapping for request and response
// bodies. The routes themselves call the gRPC services through an in-process channel (see
// router_http.h and csdb_http.h), so HTTP has no second implementation of any method.
#include <chrono>
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <google/protobuf/message.h>
#include <grpcpp/grpcpp.h>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "server/metrics.h"
#include "server/server_main.h"

namespace httplib {
class Server;
struct Request;
struct Response;
}  // namespace httplib

namespace evr::server {

struct HttpRequest {
  std::string method;  // "GET", "POST"
  std::string body;
  std::string authorization;                             // the Authorization header, if any
  std::vector<std::string> path_params;                  // the {name} parts of the route's path, in order
  std::function<std::string(const std::string&)> query;  // a query parameter's value ("" if absent)
};

struct HttpResponse {
  int status = 200;
  std::string body;
  std::string content_type = "application/json";
};

using HttpHandler = std::function<HttpResponse(const HttpRequest&)>;

// The HTTP status of a gRPC status code (issue #17's table; 500 for the rest).
int HttpStatusOf(grpc::StatusCode code);
// {"code": "NOT_FOUND", "message": "..."} with the HTTP status of `status`.
HttpResponse ErrorResponse(const grpc::Status& status);
HttpResponse ErrorResponse(int http_status, const std::string& code, const std::string& message);
// `s` as a JSON string: quoted, escaped, invalid UTF-8 replaced by U+FFFD.
std::string JsonString(absl::string_view s);
// The message as protobuf JSON (proto field names, as evr-query --json prints them).
HttpResponse JsonResponse(const google::protobuf::Message& message);
// Parses a JSON request body into `message`; the 400 to answer otherwise.
absl::Status ParseJsonBody(const std::string& body, google::protobuf::Message* message);

// Calls one unary method through `call` (which runs the stub's method with the context) and
// answers its response or its error. The context carries a deadline and the request's
// Authorization header as gRPC metadata, so the service checks it exactly as for gRPC clients.
template <typename Response>
HttpResponse CallUnary(const HttpRequest& req,
                       const std::function<grpc::Status(grpc::ClientContext*, Response*)>& call);

// A POST route whose JSON body is the method's request message.
template <typename Request, typename Response>
HttpResponse CallWithBody(const HttpRequest& req,
                          const std::function<grpc::Status(grpc::ClientContext*, const Request&, Response*)>& method);

class HttpServer {
 public:
  struct Options {
    std::string listen;               // host:port; port 0 picks a free one
    size_t max_body_bytes = 4 << 20;  // larger bodies are a 413
    // Answers may be read by pages of other origins (Access-Control-Allow-Origin: *, preflights
    // answered): the CSDB's, for the router's map page. Writes still need the bearer token, which
    // a browser never sends on its own.
    bool cors = false;
  };

  // Binds the port (nothing is served before Start). Calls are counted in `metrics`, which must
  // outlive the server (the gRPC server's interceptor counts into the same).
  static absl::StatusOr<std::unique_ptr<HttpServer>> Bind(Options options, Metrics* metrics);
  ~HttpServer();

  // A route; `path` is in OpenAPI form ("/v1/stations/{id}"), each {name} matching one path
  // segment. POST routes need a JSON body (415 for another content type). GET, POST or DELETE.
  void Handle(const std::string& method, const std::string& path, HttpHandler handler);
  // Files of `dir` under `url_prefix` ("/leaflet/"); `dir` must exist.
  absl::Status ServeFiles(const std::string& url_prefix, const std::string& dir);
  // GET /metrics: the registry's text exposition, after `before_scrape` (gauges read on demand).
  void ServeMetrics(std::function<void()> before_scrape);

  Metrics& metrics() { return *metrics_; }
  int port() const { return port_; }
  // "GET /v1/dataset, POST /v1/plan, ...": the served routes, for the log and the OpenAPI test.
  std::string RouteList() const;

  // Serves on a thread of its own until Stop.
  void Start();
  // Stops accepting, lets the calls in flight finish, joins the thread.
  void Stop();

 private:
  struct Route {
    std::string method, path;
    HttpHandler handler;
  };
  enum class BodyState { kNone, kRead, kTooLarge, kUnreadable };
  HttpServer(Options options, Metrics* metrics);
  void Serve(const Route& route, const httplib::Request& r, const std::string* body, BodyState state,
             httplib::Response& res);

  Options options_;
  std::unique_ptr<httplib::Server> server_;
  Metrics* metrics_;
  std::vector<std::string> routes_;
  std::thread thread_;
  int port_ = 0;
};

// What a server main starts beside gRPC: --http-listen's server (the routes `add_routes` adds,
// and /metrics) and --metrics-listen's (/metrics alone), each null without its flag. Both serve
// once StartHttpServers returns, are logged, and their port files written.
struct HttpServers {
  std::unique_ptr<HttpServer> http, metrics;
  // Before the gRPC server's shutdown: the HTTP calls in flight go through it.
  void Stop();
};
absl::StatusOr<HttpServers> StartHttpServers(const ServerMainOptions& main, HttpServer::Options http_options,
                                             Metrics* metrics,
                                             const std::function<absl::Status(HttpServer&)>& add_routes,
                                             const std::function<void()>& before_scrape);

// --- template implementation ---------------------------------------------------------------------

// How long an HTTP call may take (HTTP has no deadline of its own to pass on).
inline constexpr std::chrono::seconds kHttpCallDeadline{60};

template <typename Response>
HttpResponse CallUnary(const HttpRequest& req,
                       const std::function<grpc::Status(grpc::ClientContext*, Response*)>& call) {
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + kHttpCallDeadline);
  if (!req.authorization.empty()) ctx.AddMetadata("authorization", req.authorization);
  Response resp;
  if (grpc::Status s = call(&ctx, &resp); !s.ok()) return ErrorResponse(s);
  return JsonResponse(resp);
}

template <typename Request, typename Response>
HttpResponse CallWithBody(const HttpRequest& req,
                          const std::function<grpc::Status(grpc::ClientContext*, const Request&, Response*)>& method) {
  Request in;
  if (absl::Status s = ParseJsonBody(req.body, &in); !s.ok()) {
    return ErrorResponse(400, "INVALID_ARGUMENT", std::string(s.message()));
  }
  return CallUnary<Response>(req, [&](grpc::ClientContext* ctx, Response* out) { return method(ctx, in, out); });
}

}  // namespace evr::server

#endif  // EVROUTE_SERVER_HTTP_SERVER_H_
