// ptn_check_run RUN_DIR: for tests/kill_resume.sh, reads back every checkpoint in a run
// directory as --resume would and prints one line per file (its step); fails with one line
// when any is unreadable, holds a non-finite value, or its step (train.step, or pretrain.step
// for ptn-pretrain's) disagrees with its name.
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>

#include "trainer/checkpoint/file.h"
#include "trainer/checkpoint/run_dir.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: ptn_check_run RUN_DIR\n");
    return 2;
  }
  namespace ckpt = ptn::ckpt;
  try {
    for (const auto& path : ckpt::list_checkpoints(argv[1])) {
      const ckpt::Checkpoint c = ckpt::read_checkpoint(path);
      const std::string counter = c.tensors.count("pretrain.step") ? "pretrain.step" : "train.step";
      const std::uint64_t step = c.u64(counter).at(0);
      if (step != *ckpt::checkpoint_step(path))
        throw std::runtime_error(path.string() + ": holds " + counter + " " + std::to_string(step));
      if (c.meta("ptn.format") != "ptn-checkpoint 1") throw std::runtime_error(path.string() + ": no PTN format");
      for (const auto& [name, t] : c.tensors)
        if (t.dtype == "F32")
          for (float v : t.to_f32())
            if (!std::isfinite(v)) throw std::runtime_error(path.string() + ": tensor " + name + " is not finite");
      std::printf("%s step %llu\n", path.filename().c_str(), static_cast<unsigned long long>(step));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
