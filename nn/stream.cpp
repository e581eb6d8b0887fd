#include "nn/stream.h"

#include <algorithm>
#include <numeric>

#include "runtime/error.h"

namespace ptn::nn {
namespace {

// Bytes each launch's views must start on, in the storage build and the CPU build.
std::uint64_t storage_alignment(const rt::Limits& l) {
  return std::lcm<std::uint64_t>(4 * sizeof(float), std::max<std::uint64_t>(1, l.min_storage_buffer_offset_alignment));
}
std::uint64_t cpu_alignment(const rt::Limits& l) {
  return std::lcm(std::lcm<std::uint64_t>(8 * sizeof(float), storage_alignment(l)),
                  std::max<std::uint64_t>(1, l.min_texel_buffer_offset_alignment));
}

// Floats of each launch at most: a multiple of `align` bytes within `bytes`.
std::uint64_t chunk_floats(std::uint64_t bytes, std::uint64_t align) { return bytes / align * align / sizeof(float); }

}  // namespace

bool stream_cpu_takes(const rt::Context& context, const std::vector<rt::BufferView>& views) {
  const rt::Limits& l = context.limits();
  if (context.info().type != "CPU" || !context.info().shader_int64) return false;
  for (const rt::BufferView& v : views)
    if (v.offset % cpu_alignment(l) != 0 || v.size / 16 > l.max_texel_buffer_elements ||
        v.size > l.max_storage_buffer_range)
      return false;
  return true;
}

std::vector<StreamLaunch> stream_launches(const rt::Context& context, const std::vector<StreamArg>& args,
                                          std::uint64_t count, std::uint32_t workgroup) {
  const rt::Limits& l = context.limits();
  std::uint64_t words = 1;  // the most of any view, per float of the count
  for (const StreamArg& a : args) {
    if (!a.per_float) continue;
    if (a.arg.view.size < count * a.words * 4)
      throw rt::Error("stream kernel: a view holds " + std::to_string(a.arg.view.size / (a.words * 4)) + " floats, " +
                      std::to_string(count) + " needed");
    words = std::max<std::uint64_t>(words, a.words);
  }
  // The CPU build where every per-float view starts aligned for it: its body ends on a
  // boundary aligned for the storage build too, which takes the rest.
  const std::uint64_t ca = cpu_alignment(l);
  // Invocations one launch may have: 8 floats each in the CPU build, 4 in the storage build.
  const std::uint64_t groups = std::uint64_t{l.max_workgroup_count[0]} * workgroup;
  bool cpu = context.info().type == "CPU" && context.info().shader_int64;
  for (const StreamArg& a : args) cpu = cpu && (!a.per_float || a.arg.view.offset % ca == 0);
  std::uint64_t body = 0;
  std::vector<StreamLaunch> launches;
  if (cpu) {
    body = chunk_floats(count * sizeof(float), ca);
    const std::uint64_t most =
        chunk_floats(std::min<std::uint64_t>({l.max_storage_buffer_range / words,
                                              std::uint64_t{16} * l.max_texel_buffer_elements / words, 32 * groups}),
                     ca);
    if (most == 0) body = 0;
    for (std::uint64_t first = 0; first < body; first += most)
      launches.push_back({true, first, static_cast<std::uint32_t>(std::min(most, body - first))});
  }
  const std::uint64_t most =
      chunk_floats(std::min<std::uint64_t>(l.max_storage_buffer_range / words, 16ull * groups), storage_alignment(l));
  if (most == 0 && body < count)
    throw rt::Error("stream kernel: the device's workgroup count leaves no room for a launch");
  for (std::uint64_t first = body; first < count; first += most)
    launches.push_back({false, first, static_cast<std::uint32_t>(std::min(most, count - first))});
  return launches;
}

}  // namespace ptn::nn
