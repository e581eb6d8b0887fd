// Errors of the runtime: exceptions carrying one line a user can act on.
#pragma once

#include <stdexcept>
#include <string>

#include "runtime/vulkan.h"

namespace ptn::rt {

// Any failure the runtime reports; what() is a one-line message with a remedy.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The device stopped responding (driver reset, GPU hang, unplugged eGPU).
class DeviceLostError : public Error {
 public:
  using Error::Error;
};

// An allocation did not fit in device (or host) memory.
class OutOfMemoryError : public Error {
 public:
  using Error::Error;
};

// The symbolic name of a VkResult, for example "VK_ERROR_DEVICE_LOST".
const char* result_name(VkResult result);

// Throws the matching Error subclass when `result` is an error; `what` names the call.
void check(VkResult result, const std::string& what);

// Formats a byte count as "12.3 MiB".
std::string format_bytes(double bytes);

}  // namespace ptn::rt
