// Input images for the model from outside the dataset: any size or channel count becomes
// a 64x64 RGB image like the dataset's renders, then the model's [3, 64, 64] floats.
#pragma once

#include <vector>

#include "trainer/data/image.h"

namespace ptn::infer {

// RGB at 64x64: grey and alpha are made RGB on white; an image of another size has its
// content centred and scaled onto white (fit_square); a 64x64 one is kept as it is.
data::Image model_input_image(const data::Image& image);

// The model's input for a 64x64 RGB image: planar [3, 64, 64], value / 255 * 2 - 1.
std::vector<float> input_floats(const data::Image& rgb64);

}  // namespace ptn::infer
