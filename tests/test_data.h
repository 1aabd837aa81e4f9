#ifndef EVROUTE_TESTS_TEST_DATA_H_
#define EVROUTE_TESTS_TEST_DATA_H_

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>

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
