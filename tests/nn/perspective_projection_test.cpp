// Perspective projection: the forward and backward kernels against their double
// references on awkward shapes, finite-difference gradients, and bit-identical results.
// The camera's own tests are in camera_test.cpp.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <tuple>

#include "nn/perspective_projection.h"
#include "tests/vk_test.h"

namespace ptn::test {
namespace {

using nn::CameraPreset;
using nn::Shape;

struct Problem {
  Shape volume;  // [B, 1, D, H, W]
  std::uint32_t views = 0;
  nn::SamplingGrid grid;
  std::vector<float> values, cameras;

  std::uint32_t objects() const { return volume[0]; }
  Shape images() const { return {volume[0], views, grid.height, grid.width}; }
  std::vector<double> cameras_double() const { return {cameras.begin(), cameras.end()}; }
  std::vector<double> values_double() const { return {values.begin(), values.end()}; }
};

// Views 0 .. views-1 of the preset's camera, azimuths `step` apart, and uniform random values.
Problem problem(Shape volume, std::uint32_t views, CameraPreset preset, std::uint32_t depth, std::uint32_t height,
                std::uint32_t width, std::uint32_t seed, float lo = 0.0f, float hi = 1.0f, double step = 15.0) {
  const nn::Camera camera = nn::camera_preset(preset);
  Problem p{volume, views, nn::sampling_grid(camera, depth, height, width), {}, {}};
  p.values = random_floats(nn::numel(volume), seed, lo, hi);
  p.cameras = nn::projection_cameras(camera, nn::view_set(views, 30.0, step), volume[0]);
  return p;
}

// A smooth volume in [0.2, 0.8]: sums of waves of random direction and phase.
std::vector<float> smooth_values(const Shape& s, std::uint32_t seed) {
  const auto r = random_floats(4 * 3, seed, -3.0f, 3.0f);
  std::vector<float> v(nn::numel(s));
  std::size_t n = 0;
  for (std::uint32_t b = 0; b < s[0]; ++b)
    for (std::uint32_t d = 0; d < s[2]; ++d)
      for (std::uint32_t h = 0; h < s[3]; ++h)
        for (std::uint32_t w = 0; w < s[4]; ++w) {
          const double p[3] = {nn::align_corners_to_normalized(d, s[2]), nn::align_corners_to_normalized(h, s[3]),
                               nn::align_corners_to_normalized(w, s[4])};
          double x = 0;
          for (int k = 0; k < 3; ++k)
            x += std::sin(r[4 * k] * p[0] + r[4 * k + 1] * p[1] + r[4 * k + 2] * p[2] + r[4 * k + 3] + b);
          v[n++] = static_cast<float>(0.5 + 0.1 * x);
        }
  return v;
}

struct Forward {
  std::vector<float> silhouettes;
  std::vector<std::uint32_t> argmax;
};

// Runs the kernels on `ctx`, each in a graph of its own.
class Device {
 public:
  Device(rt::Context& ctx, const Problem& p)
      : ctx_(ctx),
        p_(p),
        volume_(ctx, p.volume, "volume"),
        cameras_(ctx, {p.objects(), p.views, 4, 4}, "cameras"),
        silhouettes_(ctx, p.images(), "silhouettes"),
        grad_(ctx, p.images(), "grad_silhouettes"),
        grad_volume_(ctx, p.volume, "grad_volume"),
        argmax_(ctx.buffer(nn::numel(p.images()) * 4, rt::MemoryKind::Device, "argmax")),
        scratch_(ctx.buffer(nn::perspective_projection_backward_scratch_bytes(p.volume), rt::MemoryKind::Device,
                            "scratch")) {
    ctx.upload(volume_.buffer(), p.values);
    ctx.upload(cameras_.buffer(), p.cameras);
  }

  Forward forward() {
    rt::Graph g(ctx_);
    nn::perspective_projection_forward(g, volume_, cameras_, p_.grid, silhouettes_, argmax_);
    g.run();
    return {ctx_.download<float>(silhouettes_.buffer()), ctx_.download<std::uint32_t>(argmax_)};
  }

  // Backward of the last forward's argmax; `initial` is what grad_volume holds before.
  std::vector<float> backward(const std::vector<float>& grad, bool accumulate = false,
                              const std::vector<float>& initial = {}) {
    ctx_.upload(grad_.buffer(), grad);
    if (accumulate) ctx_.upload(grad_volume_.buffer(), initial);
    rt::Graph g(ctx_);
    nn::perspective_projection_backward(g, grad_, argmax_, cameras_, p_.grid, scratch_, grad_volume_, accumulate);
    g.run();
    return ctx_.download<float>(grad_volume_.buffer());
  }

