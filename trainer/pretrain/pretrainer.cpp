#include "trainer/pretrain/pretrainer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <future>
#include <optional>
#include <stdexcept>

#include "nn/pretrain_step.h"
#include "nn/ptn_model.h"
#include "trainer/checkpoint/file.h"
#include "trainer/checkpoint/run_dir.h"
#include "trainer/data/render/image_io.h"
#include "trainer/export/plot.h"
#include "trainer/progress.h"
#include "trainer/run/batch.h"
#include "trainer/run/model_io.h"
#include "trainer/run/options.h"
#include "trainer/run/pretrain_batch.h"
#include "trainer/run/run_log.h"
#include "trainer/run/stop_signal.h"

namespace ptn::pretrain {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr const char* kOptionsKey = "ptn.pretrain_options";

struct LogEntry {
  std::uint64_t step = 0;
  std::uint32_t stage = 0, turns = 0;
  double loss = NAN, image = NAN, mask = NAN, seconds = 0;
};

nlohmann::json to_json(const LogEntry& e) {
  return {{"step", e.step},   {"stage", e.stage}, {"turns", e.turns},    {"loss", e.loss},
          {"image", e.image}, {"mask", e.mask},   {"seconds", e.seconds}};
}

// The log's entries up to step `up_to`; unreadable lines are skipped.
std::vector<LogEntry> read_log(const fs::path& path, std::uint64_t up_to) {
  std::vector<LogEntry> out;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    try {
      const nlohmann::json j = nlohmann::json::parse(line);
      LogEntry e{j.at("step"),  j.at("stage"), j.at("turns"),  j.at("loss"),
                 j.at("image"), j.at("mask"),  j.at("seconds")};
      if (e.step <= up_to) out.push_back(e);
    } catch (const std::exception&) {
    }
  }
  return out;
}

void write_log(const fs::path& path, const std::vector<LogEntry>& log) {
  std::string text;
  for (const LogEntry& e : log) text += to_json(e).dump() + "\n";
  run::replace_file(path, text);
}

void write_curve(const fs::path& path, const std::vector<LogEntry>& log) {
  out::PlotSpec spec;
  spec.title = "encoder pre-training";
  spec.x_label = "step";
  spec.y_label = "loss per step, summed over the turns (log scale)";
  spec.log_y = true;
  const char* names[] = {"total", "image (10 x MSE)", "mask (MSE)"};
  for (int i = 0; i < 3; ++i) {
    out::PlotSeries s{names[i], {}, out::series_color(i), false};
    for (const LogEntry& e : log) {
      const double v = i == 0 ? e.loss : i == 1 ? e.image : e.mask;
      if (v > 0) s.points.push_back({double(e.step), v});
    }
    if (!s.points.empty()) spec.series.push_back(std::move(s));
  }
  if (!spec.series.empty()) data::write_png(path, out::line_plot(spec));
}

// A 64 x 64 tile at column `col`, row `row` of `image`: planar RGB in [-1, 1], or a mask in [0, 1].
void put_tile(data::Image& image, std::uint32_t row, std::uint32_t col, std::span<const float> v, bool rgb) {
  const std::uint32_t S = nn::kImageSize, plane = S * S;
  for (std::uint32_t y = 0; y < S; ++y)
    for (std::uint32_t x = 0; x < S; ++x)
      for (std::uint32_t c = 0; c < 3; ++c) {
        const float f = rgb ? (v[c * plane + y * S + x] + 1.0f) * 0.5f : v[y * S + x];
        image.at(row * S + y, col * S + x)[c] =
            static_cast<std::uint8_t>(std::lround(std::clamp(f, 0.0f, 1.0f) * 255.0f));
      }
}

