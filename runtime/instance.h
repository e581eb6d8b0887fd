// The Vulkan instance: loader, optional validation with synchronization checks, device listing.
#pragma once

#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include "runtime/device_info.h"
#include "runtime/vulkan.h"

namespace ptn::rt {

struct InstanceOptions {
  // Enable VK_LAYER_KHRONOS_validation with synchronization validation. Also
  // switched on by the environment variable PTN_VALIDATION=1.
  bool validation = false;
  // Print validation messages to stderr as they arrive (they are always recorded).
  bool print_messages = true;
};

// Owns the VkInstance and the validation messenger.
class Instance {
 public:
  explicit Instance(InstanceOptions options = {});
  ~Instance();
  Instance(const Instance&) = delete;
  Instance& operator=(const Instance&) = delete;

  VkInstance handle() const { return instance_; }
  std::uint32_t api_version() const { return api_version_; }
  bool validation() const { return validation_; }

  // Every physical device, in the loader's order; throws if there is none.
  const std::vector<DeviceInfo>& devices() const { return devices_; }

  // Picks a device by index ("1") or name substring ("llvmpipe", case-insensitive).
  // An empty selector reads PTN_DEVICE, then prefers discrete, integrated, virtual, CPU;
  // with spread >= 0 it takes the spread-th device of the preferred type, modulo their
  // number (one device for each of several processes on a machine).
  const DeviceInfo& select(const std::string& selector, int spread = -1) const;

  // Validation warnings and errors received so far; take() clears them.
  std::vector<std::string> validation_messages() const;
  std::vector<std::string> take_validation_messages();
  // Messages of instances already destroyed that nobody took: a test harness
  // checks this at exit, so that no message can pass unnoticed.
  static std::size_t unclaimed_validation_messages();

 private:
  static VKAPI_ATTR VkBool32 VKAPI_CALL on_message(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                   VkDebugUtilsMessageTypeFlagsEXT types,
                                                   const VkDebugUtilsMessengerCallbackDataEXT* data, void* user);

  VkInstance instance_ = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
  std::uint32_t api_version_ = 0;
  bool validation_ = false;
  bool print_messages_ = true;
  std::vector<DeviceInfo> devices_;
  mutable std::mutex messages_mutex_;
  std::vector<std::string> messages_;
};

// True when the environment variable `name` is set to something other than "" or "0".
bool env_flag(const char* name);

}  // namespace ptn::rt
