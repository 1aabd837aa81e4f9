#ifndef EVROUTE_SERVER_INPUT_LIMITS_H_
#define EVROUTE_SERVER_INPUT_LIMITS_H_

// The limits both gRPC services put on what a client sends (README "Limits"), and the one way
// their errors quote client input. A limit is checked before the value is used or echoed, so
// that no call can make a server allocate, search or answer in proportion to an unchecked size.
#include <cstddef>
#include <cstdint>
#include <string>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"

namespace evr::server {

// Strings, in bytes.
inline constexpr size_t kMaxIdBytes = 128;            // vehicle and trip ids (the client's own)
inline constexpr size_t kMaxResourceNameBytes = 128;  // "stations/{id}", "scenarios/{name}"
inline constexpr size_t kMaxPresetBytes = 64;         // vehicle presets
inline constexpr size_t kMaxAddressBytes = 256;       // csdb.address
inline constexpr size_t kMaxStatusBytes = 32;         // OCPI status words
inline constexpr size_t kMaxPageTokenBytes = 20;      // ListStations page tokens (a decimal index)
// An error quotes at most this much of a value, and no message is longer than the second:
// a client's metadata limit (8 kB by default) must always hold the answer.
inline constexpr size_t kQuotedPrefixBytes = 32;
inline constexpr size_t kMaxErrorMessageBytes = 1024;

// Lists.
inline constexpr size_t kMaxExcludedStations = 10'000;  // PlanChargingRoute station_filter
inline constexpr uint32_t kMaxAlternatives = 5;         // PlanChargingRoute alternatives: each costs re-plans
inline constexpr size_t kMaxVias = 25;                  // PlanChargingRoute vias (HERE allows 20-ish, ABRP 25)

// Absolute times (epoch seconds) outside [2000-01-01, 2100-01-01) are INVALID_ARGUMENT: far
// enough for any simulation, near enough that no sum of durations overflows a plan's clock.
inline constexpr double kMinEpochS = 946'684'800;
inline constexpr double kMaxEpochS = 4'102'444'800;

// The router's numbers.
inline constexpr double kMaxSnapDistanceM = 100'000;  // max_snap_distance_m
inline constexpr double kMinChargeKw = 1;             // vehicle.max_charge_kw, when set
inline constexpr double kMaxChargeKw = 4'000;         // the megawatt charging standard's 3.75 MW, rounded up
inline constexpr double kMaxBatteryKwh = 2'000;       // vehicle.battery_kwh (trucks carry ~600)
inline constexpr double kMaxAuxPowerKw = 100;         // vehicle.aux_power_kw (a bus's heating is ~30)
inline constexpr double kMaxConsumptionFactor = 10;   // vehicle.consumption_factor
inline constexpr double kMaxStopOverheadS = 86'400;   // stop_overhead_s: a day
inline constexpr double kMaxDwellS = 86'400;          // vias[].dwell_s: a day

// `value` for an error message: at most kQuotedPrefixBytes of it, C-escaped, in quotes, with
// its size when cut: 'stations/abc' or 'xxxxxxxx...' (1048576 bytes).
std::string Quoted(absl::string_view value);

// INVALID_ARGUMENT "FIELD is N bytes long; at most MAX are accepted" beyond `max`.
absl::Status CheckLength(absl::string_view value, absl::string_view field, size_t max);

// INVALID_ARGUMENT unless `t` is a finite epoch time in [kMinEpochS, kMaxEpochS).
absl::Status CheckEpoch(double t, absl::string_view field);

// The message cut to kMaxErrorMessageBytes: the last guard against a core that echoes input.
std::string BoundedMessage(absl::string_view message);

// Compares in time that depends on the lengths only, not on where the strings differ, so that
// the answer's timing does not tell a client how much of a guessed token was right.
bool ConstantTimeEquals(absl::string_view a, absl::string_view b);

}  // namespace evr::server

#endif  // EVROUTE_SERVER_INPUT_LIMITS_H_
