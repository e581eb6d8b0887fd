// An image file (PNG, JPEG or BMP), as ptn-predict --image reads it: decoded, made the
// model's 64x64 RGB input, then its floats. DataError (unreadable) or InferError (unusable)
// are fine, anything else is a bug.
#include <cmath>
#include <span>

#include "fuzz_check.h"
#include "trainer/data/error.h"
#include "trainer/data/render/image_io.h"
#include "trainer/infer/error.h"
#include "trainer/infer/input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const ptn::data::Image image = ptn::data::decode_image(std::span(data, size), "fuzz.png");
    PTN_FUZZ_CHECK(image.width > 0 && image.height > 0 && (image.channels == 1 || image.channels == 3));
    PTN_FUZZ_CHECK(image.pixels.size() == std::size_t{image.width} * image.height * image.channels);
    const ptn::data::Image rgb = ptn::infer::model_input_image(image);
    for (const float v : ptn::infer::input_floats(rgb)) PTN_FUZZ_CHECK(v >= -1.0f && v <= 1.0f);
  } catch (const ptn::data::DataError&) {
  } catch (const ptn::infer::InferError&) {
  }
  return 0;
}
