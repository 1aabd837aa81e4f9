#ifndef EVROUTE_TESTS_TEST_DATA_H_
#define EVROUTE_TESTS_TEST_DATA_H_

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>

#include <unistd.h>

namespace evr::testing {

// The shared data directory: $EVR_DATA_DIR, else ../shared/data beside the source tree.
inline std::filesystem::path DataDir() {
  if (const char* dir = std::getenv("EVR_DATA_DIR"); dir != nullptr && *dir != '\0') return dir;
  return std::filesystem::path(EVR_SOURCE_DIR) / ".." / "shared" / "data";
}

// The path of a data file, or nullopt when it is absent (the caller then SKIPs with a message).
inline std::optional<std::string> DataFile(const std::string& relative) {
  std::filesystem::path p = DataDir() / relative;
  if (!std::filesystem::exists(p)) return std::nullopt;
  return p.string();
}

// A path in the temp directory for a file a test writes. ctest runs the cases of one binary as
// parallel processes, so a fixed name would be written, renamed and removed by two of them at once
// (CI saw "cannot rename" and a missing file); the process id keeps each run's files apart. It goes
// before the first dot, as importers tell formats by the ending ("a.osm.pbf" -> "a-123.osm.pbf").
inline std::string TempPath(std::string_view name) {
  const size_t dot = std::min(name.find('.'), name.size());
  std::string file =
      std::string(name.substr(0, dot)) + "-" + std::to_string(::getpid()) + std::string(name.substr(dot));
  return (std::filesystem::temp_directory_path() / file).string();
}

// A TempPath that is removed, file or directory with all in it, when it goes out of scope: with a
// process id in every name, files left behind would pile up run after run.
class ScopedTempPath {
 public:
  explicit ScopedTempPath(std::string_view name) : path_(TempPath(name)) {}
  ~ScopedTempPath() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  ScopedTempPath(const ScopedTempPath&) = delete;
  ScopedTempPath& operator=(const ScopedTempPath&) = delete;

  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace evr::testing

// Skips the rest of a test case with a clear message when a shared data file is missing.
#define EVR_REQUIRE_DATA_FILE(var, relative)                                                                   \
  const std::optional<std::string> var##_opt = ::evr::testing::DataFile(relative);                             \
  if (!var##_opt) {                                                                                            \
    WARN("skipped: " << (relative) << " not found under EVR_DATA_DIR=" << ::evr::testing::DataDir().string()); \
    return;                                                                                                    \
  }                                                                                                            \
  const std::string& var = *var##_opt

#endif  // EVROUTE_TESTS_TEST_DATA_H_
