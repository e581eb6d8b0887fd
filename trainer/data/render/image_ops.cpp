#include "trainer/data/render/image_ops.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "trainer/data/error.h"

namespace ptn::data {
namespace {

constexpr std::uint32_t kMaxSide = 16384;
constexpr std::uint8_t kContent = 245;  // a channel below this is not background white

void check_image(const Image& image, const char* what) {
  if (image.width == 0 || image.height == 0 || image.channels < 1 || image.channels > 4 || image.width > kMaxSide ||
      image.height > kMaxSide || image.pixels.size() != std::size_t{image.width} * image.height * image.channels)
    throw DataError(std::string(what) + ": invalid image " + std::to_string(image.width) + "x" +
                    std::to_string(image.height) + "x" + std::to_string(image.channels));
}

// Input taps of each output index along one axis.
struct Taps {
  std::vector<std::uint32_t> begin;  // taps of output o: [begin[o], begin[o + 1])
  std::vector<std::uint32_t> index;
  std::vector<float> weight;
};

Taps taps(std::uint32_t in, std::uint32_t out) {
  Taps t;
  t.begin.push_back(0);
  auto add = [&](std::uint32_t i, double w) {
    if (w <= 0) return;
    t.index.push_back(i);
    t.weight.push_back(static_cast<float>(w));
  };
  const double scale = static_cast<double>(in) / out;
  for (std::uint32_t o = 0; o < out; ++o) {
    if (out < in) {  // area average over the output pixel's footprint
      const double lo = o * scale, hi = (o + 1) * scale;
      const auto first = static_cast<std::uint32_t>(lo);
      const auto last = std::min(in, static_cast<std::uint32_t>(std::ceil(hi)));
      for (std::uint32_t i = first; i < last; ++i) add(i, (std::min(hi, i + 1.0) - std::max(lo, double(i))) / scale);
    } else {  // bilinear between the two nearest input centres
      const double src = std::clamp((o + 0.5) * scale - 0.5, 0.0, in - 1.0);
      const auto i0 = static_cast<std::uint32_t>(src);
      const double frac = src - i0;
      add(i0, 1.0 - frac);
      if (i0 + 1 < in) add(i0 + 1, frac);
    }
    t.begin.push_back(static_cast<std::uint32_t>(t.index.size()));
  }
  return t;
}

std::uint8_t to_byte(float v) { return static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 255L)); }

}  // namespace

Image resize_image(const Image& image, std::uint32_t width, std::uint32_t height) {
  check_image(image, "resize_image");
  if (width == 0 || height == 0 || width > kMaxSide || height > kMaxSide)
    throw DataError("resize_image: target " + std::to_string(width) + "x" + std::to_string(height) +
                    " is not within 1 .. 16384");
  const std::uint32_t c = image.channels;
  const Taps tx = taps(image.width, width), ty = taps(image.height, height);
  // Rows first (input height x output width), then columns.
  std::vector<float> rows(std::size_t{image.height} * width * c, 0.0f);
  for (std::uint32_t r = 0; r < image.height; ++r)
    for (std::uint32_t o = 0; o < width; ++o) {
      float* dst = rows.data() + (std::size_t{r} * width + o) * c;
      for (std::uint32_t k = tx.begin[o]; k < tx.begin[o + 1]; ++k) {
        const std::uint8_t* src = image.at(r, tx.index[k]);
        for (std::uint32_t ch = 0; ch < c; ++ch) dst[ch] += tx.weight[k] * src[ch];
      }
    }
  Image out(width, height, c);
  std::vector<float> acc(c);
  for (std::uint32_t o = 0; o < height; ++o)
    for (std::uint32_t col = 0; col < width; ++col) {
      std::fill(acc.begin(), acc.end(), 0.0f);
      for (std::uint32_t k = ty.begin[o]; k < ty.begin[o + 1]; ++k) {
        const float* src = rows.data() + (std::size_t{ty.index[k]} * width + col) * c;
        for (std::uint32_t ch = 0; ch < c; ++ch) acc[ch] += ty.weight[k] * src[ch];
      }
      for (std::uint32_t ch = 0; ch < c; ++ch) out.at(o, col)[ch] = to_byte(acc[ch]);
    }
  return out;
}

Image to_rgb(const Image& image) {
  check_image(image, "to_rgb");
  Image out(image.width, image.height, 3);
  const std::size_t count = std::size_t{image.width} * image.height;
  const std::uint32_t c = image.channels;
  for (std::size_t i = 0; i < count; ++i) {
    const std::uint8_t* src = image.pixels.data() + i * c;
    std::uint8_t* dst = out.pixels.data() + i * 3;
    const bool alpha = c == 2 || c == 4;
    const std::uint32_t a = alpha ? src[c - 1] : 255;
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t v = c <= 2 ? src[0] : src[k];
      dst[k] = static_cast<std::uint8_t>((v * a + 255 * (255 - a) + 127) / 255);  // over white
    }
  }
  return out;
}

Image fit_square(const Image& image, std::uint32_t size, double fill) {
  if (size == 0 || size > kMaxSide)
    throw DataError("fit_square: size " + std::to_string(size) + " is not in 1 .. 16384");
  if (!(fill > 0 && fill <= 1)) throw DataError("fit_square: fill must be in (0, 1]");
  const Image rgb = to_rgb(image);
  std::uint32_t r0 = rgb.height, r1 = 0, c0 = rgb.width, c1 = 0;  // content box, inclusive
  for (std::uint32_t r = 0; r < rgb.height; ++r)
    for (std::uint32_t c = 0; c < rgb.width; ++c) {
      const std::uint8_t* p = rgb.at(r, c);
      if (std::min({p[0], p[1], p[2]}) >= kContent) continue;
      r0 = std::min(r0, r), r1 = std::max(r1, r), c0 = std::min(c0, c), c1 = std::max(c1, c);
    }
  Image out(size, size, 3, 255);
  if (r0 > r1) return out;  // nothing but white
  const std::uint32_t bw = c1 - c0 + 1, bh = r1 - r0 + 1;
  Image crop(bw, bh, 3);
  for (std::uint32_t r = 0; r < bh; ++r) std::copy_n(rgb.at(r0 + r, c0), std::size_t{bw} * 3, crop.at(r, 0));
  const double scale = fill * size / std::max(bw, bh);
  const auto w = static_cast<std::uint32_t>(std::clamp(std::lround(bw * scale), 1L, long(size)));
  const auto h = static_cast<std::uint32_t>(std::clamp(std::lround(bh * scale), 1L, long(size)));
  const Image scaled = resize_image(crop, w, h);
  const std::uint32_t left = (size - w) / 2, top = (size - h) / 2;
  for (std::uint32_t r = 0; r < h; ++r) std::copy_n(scaled.at(r, 0), std::size_t{w} * 3, out.at(top + r, left));
  return out;
}

}  // namespace ptn::data
