#include "nn/channels_last.h"

#include "nn/launch.h"
#include "ptn_nn_shaders.h"
#include "runtime/error.h"
#include "shaders/channels_last.h"

namespace ptn::nn {

void channels_last(rt::Graph& g, std::uint32_t batch, std::uint32_t channels, std::uint64_t positions, rt::BufferView x,
                   rt::BufferView y, std::string name) {
  const char* op = "channels_last";
  const std::uint64_t count = std::uint64_t{batch} * channels * positions;
  if (count == 0) throw rt::Error(std::string(op) + ": batch, channels and positions must be positive");
  // The shader's 32-bit indices.
  if (count >= (1ull << 31))
    throw rt::Error(std::string(op) + ": " + std::to_string(count) + " elements, at most 2^31 - 1 supported");
  check_floats(op, "x", x, count);
  check_floats(op, "y", y, count);
  const std::uint64_t bytes = count * sizeof(float);
  const rt::BufferView xv{x.buffer, x.offset, bytes}, yv{y.buffer, y.offset, bytes};
  check_no_overlap(op, "x", xv, "y", yv);
  rt::Context& ctx = g.context();
  const bool texel = ctx.info().shader_int64 && cpu_reads_texels(ctx, xv);  // its u64vec4 stores
  const std::uint32_t group = texel && channels % 8 == 0 && y.offset % 32 == 0 ? 8
                              : channels % 4 == 0 && y.offset % 16 == 0        ? 4
                                                                               : 1;
  rt::KernelSpec spec = elementwise_spec(ctx);
  spec.constants = {{3, group}};
  const rt::Kernel& k = ctx.kernel(texel ? shaders::channels_last_texel : shaders::channels_last, spec);
  const std::uint64_t wg = spec.workgroup[0];
  const std::array<std::uint32_t, 3> groups{static_cast<std::uint32_t>((positions + wg - 1) / wg), channels / group,
                                            batch};
  const shader::ChannelsLastPush push{channels, static_cast<std::uint32_t>(positions)};
  g.dispatch(k, groups, {rt::in(xv), rt::out(yv)}, push, {0, 2.0 * double(bytes)}, std::move(name));
}

std::vector<double> channels_last_reference(std::span<const double> x, std::uint32_t batch, std::uint32_t channels,
                                            std::uint64_t positions) {
  std::vector<double> y(x.size());
  for (std::uint64_t b = 0; b < batch; ++b)
    for (std::uint64_t c = 0; c < channels; ++c)
      for (std::uint64_t s = 0; s < positions; ++s)
        y[(b * positions + s) * channels + c] = x[(b * channels + c) * positions + s];
  return y;
}

}  // namespace ptn::nn
