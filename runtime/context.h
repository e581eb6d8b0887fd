// The device the runtime computes on: instance, logical device, compute queue,
// memory, kernels, and one-shot transfers.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "runtime/allocator.h"
#include "runtime/buffer.h"
#include "runtime/device_info.h"
#include "runtime/instance.h"
#include "runtime/kernel.h"
#include "runtime/limits.h"
#include "runtime/vulkan.h"

namespace ptn::rt {

struct ContextOptions {
  // Index or name substring; empty reads PTN_DEVICE, then picks the best device.
  std::string device;
  // With no device named: the spread-th of the best devices, modulo their number (one device
  // per process on a machine); -1: the best.
  int spread = -1;
  // Validation layer with synchronization validation; PTN_VALIDATION=1 also enables it.
  bool validation = false;
  // Lowered limits for testing; PTN_LIMITS (see LimitOverrides::parse) adds to them.
  LimitOverrides limits;
  // Map host-visible device memory directly (UMA); false forces staging copies, for tests.
  bool map_device_memory = true;
  // Pipeline cache file, loaded at start and saved at exit; empty reads PTN_PIPELINE_CACHE.
  std::string pipeline_cache_path;
};

class Context {
 public:
  explicit Context(ContextOptions options = {});
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  Instance& instance() { return *instance_; }
  const DeviceInfo& info() const { return info_; }
  // The limits in force: the device's, lowered by any overrides.
  const Limits& limits() const { return limits_; }

  VkDevice device() const { return device_; }
  VkQueue queue() const { return queue_; }
  std::uint32_t queue_family() const { return info_.compute_queue_family; }
  VkPipelineCache pipeline_cache() const { return pipeline_cache_; }
  Allocator& allocator() { return *allocator_; }
  MemoryUsage memory_usage() const { return allocator_->usage(); }

  Buffer buffer(VkDeviceSize size, MemoryKind kind = MemoryKind::Device, std::string name = "buffer") {
    return Buffer(*this, size, kind, std::move(name));
  }

  // Copies host data into a buffer (directly when mapped, else through staging) and waits.
  void upload(BufferView dst, const void* data);
  // Copies a buffer's contents to the host and waits.
  void download(BufferView src, void* data);
  template <class T>
  std::vector<T> download(BufferView src) {
    std::vector<T> out(src.size / sizeof(T));
    download(src, out.data());
    return out;
  }
  template <class T>
  void upload(BufferView dst, const std::vector<T>& data) {
    if (data.size() * sizeof(T) != dst.size) throw_size_mismatch(dst, data.size() * sizeof(T));
    upload(dst, data.data());
  }

  // The kernel for a shader and specialization, created on first use and kept.
  const Kernel& kernel(const ShaderCode& code, const KernelSpec& spec = {});

  // Records commands with `record`, submits them alone and waits for them.
  void run_once(const std::function<void(VkCommandBuffer)>& record);
  // Waits on a fence, turning device loss into DeviceLostError.
  void wait(VkFence fence, const std::string& what);

 private:
  [[noreturn]] static void throw_size_mismatch(BufferView dst, std::size_t bytes);
  void save_pipeline_cache();

  std::unique_ptr<Instance> instance_;
  DeviceInfo info_;
  Limits limits_;
  VkDevice device_ = VK_NULL_HANDLE;
  VkQueue queue_ = VK_NULL_HANDLE;
  VkCommandPool pool_ = VK_NULL_HANDLE;
  VkFence fence_ = VK_NULL_HANDLE;
  VkPipelineCache pipeline_cache_ = VK_NULL_HANDLE;
  std::string pipeline_cache_path_;
  std::unique_ptr<Allocator> allocator_;
  struct CachedKernel {
    const ShaderCode* code;
    KernelSpec spec;
    std::unique_ptr<Kernel> kernel;
  };
  std::vector<CachedKernel> kernels_;
};

}  // namespace ptn::rt
