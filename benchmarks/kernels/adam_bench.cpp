// One Adam step over the PTN model's parameters (docs/training.md, weights and biases):
// encoder 19,381,888 (conv1-3, fc1, fc2, identity head) + voxel decoder 18,573,409 (fc,
// deconv1-3) = 37,955,297, in one flat buffer. (Until 2026-12-22 it also counted the
// pre-training model's viewpoint head, 524,800 more: 38,480,097.)
#include "bench_util.h"
#include "nn/adam.h"

namespace {

constexpr std::uint64_t layer(std::uint64_t fan_in, std::uint64_t out) { return fan_in * out + out; }

constexpr std::uint64_t kEncoder = layer(5 * 5 * 3, 64) + layer(5 * 5 * 64, 128) + layer(5 * 5 * 128, 256) +
                                   layer(16384, 1024) + layer(1024, 1024) + layer(1024, 512);
constexpr std::uint64_t kDecoder =
    layer(512, 3 * 3 * 3 * 512) + layer(4 * 4 * 4 * 512, 256) + layer(5 * 5 * 5 * 256, 96) + layer(6 * 6 * 6 * 96, 1);
static_assert(kEncoder == 19381888 && kDecoder == 18573409);

void BM_adam(benchmark::State& state) {
  using namespace ptn;
  rt::Context& ctx = bench::context();
  const nn::Shape s{static_cast<std::uint32_t>(kEncoder + kDecoder)};
  nn::Tensor p(ctx, s, "param"), g(ctx, s, "grad"), m(ctx, s, "m"), v(ctx, s, "v");
  for (nn::Tensor* t : {&p, &g, &m, &v}) ctx.upload(t->buffer(), std::vector<float>(t->numel(), 0.01f));
  rt::Buffer hyper = ctx.buffer(nn::kAdamHyperBytes, rt::MemoryKind::Device, "hyper");
  rt::Buffer nonfinite = ctx.buffer(sizeof(std::uint32_t), rt::MemoryKind::Device, "nonfinite");
  nn::adam_write_step(ctx, hyper, {}, 1);
  rt::Graph graph(ctx);
  nn::adam(graph, p, g, m, v, hyper, nonfinite, state.range(0) ? nn::WeightDecay::Decoupled : nn::WeightDecay::L2);
  bench::run_timed(state, graph);
}
// Arg: 0 L2 weight decay (the original), 1 decoupled (AdamW).
BENCHMARK(BM_adam)->Arg(0)->Arg(1)->Apply(ptn::bench::repeated);

}  // namespace
