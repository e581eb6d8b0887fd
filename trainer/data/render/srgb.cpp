#include "trainer/data/render/srgb.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace ptn::data {
namespace {

double decode(double s) { return s <= 0.04045 ? s / 12.92 : std::pow((s + 0.055) / 1.055, 2.4); }

struct Tables {
  std::array<float, 256> linear{};     // code -> linear
  std::array<float, 255> threshold{};  // linear value where code k turns into k + 1
  Tables() {
    for (int k = 0; k < 256; ++k) linear[k] = static_cast<float>(decode(k / 255.0));
    // sRGB is monotonic, so rounding the encoded value is a search among midpoints.
    for (int k = 0; k < 255; ++k) threshold[k] = static_cast<float>(decode((k + 0.5) / 255.0));
  }
};

const Tables& tables() {
  static const Tables t;
  return t;
}

}  // namespace

std::uint8_t linear_to_srgb8(float v) {
  if (!(v > 0.0f)) return 0;
  const auto& t = tables().threshold;
  return static_cast<std::uint8_t>(std::upper_bound(t.begin(), t.end(), v) - t.begin());
}

float srgb8_to_linear(std::uint8_t code) { return tables().linear[code]; }

}  // namespace ptn::data
