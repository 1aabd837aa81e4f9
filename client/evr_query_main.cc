// evr-query: one router call from the shell (plan, pareto, info), printed as a table, as the
// response's protobuf JSON (--json), and optionally written as GeoJSON (--geojson FILE).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <google/protobuf/util/json_util.h>
#include <grpcpp/grpcpp.h>

#include "absl/status/statusor.h"
#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "proto/router.grpc.pb.h"
#include "router/tools/flags.h"

namespace evr {
namespace {

namespace pb = ::evr::router::v1;

constexpr char kUsage[] = R"(usage:
  evr-query [--router ADDR] [--deadline-ms MS] plan --from WAYPOINT --to WAYPOINT
      [--depart EPOCH|now] [--battery KWH] [--preset NAME] [--soc X] [--reserve X]
      [--strategy adaptive|min-charge|charge-80|full-charge|fastest|economic] [--min-kw KW]
      [--exclude stations/N ...] [--csdb ADDR | --no-csdb] [--waits-fallback] [--scenario S]
      [--statistics] [--json] [--geojson FILE]
      [--end-soc X] [--min-arrival-soc X] [--min-charger-arrival-soc X] [--stop-overhead-s S]
      [--aux-power-kw KW] [--consumption-factor F] [--via WAYPOINT[@DWELL_S] ...] [--alternatives N]
      [--connectors TYPE,...] [--max-ac-kw KW] [--max-dc-kw KW]
      [--latest-departure EPOCH [--earliest-departure EPOCH] [--departure-step-s S]
       [--minimize total|arrival]] [--csdb-now EPOCH]
  evr-query [--router ADDR] pareto --from WAYPOINT --to WAYPOINT [--budget KWH] [--epsilon E]
      [--costs-only] [--json] [--geojson FILE]
  evr-query [--router ADDR] info [--stations] [--json]
  evr-query [--router ADDR] range --from WAYPOINT [--battery KWH] [--preset NAME] [--soc X]
      [--reserve X] [--end-soc X] [--min-arrival-soc X] [--min-charger-arrival-soc X]
      [--aux-power-kw KW] [--consumption-factor F] [--max-stops N] [--sectors N] [--min-kw KW]
      [--exclude stations/N ...] [--nodes] [--json] [--geojson FILE]

WAYPOINT is LAT,LNG (snapped to the nearest road within 5 km), stations/N or nodes/N.
TYPE is a connector: type2, ccs, chademo, tesla, schuko, type1, cee or other (default: the
preset's, else every charge point fits).
--router defaults to 127.0.0.1:50051, --deadline-ms to 60000. Waits come from the router's
--csdb unless --csdb names another or --no-csdb turns them off; without --csdb, a CSDB that
cannot be reached gives zero waits (flagged), with --csdb it is an error unless --waits-fallback.
--latest-departure asks for the best departure between --depart (or --earliest-departure) and
it, every --departure-step-s (default 900, at most 96 candidates), by least total time or
earliest arrival (--minimize, default total). --csdb-now sets the CSDB's clock for the waits.
Exit codes: 0 ok, 1 the call failed (the gRPC status is printed), 2 bad command line.
)";

struct Args {
  std::string router = "127.0.0.1:50051";
  int64_t deadline_ms = 60'000;
  std::string command;
  std::map<std::string, std::string> values;
  std::vector<std::string> excluded;
  std::vector<std::string> vias;
  bool json = false, statistics = false, no_csdb = false, stations = false, waits_fallback = false;
  bool costs_only = false;
  bool nodes = false;
};

absl::Status Usage(const std::string& message) { return absl::InvalidArgumentError(message); }

void AddFlags(Flags& flags, Args& a) {
  flags.String("--router", "ADDR", &a.router, "router-server (default 127.0.0.1:50051)");
  flags.Value("--deadline-ms", "MS", "deadline of the call (default 60000)", [&a](const std::string& v) {
    if (!absl::SimpleAtoi(v, &a.deadline_ms) || a.deadline_ms <= 0) {
      return absl::InvalidArgumentError("must be a positive number of milliseconds");
    }
    return absl::OkStatus();
  });
  // Checked when the request is built, as before: the command decides which of them count.
  static const char* const kValued[][3] = {{"--from", "WAYPOINT", "origin"},
                                           {"--to", "WAYPOINT", "destination"},
                                           {"--depart", "EPOCH|now", "departure time"},
                                           {"--battery", "KWH", "battery capacity"},
                                           {"--preset", "NAME", "vehicle preset"},
                                           {"--soc", "X", "initial state of charge"},
                                           {"--reserve", "X", "reserve state of charge"},
                                           {"--end-soc", "X", "the most a stop charges to (default 0.99)"},
                                           {"--min-arrival-soc", "X", "least SOC at the destination"},
                                           {"--min-charger-arrival-soc", "X", "least SOC at each stop"},
                                           {"--stop-overhead-s", "S", "seconds added to every stop"},
                                           {"--aux-power-kw", "KW", "auxiliary power (heating, A/C)"},
                                           {"--consumption-factor", "F", "factor on B(v) energy"},
                                           {"--connectors", "TYPE,...", "connectors the car takes"},
                                           {"--max-ac-kw", "KW", "the car's cap on AC points"},
                                           {"--max-dc-kw", "KW", "the car's cap on DC points"},
                                           {"--alternatives", "N", "further plans with other stations"},
                                           {"--latest-departure", "EPOCH", "best departure up to this time"},
                                           {"--earliest-departure", "EPOCH", "best departure from this time"},
                                           {"--departure-step-s", "S", "between candidate departures"},
                                           {"--minimize", "total|arrival", "what the best departure minimises"},
                                           {"--csdb-now", "EPOCH", "the CSDB's clock for the waits"},
                                           {"--strategy", "NAME", "charging strategy"},
                                           {"--min-kw", "KW", "slowest station to use"},
                                           {"--csdb", "ADDR", "the CSDB for waits"},
                                           {"--scenario", "S", "CSDB scenario"},
                                           {"--geojson", "FILE", "write the routes as GeoJSON"},
                                           {"--budget", "KWH", "energy budget (pareto)"},
                                           {"--epsilon", "E", "Pareto epsilon"},
                                           {"--max-stops", "N", "range: charging stops allowed (default 0)"},
                                           {"--sectors", "N", "range: sectors of the outline (default 72)"}};
  for (const auto& [name, value_name, help] : kValued) {
    flags.Value(name, value_name, help, [&a, name = std::string(name)](const std::string& v) {
      a.values[name] = v;
      return absl::OkStatus();
    });
  }
  flags.Repeated("--exclude", "stations/N", "a station not to use; repeatable", [&a](const std::string& v) {
    a.excluded.push_back(v);
    return absl::OkStatus();
  });
  flags.Repeated("--via", "WAYPOINT[@DWELL_S]", "an intermediate waypoint, in order; repeatable",
                 [&a](const std::string& v) {
                   a.vias.push_back(v);
                   return absl::OkStatus();
                 });
  flags.Switch("--json", &a.json, true, "print the response as protobuf JSON");
  flags.Switch("--statistics", &a.statistics, true, "plan with the CSDB's statistics");
  flags.Switch("--no-csdb", &a.no_csdb, true, "no waits");
  flags.Switch("--waits-fallback", &a.waits_fallback, true, "zero waits if --csdb cannot be reached");
  flags.Switch("--stations", &a.stations, true, "info: list the stations");
  flags.Switch("--costs-only", &a.costs_only, true, "pareto: times and energies only (no lengths, no paths)");
  flags.Switch("--nodes", &a.nodes, true, "range: return the reachable nodes (with --json)");
  flags.Positional("COMMAND", "plan, pareto, info or range", [&a](const std::string& v) {
    a.command = v;
    return absl::OkStatus();
  });
}

// What single flags cannot tell: the command and the flags it needs.
absl::Status CheckArgs(const Args& a) {
  if (a.command != "plan" && a.command != "pareto" && a.command != "info" && a.command != "range") {
    return Usage(a.command.empty() ? "a command is required: plan, pareto, info or range"
                                   : absl::StrCat("unknown command '", a.command, "'"));
  }
  if (a.command == "range" && (!a.values.count("--from") || a.values.count("--to"))) {
    return Usage("range needs --from (and no --to)");
  }
  if (a.command != "info" && a.command != "range" && (!a.values.count("--from") || !a.values.count("--to"))) {
    return Usage(absl::StrCat(a.command, " needs --from and --to"));
  }
  if (!a.values.count("--csdb") && a.no_csdb && a.values.count("--scenario")) {
    return Usage("--scenario needs the CSDB (drop --no-csdb)");
  }
  if (a.values.count("--csdb") && a.no_csdb) return Usage("--csdb and --no-csdb exclude each other");
  if (a.costs_only && a.values.count("--geojson")) return Usage("--costs-only leaves out the paths --geojson needs");
  return absl::OkStatus();
}

absl::StatusOr<double> Number(const Args& a, const std::string& flag) {
  double v = 0;
  if (!absl::SimpleAtod(a.values.at(flag), &v) || !std::isfinite(v)) {
    return Usage(absl::StrCat(flag, " must be a number, got '", a.values.at(flag), "'"));
  }
  return v;
}

absl::Status ParseWaypoint(const std::string& text, const char* flag, pb::Waypoint* out) {
  absl::string_view rest = text;
  uint32_t id = 0;
  if (absl::StartsWith(text, "stations/")) {
    out->set_station(text);  // the server checks the number
    return absl::OkStatus();
  }
  if (absl::ConsumePrefix(&rest, "nodes/")) {
    if (!absl::SimpleAtoi(rest, &id)) return Usage(absl::StrCat(flag, ": bad node '", text, "'"));
    out->set_node(id);
    return absl::OkStatus();
  }
  std::vector<std::string> parts = absl::StrSplit(text, ',');
  double lat = 0, lng = 0;
  if (parts.size() != 2 || !absl::SimpleAtod(parts[0], &lat) || !absl::SimpleAtod(parts[1], &lng)) {
    return Usage(absl::StrCat(flag, " must be LAT,LNG, stations/N or nodes/N, got '", text, "'"));
  }
  out->mutable_location()->set_lat(lat);
  out->mutable_location()->set_lng(lng);
  return absl::OkStatus();
}

std::string Clock(double epoch_s) {
  const std::time_t t = static_cast<std::time_t>(std::floor(epoch_s));
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof(buf), "%m-%d %H:%M", &tm);
  return buf;
}

std::string Duration(double s) {
  const int64_t m = std::llround(s / 60);
  return absl::StrFormat("%dh%02dm", m / 60, m % 60);
}

std::string Snapped(const pb::SnappedWaypoint& w) {
  return absl::StrFormat("node %u (%.5f, %.5f)%s", w.node(), w.location().lat(), w.location().lng(),
                         w.distance_m() > 0 ? absl::StrFormat(", %.0f m from the point given", w.distance_m()) : "");
}

std::string Json(const google::protobuf::Message& m) {
  std::string out;
  google::protobuf::util::JsonPrintOptions options;
  options.add_whitespace = true;
  options.preserve_proto_field_names = true;
  (void)google::protobuf::util::MessageToJsonString(m, &out, options);
  return out;
}

// A FeatureCollection of the routes' features (as the server made them) and stops as Points.
bool WriteGeoJson(const std::string& path, const std::vector<const pb::Route*>& routes,
                  const std::vector<const pb::Stop*>& stops) {
  std::ofstream out(path);
  if (!out) return false;
  out << R"({"type":"FeatureCollection","features":[)";
  bool first = true;
  for (const pb::Route* r : routes) {
    if (r->geojson().empty()) continue;
    out << (first ? "" : ",") << "\n" << r->geojson();
    first = false;
  }
  for (const pb::Stop* s : stops) {
    out << (first ? "" : ",") << "\n"
        << absl::StrFormat(R"({"type":"Feature","geometry":{"type":"Point","coordinates":[%.7f,%.7f]},)"
                           R"("properties":{"station":"%s","max_power_kw":%.1f,"expected_wait_s":%.1f,"charge_s":%.1f,)"
                           R"("soc_in":%.4f,"soc_out":%.4f}})",
                           s->location().lng(), s->location().lat(), s->station(), s->max_power_kw(),
                           s->expected_wait_s(), s->charge_s(), s->soc_in(), s->soc_out());
    first = false;
  }
  out << "\n]}\n";
  return static_cast<bool>(out);
}

int Failed(const grpc::Status& s) {
  static const char* const kNames[] = {
      "OK",        "CANCELLED",      "UNKNOWN",           "INVALID_ARGUMENT",   "DEADLINE_EXCEEDED",
      "NOT_FOUND", "ALREADY_EXISTS", "PERMISSION_DENIED", "RESOURCE_EXHAUSTED", "FAILED_PRECONDITION",
      "ABORTED",   "OUT_OF_RANGE",   "UNIMPLEMENTED",     "INTERNAL",           "UNAVAILABLE",
      "DATA_LOSS", "UNAUTHENTICATED"};
  const int code = static_cast<int>(s.error_code());
  std::fprintf(stderr, "evr-query: %s: %s\n", code >= 0 && code <= 16 ? kNames[code] : "UNKNOWN",
               s.error_message().c_str());
  return 1;
}

absl::StatusOr<pb::Strategy> ParseStrategy(const std::string& name) {
  static const std::map<std::string, pb::Strategy> kStrategies = {
      {"adaptive", pb::STRATEGY_ADAPTIVE},   {"min-charge", pb::STRATEGY_MIN_CHARGE},
      {"charge-80", pb::STRATEGY_CHARGE_80}, {"full-charge", pb::STRATEGY_FULL_CHARGE},
      {"fastest", pb::STRATEGY_FASTEST},     {"economic", pb::STRATEGY_ECONOMIC}};
  auto it = kStrategies.find(name);
  if (it == kStrategies.end()) return Usage(absl::StrCat("unknown --strategy '", name, "'"));
  return it->second;
}

// --via WAYPOINT or WAYPOINT@DWELL_S.
absl::Status ParseVia(const std::string& text, pb::Via* out) {
  const size_t at = text.rfind('@');
  if (at != std::string::npos) {
    double dwell = 0;
    if (!absl::SimpleAtod(text.substr(at + 1), &dwell) || !std::isfinite(dwell)) {
      return Usage(absl::StrCat("--via: the dwell after '@' must be seconds, got '", text.substr(at + 1), "'"));
    }
    out->set_dwell_s(dwell);
  }
  return ParseWaypoint(text.substr(0, at), "--via", out->mutable_point());
}

// --latest-departure and its companions into departure_window (which any of them sets; the
// server checks the values), and --csdb-now.
absl::Status ParseDepartureWindow(const Args& a, pb::PlanChargingRouteRequest* req) {
  pb::DepartureWindow window;
  bool any = false;
  const std::pair<const char*, void (pb::DepartureWindow::*)(double)> numeric[] = {
      {"--latest-departure", &pb::DepartureWindow::set_latest},
      {"--earliest-departure", &pb::DepartureWindow::set_earliest},
      {"--departure-step-s", &pb::DepartureWindow::set_step_s}};
  for (const auto& [flag, setter] : numeric) {
    if (!a.values.count(flag)) continue;
    absl::StatusOr<double> x = Number(a, flag);
    if (!x.ok()) return x.status();
    (window.*setter)(*x);
    any = true;
  }
  if (a.values.count("--minimize")) {
    const std::string& m = a.values.at("--minimize");
    if (m != "total" && m != "arrival")
      return Usage(absl::StrCat("--minimize must be total or arrival, got '", m, "'"));
    window.set_minimize(m == "total" ? pb::MINIMIZE_TOTAL : pb::MINIMIZE_ARRIVAL);
    any = true;
  }
  if (any) *req->mutable_departure_window() = window;
  if (a.values.count("--csdb-now")) {
    absl::StatusOr<double> now = Number(a, "--csdb-now");
    if (!now.ok()) return now.status();
    req->mutable_csdb()->set_now(*now);
  }
  return absl::OkStatus();
}

// The vehicle flags plan and range share.
absl::Status ParseVehicle(const Args& a, const char* command, pb::Vehicle* v) {
  if (a.values.count("--preset")) v->set_preset(a.values.at("--preset"));
  const std::pair<const char*, void (pb::Vehicle::*)(double)> numeric[] = {
      {"--battery", &pb::Vehicle::set_battery_kwh},
      {"--soc", &pb::Vehicle::set_initial_soc},
      {"--reserve", &pb::Vehicle::set_reserve_soc},
      {"--end-soc", &pb::Vehicle::set_end_soc},
      {"--min-arrival-soc", &pb::Vehicle::set_min_arrival_soc},
      {"--min-charger-arrival-soc", &pb::Vehicle::set_min_charger_arrival_soc},
      {"--aux-power-kw", &pb::Vehicle::set_aux_power_kw},
      {"--consumption-factor", &pb::Vehicle::set_consumption_factor},
      {"--max-ac-kw", &pb::Vehicle::set_max_ac_kw},
      {"--max-dc-kw", &pb::Vehicle::set_max_dc_kw}};
  for (const auto& [flag, setter] : numeric) {
    if (!a.values.count(flag)) continue;
    absl::StatusOr<double> x = Number(a, flag);
    if (!x.ok()) return x.status();
    (v->*setter)(*x);
  }
  if (a.values.count("--connectors")) {
    for (absl::string_view name : absl::StrSplit(a.values.at("--connectors"), ',', absl::SkipWhitespace())) {
      pb::Connector c = pb::CONNECTOR_UNSPECIFIED;
      if (!pb::Connector_Parse(absl::StrCat("CONNECTOR_", absl::AsciiStrToUpper(absl::StripAsciiWhitespace(name))),
                               &c) ||
          c == pb::CONNECTOR_UNSPECIFIED) {
        return Usage(absl::StrCat("--connectors: unknown connector '", name,
                                  "' (type2, ccs, chademo, tesla, schuko, type1, cee, other)"));
      }
      v->add_connectors(c);
    }
  }
  if (!a.values.count("--preset") && !a.values.count("--battery"))
    return Usage(absl::StrCat(command, " needs --battery or --preset"));
  return absl::OkStatus();
}

absl::Status ParseStationFilter(const Args& a, pb::StationFilter* filter) {
  if (a.values.count("--min-kw")) {
    absl::StatusOr<double> kw = Number(a, "--min-kw");
    if (!kw.ok()) return kw.status();
    filter->set_min_power_kw(*kw);
  }
  for (const std::string& s : a.excluded) filter->add_exclude_stations(s);
  return absl::OkStatus();
}

// A count flag (--max-stops, --sectors); the server checks its range.
absl::StatusOr<uint32_t> Count(const Args& a, const std::string& flag) {
  uint32_t n = 0;
  if (!absl::SimpleAtoi(a.values.at(flag), &n)) {
    return Usage(absl::StrCat(flag, " must be a count, got '", a.values.at(flag), "'"));
  }
  return n;
}

absl::StatusOr<pb::ComputeReachableRangeRequest> RangeRequest(const Args& a) {
  pb::ComputeReachableRangeRequest req;
  if (absl::Status s = ParseWaypoint(a.values.at("--from"), "--from", req.mutable_origin()); !s.ok()) return s;
  if (absl::Status s = ParseVehicle(a, "range", req.mutable_vehicle()); !s.ok()) return s;
  if (absl::Status s = ParseStationFilter(a, req.mutable_station_filter()); !s.ok()) return s;
  if (a.values.count("--max-stops")) {
    absl::StatusOr<uint32_t> n = Count(a, "--max-stops");
    if (!n.ok()) return n.status();
    req.set_max_charging_stops(*n);
  }
  if (a.values.count("--sectors")) {
    absl::StatusOr<uint32_t> n = Count(a, "--sectors");
    if (!n.ok()) return n.status();
    req.set_outline_sectors(*n);
  }
  req.set_include_nodes(a.nodes);
  return req;
}

absl::StatusOr<pb::PlanChargingRouteRequest> PlanRequest(const Args& a) {
  pb::PlanChargingRouteRequest req;
  if (absl::Status s = ParseWaypoint(a.values.at("--from"), "--from", req.mutable_origin()); !s.ok()) return s;
  if (absl::Status s = ParseWaypoint(a.values.at("--to"), "--to", req.mutable_destination()); !s.ok()) return s;
  if (a.values.count("--depart") && a.values.at("--depart") != "now") {
    absl::StatusOr<double> t = Number(a, "--depart");
    if (!t.ok()) return t.status();
    req.set_departure_time(*t);
  }
  if (absl::Status s = ParseVehicle(a, "plan", req.mutable_vehicle()); !s.ok()) return s;
  if (a.values.count("--strategy")) {
    absl::StatusOr<pb::Strategy> s = ParseStrategy(a.values.at("--strategy"));
    if (!s.ok()) return s.status();
    req.set_strategy(*s);
  }
  if (a.values.count("--alternatives")) {
    uint32_t n = 0;
    if (!absl::SimpleAtoi(a.values.at("--alternatives"), &n)) {
      return Usage(absl::StrCat("--alternatives must be a count, got '", a.values.at("--alternatives"), "'"));
    }
    req.set_alternatives(n);
  }
  if (a.values.count("--stop-overhead-s")) {
    absl::StatusOr<double> s = Number(a, "--stop-overhead-s");
    if (!s.ok()) return s.status();
    req.set_stop_overhead_s(*s);
  }
  if (absl::Status s = ParseStationFilter(a, req.mutable_station_filter()); !s.ok()) return s;
  for (const std::string& text : a.vias) {
    if (absl::Status s = ParseVia(text, req.add_vias()); !s.ok()) return s;
  }
  pb::CsdbOptions* csdb = req.mutable_csdb();
  csdb->set_enabled(!a.no_csdb);
  if (a.values.count("--csdb")) csdb->set_address(a.values.at("--csdb"));
  csdb->set_fallback_to_zero_waits(a.waits_fallback || !a.values.count("--csdb"));
  if (a.values.count("--scenario")) csdb->set_scenario(a.values.at("--scenario"));
  csdb->set_use_statistics(a.statistics);
  if (a.values.count("--geojson")) req.mutable_geometry()->set_geojson(true);
  if (absl::Status s = ParseDepartureWindow(a, &req); !s.ok()) return s;
  return req;
}

// The candidates of a departure window, the best marked, and what leaving at once would be.
void PrintDeparture(const pb::DepartureChoice& d) {
  std::printf("\nbest departure (least %s): %s UTC, waiting %.0f min less than leaving at %s\n",
              d.minimize() == "arrival" ? "arrival time" : "total time", Clock(d.best_departure_time()).c_str(),
              d.waiting_saved_s() / 60,
              d.candidates_size() > 0 ? Clock(d.candidates(0).departure_time()).c_str() : "-");
  std::printf("  %-12s %-11s %8s %8s\n", "depart", "arrive", "total", "waiting");
  for (int i = 0; i < d.candidates_size(); ++i) {
    const pb::DepartureCandidate& c = d.candidates(i);
    if (!c.reachable()) {
      std::printf("  %-12s unreachable\n", Clock(c.departure_time()).c_str());
      continue;
    }
    std::printf("%s %-12s %-11s %8s %8s\n", static_cast<uint32_t>(i) == d.best_index() ? " *" : "  ",
                Clock(c.departure_time()).c_str(), Clock(c.arrival_time()).c_str(), Duration(c.total_s()).c_str(),
                Duration(c.waiting_s()).c_str());
  }
  if (d.has_earliest()) {
    const pb::PlanTotals& t = d.earliest().totals();
    std::printf("leaving at %s instead: total %s (driving %s, waiting %s, charging %s), %d stops, arrival %s UTC\n",
                Clock(d.candidates(0).departure_time()).c_str(), Duration(t.total_s()).c_str(),
                Duration(t.driving_s()).c_str(), Duration(t.waiting_s()).c_str(), Duration(t.charging_s()).c_str(),
                d.earliest().stops_size(), Clock(t.arrival_time()).c_str());
  }
}

void PrintPlan(const pb::PlanChargingRouteResponse& r) {
  std::printf("from: %s\nto:   %s\nstrategy: %s%s\n\n", Snapped(r.origin()).c_str(), Snapped(r.destination()).c_str(),
              r.strategy().c_str(), r.waits_fallback() ? " (CSDB unreachable: waits are zero)" : "");
  std::printf("%-4s %-11s %-11s %9s %8s %8s %6s %6s\n", "leg", "depart", "arrive", "km", "time", "kWh", "SOC", "SOC");
  for (int i = 0; i < r.legs_size(); ++i) {
    const pb::Leg& l = r.legs(i);
    std::printf("%-4d %-11s %-11s %9.1f %8s %8.2f %6.2f %6.2f\n", i + 1, Clock(l.departure_time()).c_str(),
                Clock(l.arrival_time()).c_str(), l.route().length_m() / 1000, Duration(l.route().duration_s()).c_str(),
                l.route().energy_kwh(), l.soc_start(), l.soc_end());
    if (i < r.stops_size()) {
      const pb::Stop& s = r.stops(i);
      if (s.has_via()) {
        std::printf("  via %u %s  arrive %s  dwell %s\n", s.via(), s.station().empty() ? "(road)" : s.station().c_str(),
                    Clock(s.arrival_time()).c_str(), Duration(s.dwell_s()).c_str());
        if (s.charge_s() == 0) continue;
      }
      std::printf("  stop %-14s %5.0f kW x%-2u arrive %s  wait %s  charge %s  SOC %.2f -> %.2f (+%.1f kWh)%s\n",
                  s.station().c_str(), s.max_power_kw(), s.charge_points(), Clock(s.arrival_time()).c_str(),
                  Duration(s.expected_wait_s()).c_str(), Duration(s.charge_s()).c_str(), s.soc_in(), s.soc_out(),
                  s.energy_kwh(),
                  s.charge_power_kw() != s.max_power_kw()
                      ? absl::StrFormat("  at %.1f kW (fitting point)", s.charge_power_kw()).c_str()
                      : "");
    }
  }
  const pb::PlanTotals& t = r.totals();
  std::string overhead;
  if (t.overhead_s() > 0) absl::StrAppend(&overhead, ", stop overhead ", Duration(t.overhead_s()));
  if (t.dwell_s() > 0) absl::StrAppend(&overhead, ", dwell at vias ", Duration(t.dwell_s()));
  std::printf("\ntotal %s (driving %s, waiting %s, charging %s%s), %.1f km, %.1f kWh, %d stops, arrival %s UTC\n",
              Duration(t.total_s()).c_str(), Duration(t.driving_s()).c_str(), Duration(t.waiting_s()).c_str(),
              Duration(t.charging_s()).c_str(), overhead.c_str(), t.length_m() / 1000, t.energy_kwh(), r.stops_size(),
              Clock(t.arrival_time()).c_str());
  for (int i = 0; i < r.alternatives_size(); ++i) {
    const pb::AlternativePlan& alt = r.alternatives(i);
    std::string stations;
    for (const pb::Stop& s : alt.stops()) {
      if (!s.station().empty()) absl::StrAppend(&stations, " ", s.station());
    }
    std::printf("alternative %d: total %s (charging %s, waiting %s), %d stops:%s\n", i + 1,
                Duration(alt.totals().total_s()).c_str(), Duration(alt.totals().charging_s()).c_str(),
                Duration(alt.totals().waiting_s()).c_str(), alt.stops_size(), stations.c_str());
  }
  if (r.has_departure()) PrintDeparture(r.departure());
  std::printf("search %.1f ms, %llu expanded, %llu waits asked in %llu CSDB calls\n", r.stats().search_ms(),
              static_cast<unsigned long long>(r.stats().expanded()),
              static_cast<unsigned long long>(r.stats().oracle_queries()),
              static_cast<unsigned long long>(r.stats().csdb_calls()));
}

void PrintPareto(const pb::ComputeParetoRoutesResponse& r) {
  std::printf("from: %s\nto:   %s\n%d Pareto-optimal routes\n\n", Snapped(r.origin()).c_str(),
              Snapped(r.destination()).c_str(), r.routes_size());
  std::printf("%-4s %9s %9s %9s %7s\n", "#", "km", "time", "kWh", "cap");
  for (int i = 0; i < r.routes_size(); ++i) {
    const pb::Route& x = r.routes(i);
    std::printf("%-4d %9.1f %9s %9.2f %7s\n", i + 1, x.length_m() / 1000, Duration(x.duration_s()).c_str(),
                x.energy_kwh(), x.max_speed_kmh() > 0 ? absl::StrFormat("%.0f", x.max_speed_kmh()).c_str() : "-");
  }
  std::printf("search %.1f ms (%s)\n", r.stats().search_ms(), r.stats().search().c_str());
}

void PrintRange(const pb::ComputeReachableRangeResponse& r, uint32_t max_stops) {
  std::printf("from: %s\n", Snapped(r.origin()).c_str());
  std::printf("reachable with up to %u charging stops: %llu nodes, %u stations (%u usable as stops)\n", max_stops,
              static_cast<unsigned long long>(r.reachable_nodes()), r.reachable_stations(), r.stop_stations());
  std::printf("farthest node: %.1f km (straight line)\n", r.max_distance_m() / 1000);
  if (r.nodes_size() > 0 || r.nodes_truncated()) {
    std::printf("nodes returned: %d%s\n", r.nodes_size(), r.nodes_truncated() ? " (truncated)" : "");
  }
  std::printf("search %.1f ms, %llu nodes settled\n", r.stats().search_ms(),
              static_cast<unsigned long long>(r.stats().expanded()));
}

void PrintInfo(const pb::DatasetInfo& d) {
  std::printf("path: %s\nformat version: %u\nfingerprint: %s\nnodes: %llu\narcs: %llu\nstations: %u\n",
              d.path().c_str(), d.format_version(), d.fingerprint().c_str(), static_cast<unsigned long long>(d.nodes()),
              static_cast<unsigned long long>(d.arcs()), d.stations());
  std::printf("road km: %.1f\nbounding box: %.5f,%.5f .. %.5f,%.5f\n", d.total_length_km(), d.bbox_min().lat(),
              d.bbox_min().lng(), d.bbox_max().lat(), d.bbox_max().lng());
  std::string caps;
  for (double c : d.speed_level_caps_kmh())
    absl::StrAppend(&caps, caps.empty() ? "" : ", ", c == 0 ? "free" : absl::StrCat(c));
  std::string presets;
  for (const std::string& p : d.vehicle_presets()) absl::StrAppend(&presets, presets.empty() ? "" : ", ", p);
  std::printf("speed levels: %s\nstation trees: %s\nstation table: %s\nstation pairs: %s\n", caps.c_str(),
              d.has_station_trees() ? "yes" : "no", d.has_station_table() ? "yes" : "no",
              d.has_station_pairs() ? "yes" : "no");
  std::printf("station sets budget: %.1f kWh\nvehicle presets: %s\n", d.station_sets_budget_kwh(), presets.c_str());
  std::printf("plugs: %s\n", d.has_plugs() ? "yes" : "no");
  for (const pb::StationInfo& s : d.station_list()) {
    std::string plugs;
    for (const pb::ChargePointGroup& g : s.plugs()) {
      if (g.connectors().empty() && s.plugs_size() == 1) break;  // nothing known beyond the totals
      std::string names;
      for (int c : g.connectors()) {
        absl::StrAppend(&names, names.empty() ? "" : "+",
                        absl::AsciiStrToLower(pb::Connector_Name(static_cast<pb::Connector>(c)).substr(10)));
      }
      absl::StrAppend(&plugs, plugs.empty() ? "  " : ", ", names.empty() ? "any" : names, " ",
                      absl::StrFormat("%.1f", g.power_kw()), " kW x", g.points());
    }
    std::printf("%-14s %9.5f %9.5f node %-7u %2u points %6.1f kW%s\n", s.name().c_str(), s.location().lat(),
                s.location().lng(), s.node(), s.charge_points(), s.max_power_kw(), plugs.c_str());
  }
}

int RunRange(const Args& args, Flags& flags, pb::Router::Stub& stub, grpc::ClientContext& ctx,
             const std::string& geojson) {
  absl::StatusOr<pb::ComputeReachableRangeRequest> req = RangeRequest(args);
  if (!req.ok()) return flags.UsageError(req.status().message());
  pb::ComputeReachableRangeResponse resp;
  if (grpc::Status s = stub.ComputeReachableRange(&ctx, *req, &resp); !s.ok()) return Failed(s);
  if (args.json)
    std::printf("%s\n", Json(resp).c_str());
  else
    PrintRange(resp, req->max_charging_stops());
  if (!geojson.empty()) {
    std::ofstream out(geojson);
    out << R"({"type":"FeatureCollection","features":[)"
        << "\n"
        << resp.outline_geojson() << ",\n"
        << absl::StrFormat(R"({"type":"Feature","geometry":{"type":"Point","coordinates":[%.7f,%.7f]},)"
                           R"("properties":{"origin_node":%u}})",
                           resp.origin().location().lng(), resp.origin().location().lat(), resp.origin().node())
        << "\n]}\n";
    if (!out) {
      std::fprintf(stderr, "evr-query: cannot write '%s'\n", geojson.c_str());
      return 1;
    }
  }
  return 0;
}

int Run(int argc, char** argv) {
  Args args;
  Flags flags("evr-query", kUsage);
  AddFlags(flags, args);
  if (std::optional<int> rc = flags.Parse(argc, argv)) return *rc;
  if (absl::Status s = CheckArgs(args); !s.ok()) return flags.UsageError(s.message());
  auto stub = pb::Router::NewStub(grpc::CreateChannel(args.router, grpc::InsecureChannelCredentials()));
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::milliseconds(args.deadline_ms));
  const std::string geojson = args.values.count("--geojson") ? args.values.at("--geojson") : "";

