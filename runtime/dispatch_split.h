// Splits a dispatch whose workgroup count exceeds maxComputeWorkGroupCount into
// parts that fit; each part passes its workgroup offset to the shader (DispatchBase).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace ptn::rt {

struct DispatchPart {
  std::array<std::uint32_t, 3> base{};   // workgroup offset of this part
  std::array<std::uint32_t, 3> count{};  // workgroups in this part
};

// Parts covering `groups` exactly once, each at most `max` per dimension.
std::vector<DispatchPart> split_dispatch(const std::array<std::uint32_t, 3>& groups,
                                         const std::array<std::uint32_t, 3>& max);

}  // namespace ptn::rt
