#ifndef EVROUTE_ROUTER_TOOLS_FLAGS_H_
#define EVROUTE_ROUTER_TOOLS_FLAGS_H_

// The command lines of all the project's programs. CLI11 does the parsing (repeated and two-value
// options, --help, --version) but stays inside flags.cc: it reports through exceptions, which our
// code does not use, so this class turns them into exit codes and messages.
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"

namespace CLI {
class App;
}  // namespace CLI

namespace evr {

// The project's version (CMake's PROJECT_VERSION), the same for every program.
absl::string_view ProgramVersion();

// "evr-prepare 0.1.0 (data set format 1)": what every program prints for --version.
std::string VersionLine(absl::string_view program);

// The exit code of a bad command line, shared by every program.
inline constexpr int kUsageExitCode = 2;

class Flags {
 public:
  // Gets one value's text; returns an error (the flag's name is added in front) to reject it.
  using Setter = std::function<absl::Status(const std::string& value)>;

  // `usage` is the program's hand-written synopsis; --help prints it above the option list.
  Flags(std::string program, std::string usage);
  ~Flags();
  Flags(const Flags&) = delete;
  Flags& operator=(const Flags&) = delete;

  // `names` is "--flag" or aliases "--flag,--other"; `value_name` is shown in --help ("FILE").
  // Given twice, the last value counts, as it always did.
  void Value(const std::string& names, const std::string& value_name, const std::string& help, Setter set);
  void String(const std::string& names, const std::string& value_name, std::string* out, const std::string& help);
  // A repeatable flag (--roads A --roads B): `set` gets every value in order.
  void Repeated(const std::string& names, const std::string& value_name, const std::string& help, Setter set);
  // A flag with two values (--export-dimacs PREFIX FILE.evr).
  void Pair(const std::string& names, const std::string& value_names, std::string* first, std::string* second,
            const std::string& help);
  // A flag without a value: sets *out to `value`.
  void Switch(const std::string& names, bool* out, bool value, const std::string& help);
  // A flag without a value that runs `act` when given.
  void Action(const std::string& names, const std::string& help, std::function<void()> act);
  // A positional argument (no dashes in `name`), filled in the order they are declared. A
  // `repeated` one takes every further word, so its setter can name what is too many.
  void Positional(const std::string& name, const std::string& help, Setter set, bool repeated = false);

  // Parses argv. Returns nullopt to go on; else the exit code to return, with the text already
  // printed: 0 after --help (stdout) or --version, 2 for a bad command line (stderr).
  std::optional<int> Parse(int argc, const char* const* argv);
  // The same for arguments without the program name (evr-bench's families).
  std::optional<int> Parse(const std::vector<std::string>& args);

  // For errors found after parsing (a missing required flag, flags that exclude each other):
  // prints "PROGRAM: message", the usage and the --help hint on stderr, returns 2.
  int UsageError(absl::string_view message) const;

 private:
  std::string program_;
  std::string usage_;
  std::unique_ptr<CLI::App> app_;
};

// Setters for the common value kinds; each message says what was expected.
// A finite number in [lo, hi].
Flags::Setter NumberIn(double* out, double lo, double hi);
// A whole number in [lo, hi].
Flags::Setter IntegerIn(int64_t* out, int64_t lo, int64_t hi);
template <typename Int>
Flags::Setter IntIn(Int* out, int64_t lo, int64_t hi) {
  return [out, lo, hi](const std::string& v) {
    int64_t x = 0;
    absl::Status s = IntegerIn(&x, lo, hi)(v);
    if (s.ok()) *out = static_cast<Int>(x);
    return s;
  };
}
// One of `names` (fast|normal|all ...).
Flags::Setter OneOf(std::string* out, std::vector<std::string> names);

}  // namespace evr

#endif  // EVROUTE_ROUTER_TOOLS_FLAGS_H_
