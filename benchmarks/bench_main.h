// The main of the Google Benchmark binaries (ptn-bench-runtime, ptn-bench-kernels): the
// device they time named in the run's context, on the console and in --benchmark_out's
// JSON, so that every figure carries the device it came from.
#pragma once

#include <benchmark/benchmark.h>

#include <cstdio>
#include <exception>

#include "runtime/context.h"

namespace ptn::bench {

inline int run_benchmarks(int argc, char** argv, rt::Context& (*context)()) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  try {
    const rt::DeviceInfo& device = context().info();
    benchmark::AddCustomContext("device", device.name + ", " + device.driver);
    benchmark::RunSpecifiedBenchmarks();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  benchmark::Shutdown();
  return 0;
}

}  // namespace ptn::bench
