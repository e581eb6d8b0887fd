#include "trainer/data/pipeline/convert.h"

#include <algorithm>
#include <thread>

#include "trainer/data/error.h"
#include "trainer/data/mesh/normalize.h"
#include "trainer/data/mesh/voxelize.h"
#include "trainer/data/pipeline/ordered_parallel.h"

namespace ptn::data {

DatasetRecord convert_object(const SourceObject& object, const ConvertSettings& settings) {
  Mesh mesh = object.mesh();
  normalize_mesh(mesh, settings.margin);
  const DatasetInfo& info = settings.info;
  if (info.image_width != info.image_height || info.mask_width != info.mask_height)
    throw DataError("ptn-data renders square images and masks only");
  RenderOptions render = settings.render;
  render.image_size = info.image_width;
  render.mask_size = info.mask_width;

  DatasetRecord record;
  record.category = object.category;
  record.model_id = object.model_id;
  record.source = object.source;
  record.volume = voxelize(mesh, info.voxel_resolution);
  record.images.reserve(info.views.size());
  record.masks.reserve(info.views.size());
  for (const nn::View& view : info.views) {
    RenderedView rendered = render_view(mesh, info.camera, view, render);
    record.images.push_back(std::move(rendered.rgb));
    record.masks.push_back(std::move(rendered.mask));
  }
  return record;
}

SplitReport write_split(const std::filesystem::path& path, const std::vector<SourceObject>& objects,
                        const ConvertSettings& settings,
                        const std::function<void(std::size_t done, std::size_t skipped)>& progress) {
  DatasetInfo info = settings.info;
  info.categories.clear();
  for (const SourceObject& o : objects)
    if (std::find(info.categories.begin(), info.categories.end(), o.category) == info.categories.end())
      info.categories.push_back(o.category);
  std::sort(info.categories.begin(), info.categories.end());

  DatasetWriter writer;
  writer.open(path, info);
  SplitReport report;
  const unsigned threads = settings.threads ? settings.threads : std::max(1u, std::thread::hardware_concurrency());
  ordered_parallel<DatasetRecord>(
      objects.size(), threads, 2 * threads, [&](std::size_t i) { return convert_object(objects[i], settings); },
      [&](std::size_t i, Produced<DatasetRecord>& r) {
        if (r.value) {
          writer.add(*r.value);
          ++report.written;
        } else {
          report.skipped.push_back(objects[i].model_id + ": " + r.error);
        }
        if (progress) progress(i + 1, report.skipped.size());
      });
  if (report.written == 0 && !objects.empty())
    throw DataError(path.string() + ": no object could be converted; the first failure was " + report.skipped.front());
  writer.finish();
  return report;
}

}  // namespace ptn::data
