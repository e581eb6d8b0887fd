#include "runtime/loader.h"

#include <mutex>

#include "runtime/error.h"
#include "runtime/vulkan.h"

#if defined(_WIN32)
#define PTN_USE_VOLK_LOADER 1
#else
#include <dlfcn.h>
#endif

namespace ptn::rt {
namespace {

constexpr const char* kMissing =
    "the Vulkan loader (libvulkan.so.1) was not found or is unusable: install libvulkan1 and a driver "
    "(mesa-vulkan-drivers gives the CPU device)";

#ifndef PTN_USE_VOLK_LOADER
// volkInitialize() calls through a null vkGetInstanceProcAddr when a library of the
// right name lacks it, so the library is opened and checked here instead.
PFN_vkGetInstanceProcAddr open_loader() {
#if defined(__APPLE__)
  const char* names[] = {"libvulkan.1.dylib", "libvulkan.dylib", "libMoltenVK.dylib"};
#else
  const char* names[] = {"libvulkan.so.1", "libvulkan.so"};
#endif
  for (const char* name : names) {
    void* lib = dlopen(name, RTLD_NOW | RTLD_LOCAL);
    if (!lib) continue;
    if (auto gipa = reinterpret_cast<PFN_vkGetInstanceProcAddr>(dlsym(lib, "vkGetInstanceProcAddr"))) return gipa;
    dlclose(lib);
  }
  return nullptr;
}
#endif

}  // namespace

void load_vulkan() {
  static std::once_flag once;
  static bool ok = false;
  std::call_once(once, [] {
#ifdef PTN_USE_VOLK_LOADER
    ok = volkInitialize() == VK_SUCCESS;
#else
    if (PFN_vkGetInstanceProcAddr gipa = open_loader()) {
      volkInitializeCustom(gipa);
      ok = true;
    }
#endif
  });
  if (!ok) throw Error(kMissing);
}

}  // namespace ptn::rt
