#include "router/storage/dataset.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <fstream>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include "absl/strings/string_view.h"
#include "xxhash.h"

namespace evr {
namespace {

constexpr char kMagic[8] = {'E', 'V', 'R', 'O', 'U', 'T', 'E', '\x01'};
constexpr uint64_t kAlignment = 64;

struct FileHeader {
  char magic[8];
  uint32_t version;
  uint32_t section_count;
  uint64_t fingerprint;
  uint64_t file_size;
  uint64_t table_checksum;  // XXH3 of this header up to here and of the section table
};

struct SectionEntry {
  char name[kSectionNameSize];
  uint64_t offset;
  uint64_t size;
  uint64_t checksum;
  uint32_t element_size;
  uint32_t reserved;
};
static_assert(sizeof(FileHeader) == 40 && sizeof(SectionEntry) == 72);

uint64_t AlignUp(uint64_t v) { return (v + kAlignment - 1) / kAlignment * kAlignment; }

uint64_t TableChecksum(const FileHeader& h, const SectionEntry* table, size_t count) {
  XXH3_state_t* state = XXH3_createState();
  XXH3_64bits_reset(state);
  XXH3_64bits_update(state, &h, offsetof(FileHeader, table_checksum));
  XXH3_64bits_update(state, table, count * sizeof(SectionEntry));
  const uint64_t sum = XXH3_64bits_digest(state);
  XXH3_freeState(state);
  return sum;
}

std::string ErrnoText() { return std::strerror(errno); }

}  // namespace

uint64_t Hash64(const void* data, size_t bytes, uint64_t seed) { return XXH3_64bits_withSeed(data, bytes, seed); }

absl::StatusOr<uint64_t> HashFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return absl::NotFoundError(absl::StrCat(path, ": cannot open"));
  XXH3_state_t* state = XXH3_createState();
  XXH3_64bits_reset(state);
  std::vector<char> buffer(1 << 20);
  while (in) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    XXH3_64bits_update(state, buffer.data(), static_cast<size_t>(in.gcount()));
  }
  const uint64_t sum = XXH3_64bits_digest(state);
  XXH3_freeState(state);
  return sum;
}

void DataSetWriter::AddBytes(absl::string_view name, const void* data, size_t bytes, uint32_t element_size) {
  Pending p{std::string(name), std::vector<char>(bytes), element_size};
  if (bytes > 0) std::memcpy(p.bytes.data(), data, bytes);
  sections_.push_back(std::move(p));
}

absl::Status DataSetWriter::Write(const std::string& path) const {
  FileHeader header{};
  std::memcpy(header.magic, kMagic, sizeof(kMagic));
  header.version = kDataSetFormatVersion;
  header.section_count = static_cast<uint32_t>(sections_.size());
  header.fingerprint = fingerprint_;
  std::vector<SectionEntry> table(sections_.size());
  uint64_t offset = AlignUp(sizeof(FileHeader) + table.size() * sizeof(SectionEntry));
  for (size_t i = 0; i < sections_.size(); ++i) {
    const Pending& p = sections_[i];
    if (p.name.empty() || p.name.size() >= kSectionNameSize) {
      return absl::InvalidArgumentError(absl::StrCat("section name '", p.name, "' is empty or too long"));
    }
    SectionEntry& e = table[i];
    std::memcpy(e.name, p.name.data(), p.name.size());
    e.offset = offset;
    e.size = p.bytes.size();
    e.checksum = Hash64(p.bytes.data(), p.bytes.size());
    e.element_size = p.element_size;
    offset = AlignUp(offset + e.size);
  }
  header.file_size = offset;
  header.table_checksum = TableChecksum(header, table.data(), table.size());

  const std::string tmp = path + ".tmp";
  std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
  if (!out) return absl::PermissionDeniedError(absl::StrCat(tmp, ": cannot create: ", ErrnoText()));
  auto pad_to = [&](uint64_t pos) {
    static const char kZeros[kAlignment] = {};
    const auto at = static_cast<uint64_t>(out.tellp());
    out.write(kZeros, static_cast<std::streamsize>(pos - at));
  };
  out.write(reinterpret_cast<const char*>(&header), sizeof(header));
  out.write(reinterpret_cast<const char*>(table.data()),
            static_cast<std::streamsize>(table.size() * sizeof(SectionEntry)));
  for (size_t i = 0; i < sections_.size(); ++i) {
    pad_to(table[i].offset);
    out.write(sections_[i].bytes.data(), static_cast<std::streamsize>(sections_[i].bytes.size()));
  }
  pad_to(header.file_size);
  out.close();
  if (!out) return absl::DataLossError(absl::StrCat(tmp, ": write failed: ", ErrnoText()));
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    return absl::PermissionDeniedError(absl::StrCat("cannot rename ", tmp, " to ", path, ": ", ErrnoText()));
  }
  return absl::OkStatus();
}

