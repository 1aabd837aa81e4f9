#include "server/router_http.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <map>
#include <mutex>
#include <unordered_set>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "proto/router.grpc.pb.h"
#include "router/base/geo.h"
#include "server/server_main.h"

namespace evr::server {
namespace {

constexpr int kMaxZoom = 18;
// A map tile is 256 pixels wide; a cell of about three keeps the drawing dense but light.
constexpr double kCellPixels = 3;

using RouterStub = routerpb::Router::Stub;

HttpResponse Plan(RouterStub& stub, const HttpRequest& req) {
  routerpb::PlanChargingRouteRequest in;
  if (absl::Status s = ParseJsonBody(req.body, &in); !s.ok()) {
    return ErrorResponse(400, "INVALID_ARGUMENT", std::string(s.message()));
  }
  return CallUnary<routerpb::PlanChargingRouteResponse>(
      req, [&](grpc::ClientContext* ctx, routerpb::PlanChargingRouteResponse* out) {
        return stub.PlanChargingRoute(ctx, in, out);
      });
}

HttpResponse Pareto(RouterStub& stub, const HttpRequest& req) {
  routerpb::ComputeParetoRoutesRequest in;
  if (absl::Status s = ParseJsonBody(req.body, &in); !s.ok()) {
    return ErrorResponse(400, "INVALID_ARGUMENT", std::string(s.message()));
  }
  return CallUnary<routerpb::ComputeParetoRoutesResponse>(
      req, [&](grpc::ClientContext* ctx, routerpb::ComputeParetoRoutesResponse* out) {
        return stub.ComputeParetoRoutes(ctx, in, out);
      });
}

HttpResponse Range(RouterStub& stub, const HttpRequest& req) {
  routerpb::ComputeReachableRangeRequest in;
  if (absl::Status s = ParseJsonBody(req.body, &in); !s.ok()) {
    return ErrorResponse(400, "INVALID_ARGUMENT", std::string(s.message()));
  }
  return CallUnary<routerpb::ComputeReachableRangeResponse>(
      req, [&](grpc::ClientContext* ctx, routerpb::ComputeReachableRangeResponse* out) {
        return stub.ComputeReachableRange(ctx, in, out);
      });
}

HttpResponse Dataset(RouterStub& stub, const HttpRequest& req) {
  routerpb::GetDatasetInfoRequest in;
  const std::string stations = req.query("include_stations");
  if (stations == "true" || stations == "1") {
    in.set_include_stations(true);
  } else if (!stations.empty() && stations != "false" && stations != "0") {
    return ErrorResponse(400, "INVALID_ARGUMENT", "include_stations must be true or false");
  }
  return CallUnary<routerpb::DatasetInfo>(
      req, [&](grpc::ClientContext* ctx, routerpb::DatasetInfo* out) { return stub.GetDatasetInfo(ctx, in, out); });
}

// One simplified network per zoom level, made on first use: the network is immutable.
class NetworkCache {
 public:
  explicit NetworkCache(const RoadNetworkView& net) : net_(net) {}
  HttpResponse Get(const HttpRequest& req) {
    int zoom = 12;
    if (const std::string z = req.query("zoom"); !z.empty()) {
      if (z.size() > 2 || !std::all_of(z.begin(), z.end(), [](char c) { return c >= '0' && c <= '9'; })) {
        return ErrorResponse(400, "INVALID_ARGUMENT", absl::StrCat("zoom must be 0..", kMaxZoom, ", got '", z, "'"));
      }
      zoom = std::min(std::stoi(z), kMaxZoom);
    }
    std::lock_guard<std::mutex> lock(mu_);
    std::string& json = by_zoom_[zoom];
    if (json.empty()) json = NetworkJson(net_, zoom);
    HttpResponse r;
    r.body = json;
    return r;
  }

