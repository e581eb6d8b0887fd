// What an encoder pre-training run (ptn-pretrain) is configured by. Stored as JSON in every
// checkpoint, so that --resume continues with exactly the settings the run started with.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace ptn::pretrain {

struct PretrainOptions {
  std::filesystem::path data;  // dataset directory (train.ptnd, optional val.ptnd)
  std::uint32_t f_dim = 64;
  std::vector<std::uint32_t> curriculum;  // turns per stage (RNN-K); empty: the views' default
  std::vector<std::uint32_t> batches;     // batch per stage; empty: the paper's for the curriculum
  std::vector<std::uint64_t> steps;       // steps per stage: one value for all, or one per stage
  float lr_first = 1e-4f, lr = 1e-5f;     // the first stage's learning rate, and the later stages'
  std::string views = "all";              // all, narrow, sparse, or a list of view indices
  std::uint64_t seed = 1, checkpoint_every = 1000, log_every = 10;

  // The curriculum in effect: given, else RNN-1, 2, 4, 8, 12, 16 over all views and
  // RNN-1, 2, 4, 7 over the 8 of narrow or sparse (the paper's).
  std::vector<std::uint32_t> stages() const;
  // Per stage: batch and steps, in effect.
  std::vector<std::uint32_t> stage_batches() const;
  std::vector<std::uint64_t> stage_steps() const;
  // Throws std::invalid_argument naming the first bad setting.
  void validate() const;

  nlohmann::json to_json() const;
  static PretrainOptions from_json(const nlohmann::json& j);
};

// The batches of a preset for the default curriculum: "paper" (32, 32, 8, 4, 3, 2) or
// "original" (the code's 32, 32, 32, 32, 16, 8); empty for an unknown name.
std::vector<std::uint32_t> preset_batches(const std::string& name);

}  // namespace ptn::pretrain
