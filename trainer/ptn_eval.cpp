// ptn-eval: evaluates one checkpoint, or several side by side, by the paper's protocol:
// every object of a split seen from every one of its views, IoU per instance at 0.5, with
// the mean-shape and nearest-neighbour baselines from the training split, of this dataset
// or of the one the model was trained on (--baselines-from: out of category;
// docs/training.md).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "runtime/context.h"
#include "trainer/cli.h"
#include "trainer/data/error.h"
#include "trainer/data/render/image_io.h"
#include "trainer/dist/world.h"
#include "trainer/infer/baselines.h"
#include "trainer/infer/error.h"
#include "trainer/infer/figure.h"
#include "trainer/infer/identity.h"
#include "trainer/infer/iou.h"
#include "trainer/infer/nearest.h"
#include "trainer/infer/outputs.h"
#include "trainer/infer/predictor.h"
#include "trainer/infer/report.h"
#include "trainer/infer/tally.h"
#include "trainer/progress.h"
#include "trainer/run/batch.h"
#include "trainer/run/options.h"

namespace fs = std::filesystem;
using namespace ptn;
using infer::InferError;

namespace {

struct EvalOptions {
  std::vector<fs::path> checkpoints;
  std::vector<std::string> names;  // one a checkpoint, or none: "model", or "model1", "model2", ...
  fs::path data, baselines_from, out = "eval";
  std::string split = "test", nn_views = "all";
  std::uint32_t limit = 0, batch = 24, nn_samples = 2000, figure = 0;
  rt::ContextOptions context;
};

// A split of the dataset directory, checked against what the model takes.
data::Dataset open_split(const fs::path& dir, const std::string& split) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InferError(dir.string() + ": no such dataset directory");
  const fs::path path = dir / (split + ".ptnd");
  if (!fs::exists(path, ec)) throw InferError(path.string() + ": no such split in the dataset");
  data::Dataset d = data::Dataset::open(path);
  try {
    run::check_dataset(d, d.info().mask_width);
  } catch (const data::DataError& e) {
    throw InferError(std::string("dataset incompatible with the model: ") + e.what());
  }
  if (d.size() == 0) throw InferError(path.string() + ": no objects");
  return d;
}

// The volume of a training sample's object, as floats.
void train_volume(const data::Dataset& train, const run::Sample& s, std::vector<float>& out) {
  data::unpack_volume(train.record(s.record), std::span<float>(out));
}

// The methods' names for the checkpoints: --name, else "model" (one) or "model1", "model2", ...
std::vector<std::string> model_names(const EvalOptions& o) {
  const std::size_t n = o.checkpoints.size();
  if (!o.names.empty() && o.names.size() != n)
    throw InferError(std::to_string(o.names.size()) + " --name for " + std::to_string(n) + " --checkpoint");
  std::vector<std::string> names = o.names;
  for (std::size_t i = 0; names.size() < n; ++i) names.push_back(n == 1 ? "model" : "model" + std::to_string(i + 1));
  std::set<std::string> seen{"mean_shape", "nn", "nn_identity"};
  for (const std::string& name : names)
    if (name.empty() || name.find_first_of(",\"\n") != std::string::npos || !seen.insert(name).second)
      throw InferError("--name \"" + name + "\": empty, repeated, a baseline's name or not a CSV column");
  return names;
}

// The view each object of the figure is seen from (azimuth 60 in the 24-view datasets):
// neither of the figure's render views.
constexpr std::uint32_t kFigureView = 4;

