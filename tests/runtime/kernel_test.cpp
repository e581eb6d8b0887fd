// Kernels: interfaces reflected from SPIR-V, checks of launches against them,
// the kernel and pipeline caches.
#include <algorithm>
#include <filesystem>

#include "nn/axpy.h"
#include "ptn_nn_shaders.h"
#include "runtime/error.h"
#include "runtime/spirv_reflect.h"
#include "shaders/axpy.h"
#include "shaders/conv.h"
#include "tests/vk_test.h"

namespace ptn::test {
namespace {

// axpy's y in place: bound as input 1 and output 2 (shaders/stream.glsl).
TEST(Reflect, AxpyInterface) {
  const rt::ShaderInterface i = rt::reflect(shaders::axpy.span(), "axpy");
  ASSERT_EQ(i.bindings.size(), 3u);
  EXPECT_EQ(i.bindings[0].name.rfind("StreamIn", 0), 0u) << i.bindings[0].name;
  EXPECT_FALSE(i.bindings[0].writable);
  EXPECT_FALSE(i.bindings[1].writable);
  EXPECT_TRUE(i.bindings[2].writable);
  EXPECT_FALSE(i.bindings[2].readable);
  EXPECT_EQ(i.push_constant_size, 16 + sizeof(shader::AxpyPush));
  EXPECT_EQ(i.spec_ids, (std::set<std::uint32_t>{0, 1, 2}));
  EXPECT_FALSE(i.uses_subgroup_arithmetic);
}

// The CPU build of a stream kernel reads rgba32f texels and writes storage buffers.
TEST(Reflect, StreamCpuBuildBindsInputsAsTexelBuffers) {
  const rt::ShaderInterface i = rt::reflect(shaders::axpy_cpu.span(), "axpy_cpu");
  ASSERT_EQ(i.bindings.size(), 3u);
  EXPECT_EQ(i.bindings[0].texel_words, 4u);
  EXPECT_EQ(i.bindings[1].texel_words, 4u);
  EXPECT_EQ(i.bindings[2].texel_words, 0u);
  EXPECT_FALSE(i.bindings[2].readable);
}

// The projection resolve's CPU build reads its sums as rgba32ui texels (uint views).
TEST(Reflect, UintTexelBuffersAreWordTexels) {
  const rt::ShaderInterface i = rt::reflect(shaders::perspective_projection_backward_resolve_cpu.span(), "resolve");
  ASSERT_EQ(i.bindings.size(), 4u);
  EXPECT_EQ(i.bindings[0].texel_words, 4u);
  EXPECT_TRUE(i.bindings[0].texel_uint);
  EXPECT_EQ(i.bindings[1].texel_words, 0u);  // the flag, a storage buffer
  EXPECT_EQ(i.bindings[2].texel_words, 4u);
  EXPECT_FALSE(i.bindings[2].texel_uint);
}

TEST(Reflect, ReduceSumInterface) {
  const rt::ShaderInterface r = rt::reflect(shaders::reduce_sum.span(), "reduce_sum");
  EXPECT_TRUE(r.uses_subgroup_arithmetic);
  EXPECT_EQ(r.spec_ids.count(3), 1u);
}

// The three builds of a GEMM kernel differ only in how the inputs A and B are bound.
TEST(Reflect, TexelBuildBindsItsInputsAsTexelBuffers) {
  const rt::ShaderInterface s = rt::reflect(shaders::conv_gather.span(), "conv_gather");
  const rt::ShaderInterface t = rt::reflect(shaders::conv_gather_texel.span(), "conv_gather_texel");
  ASSERT_EQ(s.bindings.size(), 4u);
  ASSERT_EQ(t.bindings.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(s.bindings[i].texel_words, 0u);
    EXPECT_EQ(t.bindings[i].texel_words, i < 2 ? 1u : 0u) << i;
  }
  const rt::ShaderInterface t4 = rt::reflect(shaders::conv_gather_texel4.span(), "conv_gather_texel4");
  EXPECT_EQ(t4.bindings[0].texel_words, 4u);
  EXPECT_EQ(t4.bindings[1].texel_words, 1u);
  EXPECT_EQ(t.bindings[0].name, "weight");
  EXPECT_FALSE(t.bindings[0].writable);
  EXPECT_TRUE(t.bindings[3].writable);
  EXPECT_EQ(s.push_constant_size, t.push_constant_size);
  EXPECT_TRUE(t.uses_subgroup_shuffle);  // B is shared across the lanes
  EXPECT_TRUE(t.uses_subgroup_ballot);   // or broadcast
  EXPECT_FALSE(t.uses_subgroup_arithmetic);
}

TEST(Reflect, RejectsWordsThatAreNotSpirv) {
  const std::uint32_t junk[] = {0xdeadbeef, 1, 2, 3, 4, 5};
  EXPECT_NE(error_of([&] { rt::reflect(junk, "junk"); }).find("shader 'junk': not SPIR-V"), std::string::npos);
  // Cut inside the last instruction of more than one word.
  std::vector<std::uint32_t> cut(shaders::reduce_sum.words, shaders::reduce_sum.words + shaders::reduce_sum.word_count);
  std::size_t inside = 0;
  for (std::size_t at = 5; at < cut.size(); at += std::max<std::uint32_t>(1, cut[at] >> 16))
    if ((cut[at] >> 16) > 1) inside = at + 1;
  ASSERT_GT(inside, 5u);
  cut.resize(inside);
  EXPECT_NE(error_of([&] { rt::reflect(cut, "cut"); }).find("truncated"), std::string::npos);
}

TEST_F(VkTest, BadShaderCodeGivesAnErrorNotACrash) {
  const std::uint32_t junk[] = {0x07230203, 0x00010300, 0, 10, 0, 0x00020011};
  const rt::ShaderCode code{"broken", junk, 6};
  EXPECT_THROW(ctx().kernel(code), rt::Error);
}

TEST_F(VkTest, KernelCacheReturnsOnePipelinePerSpecialization) {
  rt::KernelSpec a, b;
  b.workgroup = {32, 1, 1};
  const rt::Kernel& k1 = ctx().kernel(shaders::axpy, a);
  const rt::Kernel& k2 = ctx().kernel(shaders::axpy, a);
  const rt::Kernel& k3 = ctx().kernel(shaders::axpy, b);
  EXPECT_EQ(&k1, &k2);
  EXPECT_NE(&k1, &k3);
  EXPECT_EQ(k3.groups_for({65, 1, 1})[0], 3u);
}

// conv_col2im: bindings readonly, readonly, read-write.
TEST_F(VkTest, LaunchesAreCheckedAgainstTheShader) {
  const rt::Kernel& k = ctx().kernel(shaders::conv_col2im);
  rt::Buffer x = ctx().buffer(256, rt::MemoryKind::Device, "x"), y = ctx().buffer(256, rt::MemoryKind::Device, "y");
  rt::Graph g(ctx());
  const shader::ConvPush push{};
  EXPECT_NE(error_of([&] {
              g.dispatch(k, {1, 1, 1}, {rt::out(x), rt::in(x), rt::inout(y)}, push);
            }).find("binding 0 (Input0): passed as out() but the shader declares it readonly"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              g.dispatch(k, {1, 1, 1}, {rt::in(x), rt::in(x), rt::in(y)}, push);
            }).find("read-write"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              g.dispatch(k, {1, 1, 1}, {rt::in(x)}, push);
            }).find("1 buffers given, the shader binds 3"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              g.dispatch(k, {1, 1, 1}, {rt::in(x), rt::in(x), rt::inout(y)}, 1.0f);
            }).find("push constants of 4 bytes given, the shader declares " + std::to_string(sizeof(shader::ConvPush))),
            std::string::npos);
  if (const auto align = ctx().limits().min_storage_buffer_offset_alignment; align >= 8) {
    EXPECT_NE(error_of([&] {
                g.dispatch(k, {1, 1, 1}, {rt::in(x.view(align / 2, 64)), rt::in(x), rt::inout(y)}, push);
              }).find("minStorageBufferOffsetAlignment"),
              std::string::npos);
  }
  EXPECT_NE(error_of([&] { nn::axpy(g, 1.0f, x, y, 65); }).find("axpy: x holds 64 floats, 65 needed"),
            std::string::npos);
  EXPECT_EQ(g.node_count(), 0u);
}

