#include "runtime/context.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "runtime/error.h"

namespace ptn::rt {
namespace {

std::vector<char> read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

Context::Context(ContextOptions options) {
  InstanceOptions instance_options;
  instance_options.validation = options.validation;
  instance_ = std::make_unique<Instance>(instance_options);
  info_ = instance_->select(options.device, options.spread);
  if (info_.compute_queue_family == UINT32_MAX) throw Error("device '" + info_.name + "' has no compute queue");
  if (VK_API_VERSION_MINOR(info_.api_version) < 1 && VK_API_VERSION_MAJOR(info_.api_version) == 1)
    throw Error("device '" + info_.name + "' supports only Vulkan 1.0; Vulkan 1.1 is needed");

  LimitOverrides overrides = options.limits;
  if (const char* env = std::getenv("PTN_LIMITS")) {
    const LimitOverrides extra = LimitOverrides::parse(env);
    limits_ = apply(apply(info_.limits, overrides), extra);
  } else {
    limits_ = apply(info_.limits, overrides);
  }

  const float priority = 1.0f;
  VkDeviceQueueCreateInfo queue_info{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
  queue_info.queueFamilyIndex = info_.compute_queue_family;
  queue_info.queueCount = 1;
  queue_info.pQueuePriorities = &priority;
  std::vector<const char*> extensions;
  if (info_.portability_subset) extensions.push_back("VK_KHR_portability_subset");
  VkPhysicalDeviceFeatures enabled{};
  enabled.shaderInt64 = info_.shader_int64 ? VK_TRUE : VK_FALSE;  // the stream kernels' CPU build stores 64-bit words
  VkDeviceCreateInfo device_info{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
  device_info.pEnabledFeatures = &enabled;
  device_info.queueCreateInfoCount = 1;
  device_info.pQueueCreateInfos = &queue_info;
  device_info.enabledExtensionCount = static_cast<std::uint32_t>(extensions.size());
  device_info.ppEnabledExtensionNames = extensions.data();
  check(vkCreateDevice(info_.handle, &device_info, nullptr, &device_), "vkCreateDevice (" + info_.name + ")");
  vkGetDeviceQueue(device_, info_.compute_queue_family, 0, &queue_);

  VkCommandPoolCreateInfo pool_info{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
  pool_info.flags = VK_COMMAND_POOL_CREATE_TRANSIENT_BIT;
  pool_info.queueFamilyIndex = info_.compute_queue_family;
  check(vkCreateCommandPool(device_, &pool_info, nullptr, &pool_), "vkCreateCommandPool");
  VkFenceCreateInfo fence_info{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
  check(vkCreateFence(device_, &fence_info, nullptr, &fence_), "vkCreateFence");

  pipeline_cache_path_ = options.pipeline_cache_path;
  if (pipeline_cache_path_.empty())
    if (const char* env = std::getenv("PTN_PIPELINE_CACHE")) pipeline_cache_path_ = env;
  // The driver checks the cache header (vendor, device, UUID) and ignores data from elsewhere.
  const std::vector<char> initial =
      pipeline_cache_path_.empty() ? std::vector<char>{} : read_file(pipeline_cache_path_);
  VkPipelineCacheCreateInfo cache_info{VK_STRUCTURE_TYPE_PIPELINE_CACHE_CREATE_INFO};
  cache_info.initialDataSize = initial.size();
  cache_info.pInitialData = initial.data();
  if (vkCreatePipelineCache(device_, &cache_info, nullptr, &pipeline_cache_) != VK_SUCCESS) {
    cache_info.initialDataSize = 0;  // unreadable cache file: start empty
    check(vkCreatePipelineCache(device_, &cache_info, nullptr, &pipeline_cache_), "vkCreatePipelineCache");
  }
  allocator_ = std::make_unique<Allocator>(device_, info_, options.map_device_memory);
}

Context::~Context() {
  if (!device_) return;
  vkDeviceWaitIdle(device_);
  kernels_.clear();
  allocator_.reset();
  save_pipeline_cache();
  vkDestroyPipelineCache(device_, pipeline_cache_, nullptr);
  vkDestroyFence(device_, fence_, nullptr);
  vkDestroyCommandPool(device_, pool_, nullptr);
  vkDestroyDevice(device_, nullptr);
}

void Context::save_pipeline_cache() {
  if (pipeline_cache_path_.empty()) return;
  std::size_t size = 0;
  if (vkGetPipelineCacheData(device_, pipeline_cache_, &size, nullptr) != VK_SUCCESS) return;
  std::vector<char> data(size);
  if (vkGetPipelineCacheData(device_, pipeline_cache_, &size, data.data()) != VK_SUCCESS) return;
  // Write beside the target and rename, so a crash never leaves half a cache; the name is
  // the process's own, for processes that share a cache (the ranks of a parallel run).
  const std::string tmp = pipeline_cache_path_ + ".tmp." + std::to_string(getpid());
  std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
  out.write(data.data(), static_cast<std::streamsize>(size));
  out.close();
  std::error_code ec;
  if (out) std::filesystem::rename(tmp, pipeline_cache_path_, ec);
  if (!out || ec)
    std::fprintf(stderr, "warning: could not save the pipeline cache to %s\n", pipeline_cache_path_.c_str());
}

void Context::throw_size_mismatch(BufferView dst, std::size_t bytes) {
  throw Error("upload of " + std::to_string(bytes) + " bytes into a view of " + std::to_string(dst.size) +
              " bytes of buffer '" + dst.buffer->name() + "'");
}

void Context::run_once(const std::function<void(VkCommandBuffer)>& record) {
  VkCommandBufferAllocateInfo alloc{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  alloc.commandPool = pool_;
  alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  alloc.commandBufferCount = 1;
  VkCommandBuffer cmd = VK_NULL_HANDLE;
  check(vkAllocateCommandBuffers(device_, &alloc, &cmd), "vkAllocateCommandBuffers");
  struct Free {
    VkDevice d;
    VkCommandPool p;
    VkCommandBuffer c;
    ~Free() { vkFreeCommandBuffers(d, p, 1, &c); }
  } free_cmd{device_, pool_, cmd};
  VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  check(vkBeginCommandBuffer(cmd, &begin), "vkBeginCommandBuffer");
  record(cmd);
  check(vkEndCommandBuffer(cmd), "vkEndCommandBuffer");
  VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  submit.commandBufferCount = 1;
  submit.pCommandBuffers = &cmd;
  check(vkResetFences(device_, 1, &fence_), "vkResetFences");
  check(vkQueueSubmit(queue_, 1, &submit, fence_), "vkQueueSubmit");
  wait(fence_, "a transfer");
}

void Context::wait(VkFence fence, const std::string& what) {
  check(vkWaitForFences(device_, 1, &fence, VK_TRUE, UINT64_MAX), "waiting for " + what);
}

void Context::upload(BufferView dst, const void* data) {
  if (!dst.buffer) throw Error("upload into an empty view");
  if (std::byte* p = dst.buffer->mapped()) {
    std::memcpy(p + dst.offset, data, dst.size);
    return;
  }
  Buffer staging(*this, dst.size, MemoryKind::Upload, "staging for " + dst.buffer->name());
  std::memcpy(staging.mapped(), data, dst.size);
  run_once([&](VkCommandBuffer cmd) {
    const VkBufferCopy region{0, dst.offset, dst.size};
    vkCmdCopyBuffer(cmd, staging.handle(), dst.buffer->handle(), 1, &region);
  });
}

void Context::download(BufferView src, void* data) {
  if (!src.buffer) throw Error("download from an empty view");
  if (const std::byte* p = src.buffer->mapped()) {
    std::memcpy(data, p + src.offset, src.size);
    return;
  }
  Buffer staging(*this, src.size, MemoryKind::Readback, "readback of " + src.buffer->name());
  run_once([&](VkCommandBuffer cmd) {
    const VkBufferCopy region{src.offset, 0, src.size};
    vkCmdCopyBuffer(cmd, src.buffer->handle(), staging.handle(), 1, &region);
    VkMemoryBarrier to_host{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    to_host.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
    to_host.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &to_host, 0, nullptr, 0,
                         nullptr);
  });
  std::memcpy(data, staging.mapped(), src.size);
}

const Kernel& Context::kernel(const ShaderCode& code, const KernelSpec& spec) {
  for (const auto& k : kernels_)
    if (k.code == &code && k.spec == spec) return *k.kernel;
  kernels_.push_back({&code, spec, std::make_unique<Kernel>(*this, code, spec)});
  return *kernels_.back().kernel;
}

}  // namespace ptn::rt
