#include "router/model/charging_model.h"

#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

namespace evr {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

ChargingModel Model(double battery_kwh, ChargingProtocol protocol, double max_kw = Vehicle::kUncappedKw) {
  Vehicle v = GenericVehicle(battery_kwh);
  v.protocol = protocol;
  v.max_charge_kw = max_kw;
  absl::StatusOr<ChargingModel> m = ChargingModel::Create(v);
  REQUIRE(m.ok());
  return *m;
}

// The worst disagreement seen over many queries, with the query that produced it.
struct Worst {
  double error = 0;
  std::string where = "none";

  void Add(double e, const std::string& what) {
    if (e > error || std::isnan(e)) {
      error = std::isnan(e) ? kInf : e;
      where = what;
    }
  }
};

// "cp-cv 40 kWh at 50 kW, 0.2 -> 0.8: fast 1728 s, reference 1728 s". For SocAfter queries `to` is
// the duration and the results are SOCs (unit "").
std::string Query(ChargingProtocol protocol, double kwh, double kw, double from, double to, double fast, double ref,
                  const char* unit = " s") {
  std::ostringstream os;
  os.precision(17);
  os << ChargingProtocolName(protocol) << " " << kwh << " kWh at " << kw << " kW, " << from << " -> " << to << ": fast "
     << fast << unit << ", reference " << ref << unit;
  return os.str();
}

// The continuous ODE d soc / dt = p(soc) / (3600 C), solved by hand per phase: an independent check
// of the per-second reference's units (it may differ from it by the Euler error, < 2 s).
double ContinuousSeconds(ChargingProtocol protocol, double kwh, double kw, double a, double b) {
  const double k = kw / (3600 * kwh);  // SOC per second at full power
  double t = 0;
  if (a < 0.8) {
    const double e = std::min(b, 0.8);
    if (protocol == ChargingProtocol::kCpCv) {
      t += (e - a) / k;
    } else {  // d soc / dt = k (3.8 + 0.5 soc) / 4.2
      t += 8.4 / k * std::log((7.6 + e) / (7.6 + a));
    }
    a = e;
  }
  if (b > a) t += std::log((1 - a) / (1 - b)) / (5 * k);  // d soc / dt = 5 k (1 - soc)
  return t;
}

TEST_CASE("Charging: power follows the paper's formulas", "[charging]") {
  const ChargingModel cp = Model(40, ChargingProtocol::kCpCv);
  const ChargingModel cc = Model(40, ChargingProtocol::kCcCv);
  // CP-CV: p_max up to SOC 0.8, then p_max * (1 - soc) / 0.2.
  CHECK(cp.PowerAt(0.0, 50) == Approx(50));
  CHECK(cp.PowerAt(0.79, 50) == Approx(50));
  CHECK(cp.PowerAt(0.8, 50) == Approx(50));
  CHECK(cp.PowerAt(0.9, 50) == Approx(25));
  CHECK(cp.PowerAt(0.95, 50) == Approx(12.5));
  CHECK(cp.PowerAt(0.989, 50) == Approx(2.75));
  // CC-CV: u(soc) * i_max below the switch, from 3.8 V to 4.2 V.
  CHECK(cc.PowerAt(0.0, 50) == Approx(50 * 3.8 / 4.2));
  CHECK(cc.PowerAt(0.4, 50) == Approx(50 * 4.0 / 4.2));
  CHECK(cc.PowerAt(0.8, 50) == Approx(50));
  CHECK(cc.PowerAt(0.9, 50) == Approx(25));
  // Charging has ended at SOC 0.99.
  CHECK(cp.PowerAt(0.99, 50) == 0);
  CHECK(cc.PowerAt(1.0, 50) == 0);
  // A station that cannot charge.
  CHECK(cp.PowerAt(0.5, 0) == 0);
  CHECK(cp.PowerAt(0.5, -3) == 0);
  CHECK(cp.PowerAt(0.5, std::nan("")) == 0);
}

TEST_CASE("Charging: the car's own maximum caps the station's power", "[charging]") {
  const absl::StatusOr<Vehicle> zoe = VehicleFromPreset("renault-zoe-ze50");
  REQUIRE(zoe.ok());
  const absl::StatusOr<ChargingModel> m = ChargingModel::Create(*zoe);
  REQUIRE(m.ok());
  CHECK(m->ChargeKw(150) == 46);
  CHECK(m->ChargeKw(22) == 22);
  CHECK(m->PowerAt(0.5, 150) == Approx(46));
  CHECK(m->SecondsToCharge(0.1, 0.9, 150) == m->SecondsToCharge(0.1, 0.9, 46));
  CHECK(m->SecondsToCharge(0.1, 0.9, 150) < m->SecondsToCharge(0.1, 0.9, 22));
}

TEST_CASE("Charging: hand-computed times", "[charging]") {
  // 40 kWh at 40 kW: 1/3600 SOC per second in the CP phase, exactly.
  const ChargingModel cp = Model(40, ChargingProtocol::kCpCv);
  CHECK(cp.SecondsToCharge(0.0, 0.8, 40) == Approx(2880).margin(1e-6));
  CHECK(cp.SecondsToCharge(0.2, 0.5, 40) == Approx(1080).margin(1e-6));
  CHECK(ReferenceSecondsToCharge(cp, 0.2, 0.5, 40) == Approx(1080).margin(1e-6));
  // The CV tail per second: (1 - soc) shrinks by (1 - 5/3600) each second; 0.8 -> 0.99 needs
  // n with 0.2 (1 - 5/3600)^n = 0.01, n = ln(0.05) / ln(1 - 5/3600) = 2155.48 s (the continuous
  // ODE gives 720 ln 20 = 2156.93 s).
  const double tail = std::log(0.05) / std::log1p(-5.0 / 3600);
  CHECK(cp.SecondsToCharge(0.8, 0.99, 40) == Approx(tail).margin(1e-6));
  CHECK(ReferenceSecondsToCharge(cp, 0.8, 0.99, 40) == Approx(tail).margin(1e-6));
  // Twice the power, half the time; twice the battery, twice the time (CP phase).
  CHECK(cp.SecondsToCharge(0.1, 0.7, 80) == Approx(cp.SecondsToCharge(0.1, 0.7, 40) / 2));
  CHECK(Model(80, ChargingProtocol::kCpCv).SecondsToCharge(0.1, 0.7, 40) ==
        Approx(2 * cp.SecondsToCharge(0.1, 0.7, 40)));
  // The paper's whole-second count is the ceiling.
  CHECK(std::ceil(cp.SecondsToCharge(0.8, 0.99, 40)) == 2156);
}

TEST_CASE("Charging: the per-second reference is close to the continuous ODE", "[charging]") {
  // Units check of the reference itself: a wrong 3600 or kW/kWh mix-up is off by far more.
  for (ChargingProtocol protocol : {ChargingProtocol::kCpCv, ChargingProtocol::kCcCv}) {
    for (double kwh : {20.0, 40.0, 85.0}) {
      for (double kw : {11.0, 50.0, 150.0}) {
        const ChargingModel m = Model(kwh, protocol);
        for (double a : {0.0, 0.3, 0.8, 0.9}) {
          for (double b : {0.5, 0.8, 0.95, 0.99}) {
            if (b <= a) continue;
            const double ode = ContinuousSeconds(protocol, kwh, kw, a, b);
            INFO(Query(protocol, kwh, kw, a, b, ode, ReferenceSecondsToCharge(m, a, b, kw)));
            CHECK(std::abs(ReferenceSecondsToCharge(m, a, b, kw) - ode) < 2.0);
          }
        }
      }
    }
  }
}

TEST_CASE("Charging: fast path agrees with the per-second reference on a dense grid", "[charging]") {
  std::vector<double> socs;
  for (int i = 0; i <= 20; ++i) socs.push_back(0.05 * i);  // 0, 0.05, ..., 1 (above 0.99: clamped)
  for (double s : {0.7999999, 0.8000001, 0.81, 0.985, 0.99, 0.999}) socs.push_back(s);
  Worst seconds, soc_after;
  int queries = 0;
  for (ChargingProtocol protocol : {ChargingProtocol::kCpCv, ChargingProtocol::kCcCv}) {
    for (double kwh : {10.0, 20.0, 40.0, 85.0, 100.0}) {
      for (double kw : {3.7, 11.0, 22.0, 50.0, 150.0, 350.0}) {
        const ChargingModel m = Model(kwh, protocol);
        for (double a : socs) {
          for (double b : socs) {
            const double fast = m.SecondsToCharge(a, b, kw);
            const double ref = ReferenceSecondsToCharge(m, a, b, kw);
            seconds.Add(std::abs(fast - ref), Query(protocol, kwh, kw, a, b, fast, ref));
            ++queries;
          }
          // The inverse at a few durations, compared in SOC and expressed in seconds of charging.
          for (double t : {0.5, 1.0, 59.0, 600.0, 1800.0, 3600.0, 20000.0}) {
            const double fast = m.SocAfter(a, t, kw);
            const double ref = ReferenceSocAfter(m, a, t, kw);
            const double gap = std::abs(m.SecondsToCharge(std::min(fast, ref), std::max(fast, ref), kw));
            soc_after.Add(gap, Query(protocol, kwh, kw, a, t, fast, ref, "") + " (SocAfter after t s)");
          }
        }
      }
    }
  }
  WARN("grid: " << queries << " queries; worst SecondsToCharge gap " << seconds.error << " s at " << seconds.where
                << "; worst SocAfter gap " << soc_after.error << " s at " << soc_after.where);
  CHECK(seconds.error <= 1.0);
  CHECK(soc_after.error <= 1.0);
  // Both evaluate the same per-second recurrence, so only rounding may separate them (seen: ~1e-7 s);
  // a fast path that drifted to the continuous ODE would be off by up to 1.5 s.
  CHECK(seconds.error <= 1e-3);
  CHECK(soc_after.error <= 1e-3);
}

TEST_CASE("Charging: fast path agrees with the per-second reference on random inputs", "[charging]") {
  std::mt19937_64 rng(20240417);
  std::uniform_real_distribution<double> soc(0.0, 1.0), kwh(5.0, 120.0), log_kw(std::log(2.0), std::log(400.0));
  std::uniform_real_distribution<double> log_t(std::log(0.1), std::log(50000.0));
  Worst seconds, soc_after, round_trip;
  for (int i = 0; i < 600; ++i) {
    const ChargingProtocol protocol = i % 2 == 0 ? ChargingProtocol::kCpCv : ChargingProtocol::kCcCv;
    const double c = kwh(rng), kw = std::exp(log_kw(rng)), a = soc(rng), b = soc(rng), t = std::exp(log_t(rng));
    // Half of the cars have a cap of their own below some stations' power.
    const ChargingModel m = Model(c, protocol, i % 4 < 2 ? Vehicle::kUncappedKw : 50.0);
    const double fast = m.SecondsToCharge(a, b, kw);
    const double ref = ReferenceSecondsToCharge(m, a, b, kw);
    seconds.Add(std::abs(fast - ref), Query(protocol, c, kw, a, b, fast, ref));
    const double s_fast = m.SocAfter(a, t, kw);
    const double s_ref = ReferenceSocAfter(m, a, t, kw);
    soc_after.Add(std::abs(m.SecondsToCharge(std::min(s_fast, s_ref), std::max(s_fast, s_ref), kw)),
                  Query(protocol, c, kw, a, t, s_fast, s_ref, "") + " (SocAfter after t s)");
    // SocAfter inverts SecondsToCharge (b clamped to end_soc; below a nothing is charged).
    const double target = std::max(a, std::min(b, m.end_soc()));
    const double back = m.SocAfter(a, fast, kw);
    round_trip.Add(std::abs(back - target) * 1e6,
                   Query(protocol, c, kw, a, b, back, target, "") + " (round trip SOC, gap x 1e6)");
  }
  WARN("random: worst SecondsToCharge gap " << seconds.error << " s at " << seconds.where << "; worst SocAfter gap "
                                            << soc_after.error << " s at " << soc_after.where << "; worst round trip "
                                            << round_trip.error << " ppm at " << round_trip.where);
  CHECK(seconds.error <= 1.0);
  CHECK(soc_after.error <= 1.0);
  CHECK(seconds.error <= 1e-3);
  CHECK(soc_after.error <= 1e-3);
  CHECK(round_trip.error <= 1e-3);  // 1e-9 in SOC
}

TEST_CASE("Charging: edge cases", "[charging]") {
  const ChargingModel m = Model(30, ChargingProtocol::kCpCv);
  SECTION("nothing to charge") {
    CHECK(m.SecondsToCharge(0.5, 0.5, 50) == 0);
    CHECK(m.SecondsToCharge(0.6, 0.4, 50) == 0);
    CHECK(m.SecondsToCharge(0.995, 1.0, 50) == 0);  // already past the end of charging
    CHECK(m.SecondsToCharge(0.6, 0.4, 0) == 0);     // no power needed for no charge
  }
  SECTION("targets above the end of charging are clamped to it") {
    CHECK(m.SecondsToCharge(0.2, 1.0, 50) == m.SecondsToCharge(0.2, 0.99, 50));
    CHECK(m.SecondsToCharge(0.2, 7.0, 50) == m.SecondsToFull(0.2, 50));
    CHECK(m.SocAfter(0.2, 1e9, 50) == 0.99);
    CHECK(m.SocAfter(0.2, kInf, 50) == 0.99);
    CHECK(m.SocAfter(0.2, m.SecondsToFull(0.2, 50) - 1, 50) < 0.99);
    CHECK(m.SocAfter(0.995, 100, 50) == 0.995);  // above the end: nothing is charged, nothing lost
  }
  SECTION("a station that cannot charge") {
    for (double kw : {0.0, -11.0, std::nan(""), kInf}) {
      CHECK(m.SecondsToCharge(0.2, 0.8, kw) == kInf);
      CHECK(m.SocAfter(0.2, 600, kw) == 0.2);
      CHECK(ReferenceSecondsToCharge(m, 0.2, 0.8, kw) == kInf);
    }
  }
  SECTION("an infinite station power with a capped car uses the car's power") {
    const ChargingModel capped = Model(30, ChargingProtocol::kCpCv, 50);
    CHECK(capped.SecondsToCharge(0.2, 0.8, kInf) == capped.SecondsToCharge(0.2, 0.8, 50));
  }
  SECTION("bad SOCs and durations") {
    CHECK(m.SecondsToCharge(std::nan(""), 0.8, 50) == kInf);
    CHECK(m.SecondsToCharge(0.2, std::nan(""), 50) == kInf);
    CHECK(std::isnan(m.SocAfter(std::nan(""), 10, 50)));
    CHECK(m.SecondsToCharge(-0.5, 0.3, 50) == m.SecondsToCharge(0.0, 0.3, 50));  // clamped to 0
    CHECK(m.SocAfter(0.3, 0, 50) == 0.3);
    CHECK(m.SocAfter(0.3, -5, 50) == 0.3);
    CHECK(m.SocAfter(0.3, std::nan(""), 50) == 0.3);
  }
  SECTION("a battery so small that one second overshoots the CV phase") {
    // 1 kWh at 1000 kW: 0.28 SOC per second, the CV step factor 1 - 1.39 < 0.
    const ChargingModel tiny = Model(1, ChargingProtocol::kCcCv);
    for (double a : {0.0, 0.5, 0.85}) {
      CHECK(tiny.SecondsToCharge(a, 0.99, 1000) == Approx(ReferenceSecondsToCharge(tiny, a, 0.99, 1000)));
      CHECK(tiny.SocAfter(a, 1.5, 1000) == Approx(ReferenceSocAfter(tiny, a, 1.5, 1000)));
    }
  }
}

TEST_CASE("Charging: time is monotone in target, power and protocol", "[charging]") {
  for (double kwh : {20.0, 60.0}) {
    const ChargingModel cp = Model(kwh, ChargingProtocol::kCpCv);
    const ChargingModel cc = Model(kwh, ChargingProtocol::kCcCv);
    for (double a = 0.0; a < 0.99; a += 0.07) {
      double previous = 0;
      for (double b = a + 0.01; b <= 0.99; b += 0.01) {
        const double t = cp.SecondsToCharge(a, b, 50);
        CHECK(t > previous);
        previous = t;
        CHECK(cp.SecondsToCharge(a, b, 100) < t);
        // CP-CV's power is never below CC-CV's, so it is never slower.
        CHECK(t <= cc.SecondsToCharge(a, b, 50) + 1e-9);
      }
    }
  }
}

TEST_CASE("Charging: Create refuses an invalid vehicle", "[charging]") {
  Vehicle v = GenericVehicle(40);
  v.battery_kwh = 0;
  const absl::StatusOr<ChargingModel> m = ChargingModel::Create(v);
  REQUIRE_FALSE(m.ok());
  CHECK(m.status().code() == absl::StatusCode::kInvalidArgument);
  CHECK(std::string(m.status().message()).find("battery_kwh") != std::string::npos);
}

}  // namespace
}  // namespace evr

