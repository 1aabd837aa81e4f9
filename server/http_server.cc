#include "server/http_server.h"

#include <filesystem>
#include <utility>

#include <google/protobuf/util/json_util.h>
#include <httplib.h>

#include "absl/container/flat_hash_set.h"
#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_replace.h"
#include "absl/strings/string_view.h"
#include "server/grpc_metrics.h"
#include "spdlog/spdlog.h"

namespace evr::server {
namespace {

// The length of the valid UTF-8 sequence at s[i], or 0 (overlong forms and surrogates are not
// told apart here: JSON readers accept them as they are).
size_t Utf8Length(absl::string_view s, size_t i) {
  const auto c = static_cast<unsigned char>(s[i]);
  const size_t n = c < 0x80                   ? 1
                   : (c >= 0xC2 && c <= 0xDF) ? 2
                   : (c >= 0xE0 && c <= 0xEF) ? 3
                   : (c >= 0xF0 && c <= 0xF4) ? 4
                                              : 0;
  if (n == 0 || i + n > s.size()) return 0;
  for (size_t k = 1; k < n; ++k) {
    if ((static_cast<unsigned char>(s[i + k]) & 0xC0) != 0x80) return 0;
  }
  return n;
}

// "/v1/stations/{id}" -> "/v1/stations/([^/]+)", which httplib matches against the whole path.
std::string PathRegex(const std::string& path) {
  std::string out;
  bool in_param = false;
  for (const char c : path) {
    if (c == '{') {
      in_param = true;
      out += "([^/]+)";
    } else if (c == '}') {
      in_param = false;
    } else if (!in_param) {
      if (c == '.' || c == '+' || c == '(' || c == ')') out += '\\';
      out += c;
    }
  }
  return out;
}

// JSON bodies only. curl's -d sends application/x-www-form-urlencoded unless told otherwise; the
// body is parsed as JSON all the same, so that `curl -d '{...}'` works as the README shows.
bool JsonContentType(const std::string& content_type) {
  const std::string type = absl::AsciiStrToLower(content_type.substr(0, content_type.find(';')));
  const absl::string_view t = absl::StripAsciiWhitespace(type);
  return t.empty() || t == "application/json" || t == "application/x-www-form-urlencoded" || absl::EndsWith(t, "+json");
}

bool SplitHostPort(const std::string& listen, std::string* host, int* port) {
  const size_t colon = listen.rfind(':');
  if (colon == std::string::npos || !absl::SimpleAtoi(listen.substr(colon + 1), port) || *port < 0 || *port > 65535) {
    return false;
  }
  *host = listen.substr(0, colon);
  if (host->size() >= 2 && host->front() == '[' && host->back() == ']') *host = host->substr(1, host->size() - 2);
  return !host->empty();
}

}  // namespace

// A JSON string of `s`, which may quote the request (error messages do): escaped, and with
// invalid UTF-8 replaced by U+FFFD so that the answer is always valid JSON.
std::string JsonString(absl::string_view s) {
  std::string out = "\"";
  for (size_t i = 0; i < s.size();) {
    const char c = s[i];
    const size_t n = Utf8Length(s, i);
    if (n == 0) {
      out += "\\ufffd";
      ++i;
      continue;
    }
    if (n > 1) {
      out.append(s.data() + i, n);
    } else if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else if (static_cast<unsigned char>(c) < 0x20) {
      out += absl::StrCat("\\u00", absl::Hex(static_cast<unsigned char>(c), absl::kZeroPad2));
    } else {
      out += c;
    }
    i += n;
  }
  return out + "\"";
}

int HttpStatusOf(grpc::StatusCode code) {
  switch (code) {
    case grpc::StatusCode::OK:
      return 200;
    case grpc::StatusCode::INVALID_ARGUMENT:
    case grpc::StatusCode::OUT_OF_RANGE:
      return 400;
    case grpc::StatusCode::UNAUTHENTICATED:
      return 401;
    case grpc::StatusCode::PERMISSION_DENIED:
      return 403;
    case grpc::StatusCode::NOT_FOUND:
      return 404;
    case grpc::StatusCode::ALREADY_EXISTS:
    case grpc::StatusCode::ABORTED:
      return 409;
    // An unreachable destination: the request was understood but cannot be served as it is.
    case grpc::StatusCode::FAILED_PRECONDITION:
      return 422;
    case grpc::StatusCode::RESOURCE_EXHAUSTED:
      return 429;
    case grpc::StatusCode::CANCELLED:
      return 499;
    case grpc::StatusCode::UNIMPLEMENTED:
      return 501;
    case grpc::StatusCode::UNAVAILABLE:
      return 503;
    case grpc::StatusCode::DEADLINE_EXCEEDED:
      return 504;
    default:
      return 500;
  }
}

HttpResponse ErrorResponse(int http_status, const std::string& code, const std::string& message) {
  HttpResponse r;
  r.status = http_status;
  r.body = absl::StrCat("{\"code\": ", JsonString(code), ", \"message\": ", JsonString(message), "}");
  return r;
}

HttpResponse ErrorResponse(const grpc::Status& status) {
  return ErrorResponse(HttpStatusOf(status.error_code()), GrpcCodeName(status.error_code()), status.error_message());
}

HttpResponse JsonResponse(const google::protobuf::Message& message) {
  google::protobuf::util::JsonPrintOptions options;
  options.preserve_proto_field_names = true;
  HttpResponse r;
  if (auto s = google::protobuf::util::MessageToJsonString(message, &r.body, options); !s.ok()) {
    return ErrorResponse(500, "INTERNAL", absl::StrCat("cannot write the answer as JSON: ", s.message().ToString()));
  }
  return r;
}

absl::Status ParseJsonBody(const std::string& body, google::protobuf::Message* message) {
  // An empty body is the empty message, as for a gRPC call with every field unset.
  if (absl::StripAsciiWhitespace(body).empty()) return absl::OkStatus();
  google::protobuf::util::JsonParseOptions options;
  options.ignore_unknown_fields = false;  // a misspelt field is an error, not silently unset
  if (auto s = google::protobuf::util::JsonStringToMessage(body, message, options); !s.ok()) {
    return absl::InvalidArgumentError(
        absl::StrCat("the body is not a JSON ", message->GetDescriptor()->name(), ": ", s.message().ToString()));
  }
  return absl::OkStatus();
}

HttpServer::HttpServer(Options options, Metrics* metrics)
    : options_(std::move(options)), server_(std::make_unique<httplib::Server>()), metrics_(metrics) {}

HttpServer::~HttpServer() { Stop(); }

absl::StatusOr<std::unique_ptr<HttpServer>> HttpServer::Bind(Options options, Metrics* metrics) {
  std::string host;
  int port = 0;
  if (!SplitHostPort(options.listen, &host, &port)) {
    return absl::InvalidArgumentError(absl::StrCat("--http-listen must be HOST:PORT, got '", options.listen, "'"));
  }
  std::unique_ptr<HttpServer> s(new HttpServer(std::move(options), metrics));
  httplib::Server& http = *s->server_;
  http.set_payload_max_length(s->options_.max_body_bytes);
  if (s->options_.cors) {
    http.set_default_headers({{"Access-Control-Allow-Origin", "*"}});
    http.Options(".*", [](const httplib::Request&, httplib::Response& res) {
      res.status = 204;
      res.set_header("Access-Control-Allow-Methods", "GET, POST, DELETE");
      res.set_header("Access-Control-Allow-Headers", "Content-Type, Authorization");
      res.set_header("Access-Control-Max-Age", "600");
    });
  }
  // Short keep-alive: a browser's idle connection must not hold Stop (and SIGTERM) for long.
  http.set_keep_alive_timeout(2);
  http.set_error_handler([srv = s.get()](const httplib::Request& req, httplib::Response& res) {
    if (!res.body.empty()) return;  // a route's own error answer
    const std::string code = res.status == 404   ? "NOT_FOUND"
                             : res.status == 413 ? "PAYLOAD_TOO_LARGE"
                             : res.status == 400 ? "INVALID_ARGUMENT"
                                                 : absl::StrCat("HTTP_", res.status);
    const std::string message = res.status == 404 ? absl::StrCat("no route for ", req.method, " ", req.path)
                                : res.status == 413
                                    ? absl::StrCat("the body is larger than ", srv->options_.max_body_bytes, " bytes")
                                    : "the request could not be read";
    const HttpResponse out = ErrorResponse(res.status, code, message);
    res.set_content(out.body, out.content_type);
    // The method is the client's word: only the known ones become label values.
    static const absl::flat_hash_set<std::string> kMethods = {"GET",    "HEAD",    "POST", "PUT",
                                                              "DELETE", "OPTIONS", "PATCH"};
    srv->metrics_->RecordRequest(kMethods.contains(req.method) ? req.method : "other", "unrouted", res.status, 0);
  });
  if (port == 0) {
    port = http.bind_to_any_port(host);
  } else if (!http.bind_to_port(host, port)) {
    port = -1;
  }
  if (port <= 0) return absl::UnavailableError(absl::StrCat("cannot listen for HTTP on '", s->options_.listen, "'"));
  s->port_ = port;
  return s;
}

// One routed call: the handler's answer (or 415 / 413 / 400), written and counted. `body` is null
// when it was not read: a GET, a DELETE, or a POST whose content type already rules it out.
void HttpServer::Serve(const Route& route, const httplib::Request& r, const std::string* body, BodyState state,
                       httplib::Response& res) {
  const auto start = std::chrono::steady_clock::now();
  metrics_->AddInFlight(1);
  HttpResponse out;
  const std::string content_type = r.get_header_value("Content-Type");
  if (route.method == "POST" && !JsonContentType(content_type)) {
    out = ErrorResponse(415, "UNSUPPORTED_MEDIA_TYPE",
                        absl::StrCat("the body must be application/json, not '", content_type, "'"));
  } else if (state == BodyState::kTooLarge) {
    out = ErrorResponse(413, "PAYLOAD_TOO_LARGE",
                        absl::StrCat("the body is larger than ", options_.max_body_bytes, " bytes"));
  } else if (state == BodyState::kUnreadable) {
    out = ErrorResponse(400, "INVALID_ARGUMENT", "the body could not be read (cut short or malformed chunks)");
  } else {
    HttpRequest req;
    req.method = route.method;
    if (body != nullptr) req.body = *body;
    req.authorization = r.get_header_value("Authorization");
    for (size_t i = 1; i < r.matches.size(); ++i) req.path_params.push_back(r.matches[i].str());
    req.query = [&r](const std::string& key) { return r.get_param_value(key); };
    out = route.handler(req);
  }
  // A body left unread (or read in part) must not be taken for the next request.
  if (route.method == "POST" && state != BodyState::kRead) res.set_header("Connection", "close");
  res.status = out.status;
  res.set_content(out.body, out.content_type);
  metrics_->AddInFlight(-1);
  metrics_->RecordRequest(route.method, route.path, out.status,
                          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
}

void HttpServer::Handle(const std::string& method, const std::string& path, HttpHandler handler) {
  routes_.push_back(absl::StrCat(method, " ", path));
  auto route = std::make_shared<const Route>(Route{method, path, std::move(handler)});
  if (method != "POST") {
    const auto serve = [this, route](const httplib::Request& r, httplib::Response& res) {
      Serve(*route, r, nullptr, BodyState::kNone, res);
    };
    if (method == "DELETE") {
      server_->Delete(PathRegex(path), serve);
    } else {
      server_->Get(PathRegex(path), serve);
    }
    return;
  }
  // POST bodies are read here, under our limit: cpp-httplib 0.11 applies its own only to bodies
  // with a Content-Length (not to chunked ones), and limits form-encoded ones (curl -d) to 8 KiB.
  server_->Post(PathRegex(path), [this, route](const httplib::Request& r, httplib::Response& res,
                                               const httplib::ContentReader& reader) {
    if (!JsonContentType(r.get_header_value("Content-Type"))) return Serve(*route, r, nullptr, BodyState::kNone, res);
    std::string body;
    BodyState state = BodyState::kRead;
    const bool read = reader([&](const char* data, size_t n) {
      if (body.size() + n > options_.max_body_bytes) {
        state = BodyState::kTooLarge;
        return false;
      }
      body.append(data, n);
      return true;
    });
    // cpp-httplib refuses a Content-Length over its limit (the same) before reading anything.
    if (!read && state == BodyState::kRead) {
      state = r.get_header_value<uint64_t>("Content-Length") > options_.max_body_bytes ? BodyState::kTooLarge
                                                                                       : BodyState::kUnreadable;
    }
    Serve(*route, r, &body, state, res);
  });
}

absl::Status HttpServer::ServeFiles(const std::string& url_prefix, const std::string& dir) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec) || !server_->set_mount_point(url_prefix, dir)) {
    return absl::NotFoundError(absl::StrCat("'", dir, "' is not a directory (for ", url_prefix, ")"));
  }
  routes_.push_back(absl::StrCat("GET ", url_prefix, "{file}"));
  return absl::OkStatus();
}

