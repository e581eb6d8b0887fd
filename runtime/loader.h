// Finds the Vulkan loader and hands its entry point to volk.
#pragma once

namespace ptn::rt {

// Loads libvulkan once per process, after prefer_wide_cpu_vectors(); throws Error when
// it is missing or unusable.
void load_vulkan();

// Whether this x86 CPU runs AVX-512 (F, VL, BW and DQ).
bool cpu_has_avx512();

// Sets LP_NATIVE_VECTOR_WIDTH=512 where the CPU has AVX-512 and the variable is unset:
// lavapipe (Mesa 22.3) compiles shaders for 256-bit vectors otherwise. The paper-size
// step took 0.81 s instead of 0.93 on a cpu family 26 host, with byte-identical
// checkpoints (docs/benchmarks.md); LP_NATIVE_VECTOR_WIDTH=256 keeps the old width. It
// must run before the driver is loaded, which reads the variable once.
void prefer_wide_cpu_vectors();

}  // namespace ptn::rt
