// Shared by the checkpoint tests: bytes from strings, float bit patterns, error checks.
#pragma once

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "trainer/checkpoint/error.h"

namespace ptn::ckpt::test {

inline std::vector<std::uint8_t> to_bytes(std::string_view s) { return {s.begin(), s.end()}; }

// The 8-byte little-endian length followed by `header`.
inline std::vector<std::uint8_t> with_length(std::string_view header, std::uint64_t n) {
  // Sized once and filled in place: GCC 12 warns falsely (-Warray-bounds) on insert here.
  std::vector<std::uint8_t> out(8 + header.size());
  for (std::size_t i = 0; i < 8; ++i) out[i] = static_cast<std::uint8_t>(n >> (8 * i));
  for (std::size_t i = 0; i < header.size(); ++i) out[8 + i] = static_cast<std::uint8_t>(header[i]);
  return out;
}

// A file whose header is `header` (its true length) and whose data is `data`.
inline std::vector<std::uint8_t> file_of(std::string_view header, const std::vector<std::uint8_t>& data = {}) {
  std::vector<std::uint8_t> out = with_length(header, header.size());
  const std::size_t n = out.size();
  out.resize(n + data.size());
  for (std::size_t i = 0; i < data.size(); ++i) out[n + i] = data[i];
  return out;
}

inline float bits_to_float(std::uint32_t bits) { return std::bit_cast<float>(bits); }
inline std::uint32_t float_bits(float f) { return std::bit_cast<std::uint32_t>(f); }

// Runs f, which must throw CheckpointError with a one-line message containing every piece
// of `needles`; returns the message.
inline std::string expect_error(const std::function<void()>& f, const std::vector<std::string>& needles) {
  try {
    f();
  } catch (const CheckpointError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    for (const std::string& n : needles) EXPECT_NE(what.find(n), std::string::npos) << "'" << n << "' not in: " << what;
    return what;
  }
  ADD_FAILURE() << "no CheckpointError thrown";
  return {};
}

}  // namespace ptn::ckpt::test
