#include "runtime/loader.h"

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <system_error>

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

std::string lavapipe_cache_dir(const char* width, const char* caps, const std::string& cache_home) {
  const auto set = [](const char* v) { return v && *v; };
  if (cache_home.empty() || (!set(width) && !set(caps))) return {};
  std::string name = std::string("ptn-lavapipe-") + (set(width) ? width : "default");
  if (set(caps)) name += std::string("-") + caps;
  for (char& c : name) {
    const bool plain =
        (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '_' || c == '-';
    if (!plain) c = '_';
  }
  return cache_home + "/" + name;
}

void separate_shader_caches() {
#ifndef _WIN32  // no setenv; prefer_wide_cpu_vectors() sets no width there either
  if (std::getenv("MESA_SHADER_CACHE_DIR") || std::getenv("MESA_GLSL_CACHE_DIR")) return;
  std::string home;
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg) {
    home = xdg;
  } else if (const char* user = std::getenv("HOME"); user && *user) {
    home = std::string(user) + "/.cache";
  }
  const std::string dir =
      lavapipe_cache_dir(std::getenv("LP_NATIVE_VECTOR_WIDTH"), std::getenv("GALLIUM_OVERRIDE_CPU_CAPS"), home);
  if (dir.empty()) return;
  std::error_code ec;                            // where it cannot be made, Mesa runs without a disk cache
  std::filesystem::create_directories(dir, ec);  // Mesa makes only the last level
  setenv("MESA_SHADER_CACHE_DIR", dir.c_str(), /*overwrite=*/0);
#endif
}

void load_vulkan() {
  static std::once_flag once;
  static bool ok = false;
  std::call_once(once, [] {
    prefer_wide_cpu_vectors();
    separate_shader_caches();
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
