// evr-bench: every benchmark of the project behind one command (`evr-bench NAME [flags]`).
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "router/tools/flags.h"
#include "tests/bench/bench.h"

namespace evr::bench {
namespace {

struct Entry {
  const char* usage;
  BenchFn fn;
};

std::map<std::string, Entry>& Registry() {
  static std::map<std::string, Entry> registry;
  return registry;
}

}  // namespace

Registrar::Registrar(const char* name, const char* usage, BenchFn fn) { Registry()[name] = {usage, fn}; }

void Figure(const std::string& name, double value, const std::string& unit) {
  std::printf("%s: %.6g%s%s\n", name.c_str(), value, unit.empty() ? "" : " ", unit.c_str());
  std::fflush(stdout);
}

std::string BenchUsage(const std::string& name) {
  return "usage: evr-bench " + name + " " + Registry().at(name).usage + "\n";
}

double Percentile(std::vector<double> samples, double percentile) {
  if (samples.empty()) return 0;
  std::sort(samples.begin(), samples.end());
  const double rank = percentile / 100.0 * static_cast<double>(samples.size() - 1);
  const size_t lo = static_cast<size_t>(rank);
  const size_t hi = std::min(lo + 1, samples.size() - 1);
  return samples[lo] + (rank - static_cast<double>(lo)) * (samples[hi] - samples[lo]);
}

double PeakRssBytes() {
  std::ifstream status("/proc/self/status");
  std::string key;
  while (status >> key) {
    if (key == "VmHWM:") {
      double kb = 0;
      status >> kb;
      return kb * 1024;
    }
  }
  return 0;
}

}  // namespace evr::bench

int main(int argc, char** argv) {
  auto& registry = evr::bench::Registry();
  // A family's name first: it parses the rest with flags of its own.
  if (argc >= 2 && registry.count(argv[1]) != 0) {
    return registry[argv[1]].fn(std::vector<std::string>(argv + 2, argv + argc));
  }
  std::string usage = "usage: evr-bench NAME [flags]\n";
  for (const auto& [name, entry] : registry) usage += "  evr-bench " + name + " " + entry.usage + "\n";
  evr::Flags flags("evr-bench", usage);
  flags.Positional("NAME", "the benchmark family",
                   [](const std::string& v) { return absl::InvalidArgumentError("unknown benchmark '" + v + "'"); });
  if (std::optional<int> rc = flags.Parse(argc, argv)) return *rc;
  return flags.UsageError("a benchmark NAME is required");
}
