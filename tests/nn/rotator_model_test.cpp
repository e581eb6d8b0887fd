// The encoder pre-training network unrolled over 3 steps at f_dim 2: the device's images,
// masks and gradients of every parameter tensor against the CPU reference in double, that
// reference against central finite differences, and the encoder's tensors named and shaped
// as PtnModel's.
#include "nn/rotator_model.h"
#include "nn/ptn_model.h"
#include "tests/vk_test.h"

namespace ptn::test {
namespace {

constexpr std::uint32_t kSteps = 3, kBatch = 2;

// Random one-hot actions [K, B, 3].
std::vector<float> one_hot_actions(std::uint32_t seed) {
  const auto r = random_floats(kSteps * kBatch, seed, 0.0f, 2.999f);
  std::vector<float> a(kSteps * kBatch * nn::kActions, 0.0f);
  for (std::size_t i = 0; i < r.size(); ++i) a[i * nn::kActions + static_cast<std::size_t>(r[i])] = 1.0f;
  return a;
}

TEST_F(VkTest, RotatorModelMatchesTheReferenceAndFiniteDifferences) {
  nn::RotatorModel model(ctx(), {2, kBatch, kSteps});
  const nn::Parameters& p = model.parameters();
  const std::vector<float> theta = spread_parameters(p, 300),
                           input = random_floats(model.input().numel(), 1, -1.0f, 1.0f);
  const std::vector<float> actions = one_hot_actions(2);
  ctx().upload(p.all_values().view, theta);
  ctx().upload(model.input().buffer(), input);
  const std::size_t per_step = std::size_t{kBatch} * nn::kActions;
  for (std::uint32_t k = 0; k < kSteps; ++k)
    ctx().upload(model.actions(k).buffer(),
                 std::vector<float>(actions.begin() + k * per_step, actions.begin() + (k + 1) * per_step));
  // The loss: sum over steps of <R_image, image_k> + <R_mask, mask_k>, R random.
  std::vector<std::vector<double>> dimages, dmasks;
  for (std::uint32_t k = 0; k < kSteps; ++k) {
    dimages.push_back(to_double(random_floats(model.image(k).numel(), 10 + k, -1.0f, 1.0f)));
    dmasks.push_back(to_double(random_floats(model.mask(k).numel(), 20 + k, -1.0f, 1.0f)));
  }
  rt::Graph forward(ctx()), backward(ctx());
  model.record_forward(forward);
  model.record_backward(backward);
  forward.run();
  for (std::uint32_t k = 0; k < kSteps; ++k) {
    ctx().upload(model.image_grad(k).buffer(), std::vector<float>(dimages[k].begin(), dimages[k].end()));
    ctx().upload(model.mask_grad(k).buffer(), std::vector<float>(dmasks[k].begin(), dmasks[k].end()));
  }
  backward.run();

  const std::vector<double> theta_d(theta.begin(), theta.end()), x(input.begin(), input.end()),
      a(actions.begin(), actions.end());
  const nn::RotatorReference ref = model.forward_reference(theta_d, x, a);
  for (std::uint32_t k = 0; k < kSteps; ++k) {
    EXPECT_LT(nn::relative_l2_error(ctx().download<float>(model.image(k).buffer()), ref.image[k].back()), 1e-4) << k;
    EXPECT_LT(nn::relative_l2_error(ctx().download<float>(model.mask(k).buffer()), ref.mask[k].back()), 1e-4) << k;
  }
  const std::vector<double> grad = model.backward_reference(theta_d, x, a, ref, dimages, dmasks);
  const std::vector<float> device_grad = ctx().download<float>(p.all_grads().view);
  auto loss = [&](const std::vector<double>& values) {
    const nn::RotatorReference r = model.forward_reference(values, x, a);
    double l = 0;
    for (std::uint32_t k = 0; k < kSteps; ++k)
      l += dot(dimages[k], r.image[k].back()) + dot(dmasks[k], r.mask[k].back());
    return l;
  };
  // fp32 against fp64 through up to 14 layers and 3 steps: relative L2 error below 1e-3; the
  // reference against central differences to 1e-4 relative.
  expect_gradients_match(p, device_grad, grad, loss, theta_d, 700, {1e-3, 1e-4, 1e-6});
}

// ptn-train --encoder takes the encoder.* tensors of a pre-training checkpoint: they must
// be PtnModel's, name for name and shape for shape.
TEST_F(VkTest, RotatorModelsEncoderIsPtnModels) {
  const nn::RotatorModel rotator(ctx(), {4, 1, 1});
  const nn::PtnModel ptn(ctx(), {4, 1});
  std::size_t shared = 0;
  for (const auto& e : ptn.parameters().entries()) {
    if (!e.name.starts_with("encoder.")) continue;
    EXPECT_EQ(rotator.parameters().entry(e.name).shape, e.shape) << e.name;
    ++shared;
  }
  EXPECT_EQ(shared, 12u);
  EXPECT_EQ(rotator.parameters().entry("encoder.viewpoint.weight").shape, (nn::Shape{32, 64}));
  EXPECT_EQ(rotator.parameters().entry("rotator.weight").shape, (nn::Shape{32, 32, 3}));
  EXPECT_EQ(rotator.parameters().entry("image_decoder.conv3.weight").shape, (nn::Shape{3, 4, 5, 5}));
  EXPECT_EQ(rotator.parameters().entry("mask_decoder.conv3.weight").shape, (nn::Shape{1, 2, 5, 5}));
}

}  // namespace
}  // namespace ptn::test
