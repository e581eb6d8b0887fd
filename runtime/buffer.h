// A storage buffer with its memory, and views of byte ranges of it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "runtime/allocator.h"
#include "runtime/vulkan.h"

namespace ptn::rt {

class Context;
class Buffer;

// A byte range of a buffer: what a kernel binding, a copy or a hazard refers to.
struct BufferView {
  const Buffer* buffer = nullptr;
  VkDeviceSize offset = 0;
  VkDeviceSize size = 0;
};

// Whether two views share a byte of one buffer.
inline bool overlaps(const BufferView& a, const BufferView& b) {
  return a.buffer == b.buffer && a.offset < b.offset + b.size && b.offset < a.offset + a.size;
}

// Move-only owner of a VkBuffer and its sub-allocated memory.
class Buffer {
 public:
  Buffer() = default;
  Buffer(Context& context, VkDeviceSize size, MemoryKind kind, std::string name);
  ~Buffer();
  Buffer(Buffer&& other) noexcept;
  Buffer& operator=(Buffer&& other) noexcept;
  Buffer(const Buffer&) = delete;
  Buffer& operator=(const Buffer&) = delete;

  VkBuffer handle() const { return buffer_; }
  VkDeviceSize size() const { return size_; }
  MemoryKind kind() const { return kind_; }
  const std::string& name() const { return name_; }
  // Unique for the process lifetime, unlike handles, which drivers reuse.
  std::uint64_t id() const { return id_; }
  // Host pointer to the contents, or null when the memory is not host-visible.
  std::byte* mapped() const { return allocation_.mapped; }

  BufferView view() const { return {this, 0, size_}; }
  BufferView view(VkDeviceSize offset, VkDeviceSize size) const;
  operator BufferView() const { return view(); }

 private:
  void release();

  Context* context_ = nullptr;
  VkBuffer buffer_ = VK_NULL_HANDLE;
  Allocation allocation_;
  VkDeviceSize size_ = 0;
  MemoryKind kind_ = MemoryKind::Device;
  std::string name_;
  std::uint64_t id_ = 0;
};

}  // namespace ptn::rt
