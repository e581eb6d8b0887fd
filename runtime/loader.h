// Finds the Vulkan loader and hands its entry point to volk.
#pragma once

namespace ptn::rt {

// Loads libvulkan once per process; throws Error when it is missing or unusable.
void load_vulkan();

}  // namespace ptn::rt
