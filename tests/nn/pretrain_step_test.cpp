// One step of encoder pre-training at f_dim 2: its losses against the double reference,
// steps on one batch that lower the loss, and runs that are bit-identical.
#include "nn/pretrain_step.h"
#include "nn/ptn_model.h"
#include "tests/vk_test.h"

namespace ptn::test {
namespace {

constexpr std::uint32_t kSteps = 2, kBatch = 2;

struct Batch {
  std::vector<float> images, actions, target_images, target_masks;
  nn::PretrainBatch view() const { return {images, actions, target_images, target_masks}; }
};

Batch random_batch(const nn::RotatorModel& m, std::uint32_t seed) {
  Batch b;
  b.images = random_floats(m.input().numel(), seed, -1.0f, 1.0f);
  b.actions.assign(kSteps * kBatch * nn::kActions, 0.0f);
  for (std::uint32_t i = 0; i < kSteps * kBatch; ++i) b.actions[i * nn::kActions + (seed + i) % nn::kActions] = 1.0f;
  b.target_images = random_floats(kSteps * m.image(0).numel(), seed + 1, -1.0f, 1.0f);
  b.target_masks = random_floats(kSteps * m.mask(0).numel(), seed + 2, 0.0f, 1.0f);
  for (float& x : b.target_masks) x = x > 0.6f ? 1.0f : 0.0f;
  return b;
}

TEST_F(VkTest, PretrainStepLossesAreTheWeightedMeanSquaredErrors) {
  nn::RotatorModel model(ctx(), {2, kBatch, kSteps});
  nn::PretrainStep step(ctx(), model, {});
  const std::vector<float> theta = spread_parameters(model.parameters(), 40);
  ctx().upload(model.parameters().all_values().view, theta);
  const Batch b = random_batch(model, 3);
  const nn::PretrainLosses got = step.run(1, b.view());
  EXPECT_TRUE(got.parameters_finite);
  const nn::RotatorReference ref = model.forward_reference(std::vector<double>(theta.begin(), theta.end()),
                                                           to_double(b.images), to_double(b.actions));
  const std::size_t per_image = model.image(0).numel(), per_mask = model.mask(0).numel();
  for (std::uint32_t k = 0; k < kSteps; ++k) {
    const double image = nn::PretrainStep::loss_reference(
        ref.image[k].back(), std::span(b.target_images).subspan(k * per_image, per_image), 10.0);
    const double mask = nn::PretrainStep::loss_reference(
        ref.mask[k].back(), std::span(b.target_masks).subspan(k * per_mask, per_mask), 1.0);
    EXPECT_NEAR(got.image[k], image, 1e-4 * image) << k;
    EXPECT_NEAR(got.mask[k], mask, 1e-4 * mask) << k;
  }
}

// Targets the network can learn (random ones are noise it can only average): a colour
// per image channel, and masks of 0.8.
TEST_F(VkTest, PretrainStepsLowerTheLossAndRepeatBitForBit) {
  auto train = [&] {
    nn::RotatorModel model(ctx(), {2, kBatch, kSteps});
    nn::PretrainConfig c;
    c.adam.lr = 1e-2f;
    nn::PretrainStep step(ctx(), model, c);
    ctx().upload(model.parameters().all_values().view, spread_parameters(model.parameters(), 50));
    Batch b = random_batch(model, 7);
    const std::size_t plane = std::size_t{nn::kImageSize} * nn::kImageSize;
    for (std::size_t i = 0; i < b.target_images.size(); ++i) b.target_images[i] = 0.6f - 0.4f * float(i / plane % 3);
    b.target_masks.assign(b.target_masks.size(), 0.8f);
    std::vector<float> losses;
    for (std::uint32_t s = 1; s <= 30; ++s) losses.push_back(step.run(s, b.view()).total());
    return std::make_pair(losses, ctx().download<float>(model.parameters().all_values().view));
  };
  const auto [losses, theta] = train();
  // Measured: 2.56 to 0.12 in 30 steps (lavapipe); at least 5x is asked.
  EXPECT_LT(losses.back(), 0.2f * losses.front()) << "from " << losses.front() << " to " << losses.back();
  const auto [again, theta_again] = train();
  EXPECT_EQ(losses, again);
  EXPECT_EQ(theta, theta_again);
}

TEST_F(VkTest, PretrainStepChecksTheBatch) {
  nn::RotatorModel model(ctx(), {2, kBatch, kSteps});
  nn::PretrainStep step(ctx(), model, {});
  Batch b = random_batch(model, 1);
  b.actions.pop_back();
  EXPECT_THROW(step.run(1, b.view()), rt::Error);
}

}  // namespace
}  // namespace ptn::test
