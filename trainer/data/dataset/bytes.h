// Little-endian loads and stores for the dataset format, independent of the host's
// byte order and alignment (memory-mapped records are only 8-byte aligned).
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>

namespace ptn::data::le {

// The n-byte little-endian unsigned integer at p.
inline std::uint64_t load(const std::uint8_t* p, int n) {
  std::uint64_t v = 0;
  for (int i = n - 1; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}
inline std::uint32_t load_u32(const std::uint8_t* p) { return static_cast<std::uint32_t>(load(p, 4)); }
inline std::uint64_t load_u64(const std::uint8_t* p) { return load(p, 8); }
inline double load_f64(const std::uint8_t* p) { return std::bit_cast<double>(load(p, 8)); }

// Writes v as n little-endian bytes at p.
inline void store(std::uint8_t* p, std::uint64_t v, int n) {
  for (int i = 0; i < n; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
inline void store_u32(std::uint8_t* p, std::uint32_t v) { store(p, v, 4); }
inline void store_u64(std::uint8_t* p, std::uint64_t v) { store(p, v, 8); }
inline void store_f64(std::uint8_t* p, double v) { store(p, std::bit_cast<std::uint64_t>(v), 8); }

}  // namespace ptn::data::le
