// Mesh to dataset record, and a whole split written on all cores: the part of
// `ptn-data` that every source (ShapeNet, a folder of meshes, procedural shapes) shares.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "trainer/data/dataset/format.h"
#include "trainer/data/dataset/writer.h"
#include "trainer/data/mesh.h"
#include "trainer/data/render/render.h"

namespace ptn::data {

struct ConvertSettings {
  DatasetInfo info;      // sizes, views, camera; categories are the split's
  RenderOptions render;  // lighting; image and mask sizes are taken from info
  float margin = 0.05f;  // normalisation: the object spans [-(1 - margin), 1 - margin]
  unsigned threads = 0;  // 0: every core
};

// One object to convert: what it is, where it came from, and how to get its mesh in
// the volume frame (axes already mapped; normalisation follows).
struct SourceObject {
  std::string category, model_id, source;
  std::function<Mesh()> mesh;
};

// Normalises the mesh, voxelises it and renders every view with the dataset's camera.
DatasetRecord convert_object(const SourceObject& object, const ConvertSettings& settings);

struct SplitReport {
  std::size_t written = 0;
  std::vector<std::string> skipped;  // "model: reason", one per object that failed
};

// Converts `objects` in parallel and writes them, in order, to the split file `path`
// (atomically: a failure leaves any earlier file as it was). Objects whose mesh cannot
// be read or converted are skipped and reported; if none succeeds it throws.
// `progress(done, skipped)` is called on the calling thread after each object.
SplitReport write_split(const std::filesystem::path& path, const std::vector<SourceObject>& objects,
                        const ConvertSettings& settings,
                        const std::function<void(std::size_t done, std::size_t skipped)>& progress = {});

}  // namespace ptn::data
