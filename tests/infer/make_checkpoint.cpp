// ptn_infer_make_checkpoint OUT [F_DIM] [--no-meta]: writes the checkpoint of a freshly
// initialised model (enough for the programs' plumbing); --no-meta leaves out the model
// metadata, to test the "not a PTN model" error.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "trainer/checkpoint/file.h"
#include "trainer/run/model_io.h"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: ptn_infer_make_checkpoint OUT [F_DIM] [--no-meta]\n");
    return 2;
  }
  try {
    ptn::rt::Context context;
    ptn::nn::ModelConfig config;
    config.f_dim = argc > 2 ? static_cast<std::uint32_t>(std::atoi(argv[2])) : 2;
    config.batch = 1;
    ptn::nn::PtnModel model(context, config);
    ptn::ckpt::Checkpoint c = ptn::run::save_model(context, model, false);
    if (argc > 3 && std::string(argv[3]) == "--no-meta") c.metadata.clear();
    ptn::ckpt::write_checkpoint(argv[1], c);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
