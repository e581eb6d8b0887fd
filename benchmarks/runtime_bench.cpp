// ptn-bench-runtime: what the runtime's building blocks cost on this machine's device.
// Device times come from the graph's timestamps (Graph::profile(), ms of the last replay).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <vector>

#include "bench_main.h"
#include "ptn-bench-runtime_shaders.h"
#include "runtime/context.h"
#include "runtime/graph.h"

namespace {

namespace rt = ptn::rt;
using Clock = std::chrono::steady_clock;

// One device for the whole binary; PTN_DEVICE and PTN_VALIDATION apply as everywhere.
rt::Context& context() {
  static rt::Context ctx;
  return ctx;
}

const rt::Kernel& empty_kernel() { return context().kernel(ptn::bench_shaders::empty); }

// Replays `graph` once and returns its device time in seconds (sum over its nodes),
// or a negative value, after flagging the benchmark, when the device has no timestamps.
double device_seconds(rt::Graph& graph, benchmark::State& state) {
  graph.run();
  if (graph.profile().empty()) {
    state.SkipWithError("the device's queue has no timestamps");
    return -1;
  }
  double ms = 0;
  for (const rt::NodeProfile& p : graph.profile()) ms += p.ms;
  return ms * 1e-3;
}

// Replays `graph` once untimed, then once per iteration; returns the total device seconds.
double timed_replays(rt::Graph& graph, benchmark::State& state) {
  graph.run();
  double total = 0;
  for (auto _ : state) {
    const double s = device_seconds(graph, state);
    if (s < 0) break;
    total += s;
    state.SetIterationTime(s);
  }
  return total;
}

// Host wall time of one replay of `graph`, in seconds.
double host_seconds(rt::Graph& graph) {
  const auto start = Clock::now();
  graph.run();
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Every benchmark: 5 repetitions, reported as mean, median, stddev, cv, and min and max.
// min is the best time; for rate counters (GB_per_s, bytes_per_second) max is the best.
void repeated(benchmark::internal::Benchmark* b) {
  b->UseManualTime()->Repetitions(5)->ReportAggregatesOnly(true);
  b->ComputeStatistics("min", [](const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); });
  b->ComputeStatistics("max", [](const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); });
}

// Each benchmark replays once untimed first: lavapipe creates queries and the OS maps
// fresh pages on first use, which would otherwise land in the first repetition.

// Device time of one empty dispatch of one workgroup: the floor under every kernel launch.
void BM_EmptyDispatch(benchmark::State& state) {
  rt::Graph graph(context());
  graph.dispatch(empty_kernel(), {1, 1, 1}, {});
  graph.run();
  for (auto _ : state) {
    const double s = device_seconds(graph, state);
    if (s < 0) break;
    state.SetIterationTime(s);
  }
}
BENCHMARK(BM_EmptyDispatch)->Apply(repeated);

// 1000 empty dispatches in one command buffer (no hazards, so no barriers): the cost per launch.
// Host wall time of the submit + wait, without timestamps, not the sum of node times: on
// lavapipe a timestamp pair around every node more than doubles the total.
void BM_Dispatches1000(benchmark::State& state) {
  constexpr int kDispatches = 1000;
  rt::Graph graph(context(), {.profile = false});
  for (int i = 0; i < kDispatches; ++i) graph.dispatch(empty_kernel(), {1, 1, 1}, {});
  graph.run();
  double total = 0;
  for (auto _ : state) {
    const double s = host_seconds(graph);
    total += s;
    state.SetIterationTime(s);
  }
  state.counters["us_per_dispatch"] = total * 1e6 / (static_cast<double>(state.iterations()) * kDispatches);
}
BENCHMARK(BM_Dispatches1000)->Apply(repeated);

// Host wall time of one submit + fence wait of a one-dispatch graph: the fixed cost of a replay.
void BM_SubmitWait(benchmark::State& state) {
  rt::Graph graph(context(), {.profile = false});
  graph.dispatch(empty_kernel(), {1, 1, 1}, {});
  graph.run();
  for (auto _ : state) state.SetIterationTime(host_seconds(graph));
}
BENCHMARK(BM_SubmitWait)->Apply(repeated);