void HttpServer::ServeMetrics(std::function<void()> before_scrape) {
  Handle("GET", "/metrics", [this, before_scrape = std::move(before_scrape)](const HttpRequest&) {
    if (before_scrape) before_scrape();
    HttpResponse r;
    r.body = metrics_->Scrape();
    r.content_type = "text/plain; version=0.0.4; charset=utf-8";
    return r;
  });
}

void HttpServers::Stop() {
  if (http) http->Stop();
  if (metrics) metrics->Stop();
}

absl::StatusOr<HttpServers> StartHttpServers(const ServerMainOptions& main, HttpServer::Options http_options,
                                             Metrics* metrics,
                                             const std::function<absl::Status(HttpServer&)>& add_routes,
                                             const std::function<void()>& before_scrape) {
  HttpServers out;
  if (!main.http_listen.empty()) {
    http_options.listen = main.http_listen;
    absl::StatusOr<std::unique_ptr<HttpServer>> http = HttpServer::Bind(http_options, metrics);
    if (!http.ok()) return http.status();
    if (absl::Status s = add_routes(**http); !s.ok()) return s;
    (*http)->ServeMetrics(before_scrape);
    out.http = *std::move(http);
  }
  if (!main.metrics_listen.empty()) {
    absl::StatusOr<std::unique_ptr<HttpServer>> m = HttpServer::Bind({main.metrics_listen, 1 << 16, false}, metrics);
    if (!m.ok()) return m.status();
    (*m)->ServeMetrics(before_scrape);
    out.metrics = *std::move(m);
  }
  // Started only once both are bound, so that a failure leaves nothing running.
  if (out.http) {
    out.http->Start();
    spdlog::info("HTTP on {} (port {}): {}", main.http_listen, out.http->port(), out.http->RouteList());
    if (!main.http_port_file.empty()) WritePortFile(main.http_port_file, out.http->port());
  }
  if (out.metrics) {
    out.metrics->Start();
    spdlog::info("metrics on {} (port {}): GET /metrics", main.metrics_listen, out.metrics->port());
    if (!main.metrics_port_file.empty()) WritePortFile(main.metrics_port_file, out.metrics->port());
  }
  return out;
}

std::string HttpServer::RouteList() const { return absl::StrJoin(routes_, ", "); }

void HttpServer::Start() {
  thread_ = std::thread([this] {
    if (!server_->listen_after_bind()) spdlog::error("HTTP server on port {} stopped with an error", port_);
  });
  // Calls that arrive before the accept loop runs wait in the socket's backlog: nothing is lost.
}

void HttpServer::Stop() {
  if (!thread_.joinable()) return;
  server_->stop();
  thread_.join();
}

}  // namespace evr::server
