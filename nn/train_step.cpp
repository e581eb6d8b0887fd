#include "nn/train_step.h"

#include <cstring>

#include "nn/losses.h"
#include "nn/perspective_projection.h"
#include "runtime/error.h"

namespace ptn::nn {
namespace {

constexpr std::uint64_t kLossStride = 256;

std::vector<std::uint32_t> chosen_views(const TrainConfig& c) {
  std::vector<std::uint32_t> v = c.views;
  if (v.empty())
    for (std::uint32_t k = 0; k < c.stored_views.size(); ++k) v.push_back(k);
  for (std::uint32_t k : v)
    if (k >= c.stored_views.size())
      throw rt::Error("training view " + std::to_string(k) + " is not among the " +
                      std::to_string(c.stored_views.size()) + " stored views");
  return v;
}

}  // namespace

TrainStep::TrainStep(rt::Context& context, PtnModel& model, const TrainConfig& config)
    : context_(context), model_(model), config_(config), views_(chosen_views(config)), graph_(context) {
  const std::uint32_t B = model.config().batch, K = static_cast<std::uint32_t>(views_.size());
  const std::uint32_t V = static_cast<std::uint32_t>(config.stored_views.size()), S = config.mask_size;
  masks_ = Tensor(context, {B, V, S, S}, "masks");
  volumes_ = Tensor(context, {B, 1, kVoxels, kVoxels, kVoxels}, "target volumes");
  cameras_ = Tensor(context, {B, K, 4, 4}, "cameras");
  silhouettes_ = Tensor(context, {B, K, S, S}, "silhouettes");
  silhouette_grad_ = Tensor(context, {B, K, S, S}, "d silhouettes");
  std::vector<View> angles;
  for (std::uint32_t k : views_) angles.push_back(config.stored_views[k]);
  context.upload(cameras_.buffer(), projection_cameras(config.camera, angles, B));
  views_buffer_ = context.buffer(K * sizeof(std::uint32_t), rt::MemoryKind::Device, "training views");
  context.upload(views_buffer_, views_);
  argmax_ = context.buffer(numel(silhouettes_.shape()) * sizeof(std::uint32_t), rt::MemoryKind::Device, "argmax");
  scratch_ = context.buffer(perspective_projection_backward_scratch_bytes(model.volume().shape()),
                            rt::MemoryKind::Device, "projection scratch");
  // The two loss values and Adam's non-finite flag 256 bytes apart: any device can bind
  // each on its own.
  losses_ = context.buffer(3 * kLossStride, rt::MemoryKind::Device, "losses");
  context.upload(losses_, std::vector<float>(3 * kLossStride / sizeof(float), 0.0f));
  hyper_ = context.buffer(kAdamHyperBytes, rt::MemoryKind::Device, "adam hyperparameters");
  if (config.lambda_proj == 0 && config.lambda_vol == 0) throw rt::Error("both loss weights are zero");

  const rt::BufferView nonfinite = losses_.view(2 * kLossStride, sizeof(std::uint32_t));
  graph_.fill(nonfinite, 0, "clear the non-finite flag");
  // encode, decode
  model.record_forward(graph_);
  // project, losses: d loss / d volume lands in the model's volume gradient
  const SamplingGrid grid = sampling_grid(config.camera, config.depth_samples, S, S);
  const TensorView dvolume = model.volume_grad();
  bool have_grad = false;
  if (config.lambda_proj != 0) {
    perspective_projection_forward(graph_, model.volume(), cameras_, grid, silhouettes_, argmax_);
    projection_loss(graph_, silhouettes_, masks_, views_buffer_, silhouette_grad_, losses_.view(0, sizeof(float)),
                    {config.lambda_proj, false});
    perspective_projection_backward(graph_, silhouette_grad_, argmax_, cameras_, grid, scratch_, dvolume);
    have_grad = true;
  }
  if (config.lambda_vol != 0)
    volume_loss(graph_, model.volume(), volumes_, dvolume, losses_.view(kLossStride, sizeof(float)), {config.lambda_vol, have_grad});
  // backward, update
  model.record_backward(graph_, config.train_encoder);
  if (config.update) {
    const Parameters& p = model.parameters();
    // Only what is trained: a frozen encoder must not even decay.
    const std::uint64_t first = config.train_encoder ? 0 : model.decoder_offset();
    const std::uint64_t bytes = (p.size() - first) * sizeof(float), at = first * sizeof(float);
    const Shape shape{static_cast<std::uint32_t>(p.size() - first)};
    auto part = [&](const TensorView& t) { return TensorView{t.view.buffer->view(t.view.offset + at, bytes), shape}; };
    adam(graph_, part(p.all_values()), part(p.all_grads()), part(p.all_m()), part(p.all_v()), hyper_, nonfinite,
         config.decay);
  }
}

StepLosses TrainStep::run(std::uint32_t step) {
  if (config_.update) adam_write_step(context_, hyper_, config_.adam, step);
  graph_.run();
  const std::vector<float> l = context_.download<float>(losses_);
  constexpr std::size_t stride = kLossStride / sizeof(float);
  std::uint32_t flag = 0;
  std::memcpy(&flag, &l[2 * stride], sizeof flag);
  return {l[0], l[stride], flag == 0};
}

}  // namespace ptn::nn
