// A compute pipeline: one shader with one specialization, its layouts derived
// from the shader's declared bindings and push constants.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "runtime/shader_code.h"
#include "runtime/spirv_reflect.h"
#include "runtime/vulkan.h"

namespace ptn::rt {

class Context;

// How a shader is specialised. Workgroup size goes to specialization constants
// 0, 1, 2; `constants` are further (id, 32-bit value) pairs, ids from 3.
struct KernelSpec {
  std::array<std::uint32_t, 3> workgroup{64, 1, 1};
  std::vector<std::pair<std::uint32_t, std::uint32_t>> constants;
  // Shared memory the shader uses under these constants, checked against the device.
  std::uint32_t shared_memory = 0;

  bool operator==(const KernelSpec&) const = default;
};

// The descriptor type of a binding the shader declares.
VkDescriptorType descriptor_type(const BindingInfo& b);

class Kernel {
 public:
  // Use Context::kernel(), which caches one Kernel per shader and specialization.
  Kernel(Context& context, const ShaderCode& code, KernelSpec spec);
  ~Kernel();
  Kernel(const Kernel&) = delete;
  Kernel& operator=(const Kernel&) = delete;

  const std::string& name() const { return name_; }
  const ShaderInterface& interface() const { return interface_; }
  const KernelSpec& spec() const { return spec_; }
  const std::array<std::uint32_t, 3>& workgroup() const { return spec_.workgroup; }
  // Bytes of the kernel's own push struct, after the runtime's DispatchBase.
  std::uint32_t push_size() const { return interface_.push_constant_size - kDispatchBaseSize; }

  VkPipeline pipeline() const { return pipeline_; }
  VkPipelineLayout layout() const { return layout_; }
  VkDescriptorSetLayout set_layout() const { return set_layout_; }

  // Workgroups that cover `invocations` along each axis.
  std::array<std::uint32_t, 3> groups_for(std::array<std::uint64_t, 3> invocations) const;

  static constexpr std::uint32_t kDispatchBaseSize = 16;

 private:
  void check_limits(const Context& context) const;
  void destroy();

  VkDevice device_;
  std::string name_;
  KernelSpec spec_;
  ShaderInterface interface_;
  VkDescriptorSetLayout set_layout_ = VK_NULL_HANDLE;
  VkPipelineLayout layout_ = VK_NULL_HANDLE;
  VkPipeline pipeline_ = VK_NULL_HANDLE;
};

}  // namespace ptn::rt
