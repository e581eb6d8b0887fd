#include "trainer/infer/predictor.h"

#include "trainer/infer/error.h"
#include "trainer/run/model_io.h"

namespace ptn::infer {

ckpt::Checkpoint read_model_checkpoint(const std::filesystem::path& path) {
  try {
    return run::read_model_checkpoint(path);
  } catch (const std::exception& e) {
    throw InferError(e.what());
  }
}

Predictor::Predictor(rt::Context& context, const ckpt::Checkpoint& checkpoint, const std::string& name,
                     std::uint32_t batch)
    : context_(context) {
  if (batch == 0) throw InferError("predictor batch must be positive");
  nn::ModelConfig config;
  config.f_dim = run::checkpoint_f_dim(checkpoint, name);
  config.batch = batch;
  model_ = std::make_unique<nn::PtnModel>(context, config);
  try {
    run::load_model(context, *model_, checkpoint, false);
  } catch (const std::exception& e) {
    throw InferError(name + ": " + e.what());
  }
  // Profiling off: inference replays the graph many times and nobody reads the timings.
  graph_ = std::make_unique<rt::Graph>(context, rt::GraphOptions{false, true});
  model_->record_forward(*graph_);
}

Predictor::~Predictor() = default;

void upload_chunk(rt::Context& context, const nn::PtnModel& model, std::span<const float> images, std::size_t first,
                  std::size_t count) {
  std::vector<float> chunk(model.input().numel(), 0.0f);
  std::copy(images.begin() + static_cast<std::ptrdiff_t>(first * kImageFloats),
            images.begin() + static_cast<std::ptrdiff_t>((first + count) * kImageFloats), chunk.begin());
  context.upload(model.input().view().view, chunk);
}

std::vector<float> Predictor::predict(std::span<const float> images) {
  if (images.size() % kImageFloats != 0)
    throw InferError("predict: " + std::to_string(images.size()) + " floats is not a whole number of 3x64x64 images");
  const std::size_t n = images.size() / kImageFloats, b = batch();
  std::vector<float> out(n * kVolumeFloats);
  for (std::size_t first = 0; first < n; first += b) {
    const std::size_t count = std::min(b, n - first);
    upload_chunk(context_, *model_, images, first, count);
    graph_->run();
    const std::vector<float> v = context_.download<float>(model_->volume().view().view);
    std::copy(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(count * kVolumeFloats),
              out.begin() + static_cast<std::ptrdiff_t>(first * kVolumeFloats));
  }
  return out;
}

void check_validation(rt::Context& context) {
  const std::vector<std::string> messages = context.instance().validation_messages();
  if (!messages.empty()) {
    std::string first = messages.front();
    first = first.substr(0, first.find('\n'));  // one line
    throw InferError("the validation layer reported " + std::to_string(messages.size()) +
                     " problem(s); first: " + first);
  }
}

}  // namespace ptn::infer
