// SPIR-V words embedded in a binary at build time (see cmake/Shaders.cmake).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

namespace ptn::rt {

// A compiled compute shader: its name (the .comp file's stem) and its words.
struct ShaderCode {
  const char* name;
  const std::uint32_t* words;
  std::size_t word_count;

  std::span<const std::uint32_t> span() const { return {words, word_count}; }
};

}  // namespace ptn::rt
