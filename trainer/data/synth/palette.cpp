#include "trainer/data/synth/palette.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <initializer_list>

namespace ptn::data {
namespace {

float to_linear(float c) {
  c = std::clamp(c, 0.0f, 1.0f);
  return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

// One of the sRGB triples (as 0..255), brightness jittered by up to +-`jitter`.
Color choose(Rng& rng, std::initializer_list<std::array<int, 3>> options, float jitter = 0.08f) {
  const auto& c = *(options.begin() + rng.below(static_cast<std::uint32_t>(options.size())));
  const float f = 1.0f + static_cast<float>(rng.uniform(-jitter, jitter));
  return srgb(c[0] * f / 255.0f, c[1] * f / 255.0f, c[2] * f / 255.0f);
}

}  // namespace

Color srgb(float r, float g, float b) { return {to_linear(r), to_linear(g), to_linear(b)}; }

Color tint(const Color& c, float factor) { return (c * factor).cwiseMax(0.0f).cwiseMin(1.0f); }

Color wood(Rng& rng) {
  return choose(rng, {{222, 184, 135},
                      {205, 160, 105},
                      {181, 128, 76},
                      {150, 96, 54},
                      {120, 72, 40},
                      {92, 56, 34},
                      {70, 42, 26},
                      {196, 170, 130}});
}

Color metal(Rng& rng) {
  return choose(rng, {{200, 202, 206}, {170, 172, 176}, {130, 132, 138}, {60, 60, 64}, {35, 35, 38}, {181, 150, 90}});
}

Color fabric(Rng& rng) {
  return choose(rng, {{120, 120, 125},
                      {80, 82, 90},
                      {190, 180, 160},
                      {60, 75, 110},
                      {140, 50, 45},
                      {70, 100, 75},
                      {180, 140, 60},
                      {150, 110, 90},
                      {95, 60, 90},
                      {40, 40, 45},
                      {200, 200, 195}});
}

Color leather(Rng& rng) {
  return choose(rng, {{30, 28, 28}, {95, 55, 35}, {150, 95, 55}, {220, 205, 180}, {110, 30, 30}});
}

Color plastic(Rng& rng) {
  return choose(rng, {{235, 235, 232},
                      {160, 160, 165},
                      {90, 90, 95},
                      {30, 30, 32},
                      {200, 40, 40},
                      {40, 90, 180},
                      {240, 190, 40},
                      {60, 150, 90}});
}

Color paint(Rng& rng) {
  return choose(rng, {{200, 30, 30},
                      {30, 60, 150},
                      {235, 235, 235},
                      {25, 25, 28},
                      {175, 178, 182},
                      {230, 190, 30},
                      {40, 110, 60},
                      {120, 130, 140},
                      {150, 20, 40},
                      {60, 140, 200}});
}

Color dark_grey(Rng& rng) { return choose(rng, {{28, 28, 30}, {40, 40, 42}, {55, 55, 58}}, 0.05f); }

Color pale(Rng& rng) {
  return choose(rng, {{245, 243, 238}, {235, 228, 212}, {225, 230, 235}, {240, 235, 225}}, 0.03f);
}

Color bright(Rng& rng) {
  return choose(rng,
                {{190, 40, 40},
                 {40, 80, 160},
                 {230, 180, 40},
                 {50, 130, 70},
                 {230, 120, 40},
                 {120, 60, 140},
                 {220, 220, 210},
                 {30, 30, 30},
                 {140, 100, 60},
                 {60, 160, 170}},
                0.15f);
}

Color glass() { return srgb(0.22f, 0.27f, 0.32f); }

Color screen() { return srgb(0.06f, 0.065f, 0.08f); }

}  // namespace ptn::data
