// Device limits: lowered artificially to prove that dispatches are split and
// that what cannot be split is rejected with a clear error.
#include <cstdlib>

#include "nn/axpy.h"
#include "nn/conv_transpose3d.h"
#include "nn/fill.h"
#include "nn/linear.h"
#include "nn/reduce_sum.h"
#include "ptn_nn_shaders.h"
#include "runtime/device_info.h"
#include "runtime/dispatch_split.h"
#include "runtime/error.h"
#include "runtime/loader.h"
#include "shaders/axpy.h"
#include "tests/vk_test.h"

namespace ptn::test {
namespace {

TEST(SplitDispatch, PartsCoverEveryGroupOnceWithinTheLimit) {
  const std::array<std::uint32_t, 3> groups{10, 7, 3}, max{4, 3, 2};
  std::vector<int> seen(10 * 7 * 3, 0);
  for (const auto& p : rt::split_dispatch(groups, max)) {
    for (int d = 0; d < 3; ++d) ASSERT_LE(p.count[d], max[d]);
    for (std::uint32_t z = 0; z < p.count[2]; ++z)
      for (std::uint32_t y = 0; y < p.count[1]; ++y)
        for (std::uint32_t x = 0; x < p.count[0]; ++x)
          ++seen[((p.base[2] + z) * 7 + p.base[1] + y) * 10 + p.base[0] + x];
  }
  EXPECT_EQ(std::count(seen.begin(), seen.end(), 1), static_cast<long>(seen.size()));
  EXPECT_EQ(rt::split_dispatch(groups, max).size(), 3u * 3u * 2u);
  EXPECT_EQ(rt::split_dispatch({5, 1, 1}, {65535, 65535, 65535}).size(), 1u);
  EXPECT_TRUE(rt::split_dispatch({0, 1, 1}, {1, 1, 1}).empty());
}

// 11 workgroups against a limit of 3: four parts, each element added exactly once.
TEST(Limits, DispatchIsSplitUnderALoweredWorkgroupCount) {
  rt::Context ctx(lowered("workgroup_count=3"));
  ASSERT_EQ(ctx.limits().max_workgroup_count[0], 3u);
  const std::uint32_t n = 64 * 10 + 5;
  const auto xs = random_floats(n, 5);
  rt::Buffer x = ctx.buffer(n * 4, rt::MemoryKind::Device, "x"), y = ctx.buffer(n * 4, rt::MemoryKind::Device, "y");
  ctx.upload(x, xs);
  ctx.upload(y, std::vector<float>(n, 0.0f));
  rt::Graph g(ctx);
  nn::axpy(g, 1.0f, x, y, n);
  g.run();
  EXPECT_EQ(ctx.download<float>(y), xs);
  EXPECT_TRUE(ctx.instance().take_validation_messages().empty());
}

TEST(Limits, ReductionIsRightUnderSmallDeviceLimits) {
  rt::Context ctx(lowered("workgroup_count=5,invocations=32,shared_memory=64,storage_buffer_range=1M"));
  const auto xs = random_floats(100003, 6, 0.0f, 1.0f);
  const double want = nn::reduce_sum_reference(xs);
  EXPECT_NEAR(device_sum(ctx, xs), want, 1e-5 * want);
  EXPECT_TRUE(ctx.instance().take_validation_messages().empty());
}

// A transposed convolution's column buffer is (out channels x taps) x (objects x positions):
// here 8 x 27 x 64 floats, 55 KB an object. Under a 128 KiB range it is filled two objects
// at a time (found by the sanitizer job: ptn-eval's 24 views at once under 64 MiB).
TEST(Limits, TransposedConvolutionColumnsComeInPiecesUnderASmallRange) {
  rt::Context ctx(lowered("storage_buffer_range=128K"));
  const nn::Shape xs{5, 3, 4, 4, 4}, ws{3, 8, 3, 3, 3};
  nn::ConvTranspose3dParams p;
  p.stride = {2, 2, 2};
  p.padding = {1, 1, 1};
  p.activation = nn::Activation::Tanh;
  const nn::Shape ys = nn::conv_transpose3d_output_shape(xs, ws, p);
  const auto x = random_floats(nn::numel(xs), 7), w = random_floats(nn::numel(ws), 8), b = random_floats(8, 9);
  nn::Tensor tx(ctx, xs, "x"), tw(ctx, ws, "w"), tb(ctx, {8}, "b"), ty(ctx, ys, "y");
  ctx.upload(tx.buffer(), x);
  ctx.upload(tw.buffer(), w);
  ctx.upload(tb.buffer(), b);
  rt::Graph g(ctx);
  nn::conv_transpose3d_forward(g, tx, tw, tb, ty, p);
  EXPECT_EQ(g.node_count(), 6u);  // three pieces (2, 2 and 1 objects), each a GEMM and a col2im
  g.run();
  EXPECT_LT(rel_l2(ctx.download<float>(ty.buffer()),
                   nn::conv_transpose3d_forward_reference(to_double(x), xs, to_double(w), ws, to_double(b), p)),
            1e-5);
  EXPECT_TRUE(ctx.instance().take_validation_messages().empty());
}

TEST(Limits, ViewLargerThanStorageBufferRangeIsRejected) {
  rt::Context ctx(lowered("storage_buffer_range=4K"));
  rt::Buffer x = ctx.buffer(8192, rt::MemoryKind::Device, "x"), y = ctx.buffer(8192, rt::MemoryKind::Device, "y");
  rt::Graph g(ctx);
  const rt::Kernel& k = ctx.kernel(shaders::axpy);
  const std::string msg = error_of([&] {
    g.dispatch(k, {1, 1, 1}, {rt::in(x), rt::in(y), rt::out(y)}, shader::AxpyPush{2048, 1});
  });
  EXPECT_NE(msg.find("kernel 'axpy' binding 0"), std::string::npos) << msg;
  EXPECT_NE(msg.find("a view of 8192 bytes exceeds"), std::string::npos) << msg;
  EXPECT_NE(msg.find("maxStorageBufferRange"), std::string::npos) << msg;
  // The element-wise launchers split such views themselves (nn/stream.h).
  EXPECT_NO_THROW(nn::axpy(g, 1.0f, x, y, 2048));
  EXPECT_GE(g.node_count(), 2u);
}

TEST(Limits, WorkgroupLargerThanInvocationLimitIsRejected) {
  rt::Context ctx(lowered("invocations=32"));
  rt::KernelSpec spec;
  spec.workgroup = {8, 8, 1};
  const std::string msg = error_of([&] { ctx.kernel(shaders::axpy, spec); });
  EXPECT_NE(msg.find("workgroup of 64 invocations exceeds the device's 32 (maxComputeWorkGroupInvocations)"),
            std::string::npos)
      << msg;
  spec.workgroup = {64, 1, 1};
  EXPECT_NE(error_of([&] { ctx.kernel(shaders::axpy, spec); }).find("maxComputeWorkGroupSize"), std::string::npos);
  spec.workgroup = {32, 1, 1};
  EXPECT_NO_THROW(ctx.kernel(shaders::axpy, spec));
}

TEST(Limits, SharedMemoryBeyondTheLimitIsRejected) {
  rt::Context ctx(lowered("shared_memory=16"));
  rt::KernelSpec spec;
  spec.workgroup = {64, 1, 1};
  spec.constants = {{3, 8}};
  spec.shared_memory = 32;
  const std::string msg = error_of([&] { ctx.kernel(shaders::reduce_sum, spec); });
  EXPECT_NE(msg.find("maxComputeSharedMemorySize"), std::string::npos) << msg;
}

TEST(Limits, LavapipeLoopLimitIsKnown) {
  rt::Context ctx(lowered(""));
  if (ctx.info().name.find("llvmpipe") == std::string::npos) GTEST_SKIP() << "not lavapipe";
  EXPECT_EQ(ctx.limits().max_loop_iterations, 65535u);
}

// The runtime asks lavapipe for 512-bit vectors on AVX-512 hosts unless the user chose a
// width (runtime/loader.h); the device's name says which width it compiles for.
TEST(Limits, LavapipeUsesTheVectorWidthAsked) {
  rt::Context ctx(lowered(""));
  if (ctx.info().name.find("llvmpipe") == std::string::npos) GTEST_SKIP() << "not lavapipe";
  const char* width = std::getenv("LP_NATIVE_VECTOR_WIDTH");
  if (rt::cpu_has_avx512()) {
    ASSERT_NE(width, nullptr);
  }
  if (!width) GTEST_SKIP() << "no AVX-512 and no LP_NATIVE_VECTOR_WIDTH: lavapipe's own default";
  EXPECT_NE(ctx.info().name.find(std::string(width) + " bits"), std::string::npos) << ctx.info().name;
}

// Each vector width and instruction set lavapipe is asked for has its own shader cache
// (runtime/loader.h): Mesa's cache would hand one width's code to another.
TEST(Limits, LavapipeCacheDirectoryPerWidth) {
  EXPECT_EQ(rt::lavapipe_cache_dir("512", nullptr, "/c"), "/c/ptn-lavapipe-512");
  EXPECT_EQ(rt::lavapipe_cache_dir("256", "avx", "/c"), "/c/ptn-lavapipe-256-avx");
  EXPECT_EQ(rt::lavapipe_cache_dir(nullptr, "avx", "/c"), "/c/ptn-lavapipe-default-avx");
  EXPECT_EQ(rt::lavapipe_cache_dir("../x y", "", "/c"), "/c/ptn-lavapipe-.._x_y");
  EXPECT_EQ(rt::lavapipe_cache_dir(nullptr, "", "/c"), "");
  EXPECT_EQ(rt::lavapipe_cache_dir("512", nullptr, ""), "");
  rt::Context ctx(lowered(""));
  const char* width = std::getenv("LP_NATIVE_VECTOR_WIDTH");
  const char* dir = std::getenv("MESA_SHADER_CACHE_DIR");
  if (!width) GTEST_SKIP() << "no width asked";
  ASSERT_NE(dir, nullptr);
  if (std::string(dir).find("/ptn-lavapipe-") == std::string::npos) GTEST_SKIP() << "the user's own: " << dir;
  EXPECT_NE(std::string(dir).find(std::string("/ptn-lavapipe-") + width), std::string::npos) << dir;
}

// Kernels pick variants by lavapipe's Mesa release (nn/conv_gemm.cpp), read from driverInfo.
TEST(Limits, MesaReleaseFromDriverInfo) {
  EXPECT_EQ(rt::parse_mesa_release("Mesa 22.3.6 (LLVM 15.0.6)"), 2203u);
  EXPECT_EQ(rt::parse_mesa_release("Mesa 25.0.7-2~bpo12+1 (LLVM 15.0.6)"), 2500u);
  EXPECT_EQ(rt::parse_mesa_release("Mesa 24.10"), 2410u);
  EXPECT_EQ(rt::parse_mesa_release("550.54.14"), 0u);
  EXPECT_EQ(rt::parse_mesa_release("Mesa devel"), 0u);
  EXPECT_EQ(rt::parse_mesa_release(""), 0u);
  rt::Context ctx(lowered(""));
  if (ctx.info().name.find("llvmpipe") == std::string::npos) GTEST_SKIP() << "not lavapipe";
  EXPECT_GE(ctx.info().mesa_release, 2000u) << ctx.info().driver;
}

// With at most 10 loop iterations per invocation, a 100-long dot product runs in
// parts that accumulate, with bias and activation applied once, at the end.
TEST(Limits, GemmSumsAreSplitUnderALoweredLoopLimit) {
  rt::Context ctx(lowered("loop_iterations=10"));
  const nn::Shape xs{3, 100}, ws{20, 100};
  const auto x = random_floats(300, 1), w = random_floats(2000, 2), b = random_floats(20, 3);
  nn::Tensor tx(ctx, xs, "x"), tw(ctx, ws, "w"), tb(ctx, {20}, "b"), ty(ctx, {3, 20}, "y"), tdw(ctx, ws, "dw");
  ctx.upload(tx.buffer(), x);
  ctx.upload(tw.buffer(), w);
  ctx.upload(tb.buffer(), b);
  for (auto v : {nn::GemmVariant::Lanes, nn::GemmVariant::Tiled, nn::GemmVariant::Columns}) {
    rt::Graph g(ctx);
    nn::linear_forward(g, tx, tw, tb, ty, {nn::Activation::Tanh, v});
    g.run();
    if (v == nn::GemmVariant::Lanes) {
      EXPECT_EQ(g.node_count(), 5u);  // parts of 20 k: half the limit, 4 k per iteration
    }
    if (v == nn::GemmVariant::Columns) {
      EXPECT_EQ(g.node_count(), 20u);  // parts of 5 k: one k per iteration
    }
    EXPECT_LT(
        rel_l2(ctx.download<float>(ty.buffer()),
               nn::linear_forward_reference(to_double(x), xs, to_double(w), ws, to_double(b), nn::Activation::Tanh)),
        1e-6);
  }
  EXPECT_TRUE(ctx.instance().take_validation_messages().empty());
}

// PTN_GEMM_VARIANT replaces Auto: columns splits the same sum into 20 parts, not 5.
TEST(Limits, GemmVariantFromTheEnvironment) {
  rt::Context ctx(lowered("loop_iterations=10"));
  nn::Tensor x(ctx, {3, 100}, "x"), w(ctx, {20, 100}, "w"), y(ctx, {3, 20}, "y");
  const auto nodes = [&](const char* variant) {
    ::setenv("PTN_GEMM_VARIANT", variant, 1);
    struct Unset {
      ~Unset() { ::unsetenv("PTN_GEMM_VARIANT"); }
    } unset;
    rt::Graph g(ctx);
    nn::linear_forward(g, x, w, {}, y, {});
    return g.node_count();
  };
  EXPECT_EQ(nodes("lanes"), 5u);
  EXPECT_EQ(nodes("columns"), 20u);
  EXPECT_NE(error_of([&] { nodes("fast"); }).find("PTN_GEMM_VARIANT is \"fast\"; expected lanes, tiled or columns"),
            std::string::npos);
}

TEST(Limits, OverridesOnlyLowerLimits) {
  rt::Context ctx(lowered("workgroup_count=4000000000"));
  EXPECT_EQ(ctx.limits().max_workgroup_count, ctx.info().limits.max_workgroup_count);
}

TEST(Limits, EnvironmentVariableLowersLimits) {
  ::setenv("PTN_LIMITS", "workgroup_count=65535,storage_buffer_range=64M,shared_memory=16K,invocations=128", 1);
  rt::Context ctx(rt::ContextOptions{});
  ::unsetenv("PTN_LIMITS");
  EXPECT_LE(ctx.limits().max_workgroup_count[0], 65535u);
  EXPECT_LE(ctx.limits().max_storage_buffer_range, 64u << 20);
  EXPECT_LE(ctx.limits().max_shared_memory, 16u << 10);
  EXPECT_LE(ctx.limits().max_workgroup_invocations, 128u);
}

TEST(Limits, ParseRejectsNonsense) {
  EXPECT_THROW(rt::LimitOverrides::parse("workgroup_count"), rt::Error);
  EXPECT_THROW(rt::LimitOverrides::parse("workgroup_count=-1"), rt::Error);
  EXPECT_THROW(rt::LimitOverrides::parse("workgroup_count=12Q"), rt::Error);
  EXPECT_THROW(rt::LimitOverrides::parse("colour=3"), rt::Error);
  EXPECT_EQ(*rt::LimitOverrides::parse("loop_iterations=100").max_loop_iterations, 100u);
  const auto o = rt::LimitOverrides::parse("storage_buffer_range=64M,shared_memory=16K");
  EXPECT_EQ(*o.max_storage_buffer_range, 64u << 20);
  EXPECT_EQ(*o.max_shared_memory, 16u << 10);
  EXPECT_FALSE(o.max_workgroup_count.has_value());
}

}  // namespace
}  // namespace ptn::test