// The paper's Figure 2: `count` objects spread evenly over the evaluated `records`, each
// seen from kFigureView, beside its true volume and each model's prediction.
data::Image qualitative_figure(const data::Dataset& test, const std::vector<std::uint32_t>& records, std::size_t count,
                               const std::vector<std::unique_ptr<infer::Predictor>>& predictors,
                               const std::vector<std::string>& names) {
  count = std::min(count, records.size());
  const std::uint32_t view = std::min(kFigureView, test.info().view_count() - 1);
  std::vector<infer::FigureRow> rows;
  for (std::size_t i = 0; i < count; ++i) {
    const run::Sample s{records[i * records.size() / count], view};
    infer::FigureRow row{infer::stored_image(test, s), infer::sample_volumes(test, {&s, 1}), {}};
    const std::vector<float> image = infer::sample_images(test, {&s, 1});
    for (const auto& p : predictors) row.predictions.push_back(p->predict(image));
    rows.push_back(std::move(row));
  }
  return infer::comparison_figure(rows, names);
}

int run_eval(const EvalOptions& o, const dist::World& world) {
  const std::vector<std::string> names = model_names(o);
  std::vector<ckpt::Checkpoint> checkpoints;
  for (const fs::path& p : o.checkpoints) checkpoints.push_back(infer::read_model_checkpoint(p));
  const data::Dataset test = open_split(o.data, o.split);
  const fs::path baselines_dir = o.baselines_from.empty() ? o.data : o.baselines_from;
  const data::Dataset train = open_split(baselines_dir, "train");
  const std::uint32_t views = test.info().view_count();
  // --limit N: N objects spread evenly over the split (whose records are grouped by category).
  const std::size_t objects = o.limit > 0 ? std::min<std::size_t>(o.limit, test.size()) : test.size();
  std::vector<std::uint32_t> records;
  for (std::size_t i = 0; i < objects; ++i) records.push_back(static_cast<std::uint32_t>(i * test.size() / objects));
  std::vector<run::Sample> inputs;
  for (const std::uint32_t r : records)
    for (std::uint32_t v = 0; v < views; ++v) inputs.push_back({r, v});

  const fs::path json_path = o.out / "eval.json", csv_path = o.out / "iou_per_view.csv",
                 png_path = o.out / "iou_per_view.png", md_path = o.out / "eval.md",
                 figure_path = o.out / "qualitative.png";
  std::vector<fs::path> outputs{json_path, csv_path, png_path, md_path};
  if (o.figure > 0) outputs.push_back(figure_path);
  if (world.root()) {  // rank 0 writes the report
    std::error_code ec;
    fs::create_directories(o.out, ec);
    if (ec || !fs::is_directory(o.out, ec))
      throw InferError(o.out.string() + ": cannot create the output directory" + (ec ? ": " + ec.message() : ""));
    infer::check_writable(outputs);
  }

  rt::Context context(o.context);
  std::vector<std::unique_ptr<infer::Predictor>> predictors;
  for (std::size_t i = 0; i < checkpoints.size(); ++i)
    predictors.push_back(
        std::make_unique<infer::Predictor>(context, checkpoints[i], o.checkpoints[i].string(), o.batch));
  const std::size_t P = predictors.size();  // the baselines' methods follow the models'
  infer::IdentityEncoder encoder(context, predictors[0]->model());

  // Baselines from the training split (of --baselines-from where given).
  const std::vector<float> mean = infer::mean_shape(train);
  std::vector<std::uint32_t> nn_views;
  try {
    nn_views = run::view_subset(o.nn_views, train.info().views, "--nn-views");
  } catch (const std::invalid_argument& e) {
    throw InferError(e.what());
  }
  const std::vector<run::Sample> candidates = infer::training_subsample(train, o.nn_samples, nn_views);
  std::vector<float> candidate_images = infer::sample_images(train, candidates);
  const infer::NearestIndex by_codes(encoder.encode(candidate_images), encoder.dim());
  const infer::NearestIndex by_pixels(std::move(candidate_images), infer::kImageFloats);

  const std::string n_cand = std::to_string(candidates.size()) + " training pairs" +
                             (o.nn_views == "all" ? "" : " (views " + o.nn_views + ")");
  std::vector<infer::Method> methods;
  for (std::size_t i = 0; i < P; ++i)
    methods.push_back({names[i], o.checkpoints[i].string() + " (f_dim " +
                                     std::to_string(predictors[i]->model().config().f_dim) + ")"});
  methods.push_back({"mean_shape", "voxel-wise mean of the " + std::to_string(train.size()) +
                                       " training volumes, thresholded at 0.5, for every input"});
  methods.push_back({"nn",
                     "volume of the training (object, view) whose 64x64 RGB input is nearest in L2 over pixels, "
                     "among " +
                         n_cand +
                         " (the paper used VGG fc6 features, which cannot be "
                         "downloaded here)"});
  methods.push_back({"nn_identity", "volume of the training (object, view) nearest by " +
                                        std::string(P == 1 ? "the model's " : names[0] + "'s ") +
                                        std::to_string(encoder.dim()) +
                                        "-value identity code (encoder.identity), "
                                        "among the same " +
                                        n_cand});
  infer::IouTally tally(methods, views, test.info().categories);

  // Chunk c of o.batch inputs goes to rank c % N; each rank's IoUs (a row of methods per
  // input) come to rank 0, which tallies them in input order, as one rank alone does.
  const std::size_t M = methods.size(), N = static_cast<std::size_t>(world.size());
  const std::size_t chunks = (inputs.size() + o.batch - 1) / o.batch;
  Progress progress("eval " + o.split, inputs.size(), "inputs", world.root() ? stderr : nullptr);
  std::vector<double> mine;
  double model_sum = 0;  // this rank's, for the progress line
  std::vector<float> neighbour(infer::kVolumeFloats);
  for (std::size_t c = static_cast<std::size_t>(world.rank()); c < chunks; c += N) {
    const std::size_t first = c * o.batch;
    const std::span<const run::Sample> chunk =
        std::span(inputs).subspan(first, std::min<std::size_t>(o.batch, inputs.size() - first));
    const std::vector<float> images = infer::sample_images(test, chunk);
    const std::vector<float> truth = infer::sample_volumes(test, chunk);
    std::vector<std::vector<float>> predicted;
    for (const auto& p : predictors) predicted.push_back(p->predict(images));
    const std::vector<std::size_t> nn_pixels = by_pixels.nearest(images);
    const std::vector<std::size_t> nn_codes = by_codes.nearest(encoder.encode(images));
    for (std::size_t i = 0; i < chunk.size(); ++i) {
      const std::span<const float> t = std::span(truth).subspan(i * infer::kVolumeFloats, infer::kVolumeFloats);
      for (std::size_t m = 0; m < P; ++m)
        mine.push_back(
            infer::voxel_iou(std::span(predicted[m]).subspan(i * infer::kVolumeFloats, infer::kVolumeFloats), t));
      model_sum += mine[mine.size() - P];
      mine.push_back(infer::voxel_iou(mean, t));
      train_volume(train, candidates[nn_pixels[i]], neighbour);
      mine.push_back(infer::voxel_iou(neighbour, t));
      train_volume(train, candidates[nn_codes[i]], neighbour);
      mine.push_back(infer::voxel_iou(neighbour, t));
    }
    char extra[64];
    std::snprintf(extra, sizeof extra, "%s IoU %.4f", names[0].c_str(), model_sum / (mine.size() / M));
    progress.update(std::min(inputs.size(), (c + 1) * o.batch), extra);
  }
  const std::vector<double> rows = world.gather_in_turn(
      mine, chunks, [&](std::size_t c) { return M * std::min<std::size_t>(o.batch, inputs.size() - c * o.batch); });
  infer::check_validation(context);
  if (!world.root()) return 0;
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    const std::uint32_t view = inputs[i].view, category = test.record(inputs[i].record).category;
    for (std::size_t m = 0; m < M; ++m) tally.add(m, view, category, rows[i * M + m]);
  }
  progress.finish();

  std::printf("%s split of %s: %zu objects x %u views = %zu inputs, IoU at 0.5\n", o.split.c_str(),
              o.data.string().c_str(), objects, views, inputs.size());
  std::printf("%s", infer::iou_table(tally).c_str());
  for (const infer::Method& m : tally.methods()) std::printf("  %s: %s\n", m.name.c_str(), m.description.c_str());

  const std::vector<nn::View>& view_angles = test.info().views;
  infer::EvalInfo info;
  info.checkpoint = o.checkpoints[0].string();
  for (const fs::path& p : o.checkpoints) info.checkpoints.push_back(p.string());
  info.dataset = o.data.string();
  info.baselines_from = baselines_dir.string();
  info.split = o.split;
  info.f_dim = predictors[0]->model().config().f_dim;
  info.objects = objects;
  info.inputs = inputs.size();
  info.nn_candidates = candidates.size();
  info.nn_views = nn_views;
  infer::write_text(csv_path, infer::view_csv(tally, view_angles));
  data::write_png(png_path, infer::view_plot(tally, view_angles));
  infer::write_text(json_path, infer::eval_json(tally, view_angles, info));
  infer::write_text(md_path, infer::iou_markdown(tally));
  if (o.figure > 0) data::write_png(figure_path, qualitative_figure(test, records, o.figure, predictors, names));
  std::printf("wrote %s, eval.md, iou_per_view.csv, iou_per_view.png%s\n", json_path.string().c_str(),
              o.figure > 0 ? " and qualitative.png" : "");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::optional<dist::World> world;
  if (const int status = ptn::run_reporting_errors([&] { return world.emplace(argc, argv), 0; })) return status;
  CLI::App app("ptn-eval: IoU of a trained PTN model on a dataset split, with the paper's baselines");
  EvalOptions o;
  app.add_option("--checkpoint", o.checkpoints, "model checkpoint (.safetensors); repeat it to compare several")
      ->required();
  app.add_option("--name", o.names, "a name per --checkpoint for the tables, in the same order");
  app.add_option("--data", o.data, "dataset directory (ptn-data); baselines come from its train split")->required();
  app.add_option("--baselines-from", o.baselines_from,
                 "dataset directory whose train split the baselines come from instead (out-of-category evaluation: "
                 "the one the model was trained on); --data then needs no train split");
  app.add_option("--split", o.split, "split to evaluate")
      ->check(CLI::IsMember({"test", "val", "train"}))
      ->capture_default_str();
  app.add_option("--out", o.out,
                 "directory for eval.json, eval.md, iou_per_view.csv, iou_per_view.png (and qualitative.png)")
      ->capture_default_str();
  app.add_option("--limit", o.limit, "evaluate N objects spread evenly over the split (0: all)")->capture_default_str();
  app.add_option("--figure", o.figure,
                 "objects in qualitative.png (the paper's Figure 2): each seen from view 4, beside renders of its "
                 "volume and of each model's prediction (0: no figure)")
      ->check(CLI::Range(0u, 64u))
      ->capture_default_str();
  app.add_option("--batch", o.batch, "inputs per model replay")->check(CLI::Range(1u, 256u))->capture_default_str();
  app.add_option("--nn-samples", o.nn_samples, "training (object, view) pairs searched by the nearest neighbours")
      ->check(CLI::Range(1u, 100000u))
      ->capture_default_str();
  app.add_option("--nn-views", o.nn_views,
                 "training views the nearest neighbours search: all, narrow, sparse or a list such as 0,3,6 (the "
                 "model's --views, for chair-N and chair-S)")
      ->capture_default_str();
  app.add_option("--device", o.context.device, "device index or name substring (default: $PTN_DEVICE, else the best)");
  app.add_flag("--validation", o.context.validation, "enable the validation layer with synchronization checks");
  if (const auto status = ptn::parse_command_line(app, argc, argv)) return *status;
  return ptn::dist::run_ranked(*world, [&] {
    o.context.spread = world->device_spread();
    return run_eval(o, *world);
  });
}
