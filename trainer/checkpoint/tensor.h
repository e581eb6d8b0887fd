// What a checkpoint holds: named tensors (raw little-endian bytes with a dtype and a shape)
// and string metadata, as in a safetensors file.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace ptn::ckpt {

// One tensor as stored: the bytes are kept raw, so any dtype round-trips bit for bit.
struct TensorData {
  std::string dtype;                 // a safetensors dtype, e.g. "F32"
  std::vector<std::uint64_t> shape;  // row-major, outermost first; [] is a scalar
  std::vector<std::uint8_t> bytes;   // little-endian elements

  // An F32 tensor holding `values` bit for bit (NaN payloads included); throws when the
  // shape's element count is not values.size().
  static TensorData from_f32(std::span<const float> values, std::vector<std::uint64_t> shape);
  // A U64 tensor holding `values`; throws when the shape's element count is not values.size().
  static TensorData from_u64(std::span<const std::uint64_t> values, std::vector<std::uint64_t> shape);

  // The elements of an F32 tensor, bit for bit; throws on another dtype or a byte count that
  // does not match the shape.
  std::vector<float> to_f32() const;
  // The elements of a U64 tensor; throws on another dtype or a mismatched byte count.
  std::vector<std::uint64_t> to_u64() const;
};

// The product of the dimensions, or nullopt when it overflows 64 bits (multiplied left to
// right, as the reference reader does, so both reject the same shapes).
std::optional<std::uint64_t> element_count(std::span<const std::uint64_t> shape);

// Throws unless the dtype is known and the byte count is element count x element size;
// `what` (e.g. "file: tensor 'w'") starts the message.
void check_tensor(const TensorData& t, const std::string& what);

// A whole file's contents; std::map keeps names sorted, so writing is deterministic.
struct Checkpoint {
  std::map<std::string, TensorData> tensors;
  std::map<std::string, std::string> metadata;

  // The tensor called `name`; throws when there is none.
  const TensorData& tensor(const std::string& name) const;
  // Tensor `name` as floats; throws when absent or not F32.
  std::vector<float> f32(const std::string& name) const;
  // Tensor `name` as floats, which must have exactly `shape` (a model's parameter on resume).
  std::vector<float> f32(const std::string& name, std::span<const std::uint64_t> shape) const;
  // Tensor `name` as u64; throws when absent or not U64.
  std::vector<std::uint64_t> u64(const std::string& name) const;
  // Metadata value `key`; throws when absent.
  const std::string& meta(const std::string& key) const;
};

}  // namespace ptn::ckpt
