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
  if (config.project_masks) {
    all_cameras_ = Tensor(context, {B, V, 4, 4}, "all cameras");
    context.upload(all_cameras_.buffer(), projection_cameras(config.camera, config.stored_views, B));
    truth_argmax_ =
        context.buffer(numel(masks_.shape()) * sizeof(std::uint32_t), rt::MemoryKind::Device, "target argmax");
  }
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
    volume_loss(graph_, model.volume(), volumes_, dvolume, losses_.view(kLossStride, sizeof(float)),
                {config.lambda_vol, have_grad});
  // backward, update
  model.record_backward(graph_, config.train_encoder);
  if (!config.update) return;
  const Parameters& p = model.parameters();
  const TensorView grads = trained(p.all_grads());
  rt::Graph* update = &graph_;
  if (config.exchange) {
    const VkDeviceSize bytes = grads.view.size;
    exchange_out_ = context.buffer(bytes + 2 * sizeof(float), rt::MemoryKind::Readback, "gradient out");
    exchange_in_ = context.buffer(bytes + 2 * sizeof(float), rt::MemoryKind::Upload, "gradient in");
    exchanged_.resize(exchange_out_.size() / sizeof(float));
    graph_.copy(grads.view, exchange_out_.view(0, bytes), "gradient out");
    graph_.copy(losses_.view(0, sizeof(float)), exchange_out_.view(bytes, sizeof(float)), "projection loss out");
    graph_.copy(losses_.view(kLossStride, sizeof(float)), exchange_out_.view(bytes + sizeof(float), sizeof(float)),
                "volume loss out");
    update_ = std::make_unique<rt::Graph>(context);
    update_->copy(exchange_in_.view(0, bytes), grads.view, "gradient in");
    update = update_.get();
  }
  adam(*update, trained(p.all_values()), grads, trained(p.all_m()), trained(p.all_v()), hyper_, nonfinite,
       config.decay);
}

TensorView TrainStep::trained(const TensorView& flat) const {
  // Only what is trained: a frozen encoder must not even decay.
  const std::uint64_t first = config_.train_encoder ? 0 : model_.decoder_offset();
  const std::uint64_t n = model_.parameters().size() - first;
  return TensorView{flat.view.buffer->view(flat.view.offset + first * sizeof(float), n * sizeof(float)),
                    Shape{static_cast<std::uint32_t>(n)}};
}

void TrainStep::exchange() {
  graph_.wait();
  context_.download(exchange_out_.view(), exchanged_.data());
  config_.exchange(exchanged_);
  context_.upload(exchange_in_.view(), exchanged_.data());
  update_->submit();
}

TrainStep::Feed& TrainStep::feed(int i) {
  if (feeds_[i]) return *feeds_[i];
  auto f = std::make_unique<Feed>();
  const std::string n = "feed " + std::to_string(i);
  auto staging = [&](const Tensor& t, const char* what) {
    return context_.buffer(t.buffer().size(), rt::MemoryKind::Upload, n + " " + what);
  };
  f->images = staging(images(), "images");
  f->masks = staging(masks_, "masks");
  f->volumes = staging(volumes_, "volumes");
  f->hyper = context_.buffer(kAdamHyperBytes, rt::MemoryKind::Upload, n + " adam hyperparameters");
  f->losses = context_.buffer(losses_.size(), rt::MemoryKind::Readback, n + " losses");
  f->graph = std::make_unique<rt::Graph>(context_);
  rt::Graph& g = *f->graph;
  g.copy(losses_.view(), f->losses.view(), "losses out");
  g.copy(f->images.view(), images().buffer(), "images in");
  g.copy(f->volumes.view(), volumes_.buffer(), "volumes in");
  if (config_.project_masks)
    perspective_projection_forward(
        g, volumes_, all_cameras_,
        sampling_grid(config_.camera, config_.depth_samples, config_.mask_size, config_.mask_size), masks_,
        truth_argmax_);
  else
    g.copy(f->masks.view(), masks_.buffer(), "masks in");
  g.copy(f->hyper.view(), hyper_.view(), "adam hyperparameters in");
  feeds_[i] = std::move(f);
  return *feeds_[i];
}

void TrainStep::submit(std::uint32_t step, const StepBatch& batch) {
  auto check = [](const char* what, std::span<const float> data, const Tensor& t) {
    if (data.size() != t.numel())
      throw rt::Error(std::string("TrainStep::submit: ") + what + " hold " + std::to_string(data.size()) + " floats, " +
                      std::to_string(t.numel()) + " expected");
  };
  check("images", batch.images, images());
  check("masks", batch.masks, masks_);
  check("volumes", batch.volumes, volumes_);
  if (pending_.size() >= (pipelined() ? 2u : 1u))
    throw rt::Error(std::string("TrainStep::submit: ") + (pipelined() ? "two steps are" : "a step is") +
                    " in flight; collect() one first");
  const int i = pending_.empty() ? 0 : 1 - pending_.back().feed;
  Feed& f = feed(i);
  f.graph->wait();  // its last replay fed a step collected since: the staging is free
  context_.upload(f.images.view(), batch.images.data());
  context_.upload(f.masks.view(), batch.masks.data());
  context_.upload(f.volumes.view(), batch.volumes.data());
  adam_write_step(context_, f.hyper.view(), config_.adam, step);
  f.graph->submit();
  if (!pending_.empty()) pending_.back().losses_in = i;
  graph_.submit();  // waits for the step in flight, if any
  pending_.push_back({i, -1});
  if (update_) exchange();
}

StepLosses TrainStep::read_losses(const std::vector<float>& l) {
  constexpr std::size_t stride = kLossStride / sizeof(float);
  std::uint32_t flag = 0;
  std::memcpy(&flag, &l[2 * stride], sizeof flag);
  return {l[0], l[stride], flag == 0};
}

StepLosses TrainStep::collect() {
  if (pending_.empty()) throw rt::Error("TrainStep::collect: no step in flight");
  const Pending p = pending_.front();
  pending_.pop_front();
  if (update_) {  // the losses as exchanged, the flag as Adam left it
    update_->wait();
    std::vector<float> words = context_.download<float>(losses_);
    constexpr std::size_t stride = kLossStride / sizeof(float);
    words[0] = exchanged_[exchanged_.size() - 2];
    words[stride] = exchanged_.back();
    return read_losses(words);
  }
  if (p.losses_in < 0) {
    graph_.wait();
    return read_losses(context_.download<float>(losses_));
  }
  Feed& f = *feeds_[p.losses_in];
  f.graph->wait();
  return read_losses(context_.download<float>(f.losses));
}

StepLosses TrainStep::run(std::uint32_t step, const StepBatch& batch) {
  if (!pending_.empty()) throw rt::Error("TrainStep::run: steps are in flight; collect() them first");
  submit(step, batch);
  return collect();
}

}  // namespace ptn::nn
