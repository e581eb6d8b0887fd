#include "trainer/pretrain/options.h"

#include <cmath>
#include <stdexcept>

namespace ptn::pretrain {
namespace {

const std::vector<std::uint32_t> kPaperBatches{32, 32, 8, 4, 3, 2};

}  // namespace

std::vector<std::uint32_t> preset_batches(const std::string& name) {
  if (name == "paper") return kPaperBatches;
  if (name == "original") return {32, 32, 32, 32, 16, 8};
  return {};
}

std::vector<std::uint32_t> PretrainOptions::stages() const {
  if (!curriculum.empty()) return curriculum;
  if (views == "narrow" || views == "sparse") return {1, 2, 4, 7};
  return {1, 2, 4, 8, 12, 16};
}

std::vector<std::uint32_t> PretrainOptions::stage_batches() const {
  const std::size_t n = stages().size();
  if (!batches.empty()) return batches;
  std::vector<std::uint32_t> b(kPaperBatches.begin(), kPaperBatches.begin() + std::min(n, kPaperBatches.size()));
  b.resize(n, kPaperBatches.back());
  return b;
}

std::vector<std::uint64_t> PretrainOptions::stage_steps() const {
  const std::size_t n = stages().size();
  if (steps.size() == 1) return std::vector<std::uint64_t>(n, steps[0]);
  return steps;
}

void PretrainOptions::validate() const {
  const std::vector<std::uint32_t> s = stages();
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == 0 || s[i] > 64)
      throw std::invalid_argument("--curriculum: " + std::to_string(s[i]) + " turns (1 to 64)");
    if (i > 0 && s[i] <= s[i - 1])
      throw std::invalid_argument("--curriculum must increase: " + std::to_string(s[i]) + " after " +
                                  std::to_string(s[i - 1]));
  }
  if (stage_batches().size() != s.size())
    throw std::invalid_argument("--batches: " + std::to_string(batches.size()) + " values for " +
                                std::to_string(s.size()) + " stages");
  for (std::uint32_t b : stage_batches())
    if (b == 0) throw std::invalid_argument("--batches must be positive");
  if (stage_steps().size() != s.size())
    throw std::invalid_argument("--steps: " + std::to_string(steps.size()) + " values for " + std::to_string(s.size()) +
                                " stages (give one for all, or one per stage)");
  if (!(lr_first > 0) || !(lr > 0) || !std::isfinite(lr_first) || !std::isfinite(lr))
    throw std::invalid_argument("--lr-first and --lr must be positive");
  if (checkpoint_every == 0 || log_every == 0)
    throw std::invalid_argument("--checkpoint-every and --log-every must be positive");
}

nlohmann::json PretrainOptions::to_json() const {
  return {{"data", data.string()},
          {"f_dim", f_dim},
          {"curriculum", stages()},
          {"batches", stage_batches()},
          {"steps", stage_steps()},
          {"lr_first", lr_first},
          {"lr", lr},
          {"views", views},
          {"seed", seed},
          {"checkpoint_every", checkpoint_every},
          {"log_every", log_every}};
}

PretrainOptions PretrainOptions::from_json(const nlohmann::json& j) {
  PretrainOptions o;
  o.data = j.at("data").get<std::string>();
  j.at("f_dim").get_to(o.f_dim);
  j.at("curriculum").get_to(o.curriculum);
  j.at("batches").get_to(o.batches);
  j.at("steps").get_to(o.steps);
  j.at("lr_first").get_to(o.lr_first);
  j.at("lr").get_to(o.lr);
  j.at("views").get_to(o.views);
  j.at("seed").get_to(o.seed);
  j.at("checkpoint_every").get_to(o.checkpoint_every);
  j.at("log_every").get_to(o.log_every);
  o.validate();
  return o;
}

}  // namespace ptn::pretrain
