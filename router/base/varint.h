#ifndef EVROUTE_ROUTER_BASE_VARINT_H_
#define EVROUTE_ROUTER_BASE_VARINT_H_

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace evr {

// LEB128 varints (7 bits a byte, low first), as the station table and the station pairs store
// their delta-coded sets: small deltas take one or two bytes.
inline void PutVarint(uint64_t v, std::vector<uint8_t>* out) {
  while (v >= 0x80) {
    out->push_back(static_cast<uint8_t>(v | 0x80));
    v >>= 7;
  }
  out->push_back(static_cast<uint8_t>(v));
}

// Reads one varint at *pos and moves past it; stops at the end of `bytes` or after 64 bits, so a
// corrupt section cannot read out of bounds.
inline uint64_t GetVarint(std::span<const uint8_t> bytes, size_t* pos) {
  uint64_t v = 0;
  for (int shift = 0; *pos < bytes.size() && shift < 64; shift += 7) {
    const uint8_t b = bytes[(*pos)++];
    v |= uint64_t{b & 0x7fu} << shift;
    if ((b & 0x80) == 0) break;
  }
  return v;
}

}  // namespace evr

#endif  // EVROUTE_ROUTER_BASE_VARINT_H_
