// ptn-data: makes PTN datasets (docs/dataset.md) from ShapeNetCore, from a folder of
// meshes, or from procedural shapes, and shows what a dataset holds.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "trainer/cli.h"
#include "trainer/data/dataset/reader.h"
#include "trainer/data/dataset/shapenet.h"
#include "trainer/data/error.h"
#include "trainer/data/mesh/mesh_io.h"
#include "trainer/data/mesh/normalize.h"
#include "trainer/data/pipeline/convert.h"
#include "trainer/data/pipeline/preview.h"
#include "trainer/data/render/image_io.h"
#include "trainer/data/synth/synth.h"
#include "trainer/dist/world.h"
#include "trainer/progress.h"

namespace fs = std::filesystem;
using namespace ptn::data;

namespace {

// Options every converting command shares.
struct CommonOptions {
  fs::path out;
  std::uint32_t views = 24, image_size = 64, mask_size = 32, voxels = 32, supersample = 4;
  double elevation = 30, azimuth_step = 15;
  std::string camera = "contained";
  unsigned threads = 0;
  double test_share = 0.2, val_share = 0.0;
  bool overwrite = false;
};

void add_common(CLI::App& app, CommonOptions& o) {
  app.add_option("--out", o.out, "dataset directory to write (train.ptnd, test.ptnd, val.ptnd)")->required();
  app.add_option("--views", o.views, "views per object")->check(CLI::Range(1u, 1024u))->capture_default_str();
  app.add_option("--elevation", o.elevation, "camera elevation, degrees")
      ->check(CLI::Range(-90.0, 90.0))
      ->capture_default_str();
  app.add_option("--azimuth-step", o.azimuth_step, "degrees between views")->capture_default_str();
  app.add_option("--image-size", o.image_size, "rendered image side, pixels")
      ->check(CLI::Range(2u, 1024u))
      ->capture_default_str();
  app.add_option("--mask-size", o.mask_size, "silhouette side, pixels (the projector's resolution)")
      ->check(CLI::Range(2u, 1024u))
      ->capture_default_str();
  app.add_option("--voxels", o.voxels, "volume resolution N (N^3 voxels)")
      ->check(CLI::Range(2u, 256u))
      ->capture_default_str();
  app.add_option("--supersample", o.supersample, "anti-aliasing subpixels per axis")
      ->check(CLI::Range(1u, 16u))
      ->capture_default_str();
  app.add_option("--camera", o.camera, "camera preset")
      ->check(CLI::IsMember({"contained", "original"}))
      ->capture_default_str();
  app.add_option("--threads", o.threads, "worker threads (0: every core)")->capture_default_str();
  app.add_option("--test-share", o.test_share, "share of objects in the test split")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  app.add_option("--val-share", o.val_share, "share of objects in the validation split")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  app.add_flag("--overwrite", o.overwrite, "replace the splits of an existing dataset");
}

ConvertSettings settings_of(const CommonOptions& o) {
  if (o.test_share + o.val_share > 1.0) throw DataError("--test-share plus --val-share exceeds 1");
  ConvertSettings s;
  s.info.image_width = s.info.image_height = o.image_size;
  s.info.mask_width = s.info.mask_height = o.mask_size;
  s.info.voxel_resolution = o.voxels;
  s.info.views = ptn::nn::view_set(o.views, o.elevation, o.azimuth_step);
  s.info.camera = ptn::nn::camera_preset(o.camera == "original" ? ptn::nn::CameraPreset::Original
                                                                : ptn::nn::CameraPreset::Contained);
  s.render.supersample = o.supersample;
  s.threads = o.threads;
  return s;
}

// Creates the output directory; refuses to replace existing splits unless asked.
void prepare_out(const CommonOptions& o) {
  std::error_code ec;
  if (fs::exists(o.out, ec) && !fs::is_directory(o.out, ec))
    throw DataError(o.out.string() + ": exists and is not a directory");
  fs::create_directories(o.out, ec);
  if (ec) throw DataError(o.out.string() + ": cannot create the directory (" + ec.message() + ")");
  for (Split s : {Split::Train, Split::Val, Split::Test}) {
    const fs::path p = o.out / (std::string(split_name(s)) + ".ptnd");
    if (fs::exists(p, ec) && !o.overwrite)
      throw DataError(p.string() + ": already exists; pass --overwrite to replace the dataset");
  }
}

// Converts and writes every split that has objects, with a progress line per split.
int write_dataset(const CommonOptions& o, const std::map<Split, std::vector<SourceObject>>& splits) {
  const ConvertSettings settings = settings_of(o);
  std::size_t total = 0, skipped = 0;
  for (const auto& [split, objects] : splits) {
    if (objects.empty()) continue;
    const fs::path path = o.out / (std::string(split_name(split)) + ".ptnd");
    ptn::Progress progress(std::string(split_name(split)), objects.size(), "objects");
    const SplitReport report = write_split(path, objects, settings, [&](std::size_t done, std::size_t bad) {
      progress.update(done, bad ? std::to_string(bad) + " skipped" : std::string());
    });
    progress.finish(report.skipped.empty() ? std::string() : std::to_string(report.skipped.size()) + " skipped");
    for (const std::string& s : report.skipped) std::fprintf(stderr, "warning: skipped %s\n", s.c_str());
    std::printf("wrote %s: %zu objects\n", path.string().c_str(), report.written);
    total += report.written;
    skipped += report.skipped.size();
  }
  if (total == 0) throw DataError("no objects to write");
  // A replaced dataset keeps no split of the old one (say, a validation split no longer asked for).
  for (Split s : {Split::Train, Split::Val, Split::Test})
    if (!splits.count(s) || splits.at(s).empty()) fs::remove(o.out / (std::string(split_name(s)) + ".ptnd"));
  std::printf("dataset %s: %zu objects%s\n", o.out.string().c_str(), total,
              skipped ? (", " + std::to_string(skipped) + " skipped").c_str() : "");
  return 0;
}

// Mesh files: load, then rotate from the file's axes into the volume frame.
SourceObject mesh_source(const ModelEntry& m) {
  SourceObject s;
  s.category = m.category;
  s.model_id = m.model_id;
  s.source = m.mesh.string();
  s.mesh = [path = m.mesh, up = m.up, front = m.front] {
    Mesh mesh = load_mesh(path);
    transform_mesh(mesh, axes_to_volume(up, front));
    return mesh;
  };
  return s;
}

std::map<Split, std::vector<SourceObject>> by_split(const std::vector<ModelEntry>& models) {
  std::map<Split, std::vector<SourceObject>> splits;
  for (const ModelEntry& m : models) splits[m.split].push_back(mesh_source(m));
  return splits;
}

int run_shapenet(const CommonOptions& o, const fs::path& root, const std::vector<std::string>& select,
                 const fs::path& split_file) {
  ShapeNetOptions options;
  options.select = select;
  options.split = {o.test_share, o.val_share, split_file};
  const ShapeNetScan scan = scan_shapenet(root, options);
  for (const std::string& s : scan.skipped) std::fprintf(stderr, "warning: %s\n", s.c_str());
  if (scan.models.empty()) throw DataError(root.string() + ": no models found for the selected categories");
  std::printf("ShapeNetCore %s: %zu models in %zu categories\n", root.string().c_str(), scan.models.size(),
              scan.categories.size());
  prepare_out(o);
  return write_dataset(o, by_split(scan.models));
}

int run_meshes(const CommonOptions& o, const fs::path& in, const std::string& category, const std::string& up,
               const std::string& front) {
  axes_to_volume(up, front);  // reject a bad pair before scanning
  std::vector<ModelEntry> models = scan_mesh_inputs(in, {o.test_share, o.val_share, {}});
  if (models.empty()) throw DataError(in.string() + ": no .obj or .off meshes found");
  for (ModelEntry& m : models) {
    if (!category.empty()) m.category = category;
    m.up = up;
    m.front = front;
  }
  std::printf("%s: %zu meshes\n", in.string().c_str(), models.size());
  prepare_out(o);
  return write_dataset(o, by_split(models));
}

// The names in `list`, with the presets "paper13" and "paper-unseen" replaced by theirs.
template <class Paper, class Unseen>
std::vector<std::string> expand_presets(const std::vector<std::string>& list, const Paper& paper,
                                        const Unseen& unseen) {
  std::vector<std::string> out;
  for (const std::string& c : list) {
    if (c == "paper13")
      out.insert(out.end(), paper.begin(), paper.end());
    else if (c == "paper-unseen")
      out.insert(out.end(), unseen.begin(), unseen.end());
    else
      out.push_back(c);
  }
  return out;
}

std::vector<std::string> synsets_of(const std::vector<ShapeNetCategory>& table) {
  std::vector<std::string> out;
  for (const ShapeNetCategory& c : table) out.push_back(c.synset);
  return out;
}

int run_synth(const CommonOptions& o, std::vector<std::string> categories, std::uint32_t count, std::uint64_t seed) {
  if (categories.size() == 1 && categories[0] == "all") {
    categories.clear();
    for (std::string_view c : synth_categories()) categories.emplace_back(c);
  }
  categories = expand_presets(categories, synth_paper_categories(), synth_unseen_categories());
  for (const std::string& c : categories)
    if (!is_synth_category(c)) synth_object(c, 0);  // throws, listing the known categories
  prepare_out(o);
  // Procedural objects are independent draws, so the split is by position: exact shares.
  const auto n_test = static_cast<std::uint32_t>(count * o.test_share + 0.5);
  const auto n_val = static_cast<std::uint32_t>(count * o.val_share + 0.5);
  std::map<Split, std::vector<SourceObject>> splits;
  for (const std::string& c : categories)
    for (std::uint32_t i = 0; i < count; ++i) {
      char id[64];
      std::snprintf(id, sizeof id, "%s-%05u", c.c_str(), i);
      const std::uint64_t object_seed = fnv1a64(std::string(id) + "/" + std::to_string(seed));
      SourceObject s;
      s.category = c;
      s.model_id = id;
      s.source = "synth " + c + " seed " + std::to_string(seed) + " index " + std::to_string(i);
      s.mesh = [c, object_seed] { return synth_object(c, object_seed); };
      const Split split = i >= count - n_test ? Split::Test : i >= count - n_test - n_val ? Split::Val : Split::Train;
      splits[split].push_back(std::move(s));
    }
  return write_dataset(o, splits);
}

std::vector<fs::path> split_files(const fs::path& dataset) {
  std::vector<fs::path> files;
  std::error_code ec;
  const fs::file_status status = fs::status(dataset, ec);
  if (fs::exists(status) && !fs::is_directory(status)) return {dataset};  // the reader says what is wrong with it
  if (!fs::is_directory(status)) throw DataError(dataset.string() + ": no such dataset (a directory or a .ptnd file)");
  for (Split s : {Split::Train, Split::Val, Split::Test}) {
    const fs::path p = dataset / (std::string(split_name(s)) + ".ptnd");
    if (fs::exists(p, ec)) files.push_back(p);
  }
  if (files.empty()) throw DataError(dataset.string() + ": holds no train.ptnd, val.ptnd or test.ptnd");
  return files;
}

int run_info(const fs::path& dataset, bool verify) {
  for (const fs::path& file : split_files(dataset)) {
    const Dataset d = Dataset::open(file);
    const DatasetInfo& info = d.info();
    std::map<std::string, std::size_t> per_category;
    for (std::size_t i = 0; i < d.size(); ++i) ++per_category[std::string(d.record(i).category_name)];
    std::printf("%s: %zu objects, %u views (elevation %g, azimuth %g..%g), images %ux%ux%u, masks %ux%u, voxels %u^3\n",
                file.string().c_str(), d.size(), info.view_count(), info.views.empty() ? 0.0 : info.views[0].elevation,
                info.views.empty() ? 0.0 : info.views.front().azimuth,
                info.views.empty() ? 0.0 : info.views.back().azimuth, info.image_width, info.image_height,
                info.image_channels, info.mask_width, info.mask_height, info.voxel_resolution);
    std::printf("  camera: focal %.6g, distance %.6g, depth %.6g..%.6g\n", info.camera.focal, info.camera.distance,
                info.camera.near, info.camera.far);
    for (const auto& [name, n] : per_category) std::printf("  %-14s %zu\n", name.c_str(), n);
    if (verify) {
      ptn::Progress progress("verify " + file.filename().string(), d.size(), "objects");
      for (std::size_t i = 0; i < d.size(); ++i) {
        d.verify_record(i);
        progress.update(i + 1);
      }
      progress.finish("all checksums match");
    }
  }
  return 0;
}

int run_preview(const fs::path& dataset, const fs::path& out, std::uint32_t objects, std::uint32_t views) {
  const std::vector<fs::path> files = split_files(dataset);
  const Dataset d = Dataset::open(files.front());
  write_png(out, preview_sheet(d, objects, views));
  std::printf("wrote %s: %u objects of %s\n", out.string().c_str(),
              std::min<std::uint32_t>(objects, static_cast<std::uint32_t>(d.size())), files.front().string().c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (!ptn::dist::alone("ptn-data")) return 1;
  CLI::App app{"ptn-data: makes PTN training sets (images, silhouettes, voxels) from meshes"};
  app.require_subcommand(1);

  CommonOptions shapenet_o, meshes_o, synth_o;
  fs::path root, split_file, in;
  std::vector<std::string> synsets, shapenet_categories, synth_categories_list{"chair"};
  std::string category, up = "+y", front = "-z";
  std::uint32_t count = 100;
  std::uint64_t seed = 1;

  CLI::App* shapenet = app.add_subcommand("shapenet", "convert a ShapeNetCore directory (v1 or v2 layout)");
  shapenet->add_option("--root", root, "ShapeNetCore root (holds <synset>/<model>/...)")->required();
  shapenet->add_option("--synsets", synsets, "synset ids, e.g. 03001627")->delimiter(',');
  shapenet
      ->add_option("--categories", shapenet_categories,
                   "category names, e.g. chair,table; paper13 and paper-unseen for the paper's sets")
      ->delimiter(',');
  shapenet->add_option("--split-file", split_file, "ShapeNet's official split (all.csv)");
  add_common(*shapenet, shapenet_o);

  CLI::App* meshes = app.add_subcommand("meshes", "convert a folder (or a list file) of OBJ / OFF meshes");
  meshes->add_option("--in", in, "directory (searched recursively) or text file listing meshes")->required();
  meshes->add_option("--category", category, "category of every mesh (default: each mesh's folder name)");
  meshes->add_option("--up", up, "the meshes' up axis")->capture_default_str();
  meshes->add_option("--front", front, "the axis the meshes' fronts face")->capture_default_str();
  add_common(*meshes, meshes_o);

  CLI::App* synth = app.add_subcommand("synth", "generate procedural shapes (no download needed)");
  synth
      ->add_option("--categories", synth_categories_list,
                   "categories, 'all', or the paper's sets paper13 and paper-unseen")
      ->delimiter(',')
      ->capture_default_str();
  synth->add_option("--count", count, "objects per category")->check(CLI::Range(1u, 1000000u))->capture_default_str();
  synth->add_option("--seed", seed, "random seed: the same seed gives the same bytes")->capture_default_str();
  add_common(*synth, synth_o);

  fs::path dataset, sheet;
  bool verify = false;
  std::uint32_t preview_objects = 8, preview_views = 4;
  CLI::App* info = app.add_subcommand("info", "describe a dataset");
  info->add_option("dataset", dataset, "dataset directory or .ptnd file")->required();
  info->add_flag("--verify", verify, "check every record's checksum");
  CLI::App* preview = app.add_subcommand("preview", "a contact sheet of inputs, masks and voxels");
  preview->add_option("dataset", dataset, "dataset directory or .ptnd file")->required();
  preview->add_option("--out", sheet, "PNG to write")->required();
  preview->add_option("--objects", preview_objects, "objects (rows)")
      ->check(CLI::Range(1u, 256u))
      ->capture_default_str();
  preview->add_option("--views", preview_views, "views per object")->check(CLI::Range(1u, 64u))->capture_default_str();

  if (const auto status = ptn::parse_command_line(app, argc, argv)) return *status;
  return ptn::run_reporting_errors([&]() -> int {
    if (shapenet->parsed()) {
      std::vector<std::string> select = synsets;
      const std::vector<std::string> named =
          expand_presets(shapenet_categories, synsets_of(paper_categories()), synsets_of(paper_unseen_categories()));
      select.insert(select.end(), named.begin(), named.end());
      return run_shapenet(shapenet_o, root, select, split_file);
    }
    if (meshes->parsed()) return run_meshes(meshes_o, in, category, up, front);
    if (synth->parsed()) return run_synth(synth_o, synth_categories_list, count, seed);
    if (info->parsed()) return run_info(dataset, verify);
    if (preview->parsed()) return run_preview(dataset, sheet, preview_objects, preview_views);
    return 1;
  });
}
