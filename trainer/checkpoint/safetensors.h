// The safetensors format, in memory: an 8-byte little-endian header length N, N bytes of JSON
// header (tensor name -> dtype, shape, data_offsets; optional "__metadata__" of strings),
// padded with spaces to a multiple of 8, then the tensors' bytes back to back.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "trainer/checkpoint/tensor.h"

namespace ptn::ckpt {

// Headers beyond this are rejected, as the reference reader does.
inline constexpr std::uint64_t kMaxHeaderBytes = 100'000'000;

// A checkpoint laid out for writing: the length and header, then the tensors in data order.
struct EncodedHeader {
  std::vector<std::uint8_t> prefix;      // 8-byte N and the padded JSON header
  std::vector<const TensorData*> order;  // the tensors whose bytes follow, in this order
  std::uint64_t data_bytes = 0;          // sum of their byte counts
};

// Validates `c` (names, dtypes, byte counts, UTF-8) and lays it out as the reference writer
// does: data sorted by descending alignment then name, header keys in data order after
// "__metadata__". `name` (the file) starts any error message. Keeps pointers into `c`.
EncodedHeader encode_header(const Checkpoint& c, const std::string& name);

// The whole file as bytes.
std::vector<std::uint8_t> encode_checkpoint(const Checkpoint& c, const std::string& name);

// Parses and validates a whole file's bytes; throws CheckpointError("<name>: <problem>") on
// anything malformed. Never reads out of bounds; memory is bounded by a small multiple of
// bytes.size().
Checkpoint parse_checkpoint(std::span<const std::uint8_t> bytes, const std::string& name);

}  // namespace ptn::ckpt