TEST_F(VkTest, TexelBufferViewsAreCheckedAgainstTheDeviceLimits) {
  lower_limits("texel_buffer_elements=16");
  const rt::Kernel& k = ctx().kernel(shaders::conv_gather_texel);
  rt::Buffer w = ctx().buffer(256, rt::MemoryKind::Device, "w"), y = ctx().buffer(256, rt::MemoryKind::Device, "y");
  rt::Graph g(ctx());
  const shader::ConvPush push{};
  const std::string msg = error_of([&] {
    g.dispatch(k, {1, 1, 1}, {rt::in(w), rt::in(w.view(0, 64)), rt::in(w), rt::out(y)}, push);
  });
  EXPECT_NE(msg.find("binding 0 (weight): a texel-buffer view of 256 bytes"), std::string::npos) << msg;
  EXPECT_NE(msg.find("at most 16 texels of 4 bytes (maxTexelBufferElements)"), std::string::npos) << msg;
  EXPECT_FALSE(rt::fits_texel_view(ctx().limits(), w.view()));
  EXPECT_TRUE(rt::fits_texel_view(ctx().limits(), w.view(0, 64)));
  EXPECT_FALSE(rt::fits_texel_view(ctx().limits(), w.view(0, 6)));
  if (const auto align = ctx().limits().min_texel_buffer_offset_alignment; align >= 8) {
    EXPECT_FALSE(rt::fits_texel_view(ctx().limits(), w.view(align / 2, 16)));
  }
  EXPECT_EQ(g.node_count(), 0u);
}

TEST(PipelineCache, IsSavedAndLoadedAgain) {
  const auto path = std::filesystem::temp_directory_path() / ("ptn_pipeline_cache_" + std::to_string(::getpid()));
  std::filesystem::remove(path);
  rt::ContextOptions o;
  o.validation = true;
  o.pipeline_cache_path = path.string();
  {
    rt::Context ctx(o);
    ctx.kernel(shaders::axpy);
  }
  ASSERT_TRUE(std::filesystem::exists(path));
  EXPECT_GT(std::filesystem::file_size(path), 16u);
  {
    rt::Context ctx(o);
    ctx.kernel(shaders::axpy);
    EXPECT_TRUE(ctx.instance().take_validation_messages().empty());
  }
  // A corrupt cache file is ignored, not fatal.
  std::filesystem::resize_file(path, 7);
  {
    rt::Context ctx(o);
    EXPECT_NO_THROW(ctx.kernel(shaders::axpy));
  }
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace ptn::test