// Device time of a buffer-to-buffer copy of N bytes; bytes/s counts read + write, 2N per copy.
void BM_CopyBandwidth(benchmark::State& state) {
  const auto bytes = static_cast<VkDeviceSize>(state.range(0));
  rt::Buffer src = context().buffer(bytes, rt::MemoryKind::Device, "src");
  rt::Buffer dst = context().buffer(bytes, rt::MemoryKind::Device, "dst");
  rt::Graph graph(context());
  graph.copy(src, dst);
  const double total = timed_replays(graph, state);
  const double moved = 2.0 * static_cast<double>(bytes) * static_cast<double>(state.iterations());
  state.SetBytesProcessed(static_cast<std::int64_t>(moved));
  state.counters["GB_per_s"] = total > 0 ? moved * 1e-9 / total : 0;
}
BENCHMARK(BM_CopyBandwidth)->Arg(64 << 10)->Arg(1 << 20)->Arg(16 << 20)->Arg(64 << 20)->Apply(repeated);

// Host wall time of Context::upload / download of N bytes (a memcpy where device memory is mapped).
template <bool kUpload>
void BM_Transfer(benchmark::State& state) {
  const auto bytes = static_cast<VkDeviceSize>(state.range(0));
  rt::Buffer buffer = context().buffer(bytes, rt::MemoryKind::Device, "buffer");
  std::vector<std::byte> host(bytes, std::byte{1});
  context().upload(buffer, host.data());
  for (auto _ : state) {
    const auto start = Clock::now();
    if (kUpload)
      context().upload(buffer, host.data());
    else
      context().download(buffer, host.data());
    state.SetIterationTime(std::chrono::duration<double>(Clock::now() - start).count());
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * bytes));
  state.SetLabel(context().allocator().device_memory_is_mapped() ? "mapped: memcpy" : "staged");
}
void BM_Upload(benchmark::State& state) { BM_Transfer<true>(state); }
void BM_Download(benchmark::State& state) { BM_Transfer<false>(state); }
BENCHMARK(BM_Upload)->Arg(1 << 20)->Arg(16 << 20)->Apply(repeated);
BENCHMARK(BM_Download)->Arg(1 << 20)->Arg(16 << 20)->Apply(repeated);

// What one non-uniform load and one FMA cost inside a kernel: 1024 workgroups of 8 lanes,
// each lane reading 1024 vec4s at scattered indices of a 64 KiB buffer, from a storage
// buffer (0), a uniform buffer (1), an r32f texel buffer (2, 4 loads) or an rgba32f one
// (3). GB_per_s counts the 16 bytes of every lane's load.
void BM_Load(benchmark::State& state) {
  rt::Context& ctx = context();
  rt::KernelSpec spec;
  spec.workgroup = {8, 1, 1};
  const rt::ShaderCode* const shaders[] = {&ptn::bench_shaders::load_ssbo, &ptn::bench_shaders::load_ubo,
                                           &ptn::bench_shaders::load_texel, &ptn::bench_shaders::load_texel4};
  static const char* const kLabels[] = {"storage buffer", "uniform buffer", "r32f texel buffer",
                                        "rgba32f texel buffer"};
  const rt::Kernel& k = ctx.kernel(*shaders[state.range(0)], spec);
  rt::Buffer a = ctx.buffer(65536, rt::MemoryKind::Device, "a");
  rt::Buffer o = ctx.buffer(1024 * 8 * sizeof(float), rt::MemoryKind::Device, "o");
  ctx.upload(a, std::vector<float>(16384, 1.0f));
  rt::Graph graph(ctx);
  graph.dispatch(k, {1024, 1, 1}, {rt::in(a), rt::out(o)});
  const double total = timed_replays(graph, state);
  state.SetLabel(kLabels[state.range(0)]);
  if (total > 0) state.counters["GB_per_s"] = 1024.0 * 8 * 1024 * 16 * state.iterations() / total * 1e-9;
}
BENCHMARK(BM_Load)->Arg(0)->Arg(1)->Arg(2)->Arg(3)->Apply(repeated);

// The cost of sharing the GEMM's B values across the lanes (share_b.comp's modes).
void BM_ShareB(benchmark::State& state) {
  rt::Context& ctx = context();
  rt::KernelSpec spec;
  spec.workgroup = {8, 1, 1};
  spec.constants = {{3, static_cast<std::uint32_t>(state.range(0))}};
  const rt::Kernel& k = ctx.kernel(ptn::bench_shaders::share_b, spec);
  rt::Buffer a = ctx.buffer(65536 + 64, rt::MemoryKind::Device, "a");
  rt::Buffer o = ctx.buffer(1024 * 8 * sizeof(float), rt::MemoryKind::Device, "o");
  ctx.upload(a, std::vector<float>(16384 + 16, 1.0f));
  rt::Graph graph(ctx);
  graph.dispatch(k, {1024, 1, 1}, {rt::in(a), rt::in(a), rt::out(o)});
  timed_replays(graph, state);
  static const char* const kModes[] = {"broadcast", "storage loads", "texel loads", "shuffle"};
  state.SetLabel(kModes[state.range(0)]);
}
BENCHMARK(BM_ShareB)->Arg(0)->Arg(1)->Arg(2)->Arg(3)->Apply(repeated);

