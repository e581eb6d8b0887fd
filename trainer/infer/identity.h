// The model's identity code (the encoder.identity layer's output, 8 f_dim values) for input
// images. PtnModel keeps its activations private, so the encoder is recorded again here from
// the same launchers and parameters, into tensors of its own; it reads the model's input.
#pragma once

#include <memory>
#include <span>
#include <vector>

#include "nn/ptn_model.h"
#include "nn/tensor.h"
#include "runtime/graph.h"

namespace ptn::infer {

class IdentityEncoder {
 public:
  // Records the encoder of `model` (which must outlive this) once, for its batch.
  IdentityEncoder(rt::Context& context, const nn::PtnModel& model);
  ~IdentityEncoder();
  IdentityEncoder(const IdentityEncoder&) = delete;
  IdentityEncoder& operator=(const IdentityEncoder&) = delete;

  // Values per code: the model's z_dim.
  std::uint32_t dim() const { return model_.config().z_dim(); }
  // Codes [n, dim()] for images [n, 3, 64, 64] in [-1, 1], a model batch at a time
  // (overwrites the model's input).
  std::vector<float> encode(std::span<const float> images);

 private:
  rt::Context& context_;
  const nn::PtnModel& model_;
  std::vector<nn::Tensor> acts_;  // conv1, conv2, conv3, fc1, fc2, identity
  std::unique_ptr<rt::Graph> graph_;
};

}  // namespace ptn::infer
