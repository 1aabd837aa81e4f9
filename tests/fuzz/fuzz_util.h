#ifndef EVROUTE_TESTS_FUZZ_FUZZ_UTIL_H_
#define EVROUTE_TESTS_FUZZ_FUZZ_UTIL_H_

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include <unistd.h>

namespace evr::fuzz {

// The fuzz input as text (every byte kept, NULs too).
inline std::string_view Text(const uint8_t* data, size_t size) {
  return std::string_view(reinterpret_cast<const char*>(data), size);
}

// Writes the input to a file of this process under $TMPDIR (or /tmp) named with `suffix`, for
// readers that take a path and pick the format by its name; the same file every run.
inline std::string WriteTemp(std::string_view bytes, const char* suffix) {
  const char* dir = std::getenv("TMPDIR");
  const std::string path =
      std::string(dir != nullptr && *dir != 0 ? dir : "/tmp") + "/evr-fuzz-" + std::to_string(::getpid()) + suffix;
  if (std::FILE* f = std::fopen(path.c_str(), "wb")) {
    std::fwrite(bytes.data(), 1, bytes.size(), f);
    std::fclose(f);
  }
  return path;
}

}  // namespace evr::fuzz

#endif  // EVROUTE_TESTS_FUZZ_FUZZ_UTIL_H_