  if (args.command == "info") {
    pb::GetDatasetInfoRequest req;
    req.set_include_stations(args.stations);
    pb::DatasetInfo resp;
    if (grpc::Status s = stub->GetDatasetInfo(&ctx, req, &resp); !s.ok()) return Failed(s);
    if (args.json)
      std::printf("%s\n", Json(resp).c_str());
    else
      PrintInfo(resp);
    return 0;
  }
  if (args.command == "pareto") {
    pb::ComputeParetoRoutesRequest req;
    absl::Status bad = ParseWaypoint(args.values.at("--from"), "--from", req.mutable_origin());
    if (bad.ok()) bad = ParseWaypoint(args.values.at("--to"), "--to", req.mutable_destination());
    if (bad.ok() && args.values.count("--budget")) {
      absl::StatusOr<double> b = Number(args, "--budget");
      bad = b.status();
      if (b.ok()) req.set_energy_budget_kwh(*b);
    }
    if (bad.ok() && args.values.count("--epsilon")) {
      absl::StatusOr<double> e = Number(args, "--epsilon");
      bad = e.status();
      if (e.ok()) req.set_epsilon(*e);
    }
    if (!bad.ok()) return flags.UsageError(bad.message());
    if (!geojson.empty()) req.mutable_geometry()->set_geojson(true);
    req.set_costs_only(args.costs_only);
    pb::ComputeParetoRoutesResponse resp;
    if (grpc::Status s = stub->ComputeParetoRoutes(&ctx, req, &resp); !s.ok()) return Failed(s);
    if (args.json)
      std::printf("%s\n", Json(resp).c_str());
    else
      PrintPareto(resp);
    if (!geojson.empty()) {
      std::vector<const pb::Route*> routes;
      for (const pb::Route& r : resp.routes()) routes.push_back(&r);
      if (!WriteGeoJson(geojson, routes, {})) {
        std::fprintf(stderr, "evr-query: cannot write '%s'\n", geojson.c_str());
        return 1;
      }
    }
    return 0;
  }
  if (args.command == "range") return RunRange(args, flags, *stub, ctx, geojson);
  absl::StatusOr<pb::PlanChargingRouteRequest> req = PlanRequest(args);
  if (!req.ok()) return flags.UsageError(req.status().message());
  pb::PlanChargingRouteResponse resp;
  if (grpc::Status s = stub->PlanChargingRoute(&ctx, *req, &resp); !s.ok()) return Failed(s);
  if (args.json)
    std::printf("%s\n", Json(resp).c_str());
  else
    PrintPlan(resp);
  if (!geojson.empty()) {
    std::vector<const pb::Route*> routes;
    std::vector<const pb::Stop*> stops;
    for (const pb::Leg& l : resp.legs()) routes.push_back(&l.route());
    for (const pb::Stop& s : resp.stops()) stops.push_back(&s);
    if (!WriteGeoJson(geojson, routes, stops)) {
      std::fprintf(stderr, "evr-query: cannot write '%s'\n", geojson.c_str());
      return 1;
    }
  }
  return 0;
}

}  // namespace
}  // namespace evr

int main(int argc, char** argv) { return evr::Run(argc, argv); }
