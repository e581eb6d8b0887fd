#include "trainer/run/trainer.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <fstream>
#include <future>
#include <stdexcept>

#include "nn/iou.h"
#include "nn/train_step.h"
#include "trainer/checkpoint/file.h"
#include "trainer/checkpoint/run_dir.h"
#include "trainer/data/rng.h"
#include "trainer/dist/world.h"
#include "trainer/progress.h"
#include "trainer/run/batch.h"
#include "trainer/run/model_io.h"
#include "trainer/run/run_log.h"
#include "trainer/run/stop_signal.h"

namespace ptn::run {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// The host side of one batch, filled while the device runs the previous step.
struct HostBatch {
  std::vector<Sample> samples;
  std::vector<float> images, masks, volumes;
};

void fill_batch(const data::Dataset& d, HostBatch& b, const nn::TrainStep& step) {
  b.images.resize(step.images().numel());
  b.masks.resize(step.masks().numel());
  b.volumes.resize(step.volumes().numel());
  fill_images(d, b.samples, b.images);
  fill_masks(d, b.samples, b.masks);
  fill_volumes(d, b.samples, b.volumes);
}

// Mean IoU (threshold 0.5) of up to `objects` validation objects seen from view 0, on rank 0
// (NaN elsewhere). The model's batches go to the ranks in turn; rank 0 adds the IoUs up in
// object order, as one rank alone does.
double evaluate(rt::Context& ctx, const dist::World& world, const nn::PtnModel& model, rt::Graph& forward,
                const data::Dataset& val, std::uint32_t objects) {
  const std::uint32_t B = model.config().batch, N = static_cast<std::uint32_t>(world.size());
  const auto n = static_cast<std::uint32_t>(objects ? std::min<std::size_t>(objects, val.size()) : val.size());
  const std::size_t voxels = std::size_t{nn::kVoxels} * nn::kVoxels * nn::kVoxels;
  std::vector<double> mine;
  for (std::uint32_t first = world.rank() * B; first < n; first += N * B) {
    std::vector<Sample> batch;
    for (std::uint32_t b = 0; b < B; ++b) batch.push_back({std::min(first + b, n - 1), 0});
    std::vector<float> images(model.input().numel()), truth(B * voxels);
    fill_images(val, batch, images);
    fill_volumes(val, batch, truth);
    ctx.upload(model.input().buffer(), images);
    forward.run();
    const std::vector<float> pred = ctx.download<float>(model.volume().buffer());
    std::vector<double> iou(B);
    std::vector<std::uint32_t> counts(2 * B);
    nn::iou_reference(pred, truth, B, 0.5f, iou, counts);
    for (std::uint32_t b = 0; b < B && first + b < n; ++b) mine.push_back(iou[b]);
  }
  const std::vector<double> ious =
      world.gather_in_turn(mine, (n + B - 1) / B, [&](std::size_t c) { return std::min<std::size_t>(B, n - c * B); });
  if (!world.root()) return NAN;
  double sum = 0;
  for (const double v : ious) sum += v;
  return n ? sum / n : NAN;
}

// The parameters of every rank must be rank 0's: they start equal and take the same
// updates, unless the ranks' devices compute differently (docs/distributed.md).
void check_replicas(rt::Context& ctx, const dist::World& world, const nn::PtnModel& model, std::uint64_t step) {
  if (!world.parallel()) return;
  const std::vector<std::uint32_t> words = ctx.download<std::uint32_t>(model.parameters().all_values().view);
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a over the words
  for (const std::uint32_t w : words) h = (h ^ w) * 1099511628211ull;
  const std::vector<double> mine{static_cast<double>(h >> 32), static_cast<double>(h & 0xffffffffu)};
  const std::vector<double> all = world.gather(mine);
  for (std::size_t r = 1; r < all.size() / 2; ++r)
    if (all[2 * r] != all[0] || all[2 * r + 1] != all[1])
      throw std::runtime_error("the parameters of rank " + std::to_string(r) + " differ from rank 0's at step " +
                               std::to_string(step) +
                               ": the ranks' devices do not compute alike (docs/distributed.md)");
}

}  // namespace

