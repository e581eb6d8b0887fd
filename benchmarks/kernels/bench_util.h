// Shared by the kernel benchmarks (ptn-bench-kernels): one device, and manual
// timing of a recorded graph from its GPU timestamps.
#pragma once

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdlib>
#include <vector>

#include "runtime/context.h"
#include "runtime/graph.h"

namespace ptn::bench {

// One device for the whole binary; PTN_DEVICE applies as everywhere.
inline rt::Context& context() {
  static rt::Context ctx;
  return ctx;
}

// Replays `graph` once untimed (first-touch pages, lazily created objects), then once
// per iteration, setting the iteration time to the sum of its nodes' GPU times and the
// counters GFLOP_per_s and GB_per_s from the work the nodes declared.
inline void run_timed(benchmark::State& state, rt::Graph& graph) {
  graph.run();
  if (graph.profile().empty()) {
    state.SkipWithError("the device's queue has no timestamps");
    return;
  }
  double seconds = 0, flops = 0, bytes = 0;
  for (auto _ : state) {
    graph.run();
    double ms = 0;
    for (const rt::NodeProfile& p : graph.profile()) {
      ms += p.ms;
      flops += p.work.flops;
      bytes += p.work.bytes;
    }
    seconds += ms * 1e-3;
    state.SetIterationTime(ms * 1e-3);
  }
  if (seconds > 0) {
    state.counters["GFLOP_per_s"] = flops * 1e-9 / seconds;
    state.counters["GB_per_s"] = bytes * 1e-9 / seconds;
  }
}

// Manual time, PTN_BENCH_REPETITIONS repetitions (default 5; the CI smoke test uses 1),
// aggregates with min (best time) and max (best rate).
inline void repeated(benchmark::internal::Benchmark* b) {
  const char* env = std::getenv("PTN_BENCH_REPETITIONS");
  const int repetitions = env ? std::max(1, std::atoi(env)) : 5;
  b->UseManualTime()->Unit(benchmark::kMillisecond)->Repetitions(repetitions)->ReportAggregatesOnly(true);
  b->ComputeStatistics("min", [](const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); });
  b->ComputeStatistics("max", [](const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); });
}

}  // namespace ptn::bench
