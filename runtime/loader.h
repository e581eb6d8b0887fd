// Finds the Vulkan loader and hands its entry point to volk.
#pragma once

#include <string>

namespace ptn::rt {

// Loads libvulkan once per process, after prefer_wide_cpu_vectors() and
// separate_shader_caches(); throws Error when it is missing or unusable.
void load_vulkan();

// Whether this x86 CPU runs AVX-512 (F, VL, BW and DQ).
bool cpu_has_avx512();

// Sets LP_NATIVE_VECTOR_WIDTH=512 where the CPU has AVX-512 and the variable is unset:
// lavapipe (Mesa 22.3) compiles shaders for 256-bit vectors otherwise. The paper-size
// step took 0.75x its 256-bit time on a cpu family 26 host, each width compiled afresh,
// with byte-identical checkpoints (docs/benchmarks.md); LP_NATIVE_VECTOR_WIDTH=256 keeps
// the old width. It must run before the driver is loaded, which reads the variable once.
void prefer_wide_cpu_vectors();

// Where lavapipe's shaders compiled for this width and instruction set are cached:
// `cache_home`/ptn-lavapipe-WIDTH[-CAPS] for LP_NATIVE_VECTOR_WIDTH=WIDTH and
// GALLIUM_OVERRIDE_CPU_CAPS=CAPS (either may be null), "" where neither is set or
// `cache_home` is empty. Characters other than letters, digits, '.', '_' and '-' become '_'.
std::string lavapipe_cache_dir(const char* width, const char* caps, const std::string& cache_home);

// Mesa's on-disk cache keys lavapipe's machine code on the shader, not on the vector
// width, so a process at 256 bits ran the code a 512-bit one had cached, and the other way
// round (docs/benchmarks.md, "The shader cache"). Unless MESA_SHADER_CACHE_DIR or
// MESA_GLSL_CACHE_DIR is set, this points MESA_SHADER_CACHE_DIR at lavapipe_cache_dir()
// under $XDG_CACHE_HOME or ~/.cache, so each width keeps its own cache (every Mesa driver
// in the process, a GPU's too, then caches there); where neither the width nor the
// instruction set is set, Mesa's default cache stands. Runs after
// prefer_wide_cpu_vectors(), before the driver is loaded.
void separate_shader_caches();

}  // namespace ptn::rt
