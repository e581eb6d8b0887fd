// ptn-bench-step: the whole PTN training step (nn::TrainStep) at the paper's size, with
// the encoder frozen and trained: wall time per step, objects/s, the nodes' device
// times from the graph's timestamps, summed per kernel, and the device memory held.
// benchmarks/ptn_torch.py bench times the same step in PyTorch (docs/benchmarks.md).
// --rotator-turns K times the encoder pre-training step (nn::PretrainStep) instead.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <random>
#include <vector>

#include "nn/pretrain_step.h"
#include "nn/train_step.h"
#include "runtime/context.h"
#include "trainer/cli.h"

namespace {

using namespace ptn;

std::vector<float> uniform(std::size_t n, std::uint32_t seed, float lo, float hi) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<float> d(lo, hi);
  std::vector<float> v(n);
  for (float& x : v) x = d(gen);
  return v;
}

struct Options {
  std::uint32_t f_dim = 64, batch = 6, views = 24, depth = 64, steps = 5;
  std::uint32_t rotator_turns = 0;  // > 0: the encoder pre-training step instead
  bool profile = false;
};

// Device time per step (from the graph's timestamps) and per kernel, over the timed steps.
struct StepTimes {
  std::vector<double> device;                // seconds, one per step
  std::map<std::string, double> per_kernel;  // ms, mean per step
  void add(const rt::Graph& g, std::uint32_t steps) {
    double ms = 0;
    for (const rt::NodeProfile& n : g.profile()) {
      ms += n.ms;
      per_kernel[n.name] += n.ms / steps;
    }
    device.push_back(ms * 1e-3);
  }
  double median_device() {
    std::sort(device.begin(), device.end());
    return device[device.size() / 2];
  }
  void print_kernels() const {
    std::vector<std::pair<double, std::string>> rows;
    for (const auto& [name, ms] : per_kernel) rows.emplace_back(ms, name);
    std::sort(rows.rbegin(), rows.rend());
    for (const auto& [ms, name] : rows) std::printf("  %-48s %9.2f ms\n", name.c_str(), ms);
  }
};

void bench(rt::Context& ctx, const Options& o, bool train_encoder) {
  nn::PtnModel model(ctx, {o.f_dim, o.batch});
  nn::TrainConfig config;
  config.stored_views = nn::view_set(o.views);
  config.depth_samples = o.depth;
  config.train_encoder = train_encoder;
  nn::TrainStep step(ctx, model, config);
  nn::Parameters& p = model.parameters();
  ctx.upload(p.all_values().view, p.initial_values(1));
  const std::vector<float> images = uniform(step.images().numel(), 1, -1.0f, 1.0f);
  std::vector<float> masks = uniform(step.masks().numel(), 2, 0.0f, 1.0f);
  for (float& x : masks) x = x > 0.7f ? 1.0f : 0.0f;
  const std::vector<float> volumes(step.volumes().numel(), 0.0f);
  const nn::StepBatch batch{images, masks, volumes};

  step.run(1, batch);  // records the graphs, compiles pipelines, touches every page
  // Queued back to back as ptn-train runs them: each step is submitted before the previous
  // one's losses are read. The wall time per step is the mean over the timed steps: where
  // vkQueueSubmit returns after the commands ran, as on lavapipe, one step's time shows up
  // in its neighbour's.
  StepTimes times;
  step.submit(2, batch);
  const auto t0 = std::chrono::steady_clock::now();
  for (std::uint32_t s = 0; s < o.steps; ++s) {
    if (s + 1 < o.steps) step.submit(s + 3, batch);
    step.collect();  // step s + 2's losses; the graph's profile is that step's now
    times.add(step.graph(), o.steps);
  }
  const double mean = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / o.steps;
  const rt::MemoryUsage mem = ctx.memory_usage();
  std::printf(
      "f_dim %u, batch %u x %u views, %u depth samples, encoder %s: step %.3f s (mean of %u steps), "
      "%.2f objects/s; device time %.3f s median; device memory %.1f MiB in buffers, %.1f MiB reserved\n",
      o.f_dim, o.batch, o.views, o.depth, train_encoder ? "trained" : "frozen", mean, o.steps, o.batch / mean,
      times.median_device(), mem.in_use / 1048576.0, mem.reserved / 1048576.0);
  times.print_kernels();
  if (o.profile) std::printf("last step, node by node:\n%s", step.graph().profile_report().c_str());
}

