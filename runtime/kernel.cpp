#include "runtime/kernel.h"

#include "runtime/context.h"
#include "runtime/error.h"

namespace ptn::rt {

VkDescriptorType descriptor_type(const BindingInfo& b) {
  return b.texel_words ? VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER
         : b.uniform   ? VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER
                       : VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
}

Kernel::Kernel(Context& context, const ShaderCode& code, KernelSpec spec)
    : device_(context.device()), name_(code.name), spec_(std::move(spec)), interface_(reflect(code.span(), name_)) {
  check_limits(context);

  std::vector<VkDescriptorSetLayoutBinding> bindings;
  for (const auto& b : interface_.bindings)
    bindings.push_back({b.binding, descriptor_type(b), 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr});
  VkDescriptorSetLayoutCreateInfo set_info{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  set_info.bindingCount = static_cast<std::uint32_t>(bindings.size());
  set_info.pBindings = bindings.data();
  VkShaderModule module = VK_NULL_HANDLE;
  try {
    check(vkCreateDescriptorSetLayout(device_, &set_info, nullptr, &set_layout_), "vkCreateDescriptorSetLayout");
    const VkPushConstantRange push{VK_SHADER_STAGE_COMPUTE_BIT, 0, interface_.push_constant_size};
    VkPipelineLayoutCreateInfo layout_info{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    layout_info.setLayoutCount = 1;
    layout_info.pSetLayouts = &set_layout_;
    layout_info.pushConstantRangeCount = 1;
    layout_info.pPushConstantRanges = &push;
    check(vkCreatePipelineLayout(device_, &layout_info, nullptr, &layout_), "vkCreatePipelineLayout");

    VkShaderModuleCreateInfo module_info{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
    module_info.codeSize = code.word_count * sizeof(std::uint32_t);
    module_info.pCode = code.words;
    check(vkCreateShaderModule(device_, &module_info, nullptr, &module), "vkCreateShaderModule (" + name_ + ")");

    std::vector<VkSpecializationMapEntry> entries;
    std::vector<std::uint32_t> values;
    auto add = [&](std::uint32_t id, std::uint32_t value) {
      if (!interface_.spec_ids.count(id)) return;  // the shader does not declare it
      entries.push_back({id, static_cast<std::uint32_t>(values.size() * 4), 4});
      values.push_back(value);
    };
    for (std::uint32_t d = 0; d < 3; ++d) add(d, spec_.workgroup[d]);
    for (const auto& [id, value] : spec_.constants) {
      if (id < 3) throw Error("kernel '" + name_ + "': specialization ids 0..2 are the workgroup size");
      if (!interface_.spec_ids.count(id))
        throw Error("kernel '" + name_ + "': the shader has no specialization constant " + std::to_string(id));
      add(id, value);
    }
    VkSpecializationInfo spec_info{static_cast<std::uint32_t>(entries.size()), entries.data(), values.size() * 4,
                                   values.data()};
    VkComputePipelineCreateInfo info{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
    info.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
    info.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
    info.stage.module = module;
    info.stage.pName = "main";
    info.stage.pSpecializationInfo = &spec_info;
    info.layout = layout_;
    check(vkCreateComputePipelines(device_, context.pipeline_cache(), 1, &info, nullptr, &pipeline_),
          "creating the pipeline of kernel '" + name_ + "'");
    vkDestroyShaderModule(device_, module, nullptr);
  } catch (...) {
    if (module) vkDestroyShaderModule(device_, module, nullptr);
    destroy();
    throw;
  }
}

Kernel::~Kernel() { destroy(); }

void Kernel::destroy() {
  if (pipeline_) vkDestroyPipeline(device_, pipeline_, nullptr);
  if (layout_) vkDestroyPipelineLayout(device_, layout_, nullptr);
  if (set_layout_) vkDestroyDescriptorSetLayout(device_, set_layout_, nullptr);
  pipeline_ = VK_NULL_HANDLE;
  layout_ = VK_NULL_HANDLE;
  set_layout_ = VK_NULL_HANDLE;
}

void Kernel::check_limits(const Context& context) const {
  const Limits& l = context.limits();
  const auto& wg = spec_.workgroup;
  auto fail = [&](const std::string& why) { throw Error("kernel '" + name_ + "': " + why); };
  const bool spec_size = interface_.spec_ids.count(0) && interface_.spec_ids.count(1) && interface_.spec_ids.count(2);
  if (!spec_size && wg != interface_.local_size)
    fail("the shader fixes its workgroup size; declare local_size_x_id etc. (include kernel.glsl)");
  const std::uint64_t invocations = std::uint64_t{wg[0]} * wg[1] * wg[2];
  if (invocations == 0) fail("workgroup size must be positive");
  for (int d = 0; d < 3; ++d)
    if (wg[d] > l.max_workgroup_size[d])
      fail("workgroup size " + std::to_string(wg[d]) + " in dimension " + std::to_string(d) + " exceeds the device's " +
           std::to_string(l.max_workgroup_size[d]) + " (maxComputeWorkGroupSize)");
  if (invocations > l.max_workgroup_invocations)
    fail("workgroup of " + std::to_string(invocations) + " invocations exceeds the device's " +
         std::to_string(l.max_workgroup_invocations) + " (maxComputeWorkGroupInvocations)");
  if (spec_.shared_memory > l.max_shared_memory)
    fail("needs " + std::to_string(spec_.shared_memory) + " bytes of shared memory, the device has " +
         std::to_string(l.max_shared_memory) + " (maxComputeSharedMemorySize)");
  if (interface_.uses_subgroup_arithmetic && !context.info().subgroup_arithmetic)
    fail("uses subgroup arithmetic, which this device does not support in compute shaders");
  if (interface_.uses_subgroup_shuffle && !context.info().subgroup_shuffle)
    fail("uses subgroup shuffles, which this device does not support in compute shaders");
  if (interface_.uses_subgroup_ballot && !context.info().subgroup_ballot)
    fail("uses subgroup broadcasts, which this device does not support in compute shaders");
  if (interface_.push_constant_size < kDispatchBaseSize)
    fail("declares no push block with DispatchBase (use PTN_PUSH or PTN_PUSH_NONE from kernel.glsl)");
  if (interface_.push_constant_size > l.max_push_constants)
    fail("push constants of " + std::to_string(interface_.push_constant_size) + " bytes exceed the device's " +
         std::to_string(l.max_push_constants));
}

std::array<std::uint32_t, 3> Kernel::groups_for(std::array<std::uint64_t, 3> invocations) const {
  std::array<std::uint32_t, 3> groups{};
  for (int d = 0; d < 3; ++d) {
    const std::uint64_t g = (invocations[d] + spec_.workgroup[d] - 1) / spec_.workgroup[d];
    if (g > UINT32_MAX)
      throw Error("kernel '" + name_ + "': dispatch of " + std::to_string(g) + " workgroups is too large");
    groups[d] = static_cast<std::uint32_t>(g);
  }
  return groups;
}

}  // namespace ptn::rt