// FMAs from registers only: every lane updates an 8 x N tile of accumulators 1024 times,
// the register-blocking shape of the GEMM kernels (N = 4, 8, 16). The ceiling for them.
void BM_FmaTile(benchmark::State& state) {
  rt::Context& ctx = context();
  rt::KernelSpec spec;
  spec.workgroup = {8, 1, 1};
  spec.constants = {{3, static_cast<std::uint32_t>(state.range(0))}};
  const rt::Kernel& k = ctx.kernel(ptn::bench_shaders::fma_tile, spec);
  rt::Buffer a = ctx.buffer(16 * sizeof(float) * 4, rt::MemoryKind::Device, "a");
  rt::Buffer o = ctx.buffer(1024 * 8 * sizeof(float), rt::MemoryKind::Device, "o");
  ctx.upload(a, std::vector<float>(64, 1.0f));
  rt::Graph graph(ctx);
  graph.dispatch(k, {1024, 1, 1}, {rt::in(a), rt::out(o)});
  const double total = timed_replays(graph, state);
  const double flops = 2.0 * 1024 * 8 * 1024 * 8 * static_cast<double>(state.range(0));
  if (total > 0) state.counters["GFLOP_per_s"] = flops * state.iterations() / total * 1e-9;
}
BENCHMARK(BM_FmaTile)->Arg(4)->Arg(8)->Arg(16)->Apply(repeated);

// y = 2 x over 16 MiB, 64 invocations a workgroup, by how floats are loaded and stored:
// 0 storage vec4 / storage vec4; 1 rgba32f texel / storage vec4; 2 rgba32f texel /
// rgba32f texel; 3 rgba32f texel / 4 r32f texels; 4 rgba32f texel / u64vec2; 5 two
// rgba32f texels / u64vec4 (shaders/stream.glsl's CPU build); 6 its stores alone (half
// the bytes); 7 its loads alone (half the bytes). GB_per_s counts the bytes moved.
void BM_Stream(benchmark::State& state) {
  rt::Context& ctx = context();
  constexpr std::uint32_t kFloats = 4u << 20;
  const auto mode = static_cast<std::uint32_t>(state.range(0));
  if (mode >= 4 && !ctx.info().shader_int64) {
    state.SkipWithError("the device has no 64-bit integers");
    return;
  }
  rt::KernelSpec spec;
  spec.workgroup = {64, 1, 1};
  if (mode >= 4) spec.constants = {{3, mode - 4}};
  const rt::ShaderCode* const shaders[] = {&ptn::bench_shaders::stream_ssbo, &ptn::bench_shaders::stream_texel_in,
                                           &ptn::bench_shaders::stream_texel_out,
                                           &ptn::bench_shaders::stream_texel_out1};
  const rt::Kernel& k = ctx.kernel(mode >= 4 ? ptn::bench_shaders::stream_u64 : *shaders[mode], spec);
  rt::Buffer x = ctx.buffer(kFloats * 4, rt::MemoryKind::Device, "x");
  rt::Buffer y = ctx.buffer(kFloats * 4, rt::MemoryKind::Device, "y");
  ctx.upload(x, std::vector<float>(kFloats, 1.0f));
  rt::Graph graph(ctx);
  const std::uint32_t floats_per_invocation = mode >= 5 ? 8 : 4;
  graph.dispatch(k, {kFloats / floats_per_invocation / 64, 1, 1}, {rt::in(x), rt::out(y)});
  const double total = timed_replays(graph, state);
  const double bytes = (mode >= 6 ? 4.0 : 8.0) * kFloats;
  static const char* const kLabels[] = {"storage/storage", "texel4/storage",   "texel4/texel4",  "texel4/texel",
                                        "texel4/u64vec2",  "2 texel4/u64vec4", "u64vec4 stores", "2 texel4 loads"};
  state.SetLabel(kLabels[mode]);
  if (total > 0) state.counters["GB_per_s"] = bytes * state.iterations() / total * 1e-9;
}
BENCHMARK(BM_Stream)->DenseRange(0, 7)->Apply(repeated);

}  // namespace

int main(int argc, char** argv) { return ptn::bench::run_benchmarks(argc, argv, context); }
