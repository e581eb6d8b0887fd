// stream: launches an element-wise kernel written with shaders/stream.glsl over `count`
// floats of each of its per-float arguments, in the build that suits the device: on CPU
// devices with 64-bit integers the `_cpu` build (texel loads, u64vec4 stores, 8 floats per
// invocation) for as much as its views allow, the storage build for the rest and on GPUs.
// Views beyond a device's descriptor ranges go in several launches; each launch's push
// struct gets its own count (every stream kernel's push struct starts with `uint count`).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "runtime/context.h"
#include "runtime/graph.h"
#include "runtime/shader_code.h"

namespace ptn::nn {

struct StreamArg {
  rt::Arg arg;
  bool per_float = true;    // false: bound whole in every launch (hyperparameters, flags)
  std::uint32_t words = 1;  // per_float: 32-bit words of the view per float of the count
};

// One launch: which build, and the floats [first, first + count) of every per-float view.
struct StreamLaunch {
  bool cpu = false;
  std::uint64_t first = 0;
  std::uint32_t count = 0;
};

// The launches covering `count` floats of `args`, with workgroups of `workgroup`
// invocations. Each launch fits maxComputeWorkGroupCount: the graph would record a larger
// one as several dispatches without barriers between them, each binding the whole views,
// which the synchronization validation rightly reports where a view is read and written.
std::vector<StreamLaunch> stream_launches(const rt::Context& context, const std::vector<StreamArg>& args,
                                          std::uint64_t count, std::uint32_t workgroup);

// Whether the CPU build of a kernel written with stream.glsl can take these views whole, in
// one launch: a CPU device with 64-bit integers, every view aligned for the build and within
// its texel-buffer and storage ranges (for kernels that index their views themselves).
bool stream_cpu_takes(const rt::Context& context, const std::vector<rt::BufferView>& views);

// Adds one dispatch per launch. `per_float` is the work of one float, for the profile.
template <class Push>
void stream(rt::Graph& graph, const rt::ShaderCode& storage, const rt::ShaderCode& cpu, rt::KernelSpec spec,
            std::uint64_t count, const std::vector<StreamArg>& args, Push push, rt::Work per_float,
            const std::string& name) {
  rt::Context& context = graph.context();
  for (const StreamLaunch& l : stream_launches(context, args, count, spec.workgroup[0])) {
    const rt::Kernel& k = context.kernel(l.cpu ? cpu : storage, spec);
    std::vector<rt::Arg> bound;
    for (const StreamArg& a : args) {
      rt::Arg b = a.arg;
      if (a.per_float)
        b.view = {b.view.buffer, b.view.offset + l.first * a.words * 4, std::uint64_t{l.count} * a.words * 4};
      bound.push_back(b);
    }
    push.count = l.count;
    const std::uint64_t invocations = l.cpu ? l.count / 8 : (std::uint64_t{l.count} + 3) / 4;
    graph.dispatch(k, k.groups_for({invocations, 1, 1}), std::move(bound), push,
                   {per_float.flops * l.count, per_float.bytes * l.count}, name);
  }
}

}  // namespace ptn::nn
