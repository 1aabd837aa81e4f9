#ifndef EVROUTE_TESTS_BENCH_BENCH_H_
#define EVROUTE_TESTS_BENCH_BENCH_H_

#include <chrono>
#include <string>
#include <vector>

#include <time.h>

namespace evr::bench {

// One benchmark family ("routing", "csdb", ...): gets the arguments after its name, prints one
// "name: value unit" line per figure on stdout, returns the exit code.
using BenchFn = int (*)(const std::vector<std::string>& args);

struct Registrar {
  Registrar(const char* name, const char* usage, BenchFn fn);
};

// Registers `fn` under `name` from its own .cc file; evr-bench NAME ... runs it.
#define EVR_BENCH(name, usage, fn) static const ::evr::bench::Registrar fn##_registrar(name, usage, fn)

// Prints "name: value unit", the one machine-readable format every benchmark uses.
void Figure(const std::string& name, double value, const std::string& unit);

// "usage: evr-bench NAME ..." from the family's EVR_BENCH usage, for its Flags.
std::string BenchUsage(const std::string& name);

// Percentile (0..100) of samples, by sorting a copy.
double Percentile(std::vector<double> samples, double percentile);

// Peak resident memory of this process so far (VmHWM), in bytes.
double PeakRssBytes();

class Stopwatch {
 public:
  Stopwatch() : start_(std::chrono::steady_clock::now()) {}
  double Seconds() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }

 private:
  std::chrono::steady_clock::time_point start_;
};

// CPU time of the calling thread: on a shared machine a wall clock also counts the time other
// processes had the core, this does not.
class ThreadCpuStopwatch {
 public:
  ThreadCpuStopwatch() : start_(Now()) {}
  double Seconds() const { return Now() - start_; }

 private:
  static double Now() {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_nsec) / 1e9;
  }
  double start_;
};

}  // namespace evr::bench

#endif  // EVROUTE_TESTS_BENCH_BENCH_H_
