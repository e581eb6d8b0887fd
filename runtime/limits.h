// The device limits the runtime respects, as queried, optionally lowered for testing.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>

namespace ptn::rt {

// The limits that decide how kernels are dispatched and bound.
struct Limits {
  std::array<std::uint32_t, 3> max_workgroup_count{};
  std::array<std::uint32_t, 3> max_workgroup_size{};
  std::uint32_t max_workgroup_invocations = 0;
  std::uint32_t max_shared_memory = 0;         // bytes per workgroup
  std::uint64_t max_storage_buffer_range = 0;  // bytes one descriptor may cover
  std::uint32_t max_push_constants = 0;        // bytes
  std::uint64_t min_storage_buffer_offset_alignment = 1;
  std::uint64_t max_uniform_buffer_range = 0;  // bytes one uniform-buffer descriptor may cover
  std::uint64_t min_uniform_buffer_offset_alignment = 1;
  std::uint64_t max_texel_buffer_elements = 0;  // texels one texel-buffer view may cover
  std::uint64_t min_texel_buffer_offset_alignment = 1;
  std::uint32_t max_memory_allocation_count = 0;
  std::uint64_t max_memory_allocation_size = 0;
  // Loop iterations one invocation may run in total: llvmpipe (lavapipe) silently
  // ends loops after 65535; kernels split their work to stay below it.
  std::uint32_t max_loop_iterations = UINT32_MAX;
  std::uint32_t subgroup_size = 0;  // the size shaders run with
  std::uint32_t min_subgroup_size = 0;
  std::uint32_t max_subgroup_size = 0;
};

// Lowered limits, so that tests can prove splitting and checks work on a big device.
// Each value, when set, replaces the device's limit only if it is smaller.
struct LimitOverrides {
  std::optional<std::uint32_t> max_workgroup_count;  // all three dimensions
  std::optional<std::uint32_t> max_workgroup_invocations;
  std::optional<std::uint32_t> max_shared_memory;
  std::optional<std::uint64_t> max_storage_buffer_range;
  std::optional<std::uint32_t> max_loop_iterations;
  std::optional<std::uint64_t> max_texel_buffer_elements;

  // Parses "workgroup_count=65535,storage_buffer_range=64M,shared_memory=16K,invocations=128"
  // (and loop_iterations=N, texel_buffer_elements=N).
  static LimitOverrides parse(const std::string& text);
};

// Returns `limits` with `overrides` applied (never raising a limit).
Limits apply(Limits limits, const LimitOverrides& overrides);

}  // namespace ptn::rt