namespace evr {
namespace {

TEST_CASE("Charging: the SOC where the power falls to a level agrees with a search over PowerAt", "[charging]") {
  for (ChargingProtocol protocol : {ChargingProtocol::kCpCv, ChargingProtocol::kCcCv}) {
    for (double car_kw : {Vehicle::kUncappedKw, 50.0}) {
      Vehicle v = GenericVehicle(30);
      v.protocol = protocol;
      v.max_charge_kw = car_kw;
      const ChargingModel model = *ChargingModel::Create(v);
      for (double station_kw : {22.0, 50.0, 150.0, 350.0}) {
        for (double kw : {0.0, 5.0, 11.0, 22.0, 49.0, 100.0, 400.0}) {
          INFO("protocol " << static_cast<int>(protocol) << " car " << car_kw << " station " << station_kw << " kw "
                           << kw);
          // The lowest SOC >= 0.8 with PowerAt <= kw, by bisection (PowerAt falls in the CV phase).
          double lo = ChargingModel::kPhaseSwitchSoc, hi = v.end_soc;
          if (model.PowerAt(lo, station_kw) <= kw) {
            hi = lo;
          } else {
            for (int i = 0; i < 60; ++i) {
              const double mid = 0.5 * (lo + hi);
              (model.PowerAt(mid, station_kw) > kw ? lo : hi) = mid;
            }
          }
          CHECK(model.SocWherePowerFallsTo(kw, station_kw) == Approx(hi).margin(1e-9));
        }
      }
    }
  }
}

TEST_CASE("Charging: a curve's least seconds bound its charging time from below, and tightly at full power",
          "[charging]") {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> soc(0, 1), kw(1, 400), kwh(10, 100);
  int below_switch = 0;
  for (int i = 0; i < 20000; ++i) {
    const ChargingProtocol protocol = i % 2 == 0 ? ChargingProtocol::kCpCv : ChargingProtocol::kCcCv;
    const ChargingModel m = Model(kwh(rng), protocol);
    const double p = kw(rng);
    const ChargingCurve c = m.Curve(p);
    double a = soc(rng), b = soc(rng);
    if (a > b) std::swap(a, b);
    INFO("a " << a << " b " << b << " kW " << p);
    const double exact = c.SecondsToCharge(a, b);
    REQUIRE(exact == m.SecondsToCharge(a, b, p));
    REQUIRE(c.LeastSeconds(a, b) <= exact);
    // CP-CV charges at p_max below the switch: the bound is then the time, to its shrink.
    if (protocol == ChargingProtocol::kCpCv && b < ChargingModel::kPhaseSwitchSoc) {
      CHECK(c.LeastSeconds(a, b) == Approx(exact).epsilon(1e-6));
      ++below_switch;
    }
  }
  CHECK(below_switch > 1000);
  const ChargingCurve none = Model(40, ChargingProtocol::kCpCv).Curve(0);
  CHECK(none.LeastSeconds(0.2, 0.5) == std::numeric_limits<double>::infinity());
  CHECK(none.LeastSeconds(0.5, 0.2) == 0);
}

}  // namespace
}  // namespace evr
