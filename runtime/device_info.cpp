#include "runtime/device_info.h"

#include <algorithm>
#include <cstdio>
#include <sstream>

#include "runtime/error.h"

namespace ptn::rt {
namespace {

const char* type_name(VkPhysicalDeviceType type) {
  switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return "discrete GPU";
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return "integrated GPU";
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return "virtual GPU";
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return "CPU";
    default: return "other";
  }
}

bool has_extension(VkPhysicalDevice device, const char* name) {
  std::uint32_t n = 0;
  vkEnumerateDeviceExtensionProperties(device, nullptr, &n, nullptr);
  std::vector<VkExtensionProperties> exts(n);
  vkEnumerateDeviceExtensionProperties(device, nullptr, &n, exts.data());
  for (const auto& e : exts)
    if (std::string(e.extensionName) == name) return true;
  return false;
}

std::string version_string(std::uint32_t v) {
  return std::to_string(VK_API_VERSION_MAJOR(v)) + "." + std::to_string(VK_API_VERSION_MINOR(v)) + "." +
         std::to_string(VK_API_VERSION_PATCH(v));
}

}  // namespace

DeviceInfo query_device_info(VkPhysicalDevice device, std::uint32_t index, std::uint32_t instance_version) {
  DeviceInfo info;
  info.index = index;
  info.handle = device;

  VkPhysicalDeviceProperties base{};
  vkGetPhysicalDeviceProperties(device, &base);
  info.api_version = base.apiVersion;
  const std::uint32_t usable = std::min(base.apiVersion, instance_version);
  const bool v12 = usable >= VK_API_VERSION_1_2;
  const bool v13 = usable >= VK_API_VERSION_1_3;
  info.subgroup_size_control = v13 || has_extension(device, VK_EXT_SUBGROUP_SIZE_CONTROL_EXTENSION_NAME);
  info.portability_subset = has_extension(device, "VK_KHR_portability_subset");

  // Chain the extended property structs the device version (or extension) guarantees.
  VkPhysicalDeviceProperties2 props{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
  VkPhysicalDeviceSubgroupProperties subgroup{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SUBGROUP_PROPERTIES};
  VkPhysicalDeviceMaintenance3Properties maint3{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_MAINTENANCE_3_PROPERTIES};
  VkPhysicalDeviceDriverProperties driver{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES};
  VkPhysicalDeviceSubgroupSizeControlProperties sizectl{
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SUBGROUP_SIZE_CONTROL_PROPERTIES};
  props.pNext = &subgroup;
  subgroup.pNext = &maint3;
  void** tail = &maint3.pNext;
  const bool has_driver = v12 || has_extension(device, VK_KHR_DRIVER_PROPERTIES_EXTENSION_NAME);
  if (has_driver) {
    *tail = &driver;
    tail = &driver.pNext;
  }
  if (info.subgroup_size_control) *tail = &sizectl;
  vkGetPhysicalDeviceProperties2(device, &props);

  info.name = base.deviceName;
  info.type = type_name(base.deviceType);
  info.driver = has_driver ? std::string(driver.driverName) + " (" + driver.driverInfo + ")"
                           : "driver version " + std::to_string(base.driverVersion);
  if (has_driver) info.mesa_release = parse_mesa_release(driver.driverInfo);
  // llvmpipe's gallivm ends any shader loop after 65535 iterations (LP_MAX_TGSI_LOOP_ITERATIONS).
  const bool llvmpipe =
      (has_driver && driver.driverID == VK_DRIVER_ID_MESA_LLVMPIPE) || info.name.find("llvmpipe") != std::string::npos;

  const VkPhysicalDeviceLimits& l = base.limits;
  Limits& lim = info.limits;
  for (int i = 0; i < 3; ++i) {
    lim.max_workgroup_count[i] = l.maxComputeWorkGroupCount[i];
    lim.max_workgroup_size[i] = l.maxComputeWorkGroupSize[i];
  }
  lim.max_workgroup_invocations = l.maxComputeWorkGroupInvocations;
  lim.max_shared_memory = l.maxComputeSharedMemorySize;
  lim.max_storage_buffer_range = l.maxStorageBufferRange;
  lim.max_push_constants = l.maxPushConstantsSize;
  lim.min_storage_buffer_offset_alignment = l.minStorageBufferOffsetAlignment;
  lim.max_uniform_buffer_range = l.maxUniformBufferRange;
  lim.min_uniform_buffer_offset_alignment = l.minUniformBufferOffsetAlignment;
  lim.max_texel_buffer_elements = l.maxTexelBufferElements;
  lim.min_texel_buffer_offset_alignment = l.minTexelBufferOffsetAlignment;
  lim.max_memory_allocation_count = l.maxMemoryAllocationCount;
  lim.max_memory_allocation_size = maint3.maxMemoryAllocationSize;
  lim.max_loop_iterations = llvmpipe ? 65535 : UINT32_MAX;
  lim.subgroup_size = subgroup.subgroupSize;
  lim.min_subgroup_size = info.subgroup_size_control ? sizectl.minSubgroupSize : subgroup.subgroupSize;
  lim.max_subgroup_size = info.subgroup_size_control ? sizectl.maxSubgroupSize : subgroup.subgroupSize;
  info.subgroup_arithmetic = (subgroup.supportedStages & VK_SHADER_STAGE_COMPUTE_BIT) &&
                             (subgroup.supportedOperations & VK_SUBGROUP_FEATURE_ARITHMETIC_BIT);
  VkPhysicalDeviceFeatures features{};
  vkGetPhysicalDeviceFeatures(device, &features);
  info.shader_int64 = features.shaderInt64 == VK_TRUE;
  info.subgroup_shuffle = (subgroup.supportedStages & VK_SHADER_STAGE_COMPUTE_BIT) &&
                          (subgroup.supportedOperations & VK_SUBGROUP_FEATURE_SHUFFLE_BIT);
  info.subgroup_ballot = (subgroup.supportedStages & VK_SHADER_STAGE_COMPUTE_BIT) &&
                         (subgroup.supportedOperations & VK_SUBGROUP_FEATURE_BALLOT_BIT);
  info.timestamp_period_ns = l.timestampPeriod;

  // The compute queue: prefer a family without graphics (async compute), else any with compute.
  std::uint32_t nq = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(device, &nq, nullptr);
  std::vector<VkQueueFamilyProperties> families(nq);
  vkGetPhysicalDeviceQueueFamilyProperties(device, &nq, families.data());
  for (std::uint32_t i = 0; i < nq; ++i) {
    if (!(families[i].queueFlags & VK_QUEUE_COMPUTE_BIT)) continue;
    const bool dedicated = !(families[i].queueFlags & VK_QUEUE_GRAPHICS_BIT);
    if (info.compute_queue_family == UINT32_MAX || dedicated) {
      info.compute_queue_family = i;
      info.timestamp_valid_bits = families[i].timestampValidBits;
      if (dedicated) break;
    }
  }

  VkPhysicalDeviceMemoryProperties mem{};
  vkGetPhysicalDeviceMemoryProperties(device, &mem);
  for (std::uint32_t i = 0; i < mem.memoryHeapCount; ++i)
    info.heaps.push_back({mem.memoryHeaps[i].size, (mem.memoryHeaps[i].flags & VK_MEMORY_HEAP_DEVICE_LOCAL_BIT) != 0});
  return info;
}

std::uint32_t parse_mesa_release(const std::string& driver_info) {
  unsigned major = 0, minor = 0;
  if (std::sscanf(driver_info.c_str(), "Mesa %u.%u", &major, &minor) != 2 || major > 999 || minor > 99) return 0;
  return major * 100 + minor;
}

std::string describe(const DeviceInfo& info) {
  const Limits& l = info.limits;
  std::ostringstream s;
  s << info.index << ": " << info.name << "\n"
    << "   type " << info.type << ", Vulkan " << version_string(info.api_version) << ", " << info.driver << "\n"
    << "   workgroup count " << l.max_workgroup_count[0] << " x " << l.max_workgroup_count[1] << " x "
    << l.max_workgroup_count[2] << ", workgroup size " << l.max_workgroup_size[0] << " x " << l.max_workgroup_size[1]
    << " x " << l.max_workgroup_size[2] << ", " << l.max_workgroup_invocations << " invocations\n"
    << "   shared memory " << format_bytes(l.max_shared_memory) << ", storage buffer range "
    << format_bytes(static_cast<double>(l.max_storage_buffer_range)) << ", push constants " << l.max_push_constants
    << " B\n"
    << "   subgroup size " << l.subgroup_size << " (" << l.min_subgroup_size << ".." << l.max_subgroup_size << ")"
    << (info.subgroup_arithmetic ? ", arithmetic" : ", no arithmetic")
    << (info.subgroup_shuffle ? ", shuffle" : ", no shuffle") << (info.shader_int64 ? ", int64" : "") << ", timestamps "
    << (info.timestamp_valid_bits ? std::to_string(info.timestamp_period_ns) + " ns/tick" : std::string("none"))
    << "\n   memory:";
  for (const auto& h : info.heaps)
    s << " " << format_bytes(static_cast<double>(h.size)) << (h.device_local ? " device-local" : " host");
  s << ", at most " << l.max_memory_allocation_count << " allocations";
  if (l.max_loop_iterations != UINT32_MAX)
    s << "\n   shader loops end after " << l.max_loop_iterations << " iterations";
  return s.str();
}

}  // namespace ptn::rt
