#include "runtime/error.h"

#include <cstdio>

namespace ptn::rt {

const char* result_name(VkResult result) {
  switch (result) {
#define PTN_RESULT(r) \
  case r: return #r;
    PTN_RESULT(VK_SUCCESS)
    PTN_RESULT(VK_NOT_READY)
    PTN_RESULT(VK_TIMEOUT)
    PTN_RESULT(VK_INCOMPLETE)
    PTN_RESULT(VK_ERROR_OUT_OF_HOST_MEMORY)
    PTN_RESULT(VK_ERROR_OUT_OF_DEVICE_MEMORY)
    PTN_RESULT(VK_ERROR_INITIALIZATION_FAILED)
    PTN_RESULT(VK_ERROR_DEVICE_LOST)
    PTN_RESULT(VK_ERROR_MEMORY_MAP_FAILED)
    PTN_RESULT(VK_ERROR_LAYER_NOT_PRESENT)
    PTN_RESULT(VK_ERROR_EXTENSION_NOT_PRESENT)
    PTN_RESULT(VK_ERROR_FEATURE_NOT_PRESENT)
    PTN_RESULT(VK_ERROR_INCOMPATIBLE_DRIVER)
    PTN_RESULT(VK_ERROR_TOO_MANY_OBJECTS)
    PTN_RESULT(VK_ERROR_FORMAT_NOT_SUPPORTED)
    PTN_RESULT(VK_ERROR_FRAGMENTED_POOL)
    PTN_RESULT(VK_ERROR_OUT_OF_POOL_MEMORY)
    PTN_RESULT(VK_ERROR_INVALID_SHADER_NV)
    PTN_RESULT(VK_ERROR_FRAGMENTATION)
    PTN_RESULT(VK_ERROR_UNKNOWN)
#undef PTN_RESULT
    default: return "VK_ERROR_(unrecognised)";
  }
}

void check(VkResult result, const std::string& what) {
  if (result >= 0) return;
  const std::string msg = what + " failed: " + result_name(result);
  switch (result) {
    case VK_ERROR_DEVICE_LOST:
      throw DeviceLostError(msg + " (the GPU was reset or removed; restart and resume from the last checkpoint)");
    case VK_ERROR_OUT_OF_DEVICE_MEMORY:
    case VK_ERROR_OUT_OF_HOST_MEMORY:
      throw OutOfMemoryError(msg + " (use a smaller batch or model, or another device)");
    case VK_ERROR_INCOMPATIBLE_DRIVER:
      throw Error(msg + " (no driver supports Vulkan 1.1; install mesa-vulkan-drivers or your GPU's driver)");
    default: throw Error(msg);
  }
}

std::string format_bytes(double bytes) {
  const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB"};
  int u = 0;
  while (bytes >= 1024.0 && u < 4) {
    bytes /= 1024.0;
    ++u;
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, u == 0 ? "%.0f %s" : "%.1f %s", bytes, units[u]);
  return buf;
}

}  // namespace ptn::rt
