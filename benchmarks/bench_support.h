// bench_support.h — pieces the kernel benchmarks share: a console reporter that keeps each
// benchmark's fastest time, so that a floor ratio printed after the run comes from the very runs
// shown, and HOTRACK_KERNEL_TARGET, which forces one SIMD target for a run.
#pragma once

#include <benchmark/benchmark.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "energy/pair_kernels.h"

namespace hotrack_bench {

// Without colour: a reporter passed in is not configured by --benchmark_color. Names are kept
// without their "/real_time" suffix.
class CapturingReporter : public benchmark::ConsoleReporter {
 public:
  CapturingReporter() : ConsoleReporter(OO_Tabular) {}
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs) {
      if (run.run_type != Run::RT_Iteration || run.error_occurred) continue;
      const double to_ns = 1e9 / benchmark::GetTimeUnitMultiplier(run.time_unit);
      std::string name = run.benchmark_name();
      const std::size_t suffix = name.rfind("/real_time");
      if (suffix != std::string::npos) name.erase(suffix);
      keepFastest(real_ns, name, run.GetAdjustedRealTime() * to_ns);
      keepFastest(cpu_ns, name, run.GetAdjustedCPUTime() * to_ns);
    }
    ConsoleReporter::ReportRuns(runs);
  }
  std::map<std::string, double> real_ns, cpu_ns;  // fastest per iteration, ns

 private:
  static void keepFastest(std::map<std::string, double>& times, const std::string& name,
                          double ns) {
    auto [it, inserted] = times.emplace(name, ns);
    if (!inserted && ns < it->second) it->second = ns;
  }
};

// Forces the target named by HOTRACK_KERNEL_TARGET; false if it names none available.
inline bool forceTargetFromEnvironment() {
  namespace hi = hotrack::internal;
  const char* wanted = std::getenv("HOTRACK_KERNEL_TARGET");
  if (wanted == nullptr || *wanted == '\0') return true;
  for (const std::int64_t t : hi::availableKernelTargets()) {
    if (std::strcmp(hi::kernelTargetName(t), wanted) == 0) {
      hi::forceKernelTarget(t);
      return true;
    }
  }
  std::fprintf(stderr, "HOTRACK_KERNEL_TARGET=%s is not an available target; available:", wanted);
  for (const std::int64_t t : hi::availableKernelTargets())
    std::fprintf(stderr, " %s", hi::kernelTargetName(t));
  std::fprintf(stderr, "\n");
  return false;
}

}  // namespace hotrack_bench
