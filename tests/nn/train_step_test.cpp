// The whole PTN training step on a tiny model: its gradient against the CPU reference
// in double and that against central finite differences (every parameter tensor), whole
// steps with Adam against the same steps on the CPU, a frozen encoder that stays put,
// bit-identical results run after run, and Adam's flag that finds NaN and Inf.
#include <cmath>
#include <functional>

#include "nn/adam.h"
#include "nn/losses.h"
#include "nn/perspective_projection.h"
#include "nn/train_step.h"
#include "tests/vk_test.h"

namespace ptn::test {
namespace {

using nn::Parameters;

constexpr std::uint32_t kBatch = 2;

nn::ModelConfig tiny() { return {2, kBatch}; }

nn::TrainConfig comb(bool update) {
  nn::TrainConfig c;
  c.stored_views = nn::view_set(4, 30.0, 90.0);
  c.views = {0, 3};
  c.depth_samples = 32;
  c.lambda_proj = 1.0f;
  c.lambda_vol = 1.0f;  // both losses, so both gradient paths are checked
  c.update = update;
  return c;
}

class TrainStepTest : public VkTest {
 protected:
  nn::StepBatch fill_batch(nn::TrainStep& step, std::uint32_t seed) {
    images_ = random_floats(step.images().numel(), seed, -1.0f, 1.0f);
    masks_ = random_floats(step.masks().numel(), seed + 1, 0.0f, 1.0f);
    volumes_ = random_floats(step.volumes().numel(), seed + 2, 0.0f, 1.0f);
    for (auto& x : volumes_) x = x > 0.7f ? 1.0f : 0.0f;
    return batch();
  }
  nn::StepBatch batch() const { return {images_, masks_, volumes_}; }

