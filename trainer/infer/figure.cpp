#include "trainer/infer/figure.h"

#include <string>

#include "trainer/data/render/sheet.h"
#include "trainer/data/render/voxel_mesh.h"
#include "trainer/export/binvox.h"
#include "trainer/infer/error.h"

namespace ptn::infer {
namespace {

// Renders of `volume` from each figure view, appended to tiles, labelled "<what> <azimuth>".
void add_renders(std::span<const float> volume, const std::string& what, std::uint32_t tile,
                 std::vector<data::Image>& tiles, std::vector<std::string>& labels) {
  const data::Volume occupied = out::threshold_volume(volume, 0.5f);
  for (const nn::View& v : figure_views()) {
    tiles.push_back(data::render_volume(occupied, nn::camera_preset(), v, tile));
    labels.push_back(what + std::to_string(static_cast<int>(v.azimuth)));
  }
}

}  // namespace

std::vector<nn::View> figure_views() { return {{30.0, 30.0}, {120.0, 30.0}}; }

data::Image prediction_figure(const data::Image& input, std::span<const float> volume, std::uint32_t tile) {
  std::vector<data::Image> tiles{input};
  std::vector<std::string> labels{"input"};
  add_renders(volume, "azimuth ", tile, tiles, labels);
  return data::contact_sheet(tiles, static_cast<std::uint32_t>(tiles.size()), tile, labels);
}

data::Image comparison_figure(const std::vector<FigureRow>& rows, const std::vector<std::string>& names,
                              std::uint32_t tile) {
  if (rows.empty()) throw InferError("comparison figure: no objects");
  std::vector<data::Image> tiles;
  std::vector<std::string> labels;
  for (const FigureRow& row : rows) {
    if (row.predictions.size() != names.size())
      throw InferError("comparison figure: " + std::to_string(row.predictions.size()) + " predictions for " +
                       std::to_string(names.size()) + " models");
    tiles.push_back(row.input);
    labels.push_back("input");
    add_renders(row.truth, "GT ", tile, tiles, labels);
    for (std::size_t m = 0; m < names.size(); ++m) add_renders(row.predictions[m], names[m] + " ", tile, tiles, labels);
  }
  const auto columns = static_cast<std::uint32_t>(tiles.size() / rows.size());
  return data::contact_sheet(tiles, columns, tile, labels);
}

}  // namespace ptn::infer
