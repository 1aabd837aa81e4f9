#ifndef EVROUTE_ROUTER_IMPORT_OSM_IMPORT_H_
#define EVROUTE_ROUTER_IMPORT_OSM_IMPORT_H_

#include <cstdint>
#include <string>

#include "absl/container/flat_hash_map.h"
#include "absl/container/flat_hash_set.h"
#include "absl/status/status.h"
#include "absl/strings/string_view.h"
#include "router/base/progress.h"
#include "router/import/profile.h"
#include "router/import/road_input.h"
#include "router/import/station_import.h"

namespace osmium {
class OSMObject;
class Way;
namespace memory {
class Buffer;
}  // namespace memory
}  // namespace osmium

namespace evr {

// Reads OpenStreetMap data (.osm.pbf, .osm, .osm.gz, .osm.bz2) through libosmium: highway ways the
// profile includes become RoadInput ways, amenity=charging_station nodes and ways become stations
// (when a station sink is given). Several files may be fed to one importer; they share OSM's id
// space, so overlapping extracts join at common nodes and a way read twice is kept once.
//
// Way rules: skipped when oneway is reversible/alternating, when access is no/private without a
// motor_vehicle/motorcar permission, when motor_vehicle/motorcar is no/private, when area=yes.
// Direction: oneway yes/true/1 forward, -1/reverse backward, no/false/0 both; without a tag
// forward for highway=motorway and junction=roundabout/circular, else both.
// `roads` or `stations` may be null to read only the other kind.
class OsmImporter {
 public:
  OsmImporter(const Profile& profile, RoadInput* roads, StationImport* stations = nullptr,
              StationFilter station_filter = {});

  absl::Status ImportFile(const std::string& path, const ProgressCallback& progress = {});
  // For tests: a buffer of nodes (with locations) and ways built in memory.
  void ImportBuffer(osmium::memory::Buffer& buffer);

  // Called by the handler; public only for it.
  void AddWay(const osmium::Way& way);
  void AddStation(const osmium::OSMObject& object, double lat, double lon);

 private:
  uint32_t NodeIndex(int64_t osm_id, double lat, double lon);

  const Profile& profile_;
  RoadInput* roads_;
  StationImport* stations_;
  StationFilter station_filter_;
  absl::flat_hash_map<int64_t, uint32_t> node_index_;
  absl::flat_hash_set<int64_t> ways_seen_;
  absl::flat_hash_set<int64_t> stations_seen_;  // osm ids, nodes positive, ways negative
};

// Power in kW of an OSM socket output value ("50 kW", "22kW", "11000 W", "150"); 0 if unparsable.
double ParseOsmPowerKw(absl::string_view value);

}  // namespace evr

#endif  // EVROUTE_ROUTER_IMPORT_OSM_IMPORT_H_
