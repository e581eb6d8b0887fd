// Test fixture: a fresh Context under validation with synchronization checks;
// any validation warning or error fails the test.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "nn/kernel_check.h"
#include "nn/parameters.h"
#include "nn/reduce_sum.h"
#include "nn/tensor.h"
#include "runtime/context.h"
#include "runtime/error.h"
#include "runtime/graph.h"

namespace ptn::test {

// Options of a validated context with lowered limits (rt::LimitOverrides::parse).
inline rt::ContextOptions lowered(const char* text) {
  rt::ContextOptions o;
  o.validation = true;
  o.limits = rt::LimitOverrides::parse(text);
  return o;
}

class VkTest : public ::testing::Test {
 protected:
  // Options for the fixture's context; tests that need other limits build their own.
  static rt::ContextOptions validated(rt::ContextOptions o = {}) {
    o.validation = true;
    return o;
  }

  void SetUp() override { ctx_ = std::make_unique<rt::Context>(validated()); }

  // Replaces the fixture's context by one with lowered limits.
  void lower_limits(const char* text) {
    expect_clean(*ctx_);
    ctx_ = std::make_unique<rt::Context>(lowered(text));
  }
  void TearDown() override {
    if (ctx_) expect_clean(*ctx_);
  }

  static void expect_clean(rt::Context& ctx) {
    const auto messages = ctx.instance().take_validation_messages();
    EXPECT_TRUE(messages.empty()) << messages.size() << " validation messages, first: " << messages.front();
  }

  rt::Context& ctx() { return *ctx_; }

  // A tensor of the fixture's context holding data.
  nn::Tensor upload(const nn::Shape& shape, const std::vector<float>& data, const char* name) {
    nn::Tensor t(ctx(), shape, name);
    ctx().upload(t.buffer(), data);
    return t;
  }

  std::unique_ptr<rt::Context> ctx_;
};

using nn::random_floats;

// Parameters of magnitude 1/sqrt(fan-in), for gradient checks of whole models: the
// default 0.02 leaves a tiny net's outputs flat (PTN's volume at sigmoid(0) = 0.5
// everywhere: all ties for the projection's argmax).
inline std::vector<float> spread_parameters(const nn::Parameters& p, std::uint32_t seed) {
  std::vector<float> v(p.size(), 0.0f);
  for (const auto& e : p.entries()) {
    const double fan_in = double(nn::numel(e.shape)) / e.shape[0];
    const auto r = random_floats(nn::numel(e.shape), seed++, -1.0f, 1.0f);
    for (std::size_t i = 0; i < r.size(); ++i)
      v[e.offset + i] = static_cast<float>(r[i] * (e.fan_in ? 1.7 / std::sqrt(fan_in) : 0.1));
  }
  return v;
}

// Relative L2 error of a device result against a double-precision reference.
// A whole model's gradient check, per parameter tensor: the device's gradient against the
// double reference's (relative L2 below device_tol), and the reference's against central
// differences of `loss` (step 1e-6) along a random direction within the tensor (within
// fd_rel relative plus fd_abs).
struct GradientTolerances {
  double device, fd_rel, fd_abs;
};
inline void expect_gradients_match(const nn::Parameters& p, const std::vector<float>& device_grad,
                                   const std::vector<double>& grad,
                                   const std::function<double(const std::vector<double>&)>& loss,
                                   const std::vector<double>& theta, std::uint32_t seed, GradientTolerances tol) {
  for (const auto& e : p.entries()) {
    const std::size_t n = nn::numel(e.shape);
    const auto at = static_cast<std::ptrdiff_t>(e.offset), end = static_cast<std::ptrdiff_t>(e.offset + n);
    const std::vector<double> want(grad.begin() + at, grad.begin() + end);
    EXPECT_LT(nn::relative_l2_error(std::vector<float>(device_grad.begin() + at, device_grad.begin() + end), want),
              tol.device)
        << e.name;
    const auto r = random_floats(n, seed++, -1.0f, 1.0f);
    std::vector<double> plus = theta, minus = theta;
    double analytic = 0;
    for (std::size_t i = 0; i < n; ++i) {
      analytic += want[i] * r[i];
      plus[e.offset + i] += 1e-6 * r[i];
      minus[e.offset + i] -= 1e-6 * r[i];
    }
    const double numeric = (loss(plus) - loss(minus)) / 2e-6;
    EXPECT_NEAR(numeric, analytic, tol.fd_rel * std::abs(analytic) + tol.fd_abs) << e.name;
  }
}

inline double rel_l2(const std::vector<float>& got, const std::vector<double>& want) {
  return nn::relative_l2_error(got, want);
}

inline std::vector<double> to_double(const std::vector<float>& v) { return {v.begin(), v.end()}; }

// Central difference of loss() with respect to v[i], in double precision.
inline double central_difference(const std::function<double()>& loss, std::vector<double>& v, std::size_t i,
                                 double h = 1e-5) {
  const double keep = v[i];
  v[i] = keep + h;
  const double up = loss();
  v[i] = keep - h;
  const double down = loss();
  v[i] = keep;
  return (up - down) / (2 * h);
}

// sum(r * y): the scalar whose gradient with respect to y is r.
inline double dot(const std::vector<double>& r, const std::vector<double>& y) {
  double s = 0;
  for (std::size_t i = 0; i < y.size(); ++i) s += r[i] * y[i];
  return s;
}

// Per-channel sums of a [batch][channels][positions] tensor: the bias gradient.
inline std::vector<double> channel_sums(const std::vector<float>& dy, std::size_t channels, std::size_t positions) {
  std::vector<double> s(channels, 0.0);
  for (std::size_t i = 0; i < dy.size(); ++i) s[(i / positions) % channels] += dy[i];
  return s;
}

// The message of the rt::Error that f throws, or "(no error)".
inline std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const rt::Error& e) {
    return e.what();
  }
  return "(no error)";
}

// Sums xs on the device with reduce_sum, in a graph of its own.
inline float device_sum(rt::Context& ctx, const std::vector<float>& xs) {
  const auto n = static_cast<std::uint32_t>(xs.size());
  rt::Buffer x = ctx.buffer(n * 4, rt::MemoryKind::Device, "x"), sum = ctx.buffer(4, rt::MemoryKind::Device, "sum");
  rt::Buffer scratch = ctx.buffer(nn::reduce_sum_scratch_bytes(ctx, n), rt::MemoryKind::Device, "scratch");
  ctx.upload(x, xs);
  rt::Graph g(ctx);
  nn::reduce_sum(g, x, n, scratch, sum);
  g.run();
  return ctx.download<float>(sum)[0];
}

}  // namespace ptn::test
