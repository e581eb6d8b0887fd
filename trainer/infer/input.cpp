#include "trainer/infer/input.h"

#include "nn/ptn_model.h"
#include "trainer/data/render/image_ops.h"
#include "trainer/infer/error.h"

namespace ptn::infer {

data::Image model_input_image(const data::Image& image) {
  if (image.width == 0 || image.height == 0) throw InferError("input image is empty");
  const data::Image rgb = data::to_rgb(image);
  if (rgb.width == nn::kImageSize && rgb.height == nn::kImageSize) return rgb;
  return data::fit_square(rgb, nn::kImageSize);
}

std::vector<float> input_floats(const data::Image& rgb64) {
  if (rgb64.width != nn::kImageSize || rgb64.height != nn::kImageSize || rgb64.channels != 3)
    throw InferError("input_floats: the image must be 64x64 RGB");
  const std::size_t plane = std::size_t{nn::kImageSize} * nn::kImageSize;
  std::vector<float> out(3 * plane);
  for (std::size_t i = 0; i < plane; ++i)
    for (std::size_t c = 0; c < 3; ++c)  // same scaling as run::fill_images: x / 255 * 2 - 1
      out[c * plane + i] = static_cast<float>(rgb64.pixels[i * 3 + c]) / 255.0f * 2.0f - 1.0f;
  return out;
}

}  // namespace ptn::infer
