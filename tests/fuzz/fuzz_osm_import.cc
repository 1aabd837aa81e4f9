// libFuzzer target: the OSM importer (libosmium underneath) on any bytes, as OSM XML when they
// start with '<', else as PBF; roads and charging stations both, then the network build.
#include <cstdint>

#include "router/build/network_build.h"
#include "router/import/osm_import.h"
#include "router/model/energy_model.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const evr::Profile profile = *evr::BuiltinProfile("paper");
  const std::string_view bytes = evr::fuzz::Text(data, size);
  const std::string path = evr::fuzz::WriteTemp(bytes, !bytes.empty() && bytes[0] == '<' ? ".osm" : ".osm.pbf");
  evr::RoadInput roads;
  evr::StationImport stations;
  evr::OsmImporter importer(profile, &roads, &stations, evr::StationFilter{evr::StationFilter::Type::kAll, 0});
  if (!importer.ImportFile(path).ok()) return 0;
  const evr::PaperEnergyModel energy;
  evr::NetworkBuildStats stats;
  (void)evr::BuildNetwork(roads, stations.stations, profile, energy, {}, &stats);
  return 0;
}
