#include "trainer/checkpoint/tensor.h"

#include <algorithm>
#include <bit>

#include "trainer/checkpoint/dtype.h"
#include "trainer/checkpoint/error.h"
#include "trainer/checkpoint/text.h"

namespace ptn::ckpt {
namespace {

// Stores and loads go through integers so that the bytes are little-endian on any host and
// no float ever passes through an arithmetic register (which could quiet a signalling NaN).
void store_le(std::uint8_t* p, std::uint64_t v, int n) {
  for (int i = 0; i < n; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
std::uint64_t load_le(const std::uint8_t* p, int n) {
  std::uint64_t v = 0;
  for (int i = n - 1; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

void check_count(std::size_t values, const std::vector<std::uint64_t>& shape, const char* kind) {
  const auto n = element_count(shape);
  if (!n || *n != values)
    throw CheckpointError(std::string(kind) + " tensor: shape " + shape_text(shape) + " does not hold " +
                          std::to_string(values) + " values");
}

void check_read(const TensorData& t, const char* dtype, std::size_t size) {
  if (t.dtype != dtype) throw CheckpointError("tensor is " + quote_name(t.dtype) + ", expected " + dtype);
  const auto n = element_count(t.shape);
  if (!n || *n > t.bytes.size() / size || *n * size != t.bytes.size())
    throw CheckpointError(std::string(dtype) + " tensor of shape " + shape_text(t.shape) + " has " +
                          std::to_string(t.bytes.size()) + " bytes");
}

}  // namespace

std::optional<std::uint64_t> element_count(std::span<const std::uint64_t> shape) {
  std::uint64_t n = 1;
  for (const std::uint64_t d : shape) {
    if (d != 0 && n > UINT64_MAX / d) return std::nullopt;
    n *= d;
  }
  return n;
}

void check_tensor(const TensorData& t, const std::string& what) {
  const DtypeInfo* d = find_dtype(t.dtype);
  if (d == nullptr)
    throw CheckpointError(what + ": unknown dtype " + quote_name(t.dtype) + " (known: " + known_dtypes() + ")");
  const auto n = element_count(t.shape);
  if (!n || *n > UINT64_MAX / d->size)
    throw CheckpointError(what + ": shape " + shape_text(t.shape) + " overflows 64 bits");
  if (*n * d->size != t.bytes.size())
    throw CheckpointError(what + ": shape " + shape_text(t.shape) + " of " + t.dtype + " needs " +
                          std::to_string(*n * d->size) + " bytes, the tensor has " + std::to_string(t.bytes.size()));
}

TensorData TensorData::from_f32(std::span<const float> values, std::vector<std::uint64_t> shape) {
  check_count(values.size(), shape, "F32");
  TensorData t{"F32", std::move(shape), std::vector<std::uint8_t>(values.size() * 4)};
  for (std::size_t i = 0; i < values.size(); ++i) store_le(&t.bytes[4 * i], std::bit_cast<std::uint32_t>(values[i]), 4);
  return t;
}

TensorData TensorData::from_u64(std::span<const std::uint64_t> values, std::vector<std::uint64_t> shape) {
  check_count(values.size(), shape, "U64");
  TensorData t{"U64", std::move(shape), std::vector<std::uint8_t>(values.size() * 8)};
  for (std::size_t i = 0; i < values.size(); ++i) store_le(&t.bytes[8 * i], values[i], 8);
  return t;
}

std::vector<float> TensorData::to_f32() const {
  check_read(*this, "F32", 4);
  std::vector<float> out(bytes.size() / 4);
  for (std::size_t i = 0; i < out.size(); ++i)
    out[i] = std::bit_cast<float>(static_cast<std::uint32_t>(load_le(&bytes[4 * i], 4)));
  return out;
}

std::vector<std::uint64_t> TensorData::to_u64() const {
  check_read(*this, "U64", 8);
  std::vector<std::uint64_t> out(bytes.size() / 8);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = load_le(&bytes[8 * i], 8);
  return out;
}

const TensorData& Checkpoint::tensor(const std::string& name) const {
  const auto it = tensors.find(name);
  if (it == tensors.end()) throw CheckpointError("checkpoint has no tensor " + quote_name(name));
  return it->second;
}

std::vector<float> Checkpoint::f32(const std::string& name) const {
  const TensorData& t = tensor(name);
  try {
    return t.to_f32();
  } catch (const CheckpointError& e) {
    throw CheckpointError("tensor " + quote_name(name) + ": " + e.what());
  }
}

std::vector<float> Checkpoint::f32(const std::string& name, std::span<const std::uint64_t> shape) const {
  const TensorData& t = tensor(name);
  if (!std::equal(t.shape.begin(), t.shape.end(), shape.begin(), shape.end()))
    throw CheckpointError("tensor " + quote_name(name) + " has shape " + shape_text(t.shape) + ", expected " +
                          shape_text(shape));
  return f32(name);
}

std::vector<std::uint64_t> Checkpoint::u64(const std::string& name) const {
  const TensorData& t = tensor(name);
  try {
    return t.to_u64();
  } catch (const CheckpointError& e) {
    throw CheckpointError("tensor " + quote_name(name) + ": " + e.what());
  }
}

const std::string& Checkpoint::meta(const std::string& key) const {
  const auto it = metadata.find(key);
  if (it == metadata.end()) throw CheckpointError("checkpoint has no metadata " + quote_name(key));
  return it->second;
}

}  // namespace ptn::ckpt
