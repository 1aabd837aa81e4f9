#ifndef EVROUTE_ROUTER_PRECOMPUTE_STATION_ROWS_H_
#define EVROUTE_ROUTER_PRECOMPUTE_STATION_ROWS_H_

#include <cstdint>
#include <vector>

namespace evr {

// One source station's row of a station-to-station store (the table, the pairs), built by one
// worker: its targets in order and their encoded sets.
struct StationRow {
  std::vector<uint32_t> targets;
  std::vector<uint8_t> bytes;
  std::vector<uint64_t> ends;  // end offset of each target's bytes within `bytes`
};

// Appends the rows, in station order, to a store's CSR arrays (first_pair, pair_target,
// first_byte, bytes: StationTableData and StationPairsData), freeing each row as it goes.
template <typename Store>
void ConcatenateRows(std::vector<StationRow>& rows, Store* data) {
  data->first_pair.push_back(0);
  data->first_byte.push_back(0);
  for (StationRow& row : rows) {
    const uint64_t base = data->bytes.size();
    data->pair_target.insert(data->pair_target.end(), row.targets.begin(), row.targets.end());
    data->bytes.insert(data->bytes.end(), row.bytes.begin(), row.bytes.end());
    for (uint64_t end : row.ends) data->first_byte.push_back(base + end);
    data->first_pair.push_back(static_cast<uint32_t>(data->pair_target.size()));
    row = StationRow();
  }
}

}  // namespace evr

#endif  // EVROUTE_ROUTER_PRECOMPUTE_STATION_ROWS_H_
