// Finding input meshes: the models of a ShapeNetCore directory (v1 or v2 layout,
// detected per model) with their categories and splits, or a folder / list of meshes.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "trainer/data/rng.h"  // fnv1a64, for the hash split

namespace ptn::data {

enum class Split : std::uint8_t { Train, Val, Test };

// "train", "val" or "test": also the split's file name, <name>.ptnd.
const char* split_name(Split split);

struct SplitOptions {
  double test_share = 0.2;  // of the models, by hash of the model id
  double val_share = 0.0;   // taken before train; train gets the rest
  // ShapeNet's all.csv (id,synsetId,subSynsetId,modelId,split); when set it decides,
  // and models it does not list are skipped. ShapeNet scans only.
  std::filesystem::path split_file;
};

struct ModelEntry {
  std::string synset;          // "03001627"; empty for scan_mesh_inputs
  std::string category;        // short name: the first word of the synset name ("airplane")
  std::string model_id;        // unique within one scan
  std::filesystem::path mesh;  // the .obj / .off file
  std::string layout;          // "v2", "v1" or "mesh"
  std::string up = "+y";       // the mesh's up axis, for the pipeline to rotate by
  std::string front = "-z";    // the axis the mesh's front faces
  Split split = Split::Train;
};

struct ShapeNetCategory {
  std::string synset;  // eight digits
  std::string name;    // as in taxonomy.json: "airplane,aeroplane,plane"
};

// The paper's 13 ShapeNetCore categories (docs/dataset.md), by synset id.
const std::vector<ShapeNetCategory>& paper_categories();
// The paper's 5 out-of-category ones: bed, bookshelf, cabinet, motorbike, train.
const std::vector<ShapeNetCategory>& paper_unseen_categories();

// Parses ShapeNet's taxonomy.json: an array of {synsetId, name, children, numInstances}.
std::vector<ShapeNetCategory> read_taxonomy(const std::filesystem::path& path);

struct ShapeNetOptions {
  std::vector<std::string> select;  // synset ids or category names (any word of a name); empty: all
  SplitOptions split;
};

struct ShapeNetScan {
  std::vector<ShapeNetCategory> categories;  // the selected ones, by synset id
  std::vector<ModelEntry> models;            // by synset id, then model id
  std::vector<std::string> skipped;          // "<path>: <why>" for model folders left out
};

// Lists the models of the selected synsets under a ShapeNetCore root.
ShapeNetScan scan_shapenet(const std::filesystem::path& root, const ShapeNetOptions& options = {});

// Meshes from a directory (recursive, .obj/.off, sorted by path) or from a text file
// listing one mesh path per line (relative to the list's directory; '#' comments).
// Model id = file stem, made unique; category = the mesh's parent folder name.
std::vector<ModelEntry> scan_mesh_inputs(const std::filesystem::path& path, const SplitOptions& split = {});

// The split of a model id: bucket = fnv1a64(id) % 10000; test below test_share * 10000,
// then val below (test_share + val_share) * 10000, else train.
Split hash_split(std::string_view model_id, double test_share, double val_share);

}  // namespace ptn::data
