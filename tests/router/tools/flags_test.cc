#include "router/tools/flags.h"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

namespace evr {
namespace {

// The parsed values of one small command line, the kinds of flags the programs use.
struct Parsed {
  std::vector<std::string> roads;
  std::string out, prefix, input, first, second;
  double km = 1;
  bool quiet = false;
};

std::optional<int> Parse(const std::vector<std::string>& args, Parsed* p) {
  Flags flags("evr-test", "usage: evr-test [flags] [FIRST [SECOND]]\n");
  flags.Repeated("--roads", "FILE", "", [p](const std::string& v) {
    p->roads.push_back(v);
    return absl::OkStatus();
  });
  flags.String("--out,--output", "FILE", &p->out, "");
  flags.Pair("--export-dimacs", "PREFIX FILE.evr", &p->prefix, &p->input, "");
  flags.Value("--km", "KM", "", NumberIn(&p->km, -100, 100));
  flags.Switch("--quiet", &p->quiet, true, "");
  flags.Positional("FIRST", "", [p](const std::string& v) {
    p->first = v;
    return absl::OkStatus();
  });
  flags.Positional("SECOND", "", [p](const std::string& v) {
    p->second = v;
    return absl::OkStatus();
  });
  return flags.Parse(args);
}

TEST_CASE("Flags: repeated, two-value and positional arguments in any order") {
  Parsed p;
  REQUIRE_FALSE(Parse({"a", "--roads", "r1", "--export-dimacs", "pre", "in.evr", "--roads", "r2", "--quiet", "b"}, &p));
  CHECK(p.roads == std::vector<std::string>{"r1", "r2"});
  CHECK(p.prefix == "pre");
  CHECK(p.input == "in.evr");
  CHECK(p.quiet);
  CHECK(p.first == "a");
  CHECK(p.second == "b");
}

TEST_CASE("Flags: the last value of a flag given twice counts, aliases included") {
  Parsed p;
  REQUIRE_FALSE(Parse({"--out", "x", "--output", "y", "--km=3"}, &p));
  CHECK(p.out == "y");
  CHECK(p.km == 3);
}

TEST_CASE("Flags: a negative number is a value, not a flag") {
  Parsed p;
  REQUIRE_FALSE(Parse({"--km", "-2.5"}, &p));
  CHECK(p.km == -2.5);
}

TEST_CASE("Flags: bad command lines exit 2, --help and --version exit 0") {
  Parsed p;
  CHECK(Parse({"--bogus"}, &p) == 2);
  CHECK(Parse({"a", "b", "c"}, &p) == 2);           // one positional too many
  CHECK(Parse({"--out"}, &p) == 2);                 // a value is missing
  CHECK(Parse({"--export-dimacs", "x"}, &p) == 2);  // one of two values
  CHECK(Parse({"--km", "nan"}, &p) == 2);
  CHECK(Parse({"--km", "101"}, &p) == 2);
  CHECK(Parse({"--help"}, &p) == 0);
  CHECK(Parse({"--version"}, &p) == 0);
}

TEST_CASE("Flags: the version line names the program, the version and the data set format") {
  const std::string start = "evr-x " + std::string(ProgramVersion()) + " (data set format ";
  CHECK(VersionLine("evr-x").rfind(start, 0) == 0);
}

TEST_CASE("Flags: setters reject what they do not accept") {
  int64_t n = 0;
  CHECK(IntegerIn(&n, 1, 5)("3").ok());
  CHECK(n == 3);
  CHECK_FALSE(IntegerIn(&n, 1, 5)("0").ok());
  CHECK_FALSE(IntegerIn(&n, 1, 5)("2.5").ok());
  std::string s;
  CHECK(OneOf(&s, {"yes", "no"})("no").ok());
  CHECK(s == "no");
  CHECK_FALSE(OneOf(&s, {"yes", "no"})("maybe").ok());
}

}  // namespace
}  // namespace evr
