#include "runtime/buffer.h"

#include <atomic>
#include <utility>

#include "runtime/context.h"
#include "runtime/error.h"

namespace ptn::rt {
namespace {
std::atomic<std::uint64_t> next_id{1};
}

Buffer::Buffer(Context& context, VkDeviceSize size, MemoryKind kind, std::string name)
    : context_(&context), size_(size), kind_(kind), name_(std::move(name)), id_(next_id++) {
  if (size == 0) throw Error("buffer '" + name_ + "': size must be positive");
  VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  info.size = size;
  // Any buffer may be bound as a storage, uniform or texel buffer (kernels declare which).
  info.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT |
               VK_BUFFER_USAGE_STORAGE_TEXEL_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT |
               VK_BUFFER_USAGE_TRANSFER_DST_BIT;
  info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  const VkResult r = vkCreateBuffer(context.device(), &info, nullptr, &buffer_);
  if (r == VK_ERROR_OUT_OF_DEVICE_MEMORY || r == VK_ERROR_OUT_OF_HOST_MEMORY)
    throw OutOfMemoryError("buffer '" + name_ + "': " + context.allocator().out_of_memory_message(size));
  check(r, "vkCreateBuffer (" + name_ + ")");
  try {
    VkMemoryRequirements req{};
    vkGetBufferMemoryRequirements(context.device(), buffer_, &req);
    allocation_ = context.allocator().allocate(req, kind);
    check(vkBindBufferMemory(context.device(), buffer_, allocation_.memory, allocation_.offset),
          "vkBindBufferMemory (" + name_ + ")");
  } catch (...) {
    release();
    throw;
  }
}

Buffer::~Buffer() { release(); }

Buffer::Buffer(Buffer&& o) noexcept { *this = std::move(o); }

Buffer& Buffer::operator=(Buffer&& o) noexcept {
  if (this != &o) {
    release();
    context_ = std::exchange(o.context_, nullptr);
    buffer_ = std::exchange(o.buffer_, VK_NULL_HANDLE);
    allocation_ = std::exchange(o.allocation_, Allocation{});
    size_ = std::exchange(o.size_, 0);
    kind_ = o.kind_;
    name_ = std::move(o.name_);
    id_ = std::exchange(o.id_, 0);
  }
  return *this;
}

void Buffer::release() {
  if (!context_) return;
  if (buffer_) vkDestroyBuffer(context_->device(), buffer_, nullptr);
  context_->allocator().free(allocation_);
  buffer_ = VK_NULL_HANDLE;
  allocation_ = {};
  context_ = nullptr;
}

BufferView Buffer::view(VkDeviceSize offset, VkDeviceSize size) const {
  if (offset > size_ || size > size_ - offset)
    throw Error("buffer '" + name_ + "': view [" + std::to_string(offset) + ", +" + std::to_string(size) +
                ") exceeds its " + std::to_string(size_) + " bytes");
  return {this, offset, size};
}

}  // namespace ptn::rt
