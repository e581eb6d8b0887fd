// Test fixture: a fresh Context under validation with synchronization checks;
// any validation warning or error fails the test.
#pragma once

#include <gtest/gtest.h>

#include <memory>
#include <random>
#include <vector>

#include "runtime/context.h"

namespace ptn::test {

class VkTest : public ::testing::Test {
 protected:
  // Options for the fixture's context; tests that need other limits build their own.
  static rt::ContextOptions validated(rt::ContextOptions o = {}) {
    o.validation = true;
    return o;
  }

  void SetUp() override { ctx_ = std::make_unique<rt::Context>(validated()); }
  void TearDown() override {
    if (ctx_) expect_clean(*ctx_);
  }

  static void expect_clean(rt::Context& ctx) {
    const auto messages = ctx.instance().take_validation_messages();
    EXPECT_TRUE(messages.empty()) << messages.size() << " validation messages, first: " << messages.front();
  }

  rt::Context& ctx() { return *ctx_; }

  std::unique_ptr<rt::Context> ctx_;
};

// Deterministic pseudo-random floats in [lo, hi).
inline std::vector<float> random_floats(std::size_t n, std::uint32_t seed, float lo = -1.0f, float hi = 1.0f) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> dist(lo, hi);
  std::vector<float> v(n);
  for (auto& x : v) x = dist(rng);
  return v;
}

}  // namespace ptn::test
