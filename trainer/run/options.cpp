#include "trainer/run/options.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace ptn::run {
namespace {

// The stored options come from a file: each number is checked before it is converted, since
// nlohmann's get_to casts without a check (1e30 into an unsigned int is undefined behaviour,
// -1 wraps, 2.5 truncates).
[[noreturn]] void bad_number(const char* key, const nlohmann::json& v, const std::string& wanted) {
  std::string message = "train options: '";  // appended piece by piece: GCC 12 -Wrestrict
  message.append(key).append("' is ").append(v.dump().substr(0, 40)).append(", not ").append(wanted);
  throw std::invalid_argument(message);
}

template <typename T>
void get_whole(const nlohmann::json& j, const char* key, T& out) {
  const nlohmann::json& v = j.at(key);
  if (!v.is_number_unsigned() || v.get<std::uint64_t>() > std::numeric_limits<T>::max())
    bad_number(key, v, std::string("a whole number from 0 to ").append(std::to_string(std::numeric_limits<T>::max())));
  out = static_cast<T>(v.get<std::uint64_t>());
}

template <typename T>
void get_real(const nlohmann::json& j, const char* key, T& out) {
  const nlohmann::json& v = j.at(key);
  if (!v.is_number()) bad_number(key, v, "a number");
  const double d = v.get<double>();
  if (std::fabs(d) > std::numeric_limits<T>::max()) bad_number(key, v, "a number in range");
  out = static_cast<T>(d);
}

}  // namespace

std::pair<float, float> TrainOptions::lambdas() const {
  float p = loss == "vol" ? 0.0f : 1.0f, v = loss == "proj" ? 0.0f : 1.0f;
  if (lambda_proj >= 0) p = lambda_proj;
  if (lambda_vol >= 0) v = lambda_vol;
  return {p, v};
}

std::vector<std::uint32_t> view_subset(const std::string& views, const std::vector<nn::View>& stored,
                                       const std::string& option) {
  const double step = stored.size() > 1 ? stored[1].azimuth - stored[0].azimuth : 15.0;
  return view_subset(views, static_cast<std::uint32_t>(stored.size()), step, option);
}

std::vector<std::uint32_t> view_subset(const std::string& views, std::uint32_t stored, double azimuth_step,
                                       const std::string& option) {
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
      if (used != item.size() || item.empty())
        throw std::invalid_argument(option + ": '" + item + "' is not a view index");
      if (k >= stored)
        throw std::invalid_argument(option + ": view " + item + " is not among the " + std::to_string(stored) +
                                    " views of the dataset");
      v.push_back(static_cast<std::uint32_t>(k));
    }
  }
  if (v.empty()) throw std::invalid_argument(option + ": no views selected");
  return v;
}

void TrainOptions::validate() const {
  if (loss != "proj" && loss != "comb" && loss != "vol")
    throw std::invalid_argument("--loss must be proj, comb or vol");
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
  return {{"data", data.string()},
          {"f_dim", f_dim},
          {"batch", batch},
          {"loss", loss},
          {"lambda_proj", lambda_proj},
          {"lambda_vol", lambda_vol},
          {"silhouettes", silhouettes},
          {"views", views},
          {"train_encoder", train_encoder},
          {"encoder", encoder.string()},
          {"init", init},
          {"output_bias", output_bias},
          {"lr", lr},
          {"weight_decay", weight_decay},
          {"decoupled_decay", decoupled_decay},
          {"depth_samples", depth_samples},
          {"steps", steps},
          {"seed", seed},
          {"minutes", minutes},
          {"eval_every", eval_every},
          {"checkpoint_every", checkpoint_every},
          {"log_every", log_every},
          {"eval_objects", eval_objects}};
}

TrainOptions TrainOptions::from_json(const nlohmann::json& j) {
  TrainOptions o;
  o.data = j.at("data").get<std::string>();
  get_whole(j, "f_dim", o.f_dim);
  get_whole(j, "batch", o.batch);
  j.at("loss").get_to(o.loss);
  get_real(j, "lambda_proj", o.lambda_proj);
  get_real(j, "lambda_vol", o.lambda_vol);
  j.at("silhouettes").get_to(o.silhouettes);
  j.at("views").get_to(o.views);
  j.at("train_encoder").get_to(o.train_encoder);
  j.at("init").get_to(o.init);
  if (j.contains("encoder")) o.encoder = j.at("encoder").get<std::string>();  // absent before it existed
  // Absent in checkpoints of runs before it existed.
  if (j.contains("output_bias")) get_real(j, "output_bias", o.output_bias);
  get_real(j, "lr", o.lr);
  get_real(j, "weight_decay", o.weight_decay);
  j.at("decoupled_decay").get_to(o.decoupled_decay);
  get_whole(j, "depth_samples", o.depth_samples);
  get_whole(j, "steps", o.steps);
  get_whole(j, "seed", o.seed);
  get_real(j, "minutes", o.minutes);
  get_whole(j, "eval_every", o.eval_every);
  get_whole(j, "checkpoint_every", o.checkpoint_every);
  get_whole(j, "log_every", o.log_every);
  get_whole(j, "eval_objects", o.eval_objects);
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
