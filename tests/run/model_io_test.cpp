// run::load_encoder: ptn-train --encoder takes exactly the encoder's tensors from a
// checkpoint, and refuses one of another width, without a tensor or with a wrong shape,
// uploading nothing then.
#include "trainer/run/model_io.h"

#include <gtest/gtest.h>

#include "runtime/error.h"
#include "tests/vk_test.h"

namespace ptn::test {
namespace {

class LoadEncoderTest : public VkTest {
 protected:
  // A model of width f whose parameters are random numbers from `seed`.
  std::unique_ptr<nn::PtnModel> model(std::uint32_t f, std::uint32_t seed) {
    auto m = std::make_unique<nn::PtnModel>(ctx(), nn::ModelConfig{f, 1});
    ctx().upload(m->parameters().all_values().view, random_floats(m->parameters().size(), seed, -1.0f, 1.0f));
    return m;
  }
  std::vector<float> values(const nn::PtnModel& m) { return ctx().download<float>(m.parameters().all_values().view); }
};

TEST_F(LoadEncoderTest, TakesTheEncoderAndLeavesTheDecoder) {
  const auto source = model(2, 1);
  const ckpt::Checkpoint c = run::save_model(ctx(), *source, true);
  const auto target = model(2, 2);
  const std::vector<float> before = values(*target);
  const std::vector<std::string> took = run::load_encoder(ctx(), *target, c, "source");
  const std::vector<float> after = values(*target), want = values(*source);
  std::vector<std::string> encoder;
  for (const auto& e : target->parameters().entries()) {
    const auto o = static_cast<std::ptrdiff_t>(e.offset), n = static_cast<std::ptrdiff_t>(nn::numel(e.shape));
    const auto at = want.begin() + o, got = after.begin() + o;
    if (e.name.starts_with("encoder.")) {
      encoder.push_back(e.name);
      EXPECT_TRUE(std::equal(at, at + n, got)) << e.name << " was not taken";
    } else {
      const auto old = before.begin() + o;
      EXPECT_TRUE(std::equal(old, old + n, got)) << e.name << " changed";
    }
  }
  EXPECT_EQ(took, encoder);
  EXPECT_EQ(took.front(), "encoder.conv1.weight");
  EXPECT_EQ(took.back(), "encoder.identity.bias");
}

TEST_F(LoadEncoderTest, RefusesAnotherWidthAMissingTensorAndAWrongShape) {
  const auto source = model(2, 3);
  const ckpt::Checkpoint good = run::save_model(ctx(), *source, false);
  auto expect_refused = [&](nn::PtnModel& m, const ckpt::Checkpoint& c, const std::string& message) {
    const std::vector<float> before = values(m);
    try {
      run::load_encoder(ctx(), m, c, "enc.safetensors");
      ADD_FAILURE() << "accepted; wanted: " << message;
    } catch (const rt::Error& e) {
      EXPECT_TRUE(std::string(e.what()).starts_with("enc.safetensors: ")) << e.what();
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
    EXPECT_EQ(values(m), before) << "uploaded despite the error";
  };
  const auto wide = model(4, 4);
  expect_refused(*wide, good, "an encoder of f_dim 2, this model's is 4");
  const auto target = model(2, 5);
  ckpt::Checkpoint missing = good;
  missing.tensors.erase("encoder.fc2.weight");
  expect_refused(*target, missing, "checkpoint has no tensor 'encoder.fc2.weight'");
  ckpt::Checkpoint misshapen = good;
  misshapen.tensors["encoder.conv2.bias"] = ckpt::TensorData::from_f32(std::vector<float>(3, 0.0f), {3});
  expect_refused(*target, misshapen, "tensor 'encoder.conv2.bias' has shape [3], expected [4]");
}

}  // namespace
}  // namespace ptn::test
