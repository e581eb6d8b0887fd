// Device memory sub-allocated from large blocks, so a training step never nears
// maxMemoryAllocationCount and allocation stays off the hot path.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "runtime/device_info.h"
#include "runtime/vulkan.h"

namespace ptn::rt {

// Where a buffer lives and who touches it.
enum class MemoryKind {
  Device,    // kernels read and write it; host-mapped too when device memory is host-visible (UMA)
  Upload,    // host writes, device reads (staging)
  Readback,  // device writes, host reads
};

struct Allocation {
  VkDeviceMemory memory = VK_NULL_HANDLE;
  VkDeviceSize offset = 0;
  VkDeviceSize size = 0;
  std::byte* mapped = nullptr;  // null when the memory is not host-visible
  std::uint32_t block = 0;
};

struct MemoryUsage {
  std::uint64_t in_use = 0;       // bytes handed out to buffers
  std::uint64_t reserved = 0;     // bytes in VkDeviceMemory blocks
  std::uint32_t allocations = 0;  // live vkAllocateMemory allocations
};

class Allocator {
 public:
  // `map_device_memory` false keeps Device buffers off host-visible types, so
  // that a UMA device (lavapipe) exercises the staging path as a GPU would.
  Allocator(VkDevice device, const DeviceInfo& info, bool map_device_memory = true,
            VkDeviceSize block_size = VkDeviceSize{64} << 20);
  ~Allocator();
  Allocator(const Allocator&) = delete;
  Allocator& operator=(const Allocator&) = delete;

  // Memory for `req` of the given kind; throws OutOfMemoryError with the amounts when it does not fit.
  Allocation allocate(const VkMemoryRequirements& req, MemoryKind kind);
  void free(const Allocation& allocation);

  MemoryUsage usage() const;
  // "out of device memory: asked for ..., the largest heap holds ..., ... reserved".
  std::string out_of_memory_message(std::uint64_t size) const;
  // True when Device memory is host-visible, so uploads and downloads skip staging.
  bool device_memory_is_mapped() const;

 private:
  struct Block {
    VkDeviceMemory memory = VK_NULL_HANDLE;
    VkDeviceSize size = 0;
    std::uint32_t type = 0;
    std::byte* mapped = nullptr;
    bool dedicated = false;
    std::map<VkDeviceSize, VkDeviceSize> free;  // offset -> size, coalesced
  };

  std::uint32_t pick_type(std::uint32_t type_bits, MemoryKind kind) const;
  std::uint32_t new_block(std::uint32_t type, VkDeviceSize size, bool dedicated);

  VkDevice device_;
  VkPhysicalDeviceMemoryProperties props_{};
  VkDeviceSize block_size_;
  std::uint64_t max_allocation_size_;
  bool uma_ = false;
  std::vector<Block> blocks_;  // a freed dedicated block leaves an empty slot
  std::uint64_t in_use_ = 0;
};

}  // namespace ptn::rt
