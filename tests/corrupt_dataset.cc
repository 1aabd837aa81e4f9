// evr-corrupt-dataset IN OUT SECTION INDEX HEXVALUE: copies a data set with element INDEX of
// SECTION (4- or 8-byte elements) set to VALUE and every checksum recomputed: a data set whose
// checksums are valid but whose indices are not (tests/dataset_corrupt_cli_test.sh). Test only.
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "router/storage/dataset.h"
#include "tests/dataset_patch.h"

namespace evr {
namespace {

int Fail(const std::string& message) {
  std::fprintf(stderr, "%s\n", message.c_str());
  return 1;
}

int Run(int argc, char** argv) {
  uint64_t index = 0, value = 0;
  if (argc != 6 || !absl::SimpleAtoi(argv[4], &index) || !absl::SimpleHexAtoi(argv[5], &value)) {
    std::fprintf(stderr, "usage: evr-corrupt-dataset IN OUT SECTION INDEX HEXVALUE\n");
    return 2;
  }
  absl::StatusOr<DataSet> in = DataSet::Open(argv[1]);
  if (!in.ok()) return Fail(std::string(in.status().message()));
  absl::StatusOr<std::vector<testing::RawSection>> sections = testing::ReadSections(*in);
  if (!sections.ok()) return Fail(std::string(sections.status().message()));
  bool patched = false;
  for (testing::RawSection& s : *sections) {
    if (s.name != argv[3]) continue;
    if (s.element_size != 4 && s.element_size != 8) return Fail("only 4- and 8-byte elements can be set");
    if ((index + 1) * s.element_size > s.bytes.size()) return Fail("index beyond the section");
    // Little-endian, as the data set is written.
    std::memcpy(s.bytes.data() + index * s.element_size, &value, s.element_size);
    patched = true;
  }
  if (!patched) return Fail(absl::StrCat("no section '", argv[3], "'"));
  if (absl::Status s = testing::WriteSections(*sections, in->fingerprint(), argv[2]); !s.ok()) {
    return Fail(std::string(s.message()));
  }
  return 0;
}

}  // namespace
}  // namespace evr

int main(int argc, char** argv) { return evr::Run(argc, argv); }
