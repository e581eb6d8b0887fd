#include "runtime/hazards.h"

namespace ptn::rt {

VkAccessFlags read_access(VkPipelineStageFlags stage) {
  VkAccessFlags a = 0;
  if (stage & VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT) a |= VK_ACCESS_SHADER_READ_BIT;
  if (stage & VK_PIPELINE_STAGE_TRANSFER_BIT) a |= VK_ACCESS_TRANSFER_READ_BIT;
  return a;
}

VkAccessFlags write_access(VkPipelineStageFlags stage) {
  VkAccessFlags a = 0;
  if (stage & VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT) a |= VK_ACCESS_SHADER_WRITE_BIT;
  if (stage & VK_PIPELINE_STAGE_TRANSFER_BIT) a |= VK_ACCESS_TRANSFER_WRITE_BIT;
  return a;
}

Barrier HazardTracker::add(std::span<const BufferUse> uses) {
  bool hazard = false;
  for (const BufferUse& u : uses)
    for (const BufferUse& p : pending_) {
      if (p.buffer != u.buffer || p.end <= u.begin || u.end <= p.begin) continue;
      if (writes(p.access) || writes(u.access)) hazard = true;
    }
  Barrier b;
  if (hazard) {
    // Cover every pending access, so that forgetting them all afterwards is sound.
    for (const BufferUse& p : pending_) {
      b.src_stages |= p.stage;
      if (writes(p.access)) b.src_access |= write_access(p.stage);
    }
    b.dst_stages = all_stages_;
    // Writes before the barrier become visible to every later access; a
    // write-after-read hazard alone needs only the execution dependency.
    if (b.src_access) b.dst_access = read_access(all_stages_) | write_access(all_stages_);
    pending_.clear();
  }
  pending_.insert(pending_.end(), uses.begin(), uses.end());
  return b;
}

}  // namespace ptn::rt
