// NumPy .npy files (format 1.0) for predicted volumes, so that Python tools read them with
// np.load. The reader validates everything: it is meant to survive fuzzing.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace ptn::out {

// An array read from a .npy file, C order, converted to float.
struct NpyArray {
  std::vector<std::size_t> shape;  // empty for a scalar
  std::vector<float> values;       // product of shape entries, last axis fastest
};

// The bytes of a version 1.0 .npy file holding values ('<f4', C order) with this shape;
// ExportError if the shape's product is not values.size() or the shape has over 32 axes.
std::vector<std::uint8_t> encode_npy(std::span<const float> values, std::span<const std::size_t> shape);

// Writes encode_npy(values, shape) to path; errors name the path.
void write_npy(const std::filesystem::path& path, std::span<const float> values, std::span<const std::size_t> shape);

// Parses .npy bytes (versions 1.0, 2.0, 3.0; descr '<f4', '<f8', '|u1' or '|b1'; C order only);
// `name` is the file the errors name. Never reads past `bytes`; allocates at most its size.
NpyArray decode_npy(std::span<const std::uint8_t> bytes, const std::string& name);

// Reads a .npy file of at most 1 GiB with decode_npy.
NpyArray read_npy(const std::filesystem::path& path);

}  // namespace ptn::out