int train(rt::Context& ctx, const dist::World& world, TrainOptions o, const fs::path& run_dir, bool resume) {
  const bool root = world.root();
  std::uint64_t start_step = 0;
  std::uint64_t rng_state = o.seed;
  ckpt::Checkpoint resumed;
  fs::path resumed_from;
  if (resume) {
    const ckpt::LatestCheckpoint latest = ckpt::latest_checkpoint(run_dir);
    if (!latest.path)  // one line, with the newest file's problem: the likely cause
      throw std::runtime_error(run_dir.string() + ": no readable checkpoint to resume from" +
                               (latest.skipped.empty() ? "" : " (newest: " + latest.skipped.front() + ")"));
    if (root)
      for (const std::string& s : latest.skipped) std::fprintf(stderr, "warning: %s\n", s.c_str());
    resumed = std::move(latest.checkpoint);
    resumed_from = *latest.path;
    checkpoint_f_dim(resumed, resumed_from.string());  // a PTN checkpoint of a format this reads
    TrainOptions stored = TrainOptions::from_json(nlohmann::json::parse(resumed.meta("ptn.train_options")));
    stored.steps = std::max(stored.steps, o.steps);
    stored.minutes = o.minutes;
    o = stored;
    start_step = resumed.u64("train.step").at(0);
    rng_state = resumed.u64("train.rng").at(0);
    std::printf("resuming %s from step %llu (%s)\n", run_dir.string().c_str(),
                static_cast<unsigned long long>(start_step), latest.path->string().c_str());
  } else {
    fs::create_directories(run_dir);
    if (!ckpt::list_checkpoints(run_dir).empty())
      throw std::runtime_error(run_dir.string() + ": already holds checkpoints; use --resume to continue it");
  }
  o.validate();
  const auto ranks = static_cast<std::uint32_t>(world.size());
  if (o.batch % ranks != 0)
    throw std::invalid_argument("--batch " + std::to_string(o.batch) + " does not divide over " +
                                std::to_string(ranks) + " ranks: the batch is global, each rank takes an equal share");
  const std::uint32_t local_batch = o.batch / ranks;

  const data::Dataset train_set = data::Dataset::open(o.data / "train.ptnd");
  check_dataset(train_set, train_set.info().mask_width);
  std::optional<data::Dataset> val_set;
  if (fs::exists(o.data / "val.ptnd")) val_set.emplace(data::Dataset::open(o.data / "val.ptnd"));
  if (val_set) check_dataset(*val_set, train_set.info().mask_width);
  const data::DatasetInfo& info = train_set.info();

  nn::PtnModel model(ctx, {o.f_dim, local_batch});
  nn::TrainConfig tc;
  tc.camera = info.camera;
  tc.stored_views = info.views;
  tc.views = view_subset(o.views, info.views);
  tc.depth_samples = o.depth_samples;
  tc.mask_size = info.mask_width;
  std::tie(tc.lambda_proj, tc.lambda_vol) = o.lambdas();
  tc.train_encoder = o.train_encoder;
  tc.adam.lr = o.lr;
  tc.adam.weight_decay = o.weight_decay;
  tc.decay = o.decoupled_decay ? nn::WeightDecay::Decoupled : nn::WeightDecay::L2;
  tc.project_masks = o.silhouettes == "projected";  // the original's targets
  // The exchange's time, apart from the wait for the slowest rank (a barrier first).
  double wait_seconds = 0, exchange_seconds = 0;
  std::uint64_t exchanges = 0, exchange_bytes = 0;
  if (world.parallel())  // the mean over the ranks of each gradient and loss value
    tc.exchange = [&](std::span<float> values) {
      const auto t0 = Clock::now();
      world.barrier();
      const auto t1 = Clock::now();
      world.sum(values);
      for (float& v : values) v /= static_cast<float>(ranks);
      wait_seconds += std::chrono::duration<double>(t1 - t0).count();
      exchange_seconds += std::chrono::duration<double>(Clock::now() - t1).count();
      ++exchanges;
      exchange_bytes = values.size_bytes();
    };
  nn::TrainStep step(ctx, model, tc);
  if (resume) {
    try {
      load_model(ctx, model, resumed, true);
    } catch (const std::exception& e) {
      throw std::runtime_error(resumed_from.string() + ": " + e.what());
    }
  } else {
    ctx.upload(model.parameters().all_values().view,
               model.initial_values(o.seed, o.init == "tf" ? nn::Parameters::Init::Tf : nn::Parameters::Init::He,
                                    o.output_bias));
    if (!o.encoder.empty()) {  // a resumed run has it in its checkpoint already
      const std::vector<std::string> took =
          load_encoder(ctx, model, read_model_checkpoint(o.encoder), o.encoder.string());
      std::string names;
      for (const std::string& n : took) names += (names.empty() ? "" : ", ") + n;
      std::printf("encoder from %s: %s\n", o.encoder.string().c_str(), names.c_str());
    }
  }

  rt::Graph forward(ctx);
  model.record_forward(forward);

  // Rank 0 keeps the log (and its clock alone decides the time limit).
  const fs::path log_path = run_dir / "log.jsonl";
  std::vector<LogLine> log = resume && root ? read_log(log_path, start_step) : std::vector<LogLine>{};
  if (root) rewrite_log(log_path, log);  // the log as of the checkpoint: lines after it are replayed anew

  data::Rng rng(rng_state);
  // The generator's state before the next batch was drawn: what a resumed run starts from.
  std::uint64_t rng_at_next = rng.state();
  fs::path last_checkpoint = resume ? resumed_from : fs::path{};
  auto save = [&](std::uint64_t at) {
    check_replicas(ctx, world, model, at);
    if (!root) return;
    ckpt::Checkpoint c = save_model(ctx, model, true);
    c.metadata["ptn.train_options"] = o.to_json().dump();
    c.tensors["train.step"] = ckpt::TensorData::from_u64(std::vector<std::uint64_t>{at}, {1});
    c.tensors["train.rng"] = ckpt::TensorData::from_u64(std::vector<std::uint64_t>{rng_at_next}, {1});
    ckpt::write_checkpoint(ckpt::checkpoint_path(run_dir, at), c);
    last_checkpoint = ckpt::checkpoint_path(run_dir, at);
    write_loss_curve(run_dir / "loss.png", log);
  };

  catch_stop_signals();
  std::printf(
      "training %s: PTN f_dim %u, %llu parameters, batch %u x %zu views, loss %s (%g/%g), %s silhouettes, on %s\n",
      run_dir.string().c_str(), o.f_dim, static_cast<unsigned long long>(model.parameters().count()), o.batch,
      tc.views.size(), o.loss.c_str(), tc.lambda_proj, tc.lambda_vol, o.silhouettes.c_str(), ctx.info().name.c_str());
  if (world.parallel()) {
    std::printf("data parallel over %d ranks, %u objects each per step\n", world.size(), local_batch);
    if (root && world.stop_grace_seconds() < 10)
      std::fprintf(stderr,
                   "warning: mpirun kills the ranks %g s after SIGINT or SIGTERM, likely too soon to finish the step "
                   "and write its checkpoint; start it with --mca odls_base_sigkill_timeout 30 "
                   "(docs/distributed.md)\n",
                   world.stop_grace_seconds());
  }
  Progress progress("train", o.steps - start_step, "steps", root ? stderr : nullptr);
  const auto t0 = Clock::now();
  const double seconds_before = log.empty() ? 0.0 : log.back().seconds;
  if (o.minutes > 0) progress.set_time_limit(o.minutes * 60 - seconds_before);
  auto elapsed = [&] { return seconds_before + std::chrono::duration<double>(Clock::now() - t0).count(); };

  // Steps are pipelined: the next one is queued before the current one's losses are read,
  // except where the current one ends in a checkpoint, an evaluation or the last step,
  // which need the parameters as that step left them. Batches are drawn in step order.
  struct InFlight {
    std::uint64_t step;
    std::uint64_t rng_after;  // the generator's state before the following step's batch was drawn
  };
  std::deque<InFlight> in_flight;
  auto drains = [&](std::uint64_t t) {
    return t % o.checkpoint_every == 0 || t >= o.steps || (val_set && o.eval_every && t % o.eval_every == 0);
  };
  const auto draw_batch = [&] {
    // The whole batch, drawn alike on every rank, of which this rank takes its share.
    std::vector<Sample> all = draw_samples(rng, static_cast<std::uint32_t>(train_set.size()), tc.views, o.batch);
    const auto mine = all.begin() + static_cast<std::ptrdiff_t>(world.rank() * local_batch);
    return HostBatch{{mine, mine + local_batch}, {}, {}, {}};
  };
  HostBatch next = draw_batch();
  fill_batch(train_set, next, step);
  std::future<void> filling;
  std::uint64_t submitted = start_step;
  auto submit_next = [&] {
    if (filling.valid()) filling.get();
    const HostBatch current = std::move(next);
    step.submit(static_cast<std::uint32_t>(++submitted), {current.images, current.masks, current.volumes});
    in_flight.push_back({submitted, rng.state()});
    if (submitted < o.steps) {  // drawn and filled while the device works
      next = draw_batch();
      filling = std::async(std::launch::async, [&] { fill_batch(train_set, next, step); });
    }
  };
  std::uint64_t s = start_step;
  double smoothed = NAN;
  int status = 0;
  bool stopping = false;  // a signal or the time limit: finish what is in flight, then save
  while (s < o.steps) {
    if (in_flight.empty()) submit_next();
    if (in_flight.size() == 1 && step.pipelined() && !stopping && submitted < o.steps && !drains(submitted))
      submit_next();
    const nn::StepLosses losses = step.collect();
    s = in_flight.front().step;
    rng_at_next = in_flight.front().rng_after;
    in_flight.pop_front();
    if (!std::isfinite(losses.total()) || !losses.parameters_finite) {
      const std::string what = !std::isfinite(losses.total()) ? "the loss is " + std::to_string(losses.total())
                                                              : std::string("the weights hold NaN or Inf");
      const std::string kept = last_checkpoint.empty()
                                   ? std::string("no checkpoint was written yet")
                                   : "the last checkpoint, " + last_checkpoint.string() + ", is kept";
      if (root)  // every rank sees the same losses and weights, and stops here
        std::fprintf(stderr, "error: %s at step %llu; stopping: %s\n", what.c_str(), static_cast<unsigned long long>(s),
                     kept.c_str());
      if (filling.valid()) filling.get();
      return 1;
    }
    smoothed = std::isnan(smoothed) ? losses.total() : 0.95 * smoothed + 0.05 * losses.total();
    LogLine line{s, losses.total(), losses.projection, losses.volume, NAN, elapsed()};
    const bool evaluated = val_set && o.eval_every && s % o.eval_every == 0;
    if (evaluated) line.val_iou = evaluate(ctx, world, model, forward, *val_set, o.eval_objects);
    if (root && (s % o.log_every == 0 || evaluated || s == o.steps)) {
      log.push_back(line);
      append_log(log_path, line);
    }
    char extra[160];
    std::snprintf(
        extra, sizeof extra, "loss %.4g%s%s", smoothed,
        std::isnan(line.val_iou) ? "" : (", val IoU " + std::to_string(line.val_iou).substr(0, 5)).c_str(),
        o.minutes > 0 ? (", time limit in " + Progress::format_duration(o.minutes * 60 - elapsed())).c_str() : "");
    progress.update(s - start_step, extra);
    // Every rank stops at the same step: a signal to any of them, or rank 0's clock.
    double stop[2] = {stop_requested() ? 1.0 : 0.0, root && o.minutes > 0 && elapsed() >= o.minutes * 60 ? 1.0 : 0.0};
    world.sum(stop);
    const bool signalled = stop[0] > 0, out_of_time = stop[1] > 0;
    stopping = stopping || signalled || out_of_time;
    if (stopping && !in_flight.empty()) continue;  // the step in flight finishes first and is saved
    if (s % o.checkpoint_every == 0 || s == o.steps || stopping) save(s);
    if (signalled) {
      std::printf("\ninterrupted at step %llu; checkpoint written, continue with --resume %s\n",
                  static_cast<unsigned long long>(s), run_dir.string().c_str());
      status = 130;
      break;
    }
    if (stopping) {
      std::printf("\ntime limit of %g minutes reached at step %llu; checkpoint written\n", o.minutes,
                  static_cast<unsigned long long>(s));
      break;
    }
  }
  if (filling.valid()) filling.get();
  progress.finish("loss " + std::to_string(smoothed));
  std::printf("run %s: %llu steps, checkpoints and log.jsonl, loss curve loss.png\n", run_dir.string().c_str(),
              static_cast<unsigned long long>(s));
  if (exchanges > 0)
    std::printf(
        "gradient exchange: %.2f MB a step; a step's average over %llu: %.1f ms summing, %.1f ms waiting for the "
        "slowest rank\n",
        exchange_bytes / 1e6, static_cast<unsigned long long>(exchanges),
        1e3 * exchange_seconds / static_cast<double>(exchanges), 1e3 * wait_seconds / static_cast<double>(exchanges));
  return status;
}

}  // namespace ptn::run
