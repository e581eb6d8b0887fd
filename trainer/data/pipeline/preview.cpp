#include "trainer/data/pipeline/preview.h"

#include <algorithm>
#include <cstring>

#include "trainer/data/render/sheet.h"
#include "trainer/data/render/voxel_mesh.h"

namespace ptn::data {
namespace {

Image view_image(const RecordView& r, std::uint32_t k) {
  Image im(r.image_width, r.image_height, r.image_channels);
  const auto bytes = r.image(k);
  std::memcpy(im.pixels.data(), bytes.data(), bytes.size());
  return im;
}

Image view_mask(const RecordView& r, std::uint32_t k) {
  Image im(r.mask_width, r.mask_height, 1);
  const auto bytes = r.mask(k);
  std::memcpy(im.pixels.data(), bytes.data(), bytes.size());
  return im;
}

}  // namespace

Image preview_sheet(const Dataset& dataset, std::uint32_t objects, std::uint32_t views) {
  const DatasetInfo& info = dataset.info();
  const auto n = static_cast<std::uint32_t>(std::min<std::size_t>(objects, dataset.size()));
  views = std::min(views, info.view_count());
  const std::uint32_t tile = std::max(64u, info.image_width);
  std::vector<Image> tiles;
  std::vector<std::string> labels;
  for (std::uint32_t row = 0; row < n; ++row) {
    const RecordView r = dataset.record(static_cast<std::size_t>(row) * dataset.size() / std::max(1u, n));
    const Volume volume = unpack_volume(r);
    std::vector<std::uint32_t> ks;
    for (std::uint32_t v = 0; v < views; ++v) ks.push_back(v * info.view_count() / views);
    // Under each tile: what it is; the row's first tile also names the object.
    for (std::uint32_t k : ks) {
      tiles.push_back(view_image(r, k));
      labels.push_back((k == ks.front() ? std::string(r.category_name) + " " : std::string()) + "az " +
                       std::to_string(static_cast<int>(info.views[k].azimuth)));
    }
    for (std::uint32_t k : ks) {
      tiles.push_back(view_mask(r, k));
      labels.push_back("mask");
    }
    for (std::uint32_t k : ks) {
      tiles.push_back(render_volume(volume, info.camera, info.views[k], tile));
      labels.push_back("voxels");
    }
  }
  return contact_sheet(tiles, 3 * views, tile, labels);
}

}  // namespace ptn::data
