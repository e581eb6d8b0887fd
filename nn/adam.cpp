#include "nn/adam.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "nn/launch.h"
#include "nn/stream.h"
#include "ptn_nn_shaders.h"
#include "runtime/error.h"

namespace ptn::nn {
namespace {

double step_size(const AdamConfig& c, std::uint32_t step) {
  const double bc1 = 1 - std::pow(double(c.beta1), step), bc2 = 1 - std::pow(double(c.beta2), step);
  return c.lr * std::sqrt(bc2) / bc1;
}

}  // namespace

shader::AdamHyper adam_hyper(const AdamConfig& config, std::uint32_t step) {
  if (step == 0) throw rt::Error("adam: steps are counted from 1");
  if (!(config.beta1 >= 0 && config.beta1 < 1 && config.beta2 >= 0 && config.beta2 < 1))
    throw rt::Error("adam: betas must lie in [0, 1), got " + std::to_string(config.beta1) + " and " +
                    std::to_string(config.beta2));
  return {config.lr,
          config.beta1,
          config.beta2,
          config.eps,
          config.weight_decay,
          step,
          static_cast<float>(step_size(config, step))};
}

void adam_write_step(rt::Context& context, rt::BufferView hyper, const AdamConfig& config, std::uint32_t step) {
  if (hyper.size < kAdamHyperBytes)
    throw rt::Error("adam: the hyperparameter buffer holds " + std::to_string(hyper.size) + " bytes, " +
                    std::to_string(kAdamHyperBytes) + " needed");
  const shader::AdamHyper h = adam_hyper(config, step);
  context.upload({hyper.buffer, hyper.offset, kAdamHyperBytes}, &h);
}

void adam(rt::Graph& graph, const TensorView& param, const TensorView& grad, const TensorView& m, const TensorView& v,
          rt::BufferView hyper, rt::BufferView nonfinite, WeightDecay decay) {
  check_shape("adam", "grad", grad, grad.shape);
  check_shape("adam", "param", param, grad.shape);
  check_shape("adam", "m", m, grad.shape);
  check_shape("adam", "v", v, grad.shape);
  if (hyper.size < kAdamHyperBytes)
    throw rt::Error("adam: the hyperparameter buffer holds " + std::to_string(hyper.size) + " bytes, " +
                    std::to_string(kAdamHyperBytes) + " needed");
  if (nonfinite.size < sizeof(std::uint32_t)) throw rt::Error("adam: no room for the non-finite flag");
  rt::KernelSpec spec = elementwise_spec(graph.context());
  spec.constants = {{3, decay == WeightDecay::Decoupled ? 1u : 0u}};
  const rt::BufferView h{hyper.buffer, hyper.offset, kAdamHyperBytes};
  const rt::BufferView flag{nonfinite.buffer, nonfinite.offset, sizeof(std::uint32_t)};
  stream(graph, shaders::adam, shaders::adam_cpu, spec, grad.numel(),
         {{rt::in(h), false},
          {rt::in(grad.view)},
          {rt::in(param.view)},
          {rt::in(m.view)},
          {rt::in(v.view)},
          {rt::out(param.view)},
          {rt::out(m.view)},
          {rt::out(v.view)},
          {rt::inout(flag), false}},
         shader::AdamPush{0}, {14, 28}, "adam");
}

void adam_reference(const AdamConfig& config, WeightDecay decay, std::uint32_t step, std::span<const double> grad,
                    std::span<double> param, std::span<double> m, std::span<double> v) {
  const double lr = config.lr, b1 = config.beta1, b2 = config.beta2, eps = config.eps, wd = config.weight_decay;
  const double size = step_size(config, step);
  for (std::size_t i = 0; i < grad.size(); ++i) {
    double p = param[i], g = grad[i];
    if (decay == WeightDecay::Decoupled)
      p -= lr * wd * p;
    else
      g += wd * p;
    m[i] = b1 * m[i] + (1 - b1) * g;
    v[i] = b2 * v[i] + (1 - b2) * g * g;
    param[i] = p - size * m[i] / (std::sqrt(v[i]) + eps);
  }
}

}  // namespace ptn::nn