 private:
  rt::Context& ctx_;
  const Problem& p_;
  nn::Tensor volume_, cameras_, silhouettes_, grad_, grad_volume_;
  rt::Buffer argmax_, scratch_;
};

double max_abs(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

// Forward and backward against the references. Silhouettes within `tol` (absolute);
// the device's argmax must pick a sample within `tol` of the maximum (ties may
// break differently in float); the volume gradient, from the device's argmax,
// within tol times the largest gradient.
void expect_matches_reference(rt::Context& ctx, const Problem& p, double tol) {
  Device dev(ctx, p);
  const Forward got = dev.forward();
  const auto values = p.values_double(), cameras = p.cameras_double();
  const nn::ProjectionReference want =
      nn::perspective_projection_forward_reference(values, p.volume, cameras, p.views, p.grid);
  const std::uint32_t pixels = p.grid.height * p.grid.width;
  double worst = 0, worst_argmax = 0;
  for (std::size_t n = 0; n < want.silhouettes.size(); ++n) {
    worst = std::max(worst, std::abs(got.silhouettes[n] - want.silhouettes[n]));
    ASSERT_LT(got.argmax[n], p.grid.depth) << "pixel " << n;
    const auto image = static_cast<std::uint32_t>(n / pixels), pixel = static_cast<std::uint32_t>(n % pixels);
    const double at = nn::perspective_projection_sample_reference(
        values, p.volume, cameras, p.views, p.grid, image, got.argmax[n], pixel / p.grid.width, pixel % p.grid.width);
    worst_argmax = std::max(worst_argmax, want.silhouettes[n] - at);
  }
  EXPECT_LE(worst, tol) << "silhouettes";
  EXPECT_LE(worst_argmax, tol) << "value at the device's argmax below the maximum";

  const auto grad = random_floats(want.silhouettes.size(), 77, -1.0f, 1.0f);
  const std::vector<float> grad_volume = dev.backward(grad);
  const std::vector<double> want_grad = nn::perspective_projection_backward_reference(
      {grad.begin(), grad.end()}, got.argmax, cameras, p.views, p.grid, p.volume);
  const double scale = std::max(1.0, max_abs(want_grad));
  double worst_grad = 0;
  for (std::size_t n = 0; n < want_grad.size(); ++n)
    worst_grad = std::max(worst_grad, std::abs(grad_volume[n] - want_grad[n]));
  EXPECT_LE(worst_grad, tol * scale) << "volume gradient (largest " << max_abs(want_grad) << ")";
}

// ---- kernels against the references ----

class PerspectiveProjectionTest : public VkTest {};

// Float sample positions are off by about 1e-5 voxel (the ray origin, at the camera,
// lies some 65 voxels away), which moves values in [-1, 1] by up to that much.
constexpr double kTolerance = 5e-5;

TEST_F(PerspectiveProjectionTest, PaperShapeMatchesTheReference) {
  expect_matches_reference(ctx(), problem({6, 1, 32, 32, 32}, 24, CameraPreset::Contained, 32, 32, 32, 1), kTolerance);
}

TEST_F(PerspectiveProjectionTest, BatchOfOneWithTheOriginalCameraMatchesTheReference) {
  expect_matches_reference(ctx(), problem({1, 1, 32, 32, 32}, 24, CameraPreset::Original, 32, 32, 32, 2), kTolerance);
}

// Sizes that are no multiple of anything: 13x17x19 volumes, 11x9 images, 7 depth samples.
TEST_F(PerspectiveProjectionTest, AwkwardSizesMatchTheReference) {
  for (CameraPreset preset : {CameraPreset::Contained, CameraPreset::Original})
    expect_matches_reference(ctx(), problem({2, 1, 13, 17, 19}, 5, preset, 7, 11, 9, 3, 0.0f, 1.0f, 50.0), kTolerance);
}

// Negative values make the zero read outside the volume the maximum of many
// rays: the skipped samples must count as zeros, at the right index.
TEST_F(PerspectiveProjectionTest, SamplesOutsideTheVolumeCountAsZero) {
  for (CameraPreset preset : {CameraPreset::Contained, CameraPreset::Original})
    expect_matches_reference(ctx(), problem({3, 1, 16, 12, 20}, 7, preset, 24, 20, 28, 4, -1.0f, 0.5f, 35.0),
                             kTolerance);
}

TEST_F(PerspectiveProjectionTest, AccumulateAddsToTheVolumeGradient) {
  const Problem p = problem({2, 1, 9, 10, 11}, 4, CameraPreset::Contained, 8, 12, 10, 5);
  Device dev(ctx(), p);
  dev.forward();
  const auto grad = random_floats(nn::numel(p.images()), 6);
  const auto initial = random_floats(nn::numel(p.volume), 7);
  const auto once = dev.backward(grad);
  const auto added = dev.backward(grad, true, initial);
  for (std::size_t n = 0; n < once.size(); ++n) ASSERT_EQ(added[n], initial[n] + once[n]) << n;
}

// Integer sums cannot hold a NaN: a non-finite gradient poisons the whole result.
TEST_F(PerspectiveProjectionTest, NonFiniteGradientsMakeTheVolumeGradientNaN) {
  const Problem p = problem({2, 1, 9, 10, 11}, 4, CameraPreset::Contained, 8, 12, 10, 8);
  Device dev(ctx(), p);
  dev.forward();
  auto grad = random_floats(nn::numel(p.images()), 9);
  const auto finite = dev.backward(grad);
  EXPECT_TRUE(std::none_of(finite.begin(), finite.end(), [](float x) { return std::isnan(x); }));
  grad[100] = std::numeric_limits<float>::infinity();
  const auto poisoned = dev.backward(grad);
  EXPECT_TRUE(std::all_of(poisoned.begin(), poisoned.end(), [](float x) { return std::isnan(x); }));
}

// ---- gradients by finite differences ----

// f(V) = sum of g * silhouettes(V) is piecewise linear in V; away from ties its
// central difference is exact up to rounding.
struct GradientCheck {
  Problem p;
  std::vector<double> g, volume;

  double f(const std::vector<double>& v) const {
    const auto r = nn::perspective_projection_forward_reference(v, p.volume, p.cameras_double(), p.views, p.grid);
    double s = 0;
    for (std::size_t n = 0; n < g.size(); ++n) s += g[n] * r.silhouettes[n];
    return s;
  }
  std::vector<double> finite_differences(double eps) const {
    std::vector<double> out(volume.size()), v = volume;
    for (std::size_t n = 0; n < v.size(); ++n) {
      v[n] = volume[n] + eps;
      const double up = f(v);
      v[n] = volume[n] - eps;
      out[n] = (up - f(v)) / (2 * eps);
      v[n] = volume[n];
    }
    return out;
  }
  // The smallest gap between a pixel's best and second-best sample: how far from a tie.
  double tie_margin() const {
    double margin = 1e300;
    const auto cams = p.cameras_double();
    const std::uint32_t images = p.objects() * p.views;
    for (std::uint32_t image = 0; image < images; ++image)
      for (std::uint32_t i = 0; i < p.grid.height; ++i)
        for (std::uint32_t j = 0; j < p.grid.width; ++j) {
          // Zeros read outside the volume are constant, and the positive volume keeps the other samples above them.
          std::vector<double> s;
          for (std::uint32_t k = 0; k < p.grid.depth; ++k) {
            const double v =
                nn::perspective_projection_sample_reference(volume, p.volume, cams, p.views, p.grid, image, k, i, j);
            if (v != 0.0) s.push_back(v);
          }
          std::sort(s.begin(), s.end());
          if (s.size() >= 2) margin = std::min(margin, s.back() - s[s.size() - 2]);
        }
    return margin;
  }
};

GradientCheck gradient_check(CameraPreset preset, std::uint32_t seed) {
  GradientCheck c{problem({2, 1, 5, 6, 7}, 3, preset, 9, 6, 5, seed, 0.0f, 1.0f, 40.0), {}, {}};
  c.p.values = smooth_values(c.p.volume, seed);
  c.volume = c.p.values_double();
  const auto g = random_floats(nn::numel(c.p.images()), seed + 1, -1.0f, 1.0f);
  c.g.assign(g.begin(), g.end());
  return c;
}

constexpr double kEps = 1e-6;

TEST(PerspectiveProjectionGradient, ReferenceBackwardMatchesFiniteDifferences) {
  for (CameraPreset preset : {CameraPreset::Contained, CameraPreset::Original}) {
    const GradientCheck c = gradient_check(preset, 11);
    ASSERT_GT(c.tie_margin(), 10 * kEps);
    const auto argmax =
        nn::perspective_projection_forward_reference(c.volume, c.p.volume, c.p.cameras_double(), c.p.views, c.p.grid)
            .argmax;
    const auto analytic = nn::perspective_projection_backward_reference(c.g, argmax, c.p.cameras_double(), c.p.views,
                                                                        c.p.grid, c.p.volume);
    const auto fd = c.finite_differences(kEps);
    ASSERT_GT(max_abs(analytic), 0.1);
    for (std::size_t n = 0; n < fd.size(); ++n) EXPECT_NEAR(analytic[n], fd[n], 1e-8) << "voxel " << n;
  }
}

TEST_F(PerspectiveProjectionTest, DeviceBackwardMatchesFiniteDifferences) {
  for (CameraPreset preset : {CameraPreset::Contained, CameraPreset::Original}) {
    const GradientCheck c = gradient_check(preset, 12);
    ASSERT_GT(c.tie_margin(), 1e-5);  // far enough from ties for float to pick the same samples
    Device dev(ctx(), c.p);
    const Forward fwd = dev.forward();
    const auto want =
        nn::perspective_projection_forward_reference(c.volume, c.p.volume, c.p.cameras_double(), c.p.views, c.p.grid);
    ASSERT_EQ(fwd.argmax, want.argmax);
    const auto got = dev.backward({c.g.begin(), c.g.end()});
    const auto fd = c.finite_differences(kEps);
    ASSERT_GT(max_abs(fd), 0.1);
    // float weights and gradients: a few ulps of the largest contributions
    for (std::size_t n = 0; n < fd.size(); ++n) EXPECT_NEAR(got[n], fd[n], 1e-5) << "voxel " << n;
  }
}

// ---- determinism ----

bool same_bits(const void* a, const void* b, std::size_t bytes) { return std::memcmp(a, b, bytes) == 0; }

// The CPU devices' builds (the forward reading the volume as r32f texels, the resolve
// the sums as rgba32ui texels) and the storage builds, which a texel-buffer limit of 1
// forces here, give the same silhouettes, argmax and volume gradients.
TEST_F(PerspectiveProjectionTest, TexelAndStorageBuildsGiveTheSameBits) {
  const Problem p = problem({2, 1, 16, 16, 16}, 4, CameraPreset::Contained, 12, 16, 16, 10);
  const auto grad = random_floats(nn::numel(p.images()), 11);
  const auto initial = random_floats(nn::numel(p.volume), 12);
  const auto run = [&] {
    Device dev(ctx(), p);
    const Forward f = dev.forward();
    return std::tuple{f, dev.backward(grad), dev.backward(grad, true, initial)};
  };
  const auto [texel, texel_grad, texel_added] = run();
  lower_limits("texel_buffer_elements=1");
  const auto [storage, storage_grad, storage_added] = run();
  EXPECT_TRUE(same_bits(texel.silhouettes.data(), storage.silhouettes.data(), storage.silhouettes.size() * 4));
  EXPECT_EQ(texel.argmax, storage.argmax);
  EXPECT_GT(std::count_if(texel.silhouettes.begin(), texel.silhouettes.end(), [](float x) { return x != 0; }), 100);
  EXPECT_TRUE(same_bits(texel_grad.data(), storage_grad.data(), storage_grad.size() * 4));
  EXPECT_TRUE(same_bits(texel_added.data(), storage_added.data(), storage_added.size() * 4));
  EXPECT_GT(std::count_if(texel_grad.begin(), texel_grad.end(), [](float x) { return x != 0; }), 100);
}

TEST_F(PerspectiveProjectionTest, ForwardAndBackwardAreBitIdenticalRunAfterRun) {
  const Problem p = problem({6, 1, 32, 32, 32}, 24, CameraPreset::Contained, 32, 32, 32, 21);
  const auto grad = random_floats(nn::numel(p.images()), 22);
  Device dev(ctx(), p);
  const Forward first = dev.forward();
  const auto first_grad = dev.backward(grad);
  for (int run = 0; run < 3; ++run) {
    const Forward again = dev.forward();
    ASSERT_TRUE(same_bits(again.silhouettes.data(), first.silhouettes.data(), first.silhouettes.size() * 4));
    ASSERT_EQ(again.argmax, first.argmax);
    const auto again_grad = dev.backward(grad);
    ASSERT_TRUE(same_bits(again_grad.data(), first_grad.data(), first_grad.size() * 4)) << "run " << run;
  }
}

// Nothing depends on the workgroup size (nor, elsewhere, on the subgroup size): the
// forward's tiles only change which invocation does a pixel, the backward sums exactly.
// A lowered workgroup count also splits every dispatch into parts.
TEST_F(PerspectiveProjectionTest, ResultsDoNotDependOnTheWorkgroupSize) {
  const Problem p = problem({2, 1, 13, 17, 19}, 6, CameraPreset::Original, 9, 21, 23, 31);
  const auto grad = random_floats(nn::numel(p.images()), 32);
  Device dev(ctx(), p);
  const Forward a = dev.forward();
  const auto a_grad = dev.backward(grad);
  rt::ContextOptions o = validated();
  o.limits.max_workgroup_invocations = 8;
  o.limits.max_workgroup_count = 5;
  rt::Context small(o);
  Device dev_small(small, p);
  const Forward b = dev_small.forward();
  const auto b_grad = dev_small.backward(grad);
  EXPECT_TRUE(same_bits(a.silhouettes.data(), b.silhouettes.data(), a.silhouettes.size() * 4));
  EXPECT_EQ(a.argmax, b.argmax);
  EXPECT_TRUE(same_bits(a_grad.data(), b_grad.data(), a_grad.size() * 4));
  expect_clean(small);
}

// ---- errors ----

TEST_F(PerspectiveProjectionTest, WrongArgumentsGiveOneLineErrors) {
  const Problem p = problem({2, 1, 8, 8, 8}, 3, CameraPreset::Contained, 8, 6, 6, 41);
  nn::Tensor volume(ctx(), p.volume, "volume"), cameras(ctx(), {2, 3, 4, 4}, "cameras");
  nn::Tensor silhouettes(ctx(), p.images(), "silhouettes");
  rt::Buffer argmax = ctx().buffer(nn::numel(p.images()) * 4, rt::MemoryKind::Device, "argmax");
  rt::Graph g(ctx());
  const auto forward = [&](const nn::TensorView& v, const nn::TensorView& c, const nn::SamplingGrid& grid,
                           const nn::TensorView& s, rt::BufferView a) {
    return error_of([&] { nn::perspective_projection_forward(g, v, c, grid, s, a); });
  };
  nn::TensorView flat = volume;
  flat.shape = {2, 8, 8, 8};
  EXPECT_NE(forward(flat, cameras, p.grid, silhouettes, argmax).find("expected [B, 1, D, H, W]"), std::string::npos);
  nn::TensorView three = cameras;
  three.shape = {2, 3, 3, 4};
  EXPECT_NE(
      forward(volume, three, p.grid, silhouettes, argmax).find("cameras has shape [2, 3, 3, 4], expected [2, 3, 4, 4]"),
      std::string::npos);
  nn::SamplingGrid wide = p.grid;
  wide.width = 7;
  EXPECT_NE(forward(volume, cameras, wide, silhouettes, argmax)
                .find("silhouettes has shape [2, 3, 6, 6], expected [2, 3, 6, 7]"),
            std::string::npos);
  nn::SamplingGrid one = p.grid;
  one.depth = 1;
  EXPECT_NE(forward(volume, cameras, one, silhouettes, argmax).find("at least 2 samples"), std::string::npos);
  nn::SamplingGrid backwards = p.grid;
  std::swap(backwards.near, backwards.far);
  EXPECT_NE(forward(volume, cameras, backwards, silhouettes, argmax).find("0 < near < far"), std::string::npos);
  EXPECT_NE(forward(volume, cameras, p.grid, silhouettes, argmax.view(0, 16)).find("argmax holds 4 uint32 values"),
            std::string::npos);
  rt::Buffer scratch =
      ctx().buffer(nn::perspective_projection_backward_scratch_bytes(p.volume), rt::MemoryKind::Device, "scratch");
  const std::string e =
      error_of([&] { nn::perspective_projection_backward(g, silhouettes, argmax, cameras, p.grid, scratch, flat); });
  EXPECT_NE(e.find("perspective_projection_backward: grad_volume has shape [2, 8, 8, 8]"), std::string::npos) << e;
  const std::string small = error_of([&] {
    nn::perspective_projection_backward(g, silhouettes, argmax, cameras, p.grid, scratch.view(0, 1024), volume);
  });
  EXPECT_NE(small.find("scratch of 1024 bytes, 24580 needed"), std::string::npos) << small;
  EXPECT_EQ(g.node_count(), 0u);
}

}  // namespace
}  // namespace ptn::test
