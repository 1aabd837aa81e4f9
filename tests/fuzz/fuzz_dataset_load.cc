// libFuzzer target: the data set loader. An input that starts like a data set file is opened as
// one (header, section table, checksums); any other input is read as patches (section, element,
// value) to the data set named by $EVR_FUZZ_DATASET, written back with valid checksums, so that
// the index checks at load are what is tested. Whatever loads is then searched: station routes
// with paths and node-to-node Pareto routes, which must not crash or loop.
#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include "router/search/pareto_router.h"
#include "router/storage/dataset.h"
#include "router/storage/routing_sections.h"
#include "tests/dataset_patch.h"
#include "tests/fuzz/fuzz_util.h"

namespace {

struct Base {
  std::vector<evr::testing::RawSection> sections;
  uint64_t fingerprint = 0;
};

// The data set the patches apply to, read once; empty without $EVR_FUZZ_DATASET.
const std::optional<Base>& BaseDataSet() {
  static const std::optional<Base> base = []() -> std::optional<Base> {
    const char* path = std::getenv("EVR_FUZZ_DATASET");
    if (path == nullptr) return std::nullopt;
    absl::StatusOr<evr::DataSet> ds = evr::DataSet::Open(path);
    if (!ds.ok()) std::abort();  // a bad base would make every run a no-op
    absl::StatusOr<std::vector<evr::testing::RawSection>> sections = evr::testing::ReadSections(*ds);
    if (!sections.ok()) std::abort();
    return Base{*std::move(sections), ds->fingerprint()};
  }();
  return base;
}

// Each 13 bytes: a section (mod the count), an element (mod its count), the element's new value.
std::string Patched(const Base& base, const uint8_t* data, size_t size) {
  std::vector<evr::testing::RawSection> sections = base.sections;
  constexpr size_t kRecord = 13;
  for (size_t at = 0; at + kRecord <= size; at += kRecord) {
    evr::testing::RawSection& s = sections[data[at] % sections.size()];
    const size_t elements = s.bytes.size() / s.element_size;
    if (elements == 0) continue;
    uint32_t index = 0;
    uint64_t value = 0;
    std::memcpy(&index, data + at + 1, 4);
    std::memcpy(&value, data + at + 5, 8);
    const size_t n = std::min<size_t>(s.element_size, 8);
    std::memcpy(s.bytes.data() + (index % elements) * s.element_size, &value, n);
  }
  const std::string path = evr::fuzz::WriteTemp("", ".evr");
  if (!evr::testing::WriteSections(sections, base.fingerprint, path).ok()) std::abort();
  return path;
}

void Search(const evr::RoutingData& data) {
  evr::ParetoRouter router(data);
  const uint32_t stations = data.network.station_count(), nodes = data.network.node_count();
  for (uint32_t s = 0; s < std::min<uint32_t>(stations, 3); ++s) {
    for (uint32_t t = 0; t < std::min<uint32_t>(stations, 3); ++t) (void)router.StationRoutes(s, t, true);
  }
  if (nodes < 2) return;
  for (auto search : {evr::ParetoRouter::NodePairSearch::kParetoCh, evr::ParetoRouter::NodePairSearch::kBoaStar}) {
    router.set_node_pair_search(search);
    (void)router.Routes(0, nodes - 1, evr::kInfDistance, 0, true);
    (void)router.Routes(nodes - 1, 0, 40'000'000, 0, true);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const char kMagic[] = "EVROUTE";
  std::string path;
  if (size >= 7 && std::memcmp(data, kMagic, 7) == 0) {
    path = evr::fuzz::WriteTemp(evr::fuzz::Text(data, size), ".evr");
  } else if (BaseDataSet().has_value()) {
    path = Patched(*BaseDataSet(), data, size);
  } else {
    return 0;
  }
  absl::StatusOr<evr::DataSet> ds = evr::DataSet::Open(path);
  if (!ds.ok()) return 0;
  absl::StatusOr<evr::RoutingData> routing = evr::LoadRoutingData(*ds);
  if (routing.ok()) Search(*routing);
  return 0;
}
