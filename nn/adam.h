// adam: one Adam step in place over param, m and v (adam.comp), its hyperparameters
// and step count in a small buffer the kernel reads, so a recorded training graph is
// replayed step after step with only adam_write_step in between.
#pragma once

#include <cstdint>
#include <span>

#include "nn/tensor.h"
#include "runtime/context.h"
#include "runtime/graph.h"
#include "shaders/adam.h"

namespace ptn::nn {

// Defaults are PTN's (lr 1e-4, betas 0.9 / 0.999, eps 1e-8, L2 weight decay 1e-3).
struct AdamConfig {
  float lr = 1e-4f;
  float beta1 = 0.9f;
  float beta2 = 0.999f;
  float eps = 1e-8f;
  float weight_decay = 1e-3f;
};

// L2: g += wd * p, as in the original. Decoupled: p -= lr * wd * p (AdamW).
enum class WeightDecay { L2, Decoupled };

// Bytes of the hyperparameter buffer adam() reads.
inline constexpr std::uint64_t kAdamHyperBytes = sizeof(shader::AdamHyper);

// The buffer's contents for step `step` (counted from 1), bias corrections in double.
shader::AdamHyper adam_hyper(const AdamConfig& config, std::uint32_t step);

// Writes adam_hyper(config, step) into hyper; call between replays, never while a
// replay that reads it is in flight.
void adam_write_step(rt::Context& context, rt::BufferView hyper, const AdamConfig& config, std::uint32_t step);

// Adds the launches updating param, m and v (all of grad's shape) in place, reading
// hyper (nn/stream.h: several launches where views exceed a device's ranges). Where a
// new parameter is NaN or Inf, the uint at `nonfinite` is set to 1 (never cleared here):
// the check for diverged weights, without another pass over them.
void adam(rt::Graph& graph, const TensorView& param, const TensorView& grad, const TensorView& m, const TensorView& v,
          rt::BufferView hyper, rt::BufferView nonfinite, WeightDecay decay = WeightDecay::L2);

// CPU reference in double: step `step` over every element.
void adam_reference(const AdamConfig& config, WeightDecay decay, std::uint32_t step, std::span<const double> grad,
                    std::span<double> param, std::span<double> m, std::span<double> v);

}  // namespace ptn::nn