// The stage's model on the first objects of `d`, each turned from the walks' first start:
// writes the strip (per object, up to 4: the input, then the predicted and the true image 1,
// 2, 4, ... K turns ahead; below, the predicted and true masks) and returns the mean mask
// IoU (threshold 0.5) over those objects at every turn.
std::vector<double> evaluate_stage(const fs::path& path, rt::Context& ctx, const nn::RotatorModel& model,
                                   rt::Graph& forward, const data::Dataset& d, const run::ViewWalks& walks) {
  const std::uint32_t B = model.config().batch, K = model.config().steps, S = nn::kImageSize;
  std::vector<run::PretrainSample> samples;
  for (std::uint32_t b = 0; b < B; ++b) samples.push_back({std::min<std::uint32_t>(b, d.size() - 1), 0});
  const run::PretrainHostBatch host = run::fill_pretrain_batch(d, walks, samples);
  ctx.upload(model.input().buffer(), host.images);
  const std::size_t per_action = std::size_t{B} * nn::kActions;
  for (std::uint32_t k = 0; k < K; ++k)
    ctx.upload(model.actions(k).buffer(),
               std::vector<float>(host.actions.begin() + k * per_action, host.actions.begin() + (k + 1) * per_action));
  forward.run();
  std::vector<std::uint32_t> shown;
  for (std::uint32_t k = 1; k < K; k *= 2) shown.push_back(k);
  shown.push_back(K);
  const std::uint32_t objects = std::min<std::uint32_t>({B, static_cast<std::uint32_t>(d.size()), 4});
  data::Image strip(S * (1 + 2 * static_cast<std::uint32_t>(shown.size())), 2 * S * objects, 3);
  const std::size_t image = 3 * S * S, plane = S * S;
  for (std::uint32_t b = 0; b < objects; ++b) {
    put_tile(strip, 2 * b, 0, std::span(host.images).subspan(b * image, image), true);
    for (std::size_t i = 0; i < shown.size(); ++i) {
      const std::uint32_t k = shown[i] - 1, col = 1 + 2 * static_cast<std::uint32_t>(i);
      const std::vector<float> pi = ctx.download<float>(model.image(k).buffer()),
                               pm = ctx.download<float>(model.mask(k).buffer());
      put_tile(strip, 2 * b, col, std::span(pi).subspan(b * image, image), true);
      put_tile(strip, 2 * b, col + 1, std::span(host.target_images).subspan((k * B + b) * image, image), true);
      put_tile(strip, 2 * b + 1, col, std::span(pm).subspan(b * plane, plane), false);
      put_tile(strip, 2 * b + 1, col + 1, std::span(host.target_masks).subspan((k * B + b) * plane, plane), false);
    }
  }
  data::write_png(path, strip);
  const std::uint32_t distinct = std::min<std::uint32_t>(B, static_cast<std::uint32_t>(d.size()));
  std::vector<double> iou(K, 0.0);
  for (std::uint32_t k = 0; k < K; ++k) {
    const std::vector<float> pm = ctx.download<float>(model.mask(k).buffer());
    for (std::uint32_t b = 0; b < distinct; ++b) {
      std::size_t both = 0, either = 0;
      for (std::size_t i = 0; i < plane; ++i) {
        const bool p = pm[b * plane + i] > 0.5f, t = host.target_masks[(k * B + b) * plane + i] > 0.5f;
        both += p && t;
        either += p || t;
      }
      iou[k] += (either ? double(both) / double(either) : 1.0) / distinct;
    }
  }
  return iou;
}

// mask_iou.json: per stage, the validation mask IoU at every turn; rewritten whole.
void record_mask_iou(const fs::path& path, std::size_t stage, std::uint32_t turns, const std::vector<double>& iou) {
  nlohmann::json j = nlohmann::json::object();
  if (std::ifstream in(path); in) j = nlohmann::json::parse(in, nullptr, false);
  if (!j.is_object()) j = nlohmann::json::object();
  j["stage " + std::to_string(stage)] = {{"turns", turns}, {"mask_iou_per_turn", iou}};
  run::replace_file(path, j.dump(2) + "\n");
}

}  // namespace

