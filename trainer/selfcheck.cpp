// ptn-selfcheck: shows the chosen Vulkan device, runs a small command graph
// (fill, axpy, reduce_sum) and compares it with the CPU.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <vector>

#include "nn/axpy.h"
#include "nn/fill.h"
#include "nn/kernel_check.h"
#include "nn/reduce_sum.h"
#include "runtime/context.h"
#include "runtime/error.h"
#include "runtime/graph.h"
#include "trainer/cli.h"

namespace {

int list_devices(bool validation) {
  ptn::rt::InstanceOptions options;
  options.validation = validation;
  ptn::rt::Instance instance(options);
  for (const auto& d : instance.devices()) std::printf("%s\n", ptn::rt::describe(d).c_str());
  return 0;
}

// Every kernel against its CPU reference, one line each.
int check_kernels(const ptn::rt::ContextOptions& options) {
  ptn::rt::Context ctx(options);
  std::printf("device %s\n", ptn::rt::describe(ctx.info()).c_str());
  int failed = 0;
  for (const auto& c : ptn::nn::check_kernels(ctx)) {
    std::printf("%-34s %-6s relative error %.2e (tolerance %.0e) %s\n", c.kernel.c_str(), c.variant.c_str(), c.error,
                c.tolerance, c.passed() ? "ok" : "FAILED");
    failed += !c.passed();
  }
  if (failed) {
    std::fprintf(stderr, "error: %d kernel checks failed on %s\n", failed, ctx.info().name.c_str());
    return 1;
  }
  std::printf("all kernels agree with their CPU references\n");
  return 0;
}

int self_check(const ptn::rt::ContextOptions& options, std::uint32_t n, int replays) {
  using namespace ptn;
  rt::Context ctx(options);
  std::printf("device %s\n", rt::describe(ctx.info()).c_str());

  rt::Buffer x = ctx.buffer(n * sizeof(float), rt::MemoryKind::Device, "x");
  rt::Buffer y = ctx.buffer(n * sizeof(float), rt::MemoryKind::Device, "y");
  rt::Buffer scratch = ctx.buffer(nn::reduce_sum_scratch_bytes(ctx, n), rt::MemoryKind::Device, "scratch");
  rt::Buffer sum = ctx.buffer(sizeof(float), rt::MemoryKind::Device, "sum");
  std::vector<float> xs(n);
  for (std::uint32_t i = 0; i < n; ++i) xs[i] = static_cast<float>(i % 97) * 0.25f - 12.0f;
  ctx.upload(x, xs);

  // y = 0.5; y += 2 x; sum = reduce(y): each node depends on the one before.
  rt::Graph graph(ctx);
  nn::fill(graph, y, n, 0.5f);
  nn::axpy(graph, 2.0f, x, y, n);
  nn::reduce_sum(graph, y, n, scratch, sum);
  for (int r = 0; r < replays; ++r) graph.run();

  std::vector<float> ys(n, 0.5f);
  nn::axpy_reference(2.0f, xs, ys);
  const double want = nn::reduce_sum_reference(ys);
  const float got = ctx.download<float>(sum)[0];
  const double err = std::abs(got - want) / std::max(1.0, std::abs(want));
  std::printf("graph: %zu nodes, %zu barriers, replayed %d times\n%s", graph.node_count(), graph.barrier_count(),
              replays, graph.profile_report().c_str());
  const rt::MemoryUsage mem = ctx.memory_usage();
  std::printf("device memory: %s in use, %s reserved in %u allocations\n",
              rt::format_bytes(static_cast<double>(mem.in_use)).c_str(),
              rt::format_bytes(static_cast<double>(mem.reserved)).c_str(), mem.allocations);
  std::printf("sum of %u values: device %.6g, cpu %.6g, relative error %.2e\n", n, got, want, err);
  const auto messages = ctx.instance().validation_messages();
  if (err > 1e-5 || !messages.empty()) {
    std::fprintf(stderr, "error: self-check failed (%s)\n",
                 err > 1e-5 ? "device result differs from the CPU" : "validation reported problems");
    return 1;
  }
  std::printf("self-check passed\n");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("ptn-selfcheck: checks that this machine's Vulkan device runs the PTN kernels");
  ptn::rt::ContextOptions options;
  bool list = false, check = false;
  std::uint32_t n = 1u << 20;
  int replays = 3;
  std::string limits;
  app.add_flag("--list-devices", list, "list every Vulkan device with its limits and exit");
  app.add_flag("--check", check, "run every kernel on the device and compare it with its CPU reference");
  app.add_option("--device", options.device, "device index or name substring (default: $PTN_DEVICE, else the best)");
  app.add_flag("--validation", options.validation, "enable the validation layer with synchronization checks");
  app.add_option("--limits", limits, "lower device limits, e.g. workgroup_count=65535,storage_buffer_range=64M");
  app.add_option("--size", n, "number of elements")->check(CLI::Range(1u, 1u << 28));
  app.add_option("--replays", replays, "times the graph is submitted")->check(CLI::Range(1, 100000));
  if (const auto status = ptn::parse_command_line(app, argc, argv)) return *status;
  return ptn::run_reporting_errors([&] {
    if (list) return list_devices(options.validation);
    options.limits = ptn::rt::LimitOverrides::parse(limits);
    return check ? check_kernels(options) : self_check(options, n, replays);
  });
}
