// binvox files (Patrick Min's voxel format, as ShapeNet ships it) for predicted volumes.
//
// Axes (docs/camera.md): binvox x is slowest, then z, then y fastest; our d is binvox z,
// h is y, and w is N - 1 - x. The header's translate and scale are chosen so that binvox
// voxel centres, in the file's world frame (X, Y, Z) = (-p2, p1, p0) (ShapeNetCore v2's),
// fall on our voxel centres p = 2 i / (N - 1) - 1: scale = 2 N / (N - 1), translate = -N / (N - 1).
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "trainer/data/volume.h"

namespace ptn::out {

// A binvox file read back: the volume in our frame, and the header's placement.
struct BinvoxFile {
  data::Volume volume;
  std::array<double, 3> translate{};
  double scale = 1;
};

// Occupancy of a predicted volume of N^3 values (N from the size, at least 2): voxel > threshold.
data::Volume threshold_volume(std::span<const float> values, float threshold = 0.5f);

// The bytes of a binvox file (version 1, run-length coded) holding `volume` (N >= 2).
std::vector<std::uint8_t> encode_binvox(const data::Volume& volume);

// Writes threshold_volume(values, threshold) as a binvox file; errors name the path.
void write_binvox(const std::filesystem::path& path, std::span<const float> values, float threshold = 0.5f);

// Parses binvox bytes (cubic, N at most 512, values 0 or 1); `name` is the file the errors name.
// Never reads past `bytes`; refuses a header whose volume the data is too short to fill
// before allocating it, so memory stays within 128 times the input size.
BinvoxFile decode_binvox(std::span<const std::uint8_t> bytes, const std::string& name);

// Reads a binvox file (at most 256 MiB) with decode_binvox.
BinvoxFile read_binvox(const std::filesystem::path& path);

}  // namespace ptn::out