int pretrain(rt::Context& ctx, PretrainOptions o, const fs::path& run_dir, bool resume) {
  std::uint64_t start = 0, rng_state = o.seed;
  ckpt::Checkpoint resumed;
  if (resume) {
    ckpt::LatestCheckpoint latest = ckpt::latest_checkpoint(run_dir);
    if (!latest.path)
      throw std::runtime_error(run_dir.string() + ": no readable checkpoint to resume from" +
                               (latest.skipped.empty() ? "" : " (newest: " + latest.skipped.front() + ")"));
    for (const std::string& s : latest.skipped) std::fprintf(stderr, "warning: %s\n", s.c_str());
    resumed = std::move(latest.checkpoint);
    if (!resumed.metadata.count(kOptionsKey))
      throw std::runtime_error(latest.path->string() + ": not a pre-training checkpoint (no '" + kOptionsKey + "')");
    o = PretrainOptions::from_json(nlohmann::json::parse(resumed.meta(kOptionsKey)));
    start = resumed.u64("pretrain.step").at(0);
    rng_state = resumed.u64("pretrain.rng").at(0);
    std::printf("resuming %s from step %llu (%s)\n", run_dir.string().c_str(), static_cast<unsigned long long>(start),
                latest.path->string().c_str());
  } else {
    o.validate();
    fs::create_directories(run_dir);
    if (!ckpt::list_checkpoints(run_dir).empty())
      throw std::runtime_error(run_dir.string() + ": already holds checkpoints; use --resume to continue it");
  }

  const data::Dataset train_set = data::Dataset::open(o.data / "train.ptnd");
  run::check_dataset(train_set, train_set.info().mask_width);
  std::optional<data::Dataset> val_set;
  if (fs::exists(o.data / "val.ptnd")) val_set.emplace(data::Dataset::open(o.data / "val.ptnd"));
  const data::DatasetInfo& info = train_set.info();
  const std::vector<std::uint32_t> allowed = run::view_subset(o.views, info.views);
  const std::vector<std::uint32_t> stages = o.stages(), batches = o.stage_batches();
  const std::vector<std::uint64_t> steps = o.stage_steps();
  std::vector<run::ViewWalks> walks;  // every stage's, before any work: a curriculum the views cannot take stops here
  for (std::uint32_t k : stages) walks.emplace_back(info.views, allowed, k);
  std::uint64_t total = 0;
  for (std::uint64_t n : steps) total += n;

  const fs::path log_path = run_dir / "log.jsonl";
  std::vector<LogEntry> log = resume ? read_log(log_path, start) : std::vector<LogEntry>{};
  write_log(log_path, log);
  data::Rng rng(rng_state);
  run::catch_stop_signals();
  std::printf("pre-training %s: f_dim %u, curriculum", run_dir.string().c_str(), o.f_dim);
  for (std::size_t s = 0; s < stages.size(); ++s)
    std::printf(" RNN-%u (batch %u, %llu steps)", stages[s], batches[s], static_cast<unsigned long long>(steps[s]));
  std::printf(", on %s\n", ctx.info().name.c_str());
  Progress progress("pretrain", total - std::min(start, total), "steps");
  const auto t0 = Clock::now();
  const double seconds_before = log.empty() ? 0.0 : log.back().seconds;
  std::vector<float> values;  // the last stage's weights, for the next
  std::uint64_t offset = 0;
  for (std::size_t s = 0; s < stages.size(); offset += steps[s], ++s) {
    if (offset + steps[s] <= start) continue;  // done before the resume
    const std::uint32_t K = stages[s], B = batches[s];
    nn::RotatorModel model(ctx, {o.f_dim, B, K});
    nn::PretrainConfig pc;
    pc.adam.lr = s == 0 ? o.lr_first : o.lr;
    nn::PretrainStep step(ctx, model, pc);
    rt::Graph forward(ctx);
    model.record_forward(forward);
    const std::uint64_t first = std::max(start, offset) - offset;
    if (!values.empty())
      ctx.upload(model.parameters().all_values().view, values);
    else if (resume)  // Adam's moments only in the middle of a stage: each stage starts them afresh
      run::load_parameters(ctx, model.parameters(), resumed, first > 0);
    else
      ctx.upload(model.parameters().all_values().view,
                 model.parameters().initial_values(o.seed, nn::Parameters::Init::He));
    const auto draw = [&] {
      return run::draw_pretrain_batch(rng, static_cast<std::uint32_t>(train_set.size()), walks[s], B);
    };
    run::PretrainHostBatch host = run::fill_pretrain_batch(train_set, walks[s], draw());
    for (std::uint64_t t = first; t < steps[s]; ++t) {
      // The next batch is drawn here, in step order, and filled on a host thread while the
      // device runs this step; a checkpoint of this step stores the generator as it was
      // before that draw, which is where a resume from it draws again.
      const std::uint64_t rng_after = rng.state();
      std::future<run::PretrainHostBatch> next;
      if (t + 1 < steps[s])
        next = std::async(std::launch::async,
                          [&, samples = draw()] { return run::fill_pretrain_batch(train_set, walks[s], samples); });
      const nn::PretrainLosses l = step.run(static_cast<std::uint32_t>(t + 1), host.view());
      const std::uint64_t g = offset + t + 1;
      if (!std::isfinite(l.total()) || !l.parameters_finite) {
        std::fprintf(stderr, "error: %s at step %llu; stopping, the last checkpoint is kept\n",
                     l.parameters_finite ? "the loss is not finite" : "the weights hold NaN or Inf",
                     static_cast<unsigned long long>(g));
        return 1;
      }
      LogEntry e{g,
                 static_cast<std::uint32_t>(s + 1),
                 K,
                 l.total(),
                 0,
                 0,
                 seconds_before + std::chrono::duration<double>(Clock::now() - t0).count()};
      for (std::uint32_t k = 0; k < K; ++k) {
        e.image += l.image[k];
        e.mask += l.mask[k];
      }
      if (g % o.log_every == 0 || t + 1 == steps[s]) {
        log.push_back(e);
        std::ofstream(log_path, std::ios::app) << to_json(e).dump() << "\n";
      }
      char extra[96];
      std::snprintf(extra, sizeof extra, "stage %zu/%zu (RNN-%u), loss %.4g", s + 1, stages.size(), K, e.loss);
      progress.update(g - start, extra);
      // Read once: a signal between two reads would stop without the checkpoint.
      const bool signalled = run::stop_requested();
      if (g % o.checkpoint_every == 0 || t + 1 == steps[s] || signalled) {
        ckpt::Checkpoint c = run::save_parameters(ctx, model.parameters(), true, o.f_dim);
        c.metadata[kOptionsKey] = o.to_json().dump();
        c.tensors["pretrain.step"] = ckpt::TensorData::from_u64(std::vector<std::uint64_t>{g}, {1});
        c.tensors["pretrain.rng"] = ckpt::TensorData::from_u64(std::vector<std::uint64_t>{rng_after}, {1});
        ckpt::write_checkpoint(ckpt::checkpoint_path(run_dir, g), c);
        write_curve(run_dir / "loss.png", log);
      }
      if (signalled) {
        std::printf("\ninterrupted at step %llu; checkpoint written, continue with --resume %s\n",
                    static_cast<unsigned long long>(g), run_dir.string().c_str());
        return 130;
      }
      if (next.valid()) host = next.get();
    }
    values = ctx.download<float>(model.parameters().all_values().view);
    const std::vector<double> iou =
        evaluate_stage(run_dir / ("strip-stage" + std::to_string(s + 1) + "-rnn" + std::to_string(K) + ".png"), ctx,
                       model, forward, val_set ? *val_set : train_set, walks[s]);
    record_mask_iou(run_dir / "mask_iou.json", s + 1, K, iou);
  }
  progress.finish();
  std::printf("run %s: %llu steps; checkpoints, log.jsonl, loss.png, mask_iou.json and a strip per stage\n",
              run_dir.string().c_str(), static_cast<unsigned long long>(total));
  return 0;
}

}  // namespace ptn::pretrain
