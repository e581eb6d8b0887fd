// Perspective projection at the paper's shape: 6 objects x 24 views of 32^3
// volumes through a 32^3 sampling grid (the Contained camera), forward and backward.
#include <cmath>

#include "bench_util.h"
#include "nn/perspective_projection.h"

namespace {

using namespace ptn;

constexpr std::uint32_t kObjects = 6, kViews = 24, kSize = 32;

// A blob of occupancy, as a decoder's sigmoid output might look, so that rays
// cross both empty and full space.
std::vector<float> blob_volume() {
  std::vector<float> v(std::size_t(kObjects) * kSize * kSize * kSize);
  std::size_t n = 0;
  for (std::uint32_t b = 0; b < kObjects; ++b)
    for (std::uint32_t d = 0; d < kSize; ++d)
      for (std::uint32_t h = 0; h < kSize; ++h)
        for (std::uint32_t w = 0; w < kSize; ++w) {
          const double x = nn::align_corners_to_normalized(d, kSize), y = nn::align_corners_to_normalized(h, kSize),
                       z = nn::align_corners_to_normalized(w, kSize);
          v[n++] = static_cast<float>(1.0 / (1.0 + std::exp(8.0 * (x * x + y * y + z * z - 0.5 - 0.05 * b))));
        }
  return v;
}

struct Setup {
  rt::Context& ctx = bench::context();
  nn::SamplingGrid grid = nn::sampling_grid(nn::camera_preset(), kSize, kSize, kSize);
  nn::Tensor volume{ctx, {kObjects, 1, kSize, kSize, kSize}, "volume"};
  nn::Tensor cameras{ctx, {kObjects, kViews, 4, 4}, "cameras"};
  nn::Tensor silhouettes{ctx, {kObjects, kViews, kSize, kSize}, "silhouettes"};
  nn::Tensor grad_silhouettes{ctx, {kObjects, kViews, kSize, kSize}, "grad_silhouettes"};
  nn::Tensor grad_volume{ctx, {kObjects, 1, kSize, kSize, kSize}, "grad_volume"};
  rt::Buffer argmax =
      ctx.buffer(std::uint64_t(kObjects) * kViews * kSize * kSize * 4, rt::MemoryKind::Device, "argmax");
  rt::Buffer scratch =
      ctx.buffer(nn::perspective_projection_backward_scratch_bytes(volume.shape()), rt::MemoryKind::Device, "scratch");

  Setup() {
    ctx.upload(volume.buffer(), blob_volume());
    const auto views = nn::view_set(kViews);
    ctx.upload(cameras.buffer(), nn::projection_cameras(nn::camera_preset(), views, kObjects));
    // A loss gradient's scale and signs: residuals in [-1, 1] over B K images.
    std::vector<float> grad(grad_silhouettes.numel());
    for (std::size_t i = 0; i < grad.size(); ++i) grad[i] = std::sin(0.37f * float(i)) / (kObjects * kViews);
    ctx.upload(grad_silhouettes.buffer(), grad);
  }
};

void BM_perspective_projection_forward(benchmark::State& state) {
  Setup s;
  rt::Graph graph(s.ctx);
  nn::perspective_projection_forward(graph, s.volume, s.cameras, s.grid, s.silhouettes, s.argmax);
  bench::run_timed(state, graph);
}
BENCHMARK(BM_perspective_projection_forward)->Apply(ptn::bench::repeated);

// The whole backward, or (`only`) its resolve pass alone.
void BM_perspective_projection_backward(benchmark::State& state, const char* only) {
  Setup s;
  {
    rt::Graph forward(s.ctx);  // the argmax the backward reads
    nn::perspective_projection_forward(forward, s.volume, s.cameras, s.grid, s.silhouettes, s.argmax);
    forward.run();
  }
  rt::Graph graph(s.ctx);
  nn::perspective_projection_backward(graph, s.grad_silhouettes, s.argmax, s.cameras, s.grid, s.scratch, s.grad_volume);
  bench::run_timed(state, graph, only);
}
BENCHMARK_CAPTURE(BM_perspective_projection_backward, all, "")->Apply(ptn::bench::repeated);
BENCHMARK_CAPTURE(BM_perspective_projection_backward, resolve, "(resolve)")->Apply(ptn::bench::repeated);

// Both in one graph, as a training step runs them (the target: 50 ms on lavapipe).
void BM_perspective_projection_forward_backward(benchmark::State& state) {
  Setup s;
  rt::Graph graph(s.ctx);
  nn::perspective_projection_forward(graph, s.volume, s.cameras, s.grid, s.silhouettes, s.argmax);
  nn::perspective_projection_backward(graph, s.grad_silhouettes, s.argmax, s.cameras, s.grid, s.scratch, s.grad_volume);
  bench::run_timed(state, graph);
}
BENCHMARK(BM_perspective_projection_forward_backward)->Apply(ptn::bench::repeated);

}  // namespace