 private:
  const RoadNetworkView& net_;
  std::mutex mu_;
  std::map<int, std::string> by_zoom_;
};

}  // namespace

std::string DefaultWebDir() {
#ifdef EVR_DEFAULT_WEB_DIR
  return EVR_DEFAULT_WEB_DIR;
#else
  return "server/web";
#endif
}

std::string NetworkJson(const RoadNetworkView& net, int zoom) {
  const double cell = 360.0 / std::pow(2.0, zoom) / 256.0 * kCellPixels;
  const auto cell_of = [cell](LatLon p) {
    const auto x = static_cast<int64_t>(std::floor(p.lon / cell));
    const auto y = static_cast<int64_t>(std::floor(p.lat / cell));
    return static_cast<uint64_t>((y + (1 << 30)) << 32) ^ static_cast<uint64_t>(x + (1 << 30));
  };
  std::unordered_set<uint64_t> seen;
  std::string out = absl::StrCat("{\"zoom\": ", zoom, ", \"cell_deg\": ", cell, ", \"lines\": [");
  bool first = true;
  // One segment per unordered pair of cells: the two directions of a road draw once, and points
  // closer than a cell (invisible at this zoom) are skipped.
  const auto add = [&](LatLon a, LatLon b) {
    const uint64_t ca = cell_of(a), cb = cell_of(b);
    if (ca == cb) return false;
    if (seen.insert(std::min(ca, cb) * 0x9E3779B97F4A7C15ULL ^ std::max(ca, cb)).second) {
      // Seven decimals: the data set's fixed-point coordinates exactly.
      absl::StrAppendFormat(&out, "%s%.7f,%.7f,%.7f,%.7f", first ? "" : ",", a.lat, a.lon, b.lat, b.lon);
      first = false;
    }
    return true;
  };
  const bool has_geometry = net.first_geometry.size() == net.head.size() + 1;
  for (uint32_t u = 0; u + 1 < net.first_out.size(); ++u) {
    for (uint32_t arc = net.first_out[u]; arc < net.first_out[u + 1]; ++arc) {
      // The arc's shape, tail to head: a segment ends where a point leaves the last one's cell.
      LatLon last = FromFixed(net.node_coord[u]);
      if (has_geometry) {
        for (uint32_t g = net.first_geometry[arc]; g < net.first_geometry[arc + 1]; ++g) {
          const LatLon p = FromFixed(net.geometry[g]);
          if (add(last, p)) last = p;
        }
      }
      add(last, FromFixed(net.node_coord[net.head[arc]]));
    }
  }
  return out + "]}";
}

absl::Status AddRouterRoutes(HttpServer& http, std::shared_ptr<grpc::Channel> channel, const RoutingData& data,
                             const RouterHttpOptions& options) {
  std::shared_ptr<RouterStub> stub = routerpb::Router::NewStub(channel);
  http.Handle("POST", "/v1/plan", [stub](const HttpRequest& r) { return Plan(*stub, r); });
  http.Handle("POST", "/v1/pareto", [stub](const HttpRequest& r) { return Pareto(*stub, r); });
  http.Handle("GET", "/v1/dataset", [stub](const HttpRequest& r) { return Dataset(*stub, r); });
  http.Handle("POST", "/v1/range", [stub](const HttpRequest& r) { return Range(*stub, r); });
  // What the page cannot know by itself: where the CSDB's HTTP API is.
  http.Handle("GET", "/v1/map-config", [url = options.map_csdb_url](const HttpRequest&) {
    HttpResponse r;
    r.body = absl::StrCat("{\"csdb_url\": ", JsonString(url), "}");
    return r;
  });
  auto network = std::make_shared<NetworkCache>(data.network);
  http.Handle("GET", "/v1/network", [network](const HttpRequest& r) { return network->Get(r); });
  const std::string index = (std::filesystem::path(options.web_dir) / "index.html").string();
  if (!std::filesystem::exists(index)) {
    return absl::NotFoundError(absl::StrCat("the map page '", index, "' is missing (--web-dir)"));
  }
  // Read on every call, so that an edited page shows without a restart.
  http.Handle("GET", "/", [index](const HttpRequest&) {
    absl::StatusOr<std::string> page = ReadWholeFile(index);
    if (!page.ok()) return ErrorResponse(404, "NOT_FOUND", std::string(page.status().message()));
    HttpResponse r;
    r.body = *std::move(page);
    r.content_type = "text/html; charset=utf-8";
    return r;
  });
  if (absl::Status s = http.ServeFiles("/web/", options.web_dir); !s.ok()) return s;
  if (absl::Status s = http.ServeFiles("/leaflet/", options.leaflet_dir); !s.ok()) {
    return absl::NotFoundError(absl::StrCat(s.message(), "; install libjs-leaflet or pass --leaflet-dir"));
  }
  return absl::OkStatus();
}

std::function<void()> AddRouterGauges(Metrics& m, std::shared_ptr<grpc::Channel> channel, RouterService& service) {
  std::unique_ptr<RouterStub> stub = routerpb::Router::NewStub(std::move(channel));
  routerpb::DatasetInfo info;
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
  if (stub->GetDatasetInfo(&ctx, routerpb::GetDatasetInfoRequest(), &info).ok()) {
    m.Gauge("evr_dataset_info", "The served data set (value 1)",
            {{"path", info.path()},
             {"fingerprint", info.fingerprint()},
             {"format_version", absl::StrCat(info.format_version())}})
        .Set(1);
    m.Gauge("evr_dataset_nodes", "Road network nodes of the data set").Set(static_cast<double>(info.nodes()));
    m.Gauge("evr_dataset_arcs", "Road network arcs of the data set").Set(static_cast<double>(info.arcs()));
    m.Gauge("evr_dataset_stations", "Charging stations of the data set").Set(info.stations());
    m.Gauge("evr_dataset_length_km", "Road length of the data set").Set(info.total_length_km());
  }
  m.Gauge("evr_router_search_threads", "Searches that run at once").Set(service.threads());
  prometheus::Gauge& interrupted =
      m.Gauge("evr_router_interrupted_searches", "Searches stopped by a deadline or a cancellation since the start");
  return [&service, &interrupted] { interrupted.Set(static_cast<double>(service.interrupted_searches())); };
}

}  // namespace evr::server
