#include "trainer/run/options.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace ptn::run {

std::pair<float, float> TrainOptions::lambdas() const {
  float p = loss == "vol" ? 0.0f : 1.0f, v = loss == "proj" ? 0.0f : 1.0f;
  if (lambda_proj >= 0) p = lambda_proj;
  if (lambda_vol >= 0) v = lambda_vol;
  return {p, v};
}

std::vector<std::uint32_t> TrainOptions::view_indices(std::uint32_t stored, double azimuth_step) const {
  std::vector<std::uint32_t> v;
  const auto every = [&](double degrees) { return std::max<std::uint32_t>(1, std::lround(degrees / azimuth_step)); };
  if (views == "all") {
    for (std::uint32_t k = 0; k < stored; ++k) v.push_back(k);
  } else if (views == "narrow") {  // the paper's chair-N: 8 consecutive views, 0 .. 105 degrees
    for (std::uint32_t k = 0; k < std::min(stored, 8u); ++k) v.push_back(k);
  } else if (views == "sparse") {  // chair-S: 8 views 45 degrees apart
    for (std::uint32_t k = 0; k < stored && v.size() < 8; k += every(45)) v.push_back(k);
  } else {
    std::stringstream in(views);
    std::string item;
    while (std::getline(in, item, ',')) {
      std::size_t used = 0;
      unsigned long k = 0;
      try {
        k = std::stoul(item, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != item.size() || item.empty()) throw std::invalid_argument("--views: '" + item + "' is not a view index");
      if (k >= stored)
        throw std::invalid_argument("--views: view " + item + " is not among the " + std::to_string(stored) +
                                    " views of the dataset");
      v.push_back(static_cast<std::uint32_t>(k));
    }
  }
  if (v.empty()) throw std::invalid_argument("--views: no views selected");
  return v;
}

void TrainOptions::validate() const {
  if (loss != "proj" && loss != "comb" && loss != "vol") throw std::invalid_argument("--loss must be proj, comb or vol");
  if (init != "he" && init != "tf") throw std::invalid_argument("--init must be he or tf");
  if (silhouettes != "rendered" && silhouettes != "projected")
    throw std::invalid_argument("--silhouettes must be rendered or projected");
  const auto [p, v] = lambdas();
  if (p == 0 && v == 0) throw std::invalid_argument("both loss weights are zero");
  if (!std::isfinite(output_bias)) throw std::invalid_argument("--output-bias must be finite");
  if (!(lr > 0) || !std::isfinite(lr)) throw std::invalid_argument("--lr must be positive");
  if (!(weight_decay >= 0)) throw std::invalid_argument("--weight-decay must not be negative");
  if (batch == 0) throw std::invalid_argument("--batch must be positive");
  if (steps == 0) throw std::invalid_argument("--steps must be positive");
  if (depth_samples < 2) throw std::invalid_argument("--depth-samples must be at least 2");
  // Steps are taken modulo these, and a NaN would silently mean "from --loss" or "no limit".
  if (checkpoint_every == 0) throw std::invalid_argument("--checkpoint-every must be positive");
  if (log_every == 0) throw std::invalid_argument("--log-every must be positive");
  if (!std::isfinite(lambda_proj) || !std::isfinite(lambda_vol))
    throw std::invalid_argument("--lambda-proj and --lambda-vol must be finite");
  if (!(minutes >= 0) || !std::isfinite(minutes)) throw std::invalid_argument("--minutes must be finite and >= 0");
}

nlohmann::json TrainOptions::to_json() const {
  return {{"data", data.string()}, {"f_dim", f_dim}, {"batch", batch}, {"loss", loss},
          {"lambda_proj", lambda_proj}, {"lambda_vol", lambda_vol}, {"silhouettes", silhouettes},
          {"views", views}, {"train_encoder", train_encoder}, {"init", init}, {"output_bias", output_bias}, {"lr", lr}, {"weight_decay", weight_decay},
          {"decoupled_decay", decoupled_decay}, {"depth_samples", depth_samples}, {"steps", steps},
          {"seed", seed}, {"minutes", minutes}, {"eval_every", eval_every},
          {"checkpoint_every", checkpoint_every}, {"log_every", log_every}, {"eval_objects", eval_objects}};
}

TrainOptions TrainOptions::from_json(const nlohmann::json& j) {
  TrainOptions o;
  o.data = j.at("data").get<std::string>();
  j.at("f_dim").get_to(o.f_dim);
  j.at("batch").get_to(o.batch);
  j.at("loss").get_to(o.loss);
  j.at("lambda_proj").get_to(o.lambda_proj);
  j.at("lambda_vol").get_to(o.lambda_vol);
  j.at("silhouettes").get_to(o.silhouettes);
  j.at("views").get_to(o.views);
  j.at("train_encoder").get_to(o.train_encoder);
  j.at("init").get_to(o.init);
  o.output_bias = j.value("output_bias", 0.0f);  // absent in checkpoints of runs before it existed
  j.at("lr").get_to(o.lr);
  j.at("weight_decay").get_to(o.weight_decay);
  j.at("decoupled_decay").get_to(o.decoupled_decay);
  j.at("depth_samples").get_to(o.depth_samples);
  j.at("steps").get_to(o.steps);
  j.at("seed").get_to(o.seed);
  j.at("minutes").get_to(o.minutes);
  j.at("eval_every").get_to(o.eval_every);
  j.at("checkpoint_every").get_to(o.checkpoint_every);
  j.at("log_every").get_to(o.log_every);
  j.at("eval_objects").get_to(o.eval_objects);
  return o;
}

bool apply_preset(const std::string& name, TrainOptions& o) {
  if (name == "paper") {
    o.f_dim = 64;
    o.batch = 6;
    o.views = "all";
    o.init = "tf";
    o.output_bias = 0;
    o.lr = 1e-4f;
    o.weight_decay = 1e-3f;
    return true;
  }
  if (name == "small") {
    o.f_dim = 16;
    o.batch = 6;
    o.views = "all";
    // What learns in minutes from scratch (docs/training.md, "The small recipe"): the
    // original's recipe needs a pre-trained encoder and tens of thousands of steps.
    o.init = "he";
    o.output_bias = -3;
    o.lr = 1e-3f;
    o.weight_decay = 0;
    o.eval_every = 200;
    o.checkpoint_every = 200;
    return true;
  }
  return false;
}

}  // namespace ptn::run