// The encoder pre-training step (nn::PretrainStep) with `o.rotator_turns` turns, timed as
// ptn-pretrain runs it: upload, replay, losses read back, one step after the other.
void bench_rotator(rt::Context& ctx, const Options& o) {
  const std::uint32_t K = o.rotator_turns;
  nn::RotatorModel model(ctx, {o.f_dim, o.batch, K});
  nn::PretrainStep step(ctx, model, {});
  ctx.upload(model.parameters().all_values().view, model.parameters().initial_values(1, nn::Parameters::Init::He));
  const std::vector<float> images = uniform(model.input().numel(), 1, -1.0f, 1.0f);
  std::vector<float> actions(std::size_t{K} * o.batch * nn::kActions, 0.0f);
  for (std::size_t i = 0; i < actions.size(); i += nn::kActions) actions[i + 2] = 1.0f;
  const std::vector<float> targets = uniform(K * model.image(0).numel(), 2, -1.0f, 1.0f);
  std::vector<float> masks = uniform(K * model.mask(0).numel(), 3, 0.0f, 1.0f);
  for (float& x : masks) x = x > 0.7f ? 1.0f : 0.0f;
  const nn::PretrainBatch batch{images, actions, targets, masks};
  step.run(1, batch);  // records the graph, compiles pipelines, touches every page
  StepTimes times;
  const auto t0 = std::chrono::steady_clock::now();
  for (std::uint32_t s = 0; s < o.steps; ++s) {
    step.run(s + 2, batch);
    times.add(step.graph(), o.steps);
  }
  const double mean = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / o.steps;
  const rt::MemoryUsage mem = ctx.memory_usage();
  std::printf(
      "rotator f_dim %u, batch %u, %u turns: step %.3f s (mean of %u steps), %.2f objects/s; device time %.3f s "
      "median; device memory %.1f MiB in buffers\n",
      o.f_dim, o.batch, K, mean, o.steps, o.batch / mean, times.median_device(), mem.in_use / 1048576.0);
  times.print_kernels();
  if (o.profile) std::printf("last step, node by node:\n%s", step.graph().profile_report().c_str());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ptn-bench-step: times the whole PTN training step on the Vulkan device"};
  Options o;
  std::string encoder = "both", device;
  app.add_option("--f-dim", o.f_dim, "model width (paper: 64)");
  app.add_option("--batch", o.batch, "objects per step")->check(CLI::PositiveNumber);
  app.add_option("--views", o.views, "supervising views per object")->check(CLI::PositiveNumber);
  app.add_option("--depth-samples", o.depth, "projector samples along each ray")->check(CLI::Range(2u, 1024u));
  app.add_option("--steps", o.steps, "timed steps (after one untimed)")->check(CLI::PositiveNumber);
  app.add_option("--encoder", encoder, "frozen, trained or both")->check(CLI::IsMember({"frozen", "trained", "both"}));
  app.add_flag("--profile", o.profile, "print every node of the last step");
  app.add_option("--rotator-turns", o.rotator_turns,
                 "time the encoder pre-training step with this many turns (RNN-K) instead");
  app.add_option("--device", device, "Vulkan device index or name substring (or PTN_DEVICE)");
  if (auto status = ptn::parse_command_line(app, argc, argv)) return *status;
  return ptn::run_reporting_errors([&] {
    rt::ContextOptions options;
    options.device = device;
    rt::Context ctx(options);
    std::printf("device %s\n", rt::describe(ctx.info()).c_str());
    if (o.rotator_turns > 0) {
      bench_rotator(ctx, o);
    } else {
      if (encoder != "trained") bench(ctx, o, false);
      if (encoder != "frozen") bench(ctx, o, true);
    }
    if (ctx.instance().validation()) {  // PTN_VALIDATION=1: the run doubles as a validation check
      const std::size_t n = ctx.instance().validation_messages().size();
      std::printf("validation layer (synchronization validation on): %zu messages\n", n);
      if (n) return 1;
    }
    return 0;
  });
}
