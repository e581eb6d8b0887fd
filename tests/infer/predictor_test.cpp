// The predictor against the model's own forward, chunk padding, the identity encoder
// against the CPU reference, and the checkpoint errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>

#include "tests/data/temp_dir.h"
#include "tests/vk_test.h"
#include "trainer/checkpoint/file.h"
#include "trainer/infer/error.h"
#include "trainer/infer/identity.h"
#include "trainer/infer/predictor.h"
#include "trainer/run/model_io.h"

namespace ptn::infer {
namespace {

class PredictorTest : public test::VkTest {
 protected:
  // A checkpoint of an f_dim 2 model with weights 15 times the usual initialisation, so the
  // volume varies well away from sigmoid(0) = 0.5 and a wrong parameter shows.
  ckpt::Checkpoint known_checkpoint() {
    nn::PtnModel model(ctx(), {2, 1});
    std::vector<float> values = model.parameters().initial_values(7);
    for (float& v : values) v *= 15.0f;
    ctx().upload(model.parameters().all_values().view, values);
    return run::save_model(ctx(), model, false);
  }

  // The model's forward recorded directly for all the images at once.
  std::vector<float> direct_forward(const ckpt::Checkpoint& c, const std::vector<float>& images) {
    const std::uint32_t n = static_cast<std::uint32_t>(images.size() / kImageFloats);
    nn::PtnModel model(ctx(), {2, n});
    run::load_model(ctx(), model, c, false);
    ctx().upload(model.input().view().view, images);
    rt::Graph graph(ctx());
    model.record_forward(graph);
    graph.run();
    return ctx().download<float>(model.volume().view().view);
  }
};

double max_abs_diff(const std::vector<float>& a, const std::vector<float>& b) {
  EXPECT_EQ(a.size(), b.size());
  double d = 0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) d = std::max(d, std::abs(double{a[i]} - b[i]));
  return d;
}

TEST_F(PredictorTest, MatchesTheModelsForwardAndPaddingChangesNothing) {
  data::TempDir dir("ptn_infer");
  const std::filesystem::path path = dir.path / "model.safetensors";
  ckpt::write_checkpoint(path, known_checkpoint());
  const ckpt::Checkpoint c = read_model_checkpoint(path);
  const std::vector<float> images = test::random_floats(5 * kImageFloats, 11);

  const std::vector<float> want = direct_forward(c, images);
  ASSERT_EQ(want.size(), 5 * kVolumeFloats);
  const auto [lo, hi] = std::minmax_element(want.begin(), want.end());
  EXPECT_GT(*hi - *lo, 0.05f) << "the test model's volume is too flat to tell parameters apart";

  for (std::uint32_t batch : {1u, 2u, 5u, 8u}) {  // chunks of 1, 2+2+1 (padded), 5, and one padded 8
    Predictor p(ctx(), c, path.string(), batch);
    EXPECT_EQ(p.model().config().f_dim, 2u);
    EXPECT_LT(max_abs_diff(p.predict(images), want), 1e-5) << "batch " << batch;
  }
}

TEST_F(PredictorTest, IdentityCodesMatchTheCpuReference) {
  const ckpt::Checkpoint c = known_checkpoint();
  Predictor p(ctx(), c, "known", 2);
  IdentityEncoder encoder(ctx(), p.model());
  ASSERT_EQ(encoder.dim(), 16u);
  const std::vector<float> images = test::random_floats(3 * kImageFloats, 5);
  const std::vector<float> codes = encoder.encode(images);
  ASSERT_EQ(codes.size(), 3u * 16u);

  std::vector<double> values(p.model().parameters().size(), 0.0);
  const std::vector<float> flat = ctx().download<float>(p.model().parameters().all_values().view);
  std::copy(flat.begin(), flat.end(), values.begin());
  double largest = 0;
  for (std::size_t first = 0; first < 3; first += 2) {  // the reference takes a whole batch of 2
    std::vector<double> input(2 * kImageFloats, 0.0);
    const std::size_t count = std::min<std::size_t>(2, 3 - first);
    std::copy(images.begin() + static_cast<std::ptrdiff_t>(first * kImageFloats),
              images.begin() + static_cast<std::ptrdiff_t>((first + count) * kImageFloats), input.begin());
    const auto outputs = p.model().forward_reference(values, input);
    const std::vector<double>& identity = outputs[5];  // conv1-3, fc1, fc2, identity
    ASSERT_EQ(identity.size(), 2u * 16u);
    for (std::size_t i = 0; i < count * 16; ++i) {
      EXPECT_NEAR(codes[first * 16 + i], identity[i], 1e-4 + 1e-4 * std::abs(identity[i])) << first * 16 + i;
      largest = std::max(largest, std::abs(identity[i]));
    }
  }
  EXPECT_GT(largest, 1e-3) << "all codes are zero: the comparison proves nothing";
}

TEST_F(PredictorTest, WrongShapesNameTheTensor) {
  ckpt::Checkpoint c = known_checkpoint();
  c.metadata.at(run::kFDimKey).assign(1, '4');  // claims a wider model than its tensors hold
  try {
    Predictor p(ctx(), c, "wide.safetensors", 1);
    FAIL() << "no error";
  } catch (const InferError& e) {
    EXPECT_NE(std::string(e.what()).find("wide.safetensors: "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("encoder.conv1"), std::string::npos) << e.what();
  }
}

TEST(ReadModelCheckpoint, ClearErrors) {
  data::TempDir dir("ptn_infer");
  try {
    read_model_checkpoint(dir.path / "missing.safetensors");
    FAIL() << "no error";
  } catch (const InferError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.safetensors: no such checkpoint"), std::string::npos) << e.what();
  }
  std::ofstream(dir.path / "text.safetensors") << "hello, not a checkpoint\n";
  try {
    read_model_checkpoint(dir.path / "text.safetensors");
    FAIL() << "no error";
  } catch (const InferError& e) {
    EXPECT_NE(std::string(e.what()).find("not a checkpoint"), std::string::npos) << e.what();
  }
  ckpt::Checkpoint other;  // a valid safetensors file that holds no model
  other.tensors["x"] = ckpt::TensorData::from_f32(std::vector<float>{1, 2}, {2});
  ckpt::write_checkpoint(dir.path / "other.safetensors", other);
  try {
    read_model_checkpoint(dir.path / "other.safetensors");
    FAIL() << "no error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("not a PTN model checkpoint"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ptn::infer
