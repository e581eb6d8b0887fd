// An occupancy volume [D, H, W] in the frame of docs/camera.md (h up), one byte per voxel.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace ptn::data {

struct Volume {
  std::uint32_t size = 0;            // N: the volume is N x N x N
  std::vector<std::uint8_t> voxels;  // 0 or 1, index (d * N + h) * N + w

  Volume() = default;
  explicit Volume(std::uint32_t n) : size(n), voxels(std::size_t{n} * n * n, 0) {}

  std::size_t index(std::uint32_t d, std::uint32_t h, std::uint32_t w) const {
    return (std::size_t{d} * size + h) * size + w;
  }
  std::uint8_t& at(std::uint32_t d, std::uint32_t h, std::uint32_t w) { return voxels[index(d, h, w)]; }
  std::uint8_t at(std::uint32_t d, std::uint32_t h, std::uint32_t w) const { return voxels[index(d, h, w)]; }
  std::size_t occupied() const {
    std::size_t n = 0;
    for (auto v : voxels) n += v != 0;
    return n;
  }
};

}  // namespace ptn::data
