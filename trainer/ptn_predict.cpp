// ptn-predict: the volume a trained PTN model sees in one image (a PNG / JPEG file, or a
// view of a dataset object), written as .npy, .binvox, .obj (marching cubes at 0.5) and a
// picture of the input beside renders of the prediction (docs/training.md).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "runtime/context.h"
#include "trainer/cli.h"
#include "trainer/data/dataset/reader.h"
#include "trainer/data/error.h"
#include "trainer/data/mesh/mesh_io.h"
#include "trainer/data/render/image_io.h"
#include "trainer/dist/world.h"
#include "trainer/export/binvox.h"
#include "trainer/export/marching.h"
#include "trainer/export/npy.h"
#include "trainer/infer/baselines.h"
#include "trainer/infer/error.h"
#include "trainer/infer/figure.h"
#include "trainer/infer/input.h"
#include "trainer/infer/outputs.h"
#include "trainer/infer/predictor.h"
#include "trainer/run/batch.h"

namespace fs = std::filesystem;
using namespace ptn;
using infer::InferError;

namespace {

struct PredictOptions {
  fs::path checkpoint, image, data, out;
  std::string split = "test";
  std::uint32_t object = 0, view = 0;
  rt::ContextOptions context;
};

// View `view` of object `object` of a dataset split, as stored (64x64 RGB once checked).
data::Image dataset_image(const PredictOptions& o) {
  std::error_code ec;
  if (!fs::is_directory(o.data, ec)) throw InferError(o.data.string() + ": no such dataset directory");
  const fs::path path = o.data / (o.split + ".ptnd");
  if (!fs::exists(path, ec)) throw InferError(path.string() + ": no such split in the dataset");
  const data::Dataset d = data::Dataset::open(path);
  try {
    run::check_dataset(d, d.info().mask_width);
  } catch (const data::DataError& e) {
    throw InferError(std::string("dataset incompatible with the model: ") + e.what());
  }
  if (o.object >= d.size())
    throw InferError(path.string() + ": --object " + std::to_string(o.object) + " out of range (" +
                     std::to_string(d.size()) + " objects)");
  if (o.view >= d.info().view_count())
    throw InferError(path.string() + ": --view " + std::to_string(o.view) + " out of range (" +
                     std::to_string(d.info().view_count()) + " views)");
  return infer::stored_image(d, {o.object, o.view});
}

fs::path with_suffix(const fs::path& prefix, const char* suffix) { return fs::path(prefix.string() + suffix); }

int run_predict(const PredictOptions& o) {
  if (o.image.empty() == o.data.empty()) throw InferError("give exactly one of --image and --data");
  // The input first: a bad image is reported before any device work.
  const data::Image input = o.image.empty() ? dataset_image(o) : infer::model_input_image(data::read_image(o.image));
  const ckpt::Checkpoint checkpoint = infer::read_model_checkpoint(o.checkpoint);
  const fs::path npy = with_suffix(o.out, ".npy"), binvox = with_suffix(o.out, ".binvox"),
                 obj = with_suffix(o.out, ".obj"), png = with_suffix(o.out, ".png");
  infer::check_writable({npy, binvox, obj, png});

  rt::Context context(o.context);
  infer::Predictor predictor(context, checkpoint, o.checkpoint.string(), 1);
  const std::vector<float> volume = predictor.predict(infer::input_floats(input));
  infer::check_validation(context);

  const std::vector<std::size_t> shape{nn::kVoxels, nn::kVoxels, nn::kVoxels};
  out::write_npy(npy, volume, shape);
  out::write_binvox(binvox, volume, 0.5f);
  data::write_obj(obj, out::marching_cubes(volume, nn::kVoxels, 0.5f));
  data::write_png(png, infer::prediction_figure(input, volume));

  std::size_t occupied = 0;
  for (float v : volume) occupied += v > 0.5f;
  std::printf("predicted %zu of %zu voxels occupied (probability > 0.5)\n", occupied, volume.size());
  std::printf("wrote %s.npy, .binvox, .obj and .png\n", o.out.string().c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (!ptn::dist::alone("ptn-predict")) return 1;
  CLI::App app("ptn-predict: the 32^3 volume a trained PTN model predicts for one image");
  PredictOptions o;
  app.add_option("--checkpoint", o.checkpoint, "model checkpoint (.safetensors)")->required();
  app.add_option("--image", o.image, "input PNG or JPEG, any size (centred and scaled onto white unless 64x64)");
  app.add_option("--data", o.data, "dataset directory, instead of --image: the input is a stored view");
  app.add_option("--split", o.split, "with --data: the split")
      ->check(CLI::IsMember({"test", "val", "train"}))
      ->capture_default_str();
  app.add_option("--object", o.object, "with --data: the object's index in the split")->capture_default_str();
  app.add_option("--view", o.view, "with --data: the view's index")->capture_default_str();
  app.add_option("--out", o.out, "output prefix: writes PREFIX.npy, .binvox, .obj and .png")->required();
  app.add_option("--device", o.context.device, "device index or name substring (default: $PTN_DEVICE, else the best)");
  app.add_flag("--validation", o.context.validation, "enable the validation layer with synchronization checks");
  if (const auto status = ptn::parse_command_line(app, argc, argv)) return *status;
  return ptn::run_reporting_errors([&] { return run_predict(o); });
}
