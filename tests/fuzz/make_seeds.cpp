// Writes the generated seeds of the fuzz corpora with the project's own writers, so that
// the fuzzers start from valid files: `make_seeds <tests/fuzz/corpus>`. The files are small
// on purpose (libFuzzer mutates small inputs much faster); they are committed, and this
// program is only rerun when a format changes.
#include <stb_image_write.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "trainer/checkpoint/safetensors.h"
#include "trainer/data/dataset/writer.h"
#include "trainer/data/render/image_io.h"
#include "trainer/run/options.h"

namespace fs = std::filesystem;
using namespace ptn;

namespace {

void write_bytes(const fs::path& path, const std::vector<std::uint8_t>& bytes) {
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

// A split of two records, grey images, three views and a 4^3 volume: a few hundred bytes.
void dataset_seed(const fs::path& dir) {
  data::DatasetInfo info;
  info.image_width = 4;
  info.image_height = 3;
  info.image_channels = 1;
  info.mask_width = 2;
  info.mask_height = 2;
  info.voxel_resolution = 4;
  info.views = nn::view_set(3);
  info.categories = {"chair", "mug"};
  data::DatasetWriter w;
  w.open(dir / "grey_two_records.ptnd", info);
  for (int i = 0; i < 2; ++i) {
    data::DatasetRecord r;
    r.category = info.categories[static_cast<std::size_t>(i)];
    r.model_id = std::to_string(i);  // not "m" + ...: GCC 12 warns falsely (-Wrestrict)
    r.source = "seed";
    for (int k = 0; k < 3; ++k) {
      r.images.emplace_back(4, 3, 1, static_cast<std::uint8_t>(40 * k + i));
      r.masks.emplace_back(2, 2, 1, static_cast<std::uint8_t>(255 - 60 * k));
    }
    r.volume = data::Volume(4);
    r.volume.at(1, 2, 3) = 1;
    r.volume.at(0, 0, i) = 1;
    w.add(r);
  }
  w.finish();
}

// A model checkpoint's shape in miniature: its metadata, F32 parameters, U64 counters.
void safetensors_seed(const fs::path& dir) {
  ckpt::Checkpoint c;
  c.metadata["ptn.format"] = "ptn-checkpoint 1";
  c.metadata["ptn.f_dim"] = "16";
  run::TrainOptions o;
  run::apply_preset("small", o);
  c.metadata["ptn.train_options"] = o.to_json().dump();
  const std::vector<float> w{0.5f, -1.0f, 2.0f, 0.0f, 1e-3f, -0.25f};
  c.tensors["encoder.conv1.weight"] = ckpt::TensorData::from_f32(w, {2, 3});
  c.tensors["encoder.conv1.bias"] = ckpt::TensorData::from_f32(std::span(w).first(2), {2});
  c.tensors["train.step"] = ckpt::TensorData::from_u64(std::vector<std::uint64_t>{200}, {1});
  c.tensors["train.rng"] = ckpt::TensorData::from_u64(std::vector<std::uint64_t>{0x9e3779b97f4a7c15}, {1});
  c.tensors["scalar"] = ckpt::TensorData{"I32", {}, {1, 0, 0, 0}};
  write_bytes(dir / "model.safetensors", ckpt::encode_checkpoint(c, "model.safetensors"));
  write_bytes(dir / "empty.safetensors", ckpt::encode_checkpoint(ckpt::Checkpoint{}, "empty.safetensors"));
}

// Every decoder path ptn-predict accepts: PNG grey, grey + alpha, RGB, RGBA; JPEG grey and
// colour; BMP RGB. 5x4 pixels of a gradient, big enough for a JPEG block, small to mutate.
void image_seeds(const fs::path& dir) {
  const int w = 5, h = 4;
  for (int c = 1; c <= 4; ++c) {
    data::Image im(w, h, static_cast<std::uint32_t>(c));
    for (std::size_t i = 0; i < im.pixels.size(); ++i) im.pixels[i] = static_cast<std::uint8_t>(i * 37);
    std::string stem = (dir / "gradient_").string();  // appended piece by piece: GCC 12 -Wrestrict
    stem.append(std::to_string(c)).append("ch");
    data::write_png(stem + ".png", im);
    if (c == 1 || c == 3) stbi_write_jpg((stem + ".jpg").c_str(), w, h, c, im.pixels.data(), 90);
    if (c == 3) stbi_write_bmp((stem + ".bmp").c_str(), w, h, c, im.pixels.data());
  }
}

// The options as a checkpoint stores them: both presets, and a run with every setting changed.
void train_options_seeds(const fs::path& dir) {
  for (const char* preset : {"small", "paper"}) {
    run::TrainOptions o;
    run::apply_preset(preset, o);
    std::ofstream(dir / (std::string(preset) + ".json")) << o.to_json().dump();
  }
  run::TrainOptions o;
  o.data = "/data/chairs";
  o.loss = "comb";
  o.lambda_proj = 2;
  o.silhouettes = "projected";
  o.views = "0,3,6";
  o.train_encoder = false;
  o.init = "he";
  o.decoupled_decay = true;
  o.minutes = 1.5;
  std::ofstream(dir / "custom.json") << o.to_json().dump(1);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s CORPUS_DIR\n", argv[0]);
    return 2;
  }
  const fs::path corpus = argv[1];
  for (const char* name : {"dataset", "safetensors", "image", "train_options"}) fs::create_directories(corpus / name);
  dataset_seed(corpus / "dataset");
  safetensors_seed(corpus / "safetensors");
  image_seeds(corpus / "image");
  train_options_seeds(corpus / "train_options");
  return 0;
}
