// Reads the interface of a compute shader from its SPIR-V: bindings, push-constant
// size, workgroup size and subgroup use. Enough to derive layouts, not a full parser.
#pragma once

#include <array>
#include <cstdint>
#include <set>
#include <span>
#include <string>
#include <vector>

namespace ptn::rt {

struct BindingInfo {
  std::uint32_t binding = 0;
  std::string name;      // the block's instance name, else its type name
  bool uniform = false;  // uniform block (else storage buffer)
  // An imageBuffer or uimageBuffer (a storage texel buffer): its 32-bit words per texel,
  // 1 (r32f, r32ui) or 4 (rgba32f, rgba32ui); 0 for buffer blocks.
  std::uint32_t texel_words = 0;
  bool texel_uint = false;  // r32ui or rgba32ui
  bool readable = true;     // false: declared writeonly
  bool writable = true;     // false: declared readonly
};

struct ShaderInterface {
  std::vector<BindingInfo> bindings;                 // set 0, sorted by binding
  std::uint32_t push_constant_size = 0;              // bytes, 0 when there is no push block
  std::array<std::uint32_t, 3> local_size{1, 1, 1};  // the literal (default) workgroup size
  std::set<std::uint32_t> spec_ids;                  // SpecId decorations present
  bool uses_subgroup_arithmetic = false;
  bool uses_subgroup_shuffle = false;
  bool uses_subgroup_ballot = false;  // subgroupBroadcast and friends
};

// Throws Error (naming `shader_name`) when the words are not a compute shader it can read.
ShaderInterface reflect(std::span<const std::uint32_t> words, const std::string& shader_name);

}  // namespace ptn::rt
