#include "runtime/allocator.h"

#include <algorithm>
#include <climits>

#include "runtime/error.h"

namespace ptn::rt {
namespace {

constexpr VkMemoryPropertyFlags kHost = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;

VkDeviceSize align_up(VkDeviceSize v, VkDeviceSize a) { return (v + a - 1) / a * a; }

}  // namespace

Allocator::Allocator(VkDevice device, const DeviceInfo& info, bool map_device_memory, VkDeviceSize block_size)
    : device_(device), block_size_(block_size), max_allocation_size_(info.limits.max_memory_allocation_size) {
  vkGetPhysicalDeviceMemoryProperties(info.handle, &props_);
  // Map device memory directly only where a host-visible device-local type sits on
  // the largest device-local heap (lavapipe, integrated GPUs), not on a small BAR window.
  VkDeviceSize largest = 0;
  for (std::uint32_t h = 0; h < props_.memoryHeapCount; ++h)
    if (props_.memoryHeaps[h].flags & VK_MEMORY_HEAP_DEVICE_LOCAL_BIT)
      largest = std::max(largest, props_.memoryHeaps[h].size);
  for (std::uint32_t t = 0; t < props_.memoryTypeCount; ++t) {
    const auto& type = props_.memoryTypes[t];
    if ((type.propertyFlags & VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT) && (type.propertyFlags & kHost) == kHost &&
        props_.memoryHeaps[type.heapIndex].size == largest)
      uma_ = map_device_memory;
  }
}

Allocator::~Allocator() {
  for (auto& b : blocks_)
    if (b.memory) vkFreeMemory(device_, b.memory, nullptr);
}

bool Allocator::device_memory_is_mapped() const { return uma_; }

std::uint32_t Allocator::pick_type(std::uint32_t type_bits, MemoryKind kind) const {
  VkMemoryPropertyFlags required = 0, preferred = 0;
  switch (kind) {
    case MemoryKind::Device: preferred = VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT | (uma_ ? kHost : 0); break;
    case MemoryKind::Upload: required = kHost; break;
    case MemoryKind::Readback:
      required = kHost;
      preferred = VK_MEMORY_PROPERTY_HOST_CACHED_BIT;
      break;
  }
  std::uint32_t best = UINT32_MAX;
  int best_score = INT_MIN;
  for (std::uint32_t t = 0; t < props_.memoryTypeCount; ++t) {
    const VkMemoryPropertyFlags f = props_.memoryTypes[t].propertyFlags;
    if (!(type_bits & (1u << t)) || (f & required) != required) continue;
    // Staging prefers host memory; unmapped device buffers prefer types the host cannot see.
    const bool off_side = kind == MemoryKind::Device ? (!uma_ && (f & VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT))
                                                     : (f & VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT) != 0;
    const int score = __builtin_popcount(f & preferred) * 2 - (off_side ? 1 : 0);
    if (score > best_score) best = t, best_score = score;
  }
  if (best == UINT32_MAX) throw Error("the device has no memory type usable for buffers of this kind");
  return best;
}

std::uint32_t Allocator::new_block(std::uint32_t type, VkDeviceSize size, bool dedicated) {
  const auto& heap = props_.memoryHeaps[props_.memoryTypes[type].heapIndex];
  if (size > heap.size || (max_allocation_size_ && size > max_allocation_size_))
    throw OutOfMemoryError(out_of_memory_message(size));
  VkMemoryAllocateInfo info{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  info.allocationSize = size;
  info.memoryTypeIndex = type;
  Block block;
  const VkResult r = vkAllocateMemory(device_, &info, nullptr, &block.memory);
  if (r == VK_ERROR_OUT_OF_DEVICE_MEMORY || r == VK_ERROR_OUT_OF_HOST_MEMORY)
    throw OutOfMemoryError(out_of_memory_message(size));
  check(r, "vkAllocateMemory");
  block.size = size;
  block.type = type;
  block.dedicated = dedicated;
  block.free[0] = size;
  if (props_.memoryTypes[type].propertyFlags & VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT) {
    void* p = nullptr;
    const VkResult m = vkMapMemory(device_, block.memory, 0, VK_WHOLE_SIZE, 0, &p);
    if (m != VK_SUCCESS) vkFreeMemory(device_, block.memory, nullptr);
    check(m, "vkMapMemory");
    block.mapped = static_cast<std::byte*>(p);
  }
  for (std::uint32_t i = 0; i < blocks_.size(); ++i)
    if (!blocks_[i].memory) {
      blocks_[i] = std::move(block);
      return i;
    }
  blocks_.push_back(std::move(block));
  return static_cast<std::uint32_t>(blocks_.size() - 1);
}

Allocation Allocator::allocate(const VkMemoryRequirements& req, MemoryKind kind) {
  const std::uint32_t type = pick_type(req.memoryTypeBits, kind);
  const VkDeviceSize size = std::max<VkDeviceSize>(req.size, 1);
  const VkDeviceSize alignment = std::max<VkDeviceSize>(req.alignment, 1);
  auto take = [&](std::uint32_t bi) -> std::optional<Allocation> {
    Block& b = blocks_[bi];
    for (auto it = b.free.begin(); it != b.free.end(); ++it) {
      const VkDeviceSize start = align_up(it->first, alignment);
      const VkDeviceSize end = it->first + it->second;
      if (start + size > end) continue;
      const VkDeviceSize head_offset = it->first, head = start - it->first, tail = end - (start + size);
      b.free.erase(it);
      if (head) b.free[head_offset] = head;
      if (tail) b.free[start + size] = tail;
      in_use_ += size;
      // Device buffers are host-accessible only on UMA devices where mapping is allowed.
      const bool host = b.mapped && (kind != MemoryKind::Device || uma_);
      return Allocation{b.memory, start, size, host ? b.mapped + start : nullptr, bi};
    }
    return std::nullopt;
  };
  if (size <= block_size_ / 2) {
    for (std::uint32_t i = 0; i < blocks_.size(); ++i)
      if (blocks_[i].memory && !blocks_[i].dedicated && blocks_[i].type == type)
        if (auto a = take(i)) return *a;
    return *take(new_block(type, block_size_, false));
  }
  return *take(new_block(type, align_up(size, alignment), true));
}

void Allocator::free(const Allocation& a) {
  if (!a.memory) return;
  Block& b = blocks_[a.block];
  in_use_ -= a.size;
  if (b.dedicated) {
    vkFreeMemory(device_, b.memory, nullptr);
    b = Block{};
    return;
  }
  auto [it, inserted] = b.free.emplace(a.offset, a.size);
  (void)inserted;
  auto next = std::next(it);
  if (next != b.free.end() && it->first + it->second == next->first) {
    it->second += next->second;
    b.free.erase(next);
  }
  if (it != b.free.begin()) {
    auto prev = std::prev(it);
    if (prev->first + prev->second == it->first) {
      prev->second += it->second;
      b.free.erase(it);
    }
  }
}

std::string Allocator::out_of_memory_message(std::uint64_t size) const {
  std::uint64_t largest = 0;
  for (std::uint32_t h = 0; h < props_.memoryHeapCount; ++h) largest = std::max(largest, props_.memoryHeaps[h].size);
  return "out of device memory: asked for " + format_bytes(static_cast<double>(size)) + ", the largest heap holds " +
         format_bytes(static_cast<double>(largest)) + ", this process has " +
         format_bytes(static_cast<double>(usage().reserved)) + " reserved (use a smaller batch or model)";
}

MemoryUsage Allocator::usage() const {
  MemoryUsage u;
  u.in_use = in_use_;
  for (const auto& b : blocks_)
    if (b.memory) {
      u.reserved += b.size;
      ++u.allocations;
    }
  return u;
}

}  // namespace ptn::rt
