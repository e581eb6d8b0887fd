// Decides where a linear command stream needs pipeline barriers: before a command
// whose buffer accesses conflict (read-after-write, write-after-read,
// write-after-write) with an access since the last barrier, and nowhere else.
// Pure logic, independent of any device, so it is unit-tested on its own.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "runtime/vulkan.h"

namespace ptn::rt {

enum class Access : std::uint8_t { Read = 1, Write = 2, ReadWrite = 3 };
inline bool reads(Access a) { return static_cast<std::uint8_t>(a) & 1; }
inline bool writes(Access a) { return static_cast<std::uint8_t>(a) & 2; }

// What a command does to a byte range of a buffer, in which pipeline stage.
struct BufferUse {
  std::uint64_t buffer = 0;  // Buffer::id()
  std::uint64_t begin = 0, end = 0;
  Access access = Access::Read;
  VkPipelineStageFlags stage = VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT;
};

// A barrier to record before a command. A global memory barrier: it orders
// everything before it, so the tracker forgets all earlier accesses.
struct Barrier {
  VkPipelineStageFlags src_stages = 0, dst_stages = 0;
  VkAccessFlags src_access = 0, dst_access = 0;  // both zero: execution-only (write-after-read)
  bool needed() const { return src_stages != 0; }
};

class HazardTracker {
 public:
  // `all_stages`: every stage the stream uses, so that a barrier covers later commands too.
  explicit HazardTracker(VkPipelineStageFlags all_stages) : all_stages_(all_stages) {}

  // The barrier needed before a command with these uses (possibly none), and records them.
  Barrier add(std::span<const BufferUse> uses);

  // Accesses since the last barrier.
  const std::vector<BufferUse>& pending() const { return pending_; }

 private:
  VkPipelineStageFlags all_stages_;
  std::vector<BufferUse> pending_;
};

// Access masks for reading / writing in a stage (shader or transfer).
VkAccessFlags read_access(VkPipelineStageFlags stage);
VkAccessFlags write_access(VkPipelineStageFlags stage);

}  // namespace ptn::rt
