// ptn-train: trains PTN on a dataset made by ptn-data (docs/training.md); under mpirun,
// one model on several ranks (docs/distributed.md).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstring>
#include <optional>

#include "runtime/context.h"
#include "trainer/cli.h"
#include "trainer/dist/world.h"
#include "trainer/run/train_cli.h"
#include "trainer/run/trainer.h"

int main(int argc, char** argv) {
  std::optional<ptn::dist::World> world;
  if (const int status = ptn::run_reporting_errors([&] { return world.emplace(argc, argv), 0; })) return status;
  ptn::run::TrainCommandLine cl;
  // A preset first (--config NAME sets the defaults), then a config file, then the flags.
  for (int i = 1; i + 1 < argc; ++i)
    if (std::strcmp(argv[i], "--config") == 0) cl.preset = argv[i + 1];
  if (!ptn::run::apply_preset(cl.preset, cl.options)) {
    std::fprintf(stderr, "error: --config: unknown preset '%s' (use paper or small; a file goes to --config-file)\n",
                 cl.preset.c_str());
    return 1;
  }
  CLI::App app{"ptn-train: trains Perspective Transformer Nets on a ptn-data dataset"};
  ptn::run::add_train_options(app, cl);
  if (const auto status = ptn::parse_command_line(app, argc, argv)) return *status;
  return ptn::dist::run_ranked(*world, [&]() -> int {
    ptn::run::TrainOptions& o = cl.options;
    if (cl.resume.empty() == cl.out.empty())
      throw std::invalid_argument("give either --out (a new run) or --resume (a run to continue)");
    if (cl.resume.empty() && o.data.empty()) throw std::invalid_argument("--data is required for a new run");
    o.train_encoder = !cl.freeze;
    if (!cl.resume.empty() && cl.steps->count() == 0) o.steps = 0;  // a resume keeps the run's own --steps
    ptn::rt::ContextOptions co;
    co.device = cl.device;
    co.spread = world->device_spread();
    co.validation = cl.validation;
    ptn::rt::Context ctx(co);
    return ptn::run::train(ctx, *world, o, cl.resume.empty() ? cl.out : cl.resume, !cl.resume.empty());
  });
}
