// ptn-predict's picture, like the paper's figures: the input beside renders of the
// predicted volume (thresholded at 0.5) from two views.
#pragma once

#include <span>
#include <vector>

#include "nn/camera.h"
#include "trainer/data/image.h"

namespace ptn::infer {

// The views of the figure: azimuth 30 and 120 at elevation 30.
std::vector<nn::View> figure_views();

// The input (any size, shown at tile size) and the voxel surface of `volume` (N^3
// probabilities, occupied > 0.5) rendered through camera_preset() from figure_views(),
// each tile tile x tile pixels, labelled.
data::Image prediction_figure(const data::Image& input, std::span<const float> volume, std::uint32_t tile = 128);

}  // namespace ptn::infer
