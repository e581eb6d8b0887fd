// A trained model as a function from input images to volumes: the checkpoint's model is
// rebuilt for a fixed batch, its forward graph recorded once and replayed per chunk.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "nn/ptn_model.h"
#include "runtime/context.h"
#include "runtime/graph.h"
#include "trainer/checkpoint/tensor.h"

namespace ptn::infer {

inline constexpr std::size_t kImageFloats = 3 * nn::kImageSize * nn::kImageSize;
inline constexpr std::size_t kVolumeFloats = std::size_t{nn::kVoxels} * nn::kVoxels * nn::kVoxels;

// Reads a model checkpoint; InferError naming the path when it is missing, not a
// safetensors file or holds no PTN model.
ckpt::Checkpoint read_model_checkpoint(const std::filesystem::path& path);

class Predictor {
 public:
  // Builds the checkpoint's model (its f_dim) for `batch` inputs per replay and loads its
  // parameters; `name` (the file) starts the errors.
  Predictor(rt::Context& context, const ckpt::Checkpoint& checkpoint, const std::string& name, std::uint32_t batch);
  ~Predictor();
  Predictor(const Predictor&) = delete;
  Predictor& operator=(const Predictor&) = delete;

  std::uint32_t batch() const { return model_->config().batch; }
  const nn::PtnModel& model() const { return *model_; }
  rt::Context& context() const { return context_; }

  // Volumes [n, 32, 32, 32] (sigmoid probabilities) for images [n, 3, 64, 64] in [-1, 1],
  // batch() at a time; the last chunk is padded with zero images, whose results are dropped.
  std::vector<float> predict(std::span<const float> images);

 private:
  rt::Context& context_;
  std::unique_ptr<nn::PtnModel> model_;
  std::unique_ptr<rt::Graph> graph_;
};

// Uploads images[first, first + count) (count <= batch) into the model's input, zero-padded.
void upload_chunk(rt::Context& context, const nn::PtnModel& model, std::span<const float> images, std::size_t first,
                  std::size_t count);

// Throws InferError quoting the first message when the validation layer reported any, so a
// program run under PTN_VALIDATION=1 fails instead of printing results of a broken run.
void check_validation(rt::Context& context);

}  // namespace ptn::infer
