// An 8-bit image, row 0 at the top, channels interleaved (1 = grey/mask, 3 = RGB).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace ptn::data {

struct Image {
  std::uint32_t width = 0, height = 0, channels = 0;
  std::vector<std::uint8_t> pixels;  // (row * width + column) * channels + channel

  Image() = default;
  Image(std::uint32_t w, std::uint32_t h, std::uint32_t c, std::uint8_t fill = 0)
      : width(w), height(h), channels(c), pixels(std::size_t{w} * h * c, fill) {}

  std::uint8_t* at(std::uint32_t row, std::uint32_t column) {
    return pixels.data() + (std::size_t{row} * width + column) * channels;
  }
  const std::uint8_t* at(std::uint32_t row, std::uint32_t column) const {
    return pixels.data() + (std::size_t{row} * width + column) * channels;
  }
};

}  // namespace ptn::data
