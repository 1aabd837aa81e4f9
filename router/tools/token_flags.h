#ifndef EVROUTE_ROUTER_TOOLS_TOKEN_FLAGS_H_
#define EVROUTE_ROUTER_TOOLS_TOKEN_FLAGS_H_

// The bearer token of the CSDB's write methods, as servers and clients take it. A --token value
// is in /proc/PID/cmdline for every local user to read, so it is only a fallback (with a
// warning): the file (--token-file, e.g. a container secret) or the environment (EVR_TOKEN) keep
// it out of the process list.
#include <cstddef>
#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "router/tools/flags.h"

namespace evr {

inline constexpr char kTokenEnvironmentVariable[] = "EVR_TOKEN";
// A token is one header value: 1 to 256 printable ASCII characters without blanks.
inline constexpr size_t kMaxTokenBytes = 256;

struct TokenFlags {
  std::string value;  // --token
  std::string file;   // --token-file
};

// Adds --token T and --token-file FILE; `what` says what the token is for ("writes must carry").
void AddTokenFlags(Flags& flags, TokenFlags* token, const std::string& what);

// The token: --token (warned on stderr as `program`), else --token-file's contents (one line;
// the line end is dropped), else $EVR_TOKEN, else empty (none). Both flags at once, an unreadable
// file or a malformed token is an error naming its source but never quoting the token.
absl::StatusOr<std::string> ResolveToken(const TokenFlags& token, absl::string_view program);

// InvalidArgument unless `token` has kMaxTokenBytes printable, non-blank ASCII characters at most.
absl::Status CheckToken(absl::string_view token, absl::string_view source);

}  // namespace evr

#endif  // EVROUTE_ROUTER_TOOLS_TOKEN_FLAGS_H_