absl::StatusOr<DataSet> DataSet::Open(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return absl::NotFoundError(absl::StrCat(path, ": cannot open: ", ErrnoText()));
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    ::close(fd);
    return absl::InternalError(absl::StrCat(path, ": cannot stat: ", ErrnoText()));
  }
  const auto size = static_cast<uint64_t>(st.st_size);
  if (size < sizeof(FileHeader)) {
    ::close(fd);
    return absl::DataLossError(absl::StrCat(path, ": ", size, " bytes, too short for a data set header"));
  }
  void* map = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE, fd, 0);
  ::close(fd);
  if (map == MAP_FAILED) return absl::InternalError(absl::StrCat(path, ": mmap failed: ", ErrnoText()));

  DataSet ds;
  ds.data_ = static_cast<const char*>(map);
  ds.size_ = size;
  FileHeader header;
  std::memcpy(&header, ds.data_, sizeof(header));
  auto fail = [&](std::string message) { return absl::DataLossError(absl::StrCat(path, ": ", message)); };
  if (std::memcmp(header.magic, kMagic, sizeof(kMagic)) != 0) return fail("not an evroute data set (bad magic)");
  if (header.version != kDataSetFormatVersion) {
    return absl::FailedPreconditionError(absl::StrCat(path, ": data set format version ", header.version,
                                                      ", this build reads version ", kDataSetFormatVersion,
                                                      "; run evr-prepare again"));
  }
  const uint64_t table_end = sizeof(FileHeader) + uint64_t{header.section_count} * sizeof(SectionEntry);
  if (table_end > size) return fail(absl::StrCat("truncated: section table ends at byte ", table_end));
  std::vector<SectionEntry> table(header.section_count);
  // An empty table has no storage to copy into (memcpy to null is undefined even for 0 bytes).
  if (!table.empty()) {
    std::memcpy(table.data(), ds.data_ + sizeof(FileHeader), table.size() * sizeof(SectionEntry));
  }
  if (TableChecksum(header, table.data(), table.size()) != header.table_checksum) {
    return fail("header or section table corrupt (checksum mismatch)");
  }
  if (header.file_size != size) {
    return fail(absl::StrCat("truncated or extended: ", size, " bytes, header says ", header.file_size));
  }
  for (const SectionEntry& e : table) {
    SectionInfo info;
    info.name.assign(e.name, strnlen(e.name, kSectionNameSize));
    info.offset = e.offset;
    info.size = e.size;
    info.element_size = e.element_size;
    info.checksum = e.checksum;
    if (e.offset % kAlignment != 0 || e.offset > size || e.size > size - e.offset) {
      return fail(absl::StrCat("section '", info.name, "' lies outside the file"));
    }
    if (Hash64(ds.data_ + e.offset, e.size) != e.checksum) {
      return fail(absl::StrCat("section '", info.name, "' is corrupt (checksum mismatch)"));
    }
    ds.sections_.push_back(std::move(info));
  }
  // Every byte outside the sections is header, table or zero padding, so that no flipped byte
  // anywhere in the file goes unnoticed.
  uint64_t covered = table_end;
  std::string after = "the section table";
  std::vector<const SectionInfo*> by_offset;
  for (const SectionInfo& s : ds.sections_) by_offset.push_back(&s);
  std::sort(by_offset.begin(), by_offset.end(), [](const SectionInfo* a, const SectionInfo* b) {
    // An empty section shares its offset with the next one.
    return std::pair(a->offset, a->size) < std::pair(b->offset, b->size);
  });
  auto padding_ok = [&](uint64_t from, uint64_t to) {
    for (uint64_t i = from; i < to; ++i) {
      if (ds.data_[i] != 0) return false;
    }
    return true;
  };
  for (const SectionInfo* s : by_offset) {
    if (s->offset < covered) return fail(absl::StrCat("section '", s->name, "' overlaps ", after));
    if (!padding_ok(covered, s->offset)) return fail(absl::StrCat("padding after ", after, " is corrupt"));
    covered = s->offset + s->size;
    after = absl::StrCat("section '", s->name, "'");
  }
  if (!padding_ok(covered, size)) return fail(absl::StrCat("padding after ", after, " is corrupt"));
  ds.version_ = header.version;
  ds.fingerprint_ = header.fingerprint;
  return ds;
}

DataSet::DataSet(DataSet&& other) noexcept { *this = std::move(other); }

DataSet& DataSet::operator=(DataSet&& other) noexcept {
  if (this != &other) {
    Release();
    data_ = std::exchange(other.data_, nullptr);
    size_ = std::exchange(other.size_, 0);
    version_ = other.version_;
    fingerprint_ = other.fingerprint_;
    sections_ = std::move(other.sections_);
  }
  return *this;
}

DataSet::~DataSet() { Release(); }

void DataSet::Release() {
  if (data_ != nullptr) ::munmap(const_cast<char*>(data_), size_);
  data_ = nullptr;
}

const SectionInfo* DataSet::Find(absl::string_view name) const {
  for (const SectionInfo& s : sections_) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

absl::StatusOr<absl::string_view> DataSet::GetText(absl::string_view name) const {
  absl::StatusOr<std::span<const char>> bytes = Get<char>(name);
  if (!bytes.ok()) return bytes.status();
  return absl::string_view(bytes->data(), bytes->size());
}

}  // namespace evr
