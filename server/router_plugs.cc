#include "server/router_plugs.h"

#include "absl/strings/str_cat.h"
#include "server/input_limits.h"

namespace evr::server {
namespace {

// The proto's order of connectors; bit i of a ConnectorMask is kProtoOrder[i].
constexpr routerpb::Connector kProtoOrder[kConnectorTypeCount] = {
    routerpb::CONNECTOR_TYPE2,  routerpb::CONNECTOR_CCS,   routerpb::CONNECTOR_CHADEMO, routerpb::CONNECTOR_TESLA,
    routerpb::CONNECTOR_SCHUKO, routerpb::CONNECTOR_TYPE1, routerpb::CONNECTOR_CEE,     routerpb::CONNECTOR_OTHER,
};

absl::Status CheckCap(bool has, double kw, const char* field) {
  if (!has || (kw >= kMinChargeKw && kw <= kMaxChargeKw)) return absl::OkStatus();
  return absl::InvalidArgumentError(absl::StrCat("vehicle.", field, " must be in [", kMinChargeKw, ", ", kMaxChargeKw,
                                                 "] kW (unset: the preset's, else no cap), got ", kw));
}

}  // namespace

routerpb::Connector ToProtoConnector(Connector connector) {
  for (int bit = 0; bit < kConnectorTypeCount; ++bit) {
    if (connector == (1 << bit)) return kProtoOrder[bit];
  }
  return routerpb::CONNECTOR_UNSPECIFIED;
}

ConnectorMask FromProtoConnector(int connector) {
  for (int bit = 0; bit < kConnectorTypeCount; ++bit) {
    if (connector == kProtoOrder[bit]) return static_cast<ConnectorMask>(1 << bit);
  }
  return 0;
}

absl::Status ApplyVehiclePlugs(const routerpb::Vehicle& v, Vehicle* car) {
  ConnectorMask mask = 0;
  for (int i = 0; i < v.connectors_size(); ++i) {
    const ConnectorMask bit = FromProtoConnector(v.connectors(i));
    if (bit == 0) {
      return absl::InvalidArgumentError(absl::StrCat("vehicle.connectors[", i, "] is ", v.connectors(i),
                                                     ": not a connector type (CONNECTOR_TYPE2 .. CONNECTOR_OTHER)"));
    }
    if ((mask & bit) != 0) {
      return absl::InvalidArgumentError(absl::StrCat("vehicle.connectors[", i, "] (",
                                                     routerpb::Connector_Name(v.connectors(i)), ") is listed twice"));
    }
    mask |= bit;
  }
  if (absl::Status s = CheckCap(v.has_max_ac_kw(), v.max_ac_kw(), "max_ac_kw"); !s.ok()) return s;
  if (absl::Status s = CheckCap(v.has_max_dc_kw(), v.max_dc_kw(), "max_dc_kw"); !s.ok()) return s;
  if (mask != 0) car->connectors = mask;
  if (v.has_max_ac_kw()) car->max_ac_kw = v.max_ac_kw();
  if (v.has_max_dc_kw()) car->max_dc_kw = v.max_dc_kw();
  return absl::OkStatus();
}

void FillStationPlugs(const RoadNetworkView& network, uint32_t s, routerpb::StationInfo* out) {
  for (const StationPlug& g : StationPlugs(network, s)) {
    routerpb::ChargePointGroup* group = out->add_plugs();
    for (int bit = 0; bit < kConnectorTypeCount; ++bit) {
      if ((g.connectors & (1 << bit)) != 0) group->add_connectors(kProtoOrder[bit]);
    }
    group->set_power_kw(static_cast<double>(g.kw));
    group->set_points(g.points);
  }
}

}  // namespace evr::server
