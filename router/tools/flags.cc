#include "router/tools/flags.h"

#include <cmath>
#include <cstdio>
#include <utility>

#include <CLI/CLI.hpp>

#include "absl/strings/ascii.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "router/storage/dataset.h"

namespace evr {
namespace {

// --help shows our synopsis where CLI11 would print its one-line "Usage:", then CLI11's list.
class UsageFormatter : public CLI::Formatter {
 public:
  explicit UsageFormatter(absl::string_view usage) : usage_(std::string(absl::StripTrailingAsciiWhitespace(usage))) {}
  std::string make_usage(const CLI::App* /*app*/, std::string /*name*/) const override { return usage_ + "\n"; }

 private:
  std::string usage_;
};

std::string FirstName(const std::string& names) { return names.substr(0, names.find(',')); }

// Runs a setter inside CLI11's callback, where an exception is CLI11's way to reject a value.
void Apply(const Flags::Setter& set, const std::string& name, const std::string& value) {
  if (absl::Status s = set(value); !s.ok()) throw CLI::ValidationError(name, std::string(s.message()));
}

// CLI11 says "--service: 1 required TEXT missing"; ours said "--service needs a value".
std::string Message(const CLI::ParseError& e) {
  const std::string what = e.what();
  if (e.get_name() != "ArgumentMismatch") return what;
  const std::vector<std::string> words = absl::StrSplit(what, ' ');
  if (words.size() < 4 || words[2] != "required" || words[0].size() < 2 || words[0].back() != ':') return what;
  const std::string flag = words[0].substr(0, words[0].size() - 1);
  if (words[1] == "1") return absl::StrCat(flag, " needs a value");
  const std::vector<std::string> type(words.begin() + 3, words.end() - 1);
  return absl::StrCat(flag, " needs ", words[1], " values: ", absl::StrJoin(type, " "));
}

}  // namespace

absl::string_view ProgramVersion() { return EVR_VERSION; }

std::string VersionLine(absl::string_view program) {
  return absl::StrCat(program, " ", ProgramVersion(), " (data set format ", kDataSetFormatVersion, ")");
}

Flags::Flags(std::string program, std::string usage)
    : program_(std::move(program)), usage_(std::move(usage)), app_(std::make_unique<CLI::App>("", program_)) {
  app_->formatter(std::make_shared<UsageFormatter>(usage_));
  app_->set_version_flag("--version", VersionLine(program_), "Print the version and the data set format, then exit");
  // Unknown words stay in remaining(), so the message can name the first one.
  app_->allow_extras();
  app_->option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
}

Flags::~Flags() = default;

void Flags::Value(const std::string& names, const std::string& value_name, const std::string& help, Setter set) {
  const std::string name = FirstName(names);
  app_->add_option(
          names,
          [set = std::move(set), name](const CLI::results_t& r) {
            Apply(set, name, r.back());
            return true;
          },
          help)
      ->type_name(value_name)
      ->type_size(1)
      ->expected(1)
      ->allow_extra_args(false);
}

void Flags::String(const std::string& names, const std::string& value_name, std::string* out, const std::string& help) {
  Value(names, value_name, help, [out](const std::string& v) {
    *out = v;
    return absl::OkStatus();
  });
}

void Flags::Repeated(const std::string& names, const std::string& value_name, const std::string& help, Setter set) {
  const std::string name = FirstName(names);
  app_->add_option(
          names,
          [set = std::move(set), name](const CLI::results_t& r) {
            for (const std::string& v : r) Apply(set, name, v);
            return true;
          },
          help)
      ->type_name(value_name)
      ->type_size(1)
      ->expected(1)
      ->allow_extra_args(false)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
}

void Flags::Pair(const std::string& names, const std::string& value_names, std::string* first, std::string* second,
                 const std::string& help) {
  app_->add_option(
          names,
          [first, second](const CLI::results_t& r) {
            *first = r[r.size() - 2];
            *second = r.back();
            return true;
          },
          help)
      ->type_name(value_names)
      ->type_size(2)
      ->expected(1)
      ->allow_extra_args(false);
}

void Flags::Switch(const std::string& names, bool* out, bool value, const std::string& help) {
  Action(names, help, [out, value] { *out = value; });
}

void Flags::Action(const std::string& names, const std::string& help, std::function<void()> act) {
  app_->add_flag_callback(names, std::move(act), help);
}

void Flags::Positional(const std::string& name, const std::string& help, Setter set, bool repeated) {
  CLI::Option* option = app_->add_option(
      name,
      [set = std::move(set), name](const CLI::results_t& r) {
        for (const std::string& v : r) Apply(set, name, v);
        return true;
      },
      help);
  // CLI11 gives a positional more words while it allows extra arguments.
  option->type_name("")->type_size(1)->expected(1)->allow_extra_args(repeated);
  if (repeated) option->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
}

std::optional<int> Flags::Parse(int argc, const char* const* argv) {
  return Parse(std::vector<std::string>(argv + (argc > 0 ? 1 : 0), argv + argc));
}

std::optional<int> Flags::Parse(const std::vector<std::string>& args) {
  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 pops from the back
  try {
    app_->parse(reversed);
  } catch (const CLI::CallForHelp&) {
    std::fputs(app_->help().c_str(), stdout);
    return 0;
  } catch (const CLI::CallForVersion& e) {
    std::printf("%s\n", e.what());
    return 0;
  } catch (const CLI::ParseError& e) {
    // An unknown flag comes first: its value, taken for a positional, may be what failed.
    const std::vector<std::string> unknown = app_->remaining();
    return UsageError(unknown.empty() ? Message(e) : absl::StrCat("unknown argument '", unknown.front(), "'"));
  }
  if (!reversed.empty()) return UsageError(absl::StrCat("unknown argument '", reversed.back(), "'"));
  return std::nullopt;
}

int Flags::UsageError(absl::string_view message) const {
  const absl::string_view usage = absl::StripTrailingAsciiWhitespace(usage_);
  std::fprintf(stderr, "%s: %.*s\n\n%.*s\n\nRun with --help for more information.\n", program_.c_str(),
               static_cast<int>(message.size()), message.data(), static_cast<int>(usage.size()), usage.data());
  return kUsageExitCode;
}

Flags::Setter NumberIn(double* out, double lo, double hi) {
  return [out, lo, hi](const std::string& v) {
    double x = 0;
    if (!absl::SimpleAtod(v, &x) || !std::isfinite(x) || x < lo || x > hi) {
      return absl::InvalidArgumentError(absl::StrCat("'", v, "' is not a number in [", lo, ", ", hi, "]"));
    }
    *out = x;
    return absl::OkStatus();
  };
}

Flags::Setter IntegerIn(int64_t* out, int64_t lo, int64_t hi) {
  return [out, lo, hi](const std::string& v) {
    int64_t x = 0;
    if (!absl::SimpleAtoi(v, &x) || x < lo || x > hi) {
      return absl::InvalidArgumentError(absl::StrCat("'", v, "' is not a whole number in [", lo, ", ", hi, "]"));
    }
    *out = x;
    return absl::OkStatus();
  };
}

Flags::Setter OneOf(std::string* out, std::vector<std::string> names) {
  return [out, names = std::move(names)](const std::string& v) {
    for (const std::string& n : names) {
      if (v == n) {
        *out = v;
        return absl::OkStatus();
      }
    }
    return absl::InvalidArgumentError(absl::StrCat("'", v, "' is not ", absl::StrJoin(names, ", ")));
  };
}

}  // namespace evr
