// Shared by the kernel benchmarks (ptn-bench-kernels): one device, and manual
// timing of a recorded graph from its GPU timestamps.
#pragma once

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <map>
#include <string_view>
#include <vector>

#include "runtime/context.h"
#include "runtime/graph.h"

namespace ptn::bench {

// One device for the whole binary; PTN_DEVICE applies as everywhere.
inline rt::Context& context() {
  static rt::Context ctx;
  return ctx;
}

// GB/s (read + write) of a Graph::copy moving `bytes` in all (bytes / 2 copied, at most
// 128 MiB), best of 5 replays after one untimed, measured once per size and process: the
// memory speed a memory-bound kernel of that size is compared with.
inline double copy_bandwidth(double bytes) {
  static std::map<std::uint64_t, double> measured;
  const std::uint64_t n = std::min<std::uint64_t>(128ull << 20, static_cast<std::uint64_t>(bytes / 2) / 16 * 16);
  if (n == 0) return 0;
  if (auto it = measured.find(n); it != measured.end()) return it->second;
  rt::Buffer a = context().buffer(n, rt::MemoryKind::Device, "copy source");
  rt::Buffer b = context().buffer(n, rt::MemoryKind::Device, "copy target");
  rt::Graph g(context());
  g.copy(a, b);
  g.run();
  double best = 0;
  for (int i = 0; i < 5; ++i) {
    g.run();
    if (g.profile().empty()) return 0;
    best = std::max(best, 2.0 * n / (g.profile().front().ms * 1e-3) * 1e-9);
  }
  return measured[n] = best;
}

// Replays `graph` once untimed (first-touch pages, lazily created objects), then once
// per iteration, setting the iteration time to the sum of its nodes' GPU times and the
// counters GFLOP_per_s and GB_per_s from the work the nodes declared; with `only`, of the
// nodes whose name ends with it.
inline void run_timed(benchmark::State& state, rt::Graph& graph, std::string_view only = {}) {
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
      if (!std::string_view(p.name).ends_with(only)) continue;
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
    // The same bytes through Graph::copy, for the memory-bound kernels (docs/benchmarks.md).
    const double copy = copy_bandwidth(bytes / static_cast<double>(state.iterations()));
    if (copy > 0) state.counters["pct_of_copy"] = 100.0 * bytes * 1e-9 / seconds / copy;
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
