// CRC-32C (Castagnoli), the checksum of PTN dataset files (docs/dataset.md).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

namespace ptn::data {

// Extends `crc` (the value returned for the bytes so far, 0 to start) over `bytes`.
std::uint32_t crc32c(std::span<const std::uint8_t> bytes, std::uint32_t crc = 0);

}  // namespace ptn::data
