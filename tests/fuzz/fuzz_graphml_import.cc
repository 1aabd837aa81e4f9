// libFuzzer target: the GraphML importer on any text, then the network build on what it read
// (segments, components, chain compression, CSR), as evr-prepare runs them.
#include <cstdint>

#include "router/build/network_build.h"
#include "router/import/graphml_import.h"
#include "router/model/energy_model.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const evr::Profile profile = *evr::BuiltinProfile("paper");
  evr::RoadInput roads;
  if (!evr::ImportGraphMlText(evr::fuzz::Text(data, size), profile, &roads).ok()) return 0;
  const evr::PaperEnergyModel energy;
  evr::NetworkBuildStats stats;
  (void)evr::BuildNetwork(roads, {}, profile, energy, {}, &stats);
  return 0;
}
