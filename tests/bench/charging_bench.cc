// evr-bench charging: evaluations per second of the charging model's fast path (closed form of
// the per-second recurrence) against the per-second reference loop, on the paper's cars (20-40
// kWh) at typical station powers, for both protocols.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "router/model/charging_model.h"
#include "router/tools/flags.h"
#include "tests/bench/bench.h"

namespace evr::bench {
namespace {

struct Query {
  size_t model;  // index into the models
  double soc_from;
  double soc_to;   // SecondsToCharge
  double seconds;  // SocAfter
  double station_kw;
};

std::vector<Query> MakeQueries(size_t count, size_t models, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> soc(0.0, 0.99), seconds(1.0, 5400.0);
  std::uniform_int_distribution<size_t> model(0, models - 1);
  constexpr double kStationKw[] = {11, 22, 50, 100, 150, 350};
  std::uniform_int_distribution<size_t> station(0, std::size(kStationKw) - 1);
  std::vector<Query> queries(count);
  for (Query& q : queries) {
    q.model = model(rng);
    const double a = soc(rng), b = soc(rng);
    q.soc_from = std::min(a, b);
    q.soc_to = std::max(a, b);
    q.seconds = seconds(rng);
    q.station_kw = kStationKw[station(rng)];
  }
  return queries;
}

template <typename Fn>
double EvalsPerSecond(const std::vector<Query>& queries, Fn fn, double* sink) {
  Stopwatch watch;
  double sum = 0;
  for (const Query& q : queries) sum += fn(q);
  const double seconds = watch.Seconds();
  *sink += sum;
  return static_cast<double>(queries.size()) / std::max(seconds, 1e-9);
}

int BenchCharging(const std::vector<std::string>& args) {
  int64_t fast_count = 1'000'000, reference_count = 2000;
  Flags flags("evr-bench charging", BenchUsage("charging"));
  flags.Value("--queries", "N", "fast-path queries", IntegerIn(&fast_count, 1, int64_t{1} << 40));
  flags.Value("--reference-queries", "N", "reference queries", IntegerIn(&reference_count, 1, int64_t{1} << 40));
  if (std::optional<int> rc = flags.Parse(args)) return *rc;
  double sink = 0;
  for (ChargingProtocol protocol : {ChargingProtocol::kCpCv, ChargingProtocol::kCcCv}) {
    std::vector<ChargingModel> models;
    for (double kwh : {20.0, 25.0, 30.0, 35.0, 40.0}) {
      Vehicle v = GenericVehicle(kwh);
      v.protocol = protocol;
      models.push_back(*ChargingModel::Create(v));
    }
    const std::vector<Query> fast_queries = MakeQueries(static_cast<size_t>(fast_count), models.size(), 1);
    const std::vector<Query> ref_queries = MakeQueries(static_cast<size_t>(reference_count), models.size(), 2);
    const std::string p(ChargingProtocolName(protocol));

    const double fast_time = EvalsPerSecond(
        fast_queries,
        [&](const Query& q) { return models[q.model].SecondsToCharge(q.soc_from, q.soc_to, q.station_kw); }, &sink);
    const double ref_time = EvalsPerSecond(
        ref_queries,
        [&](const Query& q) { return ReferenceSecondsToCharge(models[q.model], q.soc_from, q.soc_to, q.station_kw); },
        &sink);
    const double fast_soc = EvalsPerSecond(
        fast_queries, [&](const Query& q) { return models[q.model].SocAfter(q.soc_from, q.seconds, q.station_kw); },
        &sink);
    const double ref_soc = EvalsPerSecond(
        ref_queries,
        [&](const Query& q) { return ReferenceSocAfter(models[q.model], q.soc_from, q.seconds, q.station_kw); }, &sink);

    // Agreement on the reference's queries (the tests assert it; here it is shown on this sample).
    double worst_gap = 0;
    for (const Query& q : ref_queries) {
      const ChargingModel& m = models[q.model];
      worst_gap = std::max(worst_gap, std::abs(m.SecondsToCharge(q.soc_from, q.soc_to, q.station_kw) -
                                               ReferenceSecondsToCharge(m, q.soc_from, q.soc_to, q.station_kw)));
    }

    Figure("charging " + p + " fast SecondsToCharge", fast_time / 1e6, "M evals/s");
    Figure("charging " + p + " reference SecondsToCharge", ref_time / 1e3, "k evals/s");
    Figure("charging " + p + " SecondsToCharge speedup", fast_time / ref_time, "x");
    Figure("charging " + p + " fast SocAfter", fast_soc / 1e6, "M evals/s");
    Figure("charging " + p + " reference SocAfter", ref_soc / 1e3, "k evals/s");
    Figure("charging " + p + " SocAfter speedup", fast_soc / ref_soc, "x");
    Figure("charging " + p + " worst gap to reference", worst_gap, "s");
  }
  // Keeps the evaluations from being optimised away.
  if (std::isnan(sink)) std::fprintf(stderr, "unexpected NaN\n");
  return 0;
}

EVR_BENCH("charging", "[--queries N (fast path, default 1000000)] [--reference-queries N (default 2000)]",
          BenchCharging);

}  // namespace
}  // namespace evr::bench
