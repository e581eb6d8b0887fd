// ptn-pretrain: pre-trains PTN's encoder with the recurrent rotator and its curriculum
// (docs/training.md, "Encoder pre-training"); ptn-train --encoder then takes the result.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "runtime/context.h"
#include "trainer/cli.h"
#include "trainer/dist/world.h"
#include "trainer/pretrain/pretrainer.h"

int main(int argc, char** argv) {
  if (!ptn::dist::alone("ptn-pretrain")) return 1;
  ptn::pretrain::PretrainOptions o;
  std::filesystem::path out, resume;
  std::string preset, device;
  bool validation = false;
  CLI::App app{"ptn-pretrain: pre-trains the PTN encoder (recurrent rotator, curriculum RNN-1 ... RNN-16)"};
  app.add_option("--data", o.data, "dataset directory (train.ptnd, optional val.ptnd)");
  app.add_option("--out", out, "run directory: checkpoints, log.jsonl, loss.png, strips");
  app.add_option("--resume", resume, "continue the run in this directory from its newest checkpoint");
  app.add_option("--f-dim", o.f_dim, "model width (paper: 64)")->capture_default_str();
  app.add_option("--curriculum", o.curriculum,
                 "turns per stage, increasing (default 1,2,4,8,12,16; 1,2,4,7 for narrow or sparse views)")
      ->delimiter(',');
  app.add_option("--batches", o.batches, "batch per stage (default the paper's 32,32,8,4,3,2)")->delimiter(',');
  app.add_option("--preset", preset,
                 "batches of a preset: paper (32,32,8,4,3,2) or original (the code's 32,32,32,32,16,8)");
  app.add_option("--steps", o.steps, "steps per stage: one value for all, or one per stage")->delimiter(',');
  app.add_option("--lr-first", o.lr_first, "learning rate of the first stage")->capture_default_str();
  app.add_option("--lr", o.lr, "learning rate of the later stages")->capture_default_str();
  app.add_option("--views", o.views, "views to pre-train on: all, narrow, sparse or a list such as 0,3,6")
      ->capture_default_str();
  app.add_option("--seed", o.seed, "seed of initialisation and batch sampling")->capture_default_str();
  app.add_option("--checkpoint-every", o.checkpoint_every, "steps between checkpoints (and one at each stage's end)")
      ->capture_default_str();
  app.add_option("--log-every", o.log_every, "steps between log lines")->capture_default_str();
  app.add_option("--device", device, "Vulkan device index or name substring (or PTN_DEVICE)");
  app.add_flag("--validation", validation, "Vulkan validation layer with synchronization validation");
  if (const auto status = ptn::parse_command_line(app, argc, argv)) return *status;
  return ptn::run_reporting_errors([&]() -> int {
    if (resume.empty() == out.empty())
      throw std::invalid_argument("give either --out (a new run) or --resume (a run to continue)");
    if (resume.empty() && (o.data.empty() || o.steps.empty()))
      throw std::invalid_argument("--data and --steps are required for a new run");
    if (!preset.empty()) {
      o.batches = ptn::pretrain::preset_batches(preset);
      if (o.batches.empty())
        throw std::invalid_argument("--preset: unknown preset '" + preset + "' (paper or original)");
    }
    ptn::rt::ContextOptions co;
    co.device = device;
    co.validation = validation;
    ptn::rt::Context ctx(co);
    return ptn::pretrain::pretrain(ctx, o, resume.empty() ? out : resume, !resume.empty());
  });
}
