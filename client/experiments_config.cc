#include "client/experiments_config.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "absl/strings/ascii.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"

namespace evr {
namespace {

absl::StatusOr<std::vector<std::string>> ParseList(std::string_view value) {
  std::vector<std::string> out;
  for (absl::string_view part : absl::StrSplit(absl::string_view(value.data(), value.size()), ',')) {
    part = absl::StripAsciiWhitespace(part);
    if (part.empty()) return absl::InvalidArgumentError("empty list item");
    out.emplace_back(part);
  }
  return out;
}

absl::StatusOr<double> ParseShare(std::string_view text) {
  absl::string_view t(text.data(), text.size());
  const bool percent = absl::ConsumeSuffix(&t, "%");
  t = absl::StripAsciiWhitespace(t);
  double v = 0;
  if (!absl::SimpleAtod(t, &v) || !std::isfinite(v)) {
    return absl::InvalidArgumentError(absl::StrCat("'", std::string(text), "' is not a number"));
  }
  if (percent) v /= 100.0;
  if (v < 0 || v > 1) {
    return absl::InvalidArgumentError(
        absl::StrCat("penetration '", std::string(text), "' is outside 0..1 (or 0..100%)"));
  }
  return v;
}

absl::StatusOr<std::vector<double>> ParseShares(std::string_view value) {
  absl::StatusOr<std::vector<std::string>> items = ParseList(value);
  if (!items.ok()) return items.status();
  std::vector<double> out;
  for (const std::string& item : *items) {
    absl::StatusOr<double> v = ParseShare(item);
    if (!v.ok()) return v.status();
    out.push_back(*v);
  }
  return out;
}

absl::StatusOr<bool> ParseBool(std::string_view value) {
  const std::string v = absl::AsciiStrToLower(absl::string_view(value.data(), value.size()));
  if (v == "true" || v == "yes" || v == "1" || v == "on") return true;
  if (v == "false" || v == "no" || v == "0" || v == "off") return false;
  return absl::InvalidArgumentError(absl::StrCat("'", v, "' is not true/false"));
}

template <typename Int>
absl::Status ParseCount(std::string_view value, Int min, Int& out) {
  Int v = 0;
  if (!absl::SimpleAtoi(absl::string_view(value.data(), value.size()), &v) || v < min) {
    return absl::InvalidArgumentError(absl::StrCat("'", std::string(value), "' is not a whole number >= ", min));
  }
  out = v;
  return absl::OkStatus();
}

}  // namespace

absl::Status SetConfigValue(ExperimentConfig& c, std::string_view key_in, std::string_view value) {
  std::string key(key_in);
  std::replace(key.begin(), key.end(), '-', '_');  // flags use dashes, files may use either
  auto assign_bool = [&](bool& out) -> absl::Status {
    absl::StatusOr<bool> b = ParseBool(value);
    if (!b.ok()) return b.status();
    out = *b;
    return absl::OkStatus();
  };
  auto assign_shares = [&](std::vector<double>& out) -> absl::Status {
    absl::StatusOr<std::vector<double>> v = ParseShares(value);
    if (!v.ok()) return v.status();
    out = *v;
    return absl::OkStatus();
  };
  if (key == "router") {
    c.router = value;
  } else if (key == "csdb") {
    c.csdb = value;
  } else if (key == "fleet") {
    c.fleet = value;
  } else if (key == "gnuplot") {
    c.gnuplot = value;
  } else if (key == "scenario_prefix") {
    // The CSDB's scenario names: 1..63 of a-z, 0-9, '-', '_'; the run name takes up to ~35.
    const bool valid = !value.empty() && value.size() <= 24 && std::all_of(value.begin(), value.end(), [](char ch) {
      return (ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9') || ch == '-' || ch == '_';
    });
    if (!valid) {
      return absl::InvalidArgumentError(
          absl::StrCat("scenario_prefix '", std::string(value), "' must be 1 to 24 of a-z, 0-9, '-', '_'"));
    }
    c.scenario_prefix = value;
  } else if (key == "vehicles") {
    return ParseCount<int64_t>(value, 0, c.vehicles);
  } else if (key == "seeds") {
    return ParseCount<int>(value, 1, c.seeds);
  } else if (key == "first_seed") {
    return ParseCount<int>(value, 0, c.first_seed);
  } else if (key == "jobs") {
    return ParseCount<int>(value, 1, c.jobs);
  } else if (key == "penetrations") {
    return assign_shares(c.penetrations);
  } else if (key == "statistics_penetrations") {
    return assign_shares(c.statistics_penetrations);
  } else if (key == "strategy_penetrations") {
    return assign_shares(c.strategy_penetrations);
  } else if (key == "utilization_penetrations") {
    return assign_shares(c.utilization_penetrations);
  } else if (key == "penetration_experiment") {
    return assign_bool(c.penetration_experiment);
  } else if (key == "statistics_experiment") {
    return assign_bool(c.statistics_experiment);
  } else if (key == "strategy_statistics") {
    return assign_bool(c.strategy_statistics);
  } else if (key == "strategies") {
    if (absl::AsciiStrToLower(absl::string_view(value.data(), value.size())) == "none") {
      c.strategies.clear();
      return absl::OkStatus();
    }
    absl::StatusOr<std::vector<std::string>> v = ParseList(value);
    if (!v.ok()) return v.status();
    for (const std::string& s : *v) {
      const auto& all = PaperStrategies();
      if (std::find(all.begin(), all.end(), s) == all.end()) {
        return absl::InvalidArgumentError(absl::StrCat(
            "unknown strategy '", s, "' (adaptive, min-charge, charge-80, full-charge, fastest, economic)"));
      }
    }
    c.strategies = *v;
  } else if (key == "network") {
    if (value != "skeleton" && value != "germany-like") {
      return absl::InvalidArgumentError(
          absl::StrCat("network '", std::string(value), "' is neither skeleton nor germany-like"));
    }
    c.network = value;
  } else if (key == "trip_ends") {
    if (value != "uniform" && value != "population") {
      return absl::InvalidArgumentError(
          absl::StrCat("trip_ends '", std::string(value), "' is neither uniform nor population"));
    }
    c.trip_ends = value;
  } else if (key == "places") {
    c.places = value;
  } else if (key == "fleet_args") {
    c.fleet_args.clear();
    for (absl::string_view a : absl::StrSplit(absl::string_view(value.data(), value.size()), ' ', absl::SkipEmpty())) {
      c.fleet_args.emplace_back(a);
    }
  } else {
    return absl::InvalidArgumentError(absl::StrCat("unknown key '", std::string(key_in), "'"));
  }
  return absl::OkStatus();
}

absl::Status ParseConfig(std::string_view text, ExperimentConfig& config) {
  int line_number = 0;
  for (absl::string_view line : absl::StrSplit(absl::string_view(text.data(), text.size()), '\n')) {
    ++line_number;
    const size_t hash = line.find('#');
    if (hash != absl::string_view::npos) line = line.substr(0, hash);
    line = absl::StripAsciiWhitespace(line);
    if (line.empty()) continue;
    const size_t eq = line.find('=');
    if (eq == absl::string_view::npos) {
      return absl::InvalidArgumentError(
          absl::StrCat("line ", line_number, ": expected 'key = value', got '", line, "'"));
    }
    const absl::string_view key = absl::StripAsciiWhitespace(line.substr(0, eq));
    const absl::string_view value = absl::StripAsciiWhitespace(line.substr(eq + 1));
    if (key.empty()) return absl::InvalidArgumentError(absl::StrCat("line ", line_number, ": missing key"));
    const absl::Status s =
        SetConfigValue(config, std::string_view(key.data(), key.size()), std::string_view(value.data(), value.size()));
    if (!s.ok()) return absl::InvalidArgumentError(absl::StrCat("line ", line_number, ": ", s.message()));
  }
  return absl::OkStatus();
}

absl::Status ValidateConfig(const ExperimentConfig& c, bool need_servers) {
  if (need_servers && c.router.empty())
    return absl::InvalidArgumentError("need the router address (router = HOST:PORT)");
  if (need_servers && c.csdb.empty()) return absl::InvalidArgumentError("need the CSDB address (csdb = HOST:PORT)");
  if (c.penetration_experiment && c.penetrations.empty()) {
    return absl::InvalidArgumentError("penetrations is empty");
  }
  if (!c.strategies.empty() && c.strategy_penetrations.empty()) {
    return absl::InvalidArgumentError("strategies are set but strategy_penetrations is empty");
  }
  if ((c.trip_ends == "population") != !c.places.empty()) {
    return absl::InvalidArgumentError("trip_ends = population and places = FILE go together");
  }
  if (!c.penetration_experiment && !c.statistics_experiment && c.strategies.empty()) {
    return absl::InvalidArgumentError("nothing to run: no experiment is enabled");
  }
  return absl::OkStatus();
}

std::string ConfigKeysHelp() {
  return R"(  router = HOST:PORT              router-server address (required to run)
  csdb = HOST:PORT                csdb-server address (required to run)
  fleet = PATH                    evr-fleet binary (default: next to evr-experiments)
  vehicles = 5000                 vehicles per simulated day
  seeds = 10                      runs per setting, seeds first_seed..first_seed+seeds-1
  first_seed = 1
  penetration_experiment = true   experiment 1: adaptive, no statistics
  penetrations = 0,0.1,...,1      shares 0..1 or percentages (50%); default 0..1 in 0.1 steps
  statistics_experiment = true    experiment 2: adaptive with the statistics of the exp. 1 run
  statistics_penetrations =       default: penetrations above 0
  strategies = adaptive,min-charge,charge-80,full-charge,fastest,economic   (or none)
  strategy_penetrations = 0.5     experiment 3 at these penetrations
  strategy_statistics = true      experiment 3 with statistics, as in the paper
  utilization_penetrations = 0,0.5,1   report: peak-hour utilization figure
  jobs = 1                        evr-fleet processes at once
  scenario_prefix = exp           CSDB scenario of a run = PREFIX-RUNNAME
  network = skeleton              skeleton or germany-like: what scripts/experiments prepares
  trip_ends = uniform             evr-fleet --trip-ends: uniform or population (needs places)
  places = FILE                   evr-fleet --places: towns with populations (GeoNames CSV)
  fleet_args =                    extra evr-fleet arguments, space-separated
  gnuplot = gnuplot               gnuplot binary
)";
}

std::vector<std::string> ConfigKeys() {
  std::vector<std::string> keys;
  for (absl::string_view line : absl::StrSplit(ConfigKeysHelp(), '\n')) {
    if (!absl::ConsumePrefix(&line, "  ")) continue;
    const size_t end = line.find(" =");
    if (end != absl::string_view::npos) keys.emplace_back(line.substr(0, end));
  }
  return keys;
}

}  // namespace evr
