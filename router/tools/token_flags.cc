#include "router/tools/token_flags.h"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"

namespace evr {
namespace {

// More than any token could be: a file this long is the wrong file, and is not read on.
constexpr size_t kMaxTokenFileBytes = 4096;

absl::StatusOr<std::string> ReadTokenFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return absl::NotFoundError(absl::StrCat("cannot read --token-file '", path, "'"));
  std::string text(kMaxTokenFileBytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<size_t>(in.gcount()));
  if (text.size() > kMaxTokenFileBytes) {
    return absl::InvalidArgumentError(
        absl::StrCat("--token-file '", path, "' is longer than ", kMaxTokenFileBytes, " bytes: not a token file"));
  }
  // Editors and `echo` end the line; secrets mounted by orchestrators often do not.
  return std::string(absl::StripTrailingAsciiWhitespace(text));
}

}  // namespace

void AddTokenFlags(Flags& flags, TokenFlags* token, const std::string& what) {
  flags.String("--token", "T", &token->value,
               absl::StrCat("bearer token ", what, " (visible in the process list: prefer --token-file or $",
                            kTokenEnvironmentVariable, ")"));
  flags.String("--token-file", "FILE", &token->file,
               absl::StrCat("read the bearer token from FILE (one line); default $", kTokenEnvironmentVariable));
}

absl::Status CheckToken(absl::string_view token, absl::string_view source) {
  if (token.empty()) return absl::InvalidArgumentError(absl::StrCat("the token from ", source, " is empty"));
  if (token.size() > kMaxTokenBytes) {
    return absl::InvalidArgumentError(
        absl::StrCat("the token from ", source, " has ", token.size(), " bytes; at most ", kMaxTokenBytes));
  }
  for (char c : token) {
    if (c <= ' ' || c > '~') {
      return absl::InvalidArgumentError(
          absl::StrCat("the token from ", source, " may only hold printable ASCII characters without blanks"));
    }
  }
  return absl::OkStatus();
}

absl::StatusOr<std::string> ResolveToken(const TokenFlags& token, absl::string_view program) {
  if (!token.value.empty() && !token.file.empty()) {
    return absl::InvalidArgumentError("give --token or --token-file, not both");
  }
  std::string value, source;
  if (!token.value.empty()) {
    std::fprintf(stderr,
                 "%.*s: warning: --token shows the token to every local user (/proc/PID/cmdline); use --token-file "
                 "FILE or $%s instead\n",
                 static_cast<int>(program.size()), program.data(), kTokenEnvironmentVariable);
    value = token.value;
    source = "--token";
  } else if (!token.file.empty()) {
    absl::StatusOr<std::string> read = ReadTokenFile(token.file);
    if (!read.ok()) return read.status();
    value = *std::move(read);
    source = absl::StrCat("--token-file '", token.file, "'");
  } else if (const char* env = std::getenv(kTokenEnvironmentVariable); env != nullptr && *env != '\0') {
    value = env;
    source = absl::StrCat("$", kTokenEnvironmentVariable);
  } else {
    return std::string();
  }
  if (absl::Status s = CheckToken(value, source); !s.ok()) return s;
  return value;
}

}  // namespace evr
