#include "runtime/dispatch_split.h"

#include <algorithm>

#include "runtime/error.h"

namespace ptn::rt {

std::vector<DispatchPart> split_dispatch(const std::array<std::uint32_t, 3>& groups,
                                         const std::array<std::uint32_t, 3>& max) {
  for (int d = 0; d < 3; ++d)
    if (max[d] == 0) throw Error("maxComputeWorkGroupCount is zero in dimension " + std::to_string(d));
  std::vector<DispatchPart> parts;
  if (groups[0] == 0 || groups[1] == 0 || groups[2] == 0) return parts;
  for (std::uint32_t z = 0; z < groups[2]; z += std::min(max[2], groups[2] - z))
    for (std::uint32_t y = 0; y < groups[1]; y += std::min(max[1], groups[1] - y))
      for (std::uint32_t x = 0; x < groups[0]; x += std::min(max[0], groups[0] - x))
        parts.push_back(
            {{x, y, z},
             {std::min(max[0], groups[0] - x), std::min(max[1], groups[1] - y), std::min(max[2], groups[2] - z)}});
  return parts;
}

}  // namespace ptn::rt
