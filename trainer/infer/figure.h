// Pictures of predictions, like the paper's figures: an input beside renders of volumes
// (thresholded at 0.5) from two views. ptn-predict draws one model's prediction, ptn-eval
// --figure the ground truth and several models' side by side (the paper's Figure 2).
#pragma once

#include <span>
#include <string>
#include <vector>

#include "nn/camera.h"
#include "trainer/data/image.h"

namespace ptn::infer {

// The views of the figures: azimuth 30 and 120 at elevation 30.
std::vector<nn::View> figure_views();

// The input (any size, shown at tile size) and the voxel surface of `volume` (N^3
// probabilities, occupied > 0.5) rendered through camera_preset() from figure_views(),
// each tile tile x tile pixels, labelled.
data::Image prediction_figure(const data::Image& input, std::span<const float> volume, std::uint32_t tile = 128);

// One object of comparison_figure: its input image, true volume and each model's prediction.
struct FigureRow {
  data::Image input;
  std::vector<float> truth;
  std::vector<std::vector<float>> predictions;  // one per model name, N^3 probabilities
};

// A row per object: the input, then the truth ("GT") and each model's prediction (labelled
// by `names`) rendered from figure_views(). InferError when a row's predictions do not
// match the names.
data::Image comparison_figure(const std::vector<FigureRow>& rows, const std::vector<std::string>& names,
                              std::uint32_t tile = 96);

}  // namespace ptn::infer
