#ifndef EVROUTE_TESTS_DATASET_PATCH_H_
#define EVROUTE_TESTS_DATASET_PATCH_H_

#include <array>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "router/storage/dataset.h"

namespace evr::testing {

// A data set's sections as plain bytes, to write back with some bytes changed and every checksum
// recomputed: a data set whose checksums are valid but whose contents are not (the corrupt-data
// set tool and the loader's fuzz target).
struct RawSection {
  std::string name;
  uint32_t element_size = 1;
  std::vector<char> bytes;
};

namespace internal {
// Sections are typed by their element size only; these run `fn` with an N-byte element type.
template <typename Fn>
bool WithElementSize(uint32_t size, Fn&& fn) {
  switch (size) {
    case 1:
      return fn(std::array<char, 1>{});
    case 2:
      return fn(std::array<char, 2>{});
    case 4:
      return fn(std::array<char, 4>{});
    case 8:
      return fn(std::array<char, 8>{});
    case 12:
      return fn(std::array<char, 12>{});
    case 16:
      return fn(std::array<char, 16>{});
    case 24:
      return fn(std::array<char, 24>{});
    case 32:
      return fn(std::array<char, 32>{});
    default:
      return false;
  }
}
}  // namespace internal

inline absl::StatusOr<std::vector<RawSection>> ReadSections(const DataSet& dataset) {
  std::vector<RawSection> out;
  for (const SectionInfo& s : dataset.sections()) {
    RawSection raw{s.name, s.element_size, {}};
    const bool ok = internal::WithElementSize(s.element_size, [&](auto element) {
      auto data = dataset.Get<decltype(element)>(s.name);
      if (!data.ok()) return false;
      const auto* bytes = reinterpret_cast<const char*>(data->data());
      raw.bytes.assign(bytes, bytes + data->size_bytes());
      return true;
    });
    if (!ok) return absl::InvalidArgumentError(absl::StrCat("section '", s.name, "': unknown element size"));
    out.push_back(std::move(raw));
  }
  return out;
}

inline absl::Status WriteSections(const std::vector<RawSection>& sections, uint64_t fingerprint,
                                  const std::string& path) {
  DataSetWriter writer;
  writer.set_fingerprint(fingerprint);
  for (const RawSection& s : sections) {
    const bool ok = internal::WithElementSize(s.element_size, [&](auto element) {
      using T = decltype(element);
      if (s.bytes.size() % sizeof(T) != 0) return false;
      std::vector<T> copy(s.bytes.size() / sizeof(T));
      if (!copy.empty()) std::memcpy(copy.data(), s.bytes.data(), s.bytes.size());
      writer.Add(s.name, copy);
      return true;
    });
    if (!ok) return absl::InvalidArgumentError(absl::StrCat("section '", s.name, "': bad size"));
  }
  return writer.Write(path);
}

}  // namespace evr::testing

#endif  // EVROUTE_TESTS_DATASET_PATCH_H_
