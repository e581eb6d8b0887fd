// Image files: PNG out, PNG / JPEG / BMP in (stb). Errors name the file.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

#include "trainer/data/image.h"

namespace ptn::data {

// Writes an image (1 to 4 channels) as PNG; DataError naming the path if it cannot.
void write_png(const std::filesystem::path& path, const Image& image);

// Reads a PNG, JPEG or BMP file as grey (1 channel) or RGB (3); alpha is composited on white.
Image read_image(const std::filesystem::path& path);

// Decodes image bytes like read_image; `name` is the file name the errors give.
Image decode_image(std::span<const std::uint8_t> bytes, const std::string& name);

}  // namespace ptn::data