  std::vector<float> images_, masks_, volumes_;
};

// The step's loss and d loss / d volume on the CPU in double, from the references of
// the projection and the losses.
struct HostLoss {
  double loss = 0;
  std::vector<double> dvolume;
};

HostLoss host_loss(const nn::TrainConfig& c, const std::vector<double>& volume, const std::vector<float>& masks,
                   const std::vector<float>& targets, const std::vector<std::uint32_t>& views) {
  const auto K = static_cast<std::uint32_t>(views.size()), V = static_cast<std::uint32_t>(c.stored_views.size());
  const nn::Shape vs{kBatch, 1, nn::kVoxels, nn::kVoxels, nn::kVoxels};
  std::vector<nn::View> angles;
  for (std::uint32_t k : views) angles.push_back(c.stored_views[k]);
  const auto cf = nn::projection_cameras(c.camera, angles, kBatch);
  const std::vector<double> cameras(cf.begin(), cf.end());
  const nn::SamplingGrid grid = nn::sampling_grid(c.camera, c.depth_samples, c.mask_size, c.mask_size);
  const auto proj = nn::perspective_projection_forward_reference(volume, vs, cameras, K, grid);
  std::vector<double> dsil(proj.silhouettes.size());
  HostLoss out;
  out.loss = nn::projection_loss_reference(proj.silhouettes, {kBatch, K, c.mask_size, c.mask_size}, masks,
                                           {kBatch, V, c.mask_size, c.mask_size}, views, c.lambda_proj, dsil);
  out.dvolume = nn::perspective_projection_backward_reference(dsil, proj.argmax, cameras, K, grid, vs);
  std::vector<double> dvol(volume.size());
  out.loss += nn::volume_loss_reference(volume, kBatch, targets, c.lambda_vol, dvol);
  for (std::size_t i = 0; i < dvol.size(); ++i) out.dvolume[i] += dvol[i];
  return out;
}

// The device's whole-step gradient against the CPU reference in double (all parameter
// tensors), and that reference against central finite differences of its own loss.
TEST_F(TrainStepTest, GradientMatchesReferenceAndFiniteDifferences) {
  nn::PtnModel model(ctx(), tiny());
  const nn::TrainConfig config = comb(false);
  nn::TrainStep step(ctx(), model, config);
  const nn::StepBatch batch = fill_batch(step, 11);
  const Parameters& p = model.parameters();
  const std::vector<float> theta = spread_parameters(p, 100);
  ctx().upload(p.all_values().view, theta);
  const nn::StepLosses device_loss = step.run(1, batch);
  const std::vector<float> device_grad = ctx().download<float>(p.all_grads().view);

  const auto input_f = ctx().download<float>(step.images().buffer());
  const std::vector<double> input(input_f.begin(), input_f.end());
  auto loss_and_grad = [&](const std::vector<double>& values, bool with_grad) {
    const auto outs = model.forward_reference(values, input);
    const HostLoss l = host_loss(config, outs.back(), masks_, volumes_, step.views());
    return std::make_pair(
        l.loss, with_grad ? model.backward_reference(values, input, outs, l.dvolume, true) : std::vector<double>{});
  };
  const std::vector<double> theta_d(theta.begin(), theta.end());
  const auto [loss, grad] = loss_and_grad(theta_d, true);
  EXPECT_NEAR(device_loss.total(), loss, 1e-4 * loss);

  // fp32 against fp64 through up to nine layers: relative L2 error below 1e-3. Steps of 1e-6
  // rarely cross a ReLU kink or an argmax switch, but the loss (about 1e5 here) loses about
  // 3e-5 to rounding at that step: agreement to 3e-3 relative plus 5e-5 (measured: at most
  // 1.2e-3 relative). A wrong term would be off by far more.
  expect_gradients_match(p, device_grad, grad,
                         [&](const std::vector<double>& v) { return loss_and_grad(v, false).first; }, theta_d, 500,
                         {1e-3, 3e-3, 5e-5});
}

// Two whole steps (gradient and Adam) on the device against the same two steps on the
// CPU in double, from the same weights and batches: losses and updated weights agree.
TEST_F(TrainStepTest, StepsMatchTheCpuStep) {
  nn::PtnModel model(ctx(), tiny());
  nn::TrainConfig config = comb(true);
  config.adam.lr = 1e-3f;
  nn::TrainStep step(ctx(), model, config);
  const Parameters& p = model.parameters();
  const std::vector<float> theta = spread_parameters(p, 300);
  ctx().upload(p.all_values().view, theta);
  std::vector<double> values(theta.begin(), theta.end());
  std::vector<double> m(theta.size()), v(theta.size());
  for (std::uint32_t s = 1; s <= 2; ++s) {
    const nn::StepLosses device_loss = step.run(s, fill_batch(step, 40 + s));
    const auto input_f = ctx().download<float>(step.images().buffer());
    const std::vector<double> input(input_f.begin(), input_f.end());
    const auto outs = model.forward_reference(values, input);
    const HostLoss l = host_loss(config, outs.back(), masks_, volumes_, step.views());
    const auto grad = model.backward_reference(values, input, outs, l.dvolume, true);
    nn::adam_reference(config.adam, config.decay, s, grad, values, m, v);
    EXPECT_NEAR(device_loss.total(), l.loss, 1e-4 * l.loss) << "step " << s;

    // Adam's first steps move each weight by about lr whatever its gradient's size, so
    // a gradient within fp32 rounding of zero may move either way: compare the updates
    // (new - initial weights) over each tensor, in relative L2 (measured: 2e-6 after the
    // first step, at most 1e-3 after the second, in encoder.fc1.weight).
    const std::vector<float> got = ctx().download<float>(p.all_values().view);
    for (const auto& e : p.entries()) {
      const std::size_t n = nn::numel(e.shape);
      std::vector<float> got_update(n);
      std::vector<double> want_update(n);
      for (std::size_t i = 0; i < n; ++i) {
        got_update[i] = got[e.offset + i] - theta[e.offset + i];
        want_update[i] = values[e.offset + i] - theta[e.offset + i];
      }
      EXPECT_LT(nn::relative_l2_error(got_update, want_update), 5e-3) << e.name << " after step " << s;
    }
  }
}

TEST_F(TrainStepTest, FrozenEncoderStaysAndRunsAreBitIdentical) {
  auto train = [&](bool train_encoder) {
    nn::PtnModel model(ctx(), tiny());
    nn::TrainConfig c = comb(true);
    c.train_encoder = train_encoder;
    c.adam.lr = 1e-2f;
    nn::TrainStep step(ctx(), model, c);
    const Parameters& p = model.parameters();
    ctx().upload(p.all_values().view, spread_parameters(p, 7));
    std::vector<float> losses;
    for (std::uint32_t s = 1; s <= 3; ++s) {
      losses.push_back(step.run(s, fill_batch(step, 20 + s)).total());
    }
    return std::make_pair(ctx().download<float>(p.all_values().view), losses);
  };
  const auto [a, la] = train(true);
  const auto [b, lb] = train(true);
  EXPECT_EQ(a, b) << "parameters differ between identical runs";
  EXPECT_EQ(la, lb);

  const auto [frozen, lf] = train(false);
  nn::PtnModel probe(ctx(), tiny());
  const std::vector<float> start = spread_parameters(probe.parameters(), 7);
  const std::uint64_t d = probe.decoder_offset();
  EXPECT_TRUE(std::equal(start.begin(), start.begin() + d, frozen.begin())) << "the frozen encoder changed";
  EXPECT_FALSE(std::equal(start.begin() + d, start.end(), frozen.begin() + d)) << "the decoder did not train";
  EXPECT_FALSE(std::equal(start.begin(), start.begin() + d, a.begin())) << "the trained encoder did not change";
}

// Steps queued back to back (each submitted before the previous one's losses are read)
// give the same losses and parameters, bit for bit, as steps run one at a time; the
// batch is copied at submit(), so the host may reuse its memory at once.
TEST_F(TrainStepTest, PipelinedStepsMatchStepsRunOneByOne) {
  auto train = [&](bool pipelined) {
    nn::PtnModel model(ctx(), tiny());
    nn::TrainConfig c = comb(true);
    c.adam.lr = 1e-2f;
    nn::TrainStep step(ctx(), model, c);
    ctx().upload(model.parameters().all_values().view, spread_parameters(model.parameters(), 9));
    std::vector<float> losses;
    for (std::uint32_t s = 1; s <= 5; ++s) {
      if (!pipelined) {
        losses.push_back(step.run(s, fill_batch(step, 70 + s)).total());
        continue;
      }
      step.submit(s, fill_batch(step, 70 + s));
      images_.assign(images_.size(), 5.0f);  // the staging holds its own copy
      if (step.in_flight() == 2) losses.push_back(step.collect().total());
    }
    if (pipelined) {
      EXPECT_EQ(step.in_flight(), 1u);
      EXPECT_THROW(step.run(6, batch()), rt::Error);
      losses.push_back(step.collect().total());
      EXPECT_THROW(step.collect(), rt::Error);
    }
    return std::make_pair(ctx().download<float>(model.parameters().all_values().view), losses);
  };
  const auto [one, l1] = train(false);
  const auto [piped, l2] = train(true);
  EXPECT_EQ(l1, l2);
  EXPECT_EQ(one, piped) << "pipelined steps changed the parameters";
}

// With an exchange (data parallelism), the step hands over the trained gradient and the two
// losses and applies what comes back: an exchange that returns them unchanged (one replica)
// is the local step, bit for bit; one that turns the gradient round moves the weights otherwise.
TEST_F(TrainStepTest, ExchangedStepsMatchLocalStepsAndApplyTheExchange) {
  for (const bool frozen : {false, true}) {
    std::size_t handed = 0;
    auto train = [&](std::function<void(std::span<float>)> exchange) {
      nn::PtnModel model(ctx(), tiny());
      nn::TrainConfig c = comb(true);
      c.train_encoder = !frozen;
      c.adam.lr = 1e-2f;
      std::vector<float> seen;
      if (exchange)
        c.exchange = [&, exchange](std::span<float> v) {
          handed = v.size();
          seen.assign(v.end() - 2, v.end());
          exchange(v);
        };
      nn::TrainStep step(ctx(), model, c);
      EXPECT_EQ(step.pipelined(), !exchange);
      ctx().upload(model.parameters().all_values().view, spread_parameters(model.parameters(), 9));
      std::vector<float> losses;
      for (std::uint32_t s = 1; s <= 3; ++s) {
        const nn::StepLosses l = step.run(s, fill_batch(step, 40 + s));
        losses.insert(losses.end(), {l.projection, l.volume});
        if (exchange) {
          EXPECT_EQ(seen, std::vector<float>(losses.end() - 2, losses.end()));
        }
      }
      std::vector<float> values = ctx().download<float>(model.parameters().all_values().view);
      if (exchange) {  // one step in flight at most
        step.submit(4, fill_batch(step, 44));
        EXPECT_THROW(step.submit(5, fill_batch(step, 45)), rt::Error);
        step.collect();
      }
      return std::make_pair(values, losses);
    };
    const auto [local, l1] = train(nullptr);
    const auto [same, l2] = train([](std::span<float>) {});
    nn::PtnModel probe(ctx(), tiny());
    EXPECT_EQ(handed, probe.parameters().size() - (frozen ? probe.decoder_offset() : 0) + 2)
        << "the trained gradient and the two losses";
    EXPECT_EQ(l1, l2);
    EXPECT_EQ(local, same) << "an exchange that changes nothing changed the parameters";
    const auto [reversed, l3] = train([](std::span<float> v) {
      for (float& x : v.first(v.size() - 2)) x = -x;
    });
    EXPECT_EQ(l1[0], l3[0]) << "the first step's loss comes before any update";
    EXPECT_NE(local, reversed) << "the exchanged gradient was not applied";
  }
}

TEST_F(TrainStepTest, SubmitChecksTheBatchAndTheStepsInFlight) {
  nn::PtnModel model(ctx(), tiny());
  nn::TrainStep step(ctx(), model, comb(true));
  const nn::StepBatch good = fill_batch(step, 3);
  EXPECT_THROW(step.submit(1, {good.images.first(1), good.masks, good.volumes}), rt::Error);
  EXPECT_EQ(step.in_flight(), 0u);
  step.submit(1, good);
  step.submit(2, good);
  EXPECT_THROW(step.submit(3, good), rt::Error);
  step.collect();
  step.collect();
}

// project_masks: the feed replaces the batch's masks with the target volumes seen through
// the projector from every stored view, as the CPU reference projects them.
TEST_F(TrainStepTest, ProjectedMasksAreTheVolumesProjections) {
  nn::PtnModel model(ctx(), tiny());
  nn::TrainConfig c = comb(false);
  c.project_masks = true;
  nn::TrainStep step(ctx(), model, c);
  const nn::StepBatch batch = fill_batch(step, 5);
  step.run(1, batch);
  const std::vector<double> volume(volumes_.begin(), volumes_.end());
  const auto cf = nn::projection_cameras(c.camera, c.stored_views, kBatch);
  const auto V = static_cast<std::uint32_t>(c.stored_views.size());
  const auto want = nn::perspective_projection_forward_reference(
      volume, {kBatch, 1, nn::kVoxels, nn::kVoxels, nn::kVoxels}, std::vector<double>(cf.begin(), cf.end()), V,
      nn::sampling_grid(c.camera, c.depth_samples, c.mask_size, c.mask_size));
  const std::vector<float> got = ctx().download<float>(step.masks().buffer());
  ASSERT_EQ(got.size(), want.silhouettes.size());
  for (std::size_t i = 0; i < got.size(); ++i)
    ASSERT_NEAR(got[i], want.silhouettes[i], 5e-5) << i;  // float sample positions (perspective_projection_test)
  EXPECT_NE(std::vector<float>(got), masks_) << "the batch's masks were used";
}

// A weight turned NaN or Inf shows in the step's losses (Adam's flag), also where the
// parameters exceed one descriptor's range and are updated in pieces (f_dim 16's 9.5 MB
// of parameters under an 8 MiB range); a finite step clears the flag again.
TEST_F(TrainStepTest, NonFiniteParametersAreFound) {
  for (const char* limits : {"", "storage_buffer_range=8M"}) {
    rt::ContextOptions options;
    options.validation = true;
    options.limits = rt::LimitOverrides::parse(limits);
    rt::Context context(options);
    nn::PtnModel model(context, {16, 1});
    nn::TrainStep step(context, model, comb(true));
    const std::vector<float> images(step.images().numel()), masks(step.masks().numel()),
        volumes(step.volumes().numel());
    const nn::StepBatch batch{images, masks, volumes};
    const Parameters& p = model.parameters();
    std::vector<float> theta = spread_parameters(p, 61);
    context.upload(p.all_values().view, theta);
    EXPECT_TRUE(step.run(1, batch).parameters_finite) << limits;
    for (const float bad : {NAN, INFINITY}) {
      theta[p.entry("decoder.deconv3.bias").offset] = bad;  // the last parameter: the last piece
      context.upload(p.all_values().view, theta);
      EXPECT_FALSE(step.run(1, batch).parameters_finite) << limits << " " << bad;
    }
    theta[p.entry("decoder.deconv3.bias").offset] = 0.0f;  // and Adam's state, NaN now
    context.upload(p.all_values().view, theta);
    context.upload(p.all_m().view, std::vector<float>(p.size(), 0.0f));
    context.upload(p.all_v().view, std::vector<float>(p.size(), 0.0f));
    EXPECT_TRUE(step.run(1, batch).parameters_finite) << limits;
    EXPECT_TRUE(context.instance().take_validation_messages().empty()) << limits;
  }
}

}  // namespace
}  // namespace ptn::test
