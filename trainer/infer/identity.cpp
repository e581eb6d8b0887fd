#include "trainer/infer/identity.h"

#include "nn/conv2d.h"
#include "nn/linear.h"
#include "trainer/infer/error.h"
#include "trainer/infer/predictor.h"

namespace ptn::infer {

IdentityEncoder::IdentityEncoder(rt::Context& context, const nn::PtnModel& model) : context_(context), model_(model) {
  const nn::ModelConfig& c = model.config();
  const std::uint32_t B = c.batch, f = c.f_dim;
  acts_.emplace_back(context, nn::Shape{B, f, 32, 32}, "id conv1");
  acts_.emplace_back(context, nn::Shape{B, 2 * f, 16, 16}, "id conv2");
  acts_.emplace_back(context, nn::Shape{B, 4 * f, 8, 8}, "id conv3");
  acts_.emplace_back(context, nn::Shape{B, c.fc_dim()}, "id fc1");
  acts_.emplace_back(context, nn::Shape{B, c.fc_dim()}, "id fc2");
  acts_.emplace_back(context, nn::Shape{B, c.z_dim()}, "id identity");
  graph_ = std::make_unique<rt::Graph>(context, rt::GraphOptions{false, true});
  const nn::Parameters& p = model.parameters();
  // The same layers as PtnModel's constructor: 5x5 convolutions of stride 2, ReLU throughout.
  const nn::Conv2dParams conv{{2, 2}, {2, 2}, nn::Activation::Relu, nn::GemmVariant::Auto};
  const char* convs[] = {"encoder.conv1", "encoder.conv2", "encoder.conv3"};
  nn::TensorView x = model.input();
  for (int i = 0; i < 3; ++i) {
    const std::string n = convs[i];
    nn::conv2d_forward(*graph_, x, p.value(n + ".weight"), p.value(n + ".bias"), acts_[i], conv);
    x = acts_[i];
  }
  x = {acts_[2].view().view, {B, 4 * f * 64}};  // flattened as the model's fc1 sees it
  const char* fcs[] = {"encoder.fc1", "encoder.fc2", "encoder.identity"};
  for (int i = 0; i < 3; ++i) {
    const std::string n = fcs[i];
    nn::linear_forward(*graph_, x, p.value(n + ".weight"), p.value(n + ".bias"), acts_[3 + i],
                       {nn::Activation::Relu, nn::GemmVariant::Auto});
    x = acts_[3 + i];
  }
}

IdentityEncoder::~IdentityEncoder() = default;

std::vector<float> IdentityEncoder::encode(std::span<const float> images) {
  if (images.size() % kImageFloats != 0)
    throw InferError("encode: " + std::to_string(images.size()) + " floats is not a whole number of 3x64x64 images");
  const std::size_t n = images.size() / kImageFloats, b = model_.config().batch, z = dim();
  std::vector<float> out(n * z);
  for (std::size_t first = 0; first < n; first += b) {
    const std::size_t count = std::min(b, n - first);
    upload_chunk(context_, model_, images, first, count);
    graph_->run();
    const std::vector<float> v = context_.download<float>(acts_.back().view().view);
    std::copy(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(count * z),
              out.begin() + static_cast<std::ptrdiff_t>(first * z));
  }
  return out;
}

}  // namespace ptn::infer
