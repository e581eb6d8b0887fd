#include "runtime/loader.h"

#include <cstdlib>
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

bool cpu_has_avx512() {
#if (defined(__x86_64__) || defined(__i386__)) && (defined(__GNUC__) || defined(__clang__))
  return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
         __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512dq");
#else
  return false;
#endif
}

void prefer_wide_cpu_vectors() {
#ifndef _WIN32  // cpu_has_avx512() is false there
  if (cpu_has_avx512()) setenv("LP_NATIVE_VECTOR_WIDTH", "512", /*overwrite=*/0);
#endif
}

void load_vulkan() {
  static std::once_flag once;
  static bool ok = false;
  std::call_once(once, [] {
    prefer_wide_cpu_vectors();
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
