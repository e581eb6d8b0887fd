// A model in a checkpoint: its parameters under their state_dict names (as a PyTorch
// module would save them), Adam's moments under "adam.m.<name>" and "adam.v.<name>",
// and the model configuration in the metadata, so a checkpoint alone rebuilds the model.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "nn/ptn_model.h"
#include "runtime/context.h"
#include "trainer/checkpoint/tensor.h"

namespace ptn::run {

// Metadata keys every model checkpoint carries.
inline constexpr const char* kFormatKey = "ptn.format";  // "ptn-checkpoint 1"
inline constexpr const char* kFDimKey = "ptn.f_dim";

// The model's parameters (and, with_adam, its Adam moments) read back from the device.
ckpt::Checkpoint save_model(rt::Context& context, const nn::PtnModel& model, bool with_adam);

// Reads a model checkpoint; throws, naming the path, when it is missing, not a safetensors
// file or holds no PTN model.
ckpt::Checkpoint read_model_checkpoint(const std::filesystem::path& path);

// The same for any model's parameters (nn::RotatorModel's), of width f_dim.
ckpt::Checkpoint save_parameters(rt::Context& context, const nn::Parameters& p, bool with_adam, std::uint32_t f_dim);
void load_parameters(rt::Context& context, const nn::Parameters& p, const ckpt::Checkpoint& c, bool with_adam);

// The width a checkpoint's model was saved with; throws for a file that holds no PTN model.
std::uint32_t checkpoint_f_dim(const ckpt::Checkpoint& c, const std::string& name);

// Uploads a checkpoint's parameters (and, with_adam, moments) into `model`; throws,
// naming the first tensor, when a name is missing or a shape differs.
void load_model(rt::Context& context, nn::PtnModel& model, const ckpt::Checkpoint& c, bool with_adam);

// Uploads the encoder's parameters (every "encoder." tensor of `model`: the identity path)
// from a training or pre-training checkpoint `c`, read from `name`, over the model's
// current values, and returns their names. Throws for another f_dim, a missing tensor or a
// shape that differs; nothing is uploaded then.
std::vector<std::string> load_encoder(rt::Context& context, nn::PtnModel& model, const ckpt::Checkpoint& c,
                                      const std::string& name);

}  // namespace ptn::run
