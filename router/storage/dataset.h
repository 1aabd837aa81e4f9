#ifndef EVROUTE_ROUTER_STORAGE_DATASET_H_
#define EVROUTE_ROUTER_STORAGE_DATASET_H_

#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"

namespace evr {

// The prepared data set: one file joining evr-prepare and the servers (OSRM's split). Layout:
// a fixed header (magic, format version, fingerprint of inputs + profile, file size), a table of
// named sections (offset, size, element size, XXH3 checksum), then the sections, each aligned to
// 64 bytes so that arrays can be used in place from a read-only mmap.
inline constexpr uint32_t kDataSetFormatVersion = 1;
inline constexpr size_t kSectionNameSize = 40;

struct SectionInfo {
  std::string name;
  uint64_t offset = 0;
  uint64_t size = 0;
  uint32_t element_size = 0;
  uint64_t checksum = 0;
};

class DataSetWriter {
 public:
  void set_fingerprint(uint64_t fingerprint) { fingerprint_ = fingerprint; }

  template <typename T>
  void Add(absl::string_view name, std::span<const T> data) {
    static_assert(std::is_trivially_copyable_v<T>);
    AddBytes(name, data.data(), data.size_bytes(), sizeof(T));
  }
  template <typename T>
  void Add(absl::string_view name, const std::vector<T>& data) {
    Add(name, std::span<const T>(data));
  }
  void AddText(absl::string_view name, absl::string_view text) { AddBytes(name, text.data(), text.size(), 1); }

  // Writes to PATH.tmp, then renames, so that a reader never sees half a file.
  absl::Status Write(const std::string& path) const;

 private:
  void AddBytes(absl::string_view name, const void* data, size_t bytes, uint32_t element_size);

  struct Pending {
    std::string name;
    std::vector<char> bytes;
    uint32_t element_size;
  };
  uint64_t fingerprint_ = 0;
  std::vector<Pending> sections_;
};

// A data set mapped read-only. Open verifies the header, the version, the size and the checksum
// of every section, and names what is wrong when it fails.
class DataSet {
 public:
  static absl::StatusOr<DataSet> Open(const std::string& path);

  DataSet(DataSet&& other) noexcept;
  DataSet& operator=(DataSet&& other) noexcept;
  DataSet(const DataSet&) = delete;
  DataSet& operator=(const DataSet&) = delete;
  ~DataSet();

  uint32_t version() const { return version_; }
  uint64_t fingerprint() const { return fingerprint_; }
  uint64_t file_size() const { return size_; }
  const std::vector<SectionInfo>& sections() const { return sections_; }
  bool Has(absl::string_view name) const { return Find(name) != nullptr; }

  template <typename T>
  absl::StatusOr<std::span<const T>> Get(absl::string_view name) const {
    static_assert(std::is_trivially_copyable_v<T>);
    const SectionInfo* s = Find(name);
    if (s == nullptr) return absl::NotFoundError(absl::StrCat("data set has no section '", name, "'"));
    if (s->element_size != sizeof(T) || s->size % sizeof(T) != 0) {
      return absl::DataLossError(
          absl::StrCat("section '", name, "' has elements of ", s->element_size, " bytes, expected ", sizeof(T)));
    }
    return std::span<const T>(reinterpret_cast<const T*>(data_ + s->offset), s->size / sizeof(T));
  }
  absl::StatusOr<absl::string_view> GetText(absl::string_view name) const;

 private:
  DataSet() = default;
  const SectionInfo* Find(absl::string_view name) const;
  void Release();

  const char* data_ = nullptr;
  uint64_t size_ = 0;
  uint32_t version_ = 0;
  uint64_t fingerprint_ = 0;
  std::vector<SectionInfo> sections_;
};

// Array structs (network, CHs, trees, table) list their members once, in a function
// `for_each(fn, data)` that calls fn(name, member) for each; these two run such a list to store
// the members as sections "<prefix><name>" and to point a view's spans back at them.
template <typename ForEach, typename Data>
void AddSections(DataSetWriter* writer, absl::string_view prefix, ForEach&& for_each, const Data& data) {
  for_each([&](const char* name, const auto& member) { writer->Add(absl::StrCat(prefix, name), member); }, data);
}

template <typename ForEach, typename View>
absl::Status GetSections(const DataSet& dataset, absl::string_view prefix, ForEach&& for_each, View* view) {
  absl::Status status;
  for_each(
      [&](const char* name, auto& span) {
        if (!status.ok()) return;
        using T = std::remove_const_t<typename std::remove_reference_t<decltype(span)>::element_type>;
        absl::StatusOr<std::span<const T>> section = dataset.Get<T>(absl::StrCat(prefix, name));
        if (section.ok()) {
          span = *section;
        } else {
          status = section.status();
        }
      },
      *view);
  return status;
}

// XXH3 of bytes, for checksums and fingerprints.
uint64_t Hash64(const void* data, size_t bytes, uint64_t seed = 0);
// XXH3 of a whole file, streamed; error when unreadable.
absl::StatusOr<uint64_t> HashFile(const std::string& path);

}  // namespace evr

#endif  // EVROUTE_ROUTER_STORAGE_DATASET_H_
