#include "trainer/data/render/image_io.h"

#include <stb_image.h>
#include <stb_image_write.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cstring>
#include <fstream>
#include <initializer_list>
#include <memory>
#include <vector>

#include "trainer/data/error.h"
#include "trainer/data/render/stb_guard.h"

namespace ptn::data {
namespace {

constexpr int kMaxSide = 16384;
constexpr std::uintmax_t kMaxFileBytes = std::uintmax_t{1} << 30;

std::string stb_reason() {
  const char* r = stbi_failure_reason();
  return r ? r : "unknown error";
}

[[noreturn]] void unreadable(const std::string& name, const std::string& reason) {
  throw DataError(name + ": not a readable image (" + reason + ")");
}

// The most pixels a file of each format can hold per byte, with room to spare: PNG's deflate
// expands at most about 1032 times, at 8 pixels a byte for 1-bit images; a JPEG codes at least
// one bit per 8x8 block; stb reads BMP of 4 bits a pixel or more. A header claiming more is a
// few hundred bytes asking the decoder to fill gigabytes for seconds (found by
// tests/fuzz/image_fuzz.cpp: a 337-byte BMP of 8965x9476 took 5 s and 1 GB).
std::uint64_t max_pixels_per_byte(std::uint8_t first_byte) {
  return first_byte == 0x89 ? 16384 : first_byte == 0xff ? 1024 : 8;
}

// stb_image reads more formats than we trust; TGA, for one, has no signature, so any
// bytes might "decode". Accept only formats that announce themselves.
bool known_signature(std::span<const std::uint8_t> b) {
  auto starts = [&](std::initializer_list<std::uint8_t> sig) {
    return b.size() >= sig.size() && std::equal(sig.begin(), sig.end(), b.begin());
  };
  return starts({0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'}) || starts({0xff, 0xd8, 0xff}) || starts({'B', 'M'});
}

}  // namespace

void write_png(const std::filesystem::path& path, const Image& image) {
  if (image.width == 0 || image.height == 0 || image.channels < 1 || image.channels > 4 || image.width > kMaxSide ||
      image.height > kMaxSide || image.pixels.size() != std::size_t{image.width} * image.height * image.channels)
    throw DataError(path.string() + ": cannot write PNG (invalid image " + std::to_string(image.width) + "x" +
                    std::to_string(image.height) + "x" + std::to_string(image.channels) + ")");
  errno = 0;
  const int ok = stbi_write_png(path.c_str(), static_cast<int>(image.width), static_cast<int>(image.height),
                                static_cast<int>(image.channels), image.pixels.data(),
                                static_cast<int>(image.width * image.channels));
  if (!ok) {
    const int err = errno;
    std::error_code ec;
    const auto parent = path.parent_path();
    std::string reason = err != 0 ? std::strerror(err) : "write failed";
    if (!parent.empty() && !std::filesystem::is_directory(parent, ec)) reason = "no such directory";
    throw DataError(path.string() + ": cannot write PNG (" + reason + ")");
  }
}

Image read_image(const std::filesystem::path& path) {
  const std::string name = path.string();
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) unreadable(name, "is a directory");
  if (!std::filesystem::exists(path, ec)) unreadable(name, "no such file");
  // Not a FIFO or device: opening one could block or never end.
  if (!std::filesystem::is_regular_file(path, ec)) unreadable(name, "not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in) unreadable(name, "cannot open file");
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) unreadable(name, "cannot read file");
  if (static_cast<std::uintmax_t>(size) > kMaxFileBytes) unreadable(name, "file larger than 1 GiB");
  in.seekg(0, std::ios::beg);
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(size));
  if (!bytes.empty() && !in.read(reinterpret_cast<char*>(bytes.data()), size)) unreadable(name, "cannot read file");
  return decode_image(bytes, name);
}

Image decode_image(std::span<const std::uint8_t> bytes, const std::string& name) {
  if (bytes.empty()) unreadable(name, "empty");
  if (bytes.size() > static_cast<std::size_t>(INT_MAX)) unreadable(name, "larger than 2 GiB");
  if (!known_signature(bytes)) unreadable(name, "not PNG, JPEG or BMP");
  // What stb_image would mishandle (stb_guard.h).
  const std::string problem = bytes[0] == 0x89   ? png_chunk_problem(bytes)
                              : bytes[0] == 0xff ? jpeg_huffman_problem(bytes)
                                                 : std::string();
  if (!problem.empty()) unreadable(name, problem);
  std::vector<std::uint8_t> cleaned;  // without empty IDAT chunks, where it has any
  if (bytes[0] == 0x89) cleaned = png_without_empty_idat(bytes);
  if (!cleaned.empty()) bytes = cleaned;
  const int len = static_cast<int>(bytes.size());
  int w = 0, h = 0, channels = 0;
  // The header alone first, so that no huge image is ever allocated.
  if (!stbi_info_from_memory(bytes.data(), len, &w, &h, &channels)) unreadable(name, stb_reason());
  if (w <= 0 || h <= 0 || w > kMaxSide || h > kMaxSide)
    unreadable(name, std::to_string(w) + "x" + std::to_string(h) + " is not within 16384x16384");
  if (channels < 1 || channels > 4) unreadable(name, std::to_string(channels) + " channels");
  if (std::uint64_t(w) * std::uint64_t(h) > max_pixels_per_byte(bytes[0]) * bytes.size()) {
    std::string reason = std::to_string(w);  // appended piece by piece: GCC 12 -Wrestrict
    reason.append("x").append(std::to_string(h)).append(" is more than a ").append(std::to_string(bytes.size()));
    reason.append("-byte file of its format can hold (truncated?)");
    unreadable(name, reason);
  }
  int dw = 0, dh = 0, dc = 0;
  std::unique_ptr<stbi_uc, void (*)(void*)> data(stbi_load_from_memory(bytes.data(), len, &dw, &dh, &dc, 0),
                                                 stbi_image_free);
  if (!data) unreadable(name, stb_reason());
  if (dw != w || dh != h || dc != channels) unreadable(name, "header and data disagree");

  const bool grey = channels <= 2, alpha = channels == 2 || channels == 4;
  Image image(static_cast<std::uint32_t>(w), static_cast<std::uint32_t>(h), grey ? 1 : 3);
  const std::size_t count = std::size_t(w) * std::size_t(h);
  const std::uint32_t out_channels = image.channels;
  for (std::size_t i = 0; i < count; ++i) {
    const stbi_uc* src = data.get() + i * static_cast<std::size_t>(channels);
    std::uint8_t* dst = image.pixels.data() + i * out_channels;
    const std::uint32_t a = alpha ? src[channels - 1] : 255;
    for (std::uint32_t c = 0; c < out_channels; ++c)  // over white: v a + 255 (1 - a), rounded
      dst[c] = static_cast<std::uint8_t>((src[c] * a + 255 * (255 - a) + 127) / 255);
  }
  return image;
}

}  // namespace ptn::data
