#include "trainer/infer/figure.h"

#include <string>

#include "trainer/data/render/sheet.h"
#include "trainer/data/render/voxel_mesh.h"
#include "trainer/export/binvox.h"

namespace ptn::infer {

std::vector<nn::View> figure_views() { return {{30.0, 30.0}, {120.0, 30.0}}; }

data::Image prediction_figure(const data::Image& input, std::span<const float> volume, std::uint32_t tile) {
  const data::Volume occupied = out::threshold_volume(volume, 0.5f);
  std::vector<data::Image> tiles{input};
  std::vector<std::string> labels{"input"};
  for (const nn::View& v : figure_views()) {
    tiles.push_back(data::render_volume(occupied, nn::camera_preset(), v, tile));
    labels.push_back("azimuth " + std::to_string(static_cast<int>(v.azimuth)));
  }
  return data::contact_sheet(tiles, static_cast<std::uint32_t>(tiles.size()), tile, labels);
}

}  // namespace ptn::infer
