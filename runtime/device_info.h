// What a physical device is and can do, read once from Vulkan.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "runtime/limits.h"
#include "runtime/vulkan.h"

namespace ptn::rt {

struct MemoryHeapInfo {
  std::uint64_t size = 0;
  bool device_local = false;
};

struct DeviceInfo {
  std::uint32_t index = 0;  // position in the instance's enumeration
  VkPhysicalDevice handle = VK_NULL_HANDLE;
  std::string name;
  std::string type;    // "discrete GPU", "integrated GPU", "CPU", ...
  std::string driver;  // driver name and version string
  // A Mesa driver's release as major * 100 + minor (2203 for "Mesa 22.3.6" in driverInfo),
  // 0 for other drivers: lavapipe's code generation, and so the fastest kernel variant,
  // changes between releases.
  std::uint32_t mesa_release = 0;
  std::uint32_t api_version = 0;
  std::uint32_t compute_queue_family = UINT32_MAX;
  std::uint32_t timestamp_valid_bits = 0;  // 0: the compute queue cannot time nodes
  float timestamp_period_ns = 0.0f;
  bool subgroup_arithmetic = false;  // compute stage supports subgroupAdd and friends
  bool subgroup_shuffle = false;     // compute stage supports subgroupShuffle
  bool subgroup_ballot = false;      // compute stage supports subgroupBroadcast
  bool subgroup_size_control = false;
  bool shader_int64 = false;        // 64-bit integers in shaders (enabled when present)
  bool portability_subset = false;  // VK_KHR_portability_subset (MoltenVK) must be enabled
  Limits limits;
  std::vector<MemoryHeapInfo> heaps;
};

// major * 100 + minor from a driverInfo string that starts "Mesa X.Y", else 0.
std::uint32_t parse_mesa_release(const std::string& driver_info);

// Reads everything above for one physical device.
// `instance_version` caps which core-version structs may be queried.
DeviceInfo query_device_info(VkPhysicalDevice device, std::uint32_t index, std::uint32_t instance_version);

// Several lines describing the device: type, driver, and the limits that matter.
std::string describe(const DeviceInfo& info);

}  // namespace ptn::rt
