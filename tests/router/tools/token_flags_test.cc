#include "router/tools/token_flags.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <catch2/catch.hpp>

#include "tests/test_data.h"

namespace evr {
namespace {

// A token file in the temp directory, removed when the test ends.
class TokenFile {
 public:
  explicit TokenFile(const std::string& contents) : file_("evr_token_test") {
    std::ofstream(file_.path(), std::ios::binary) << contents;
  }
  const std::string& path() const { return file_.path(); }

 private:
  testing::ScopedTempPath file_;
};

// Sets $EVR_TOKEN for one scope.
struct EnvToken {
  explicit EnvToken(const char* value) { ::setenv(kTokenEnvironmentVariable, value, 1); }
  ~EnvToken() { ::unsetenv(kTokenEnvironmentVariable); }
};

// Issue #20 item 10: the token was only on the command line, in /proc/PID/cmdline.
TEST_CASE("Token: from --token-file (line end dropped), $EVR_TOKEN or --token, in that order", "[token]") {
  ::unsetenv(kTokenEnvironmentVariable);
  CHECK(ResolveToken({}, "test").value().empty());  // none
  const TokenFile file("s3cret-from-file\n");
  CHECK(ResolveToken({"", file.path()}, "test").value() == "s3cret-from-file");
  {
    const EnvToken env("s3cret-from-env");
    CHECK(ResolveToken({}, "test").value() == "s3cret-from-env");
    CHECK(ResolveToken({"", file.path()}, "test").value() == "s3cret-from-file");  // the flag beats the environment
    CHECK(ResolveToken({"on-the-command-line", ""}, "test").value() == "on-the-command-line");
  }
  CHECK(ResolveToken({"a", file.path()}, "test").status().code() == absl::StatusCode::kInvalidArgument);
}

TEST_CASE("Token: unreadable files and malformed tokens are errors that never quote the token", "[token]") {
  ::unsetenv(kTokenEnvironmentVariable);
  CHECK(ResolveToken({"", "/nonexistent/evr-token"}, "test").status().code() == absl::StatusCode::kNotFound);
  for (const std::string& bad : {std::string("two words"), std::string("tab\there"), std::string(257, 'x'),
                                 std::string("\n"), std::string(5000, 'y')}) {
    const TokenFile file(bad);
    const absl::StatusOr<std::string> got = ResolveToken({"", file.path()}, "test");
    INFO(got.status().message());
    CHECK(got.status().code() == absl::StatusCode::kInvalidArgument);
    CHECK(std::string(got.status().message()).find(bad) == std::string::npos);
  }
  const TokenFile at_limit(std::string(kMaxTokenBytes, 'z'));
  CHECK(ResolveToken({"", at_limit.path()}, "test").ok());
  const EnvToken blank("has blank");
  CHECK(ResolveToken({}, "test").status().code() == absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace evr
