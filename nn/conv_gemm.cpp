#include "nn/conv_gemm.h"

#include <algorithm>
#include <cstdlib>

#include "nn/channels_last.h"
#include "nn/launch.h"
#include "nn/stream.h"
#include "ptn_nn_shaders.h"
#include "shaders/conv.h"

namespace ptn::nn {
namespace {

// How the lanes variant may read A (kGemmALayout in gemm.glsl).
enum ALayout : std::uint32_t { kAScalar = 0, kAAlongK = 1, kAAlongM = 2 };

// CPU devices run GEMMs of fewer rows than this with the columns variant: there the
// lanes variant leaves more than half its rows idle (docs/kernels.md).
constexpr std::uint64_t kColumnsBelowRows = 32;

// bias_grad sums at most this many elements per channel in one invocation.
constexpr double kSerialBiasSum = 256;
// Slots an invocation of bias_grad's CPU build.
constexpr std::uint32_t kBiasRun = 16;

// Lanes: one subgroup of lanes, 8 rows each. Tiled: 16 x 16 threads, 64 x 64 tiles.
// Columns: one subgroup of lanes, 8 rows, 8 columns each.
// 16 columns per tile (kGemmWide) unless N is small, as for linear layers (N = batch).
bool wide(std::uint64_t n) { return n >= 16; }

std::uint32_t variant_constant(GemmVariant v) {
  return v == GemmVariant::Tiled ? 1 : v == GemmVariant::Columns ? 2 : 0;
}

// k a part of a split sum takes at most: each invocation's loop stays below the device's
// iteration limit.
std::uint64_t gemm_chunk(const rt::Context& ctx, GemmVariant v) {
  const std::uint64_t per_trip = v == GemmVariant::Tiled     ? 16
                                 : v == GemmVariant::Columns ? 1
                                                             : 4;  // k per loop iteration
  return std::max<std::uint64_t>(1, ctx.limits().max_loop_iterations / 2) * per_trip;
}
bool split_sum(const rt::Context& ctx, GemmVariant v, std::uint64_t k) { return k > gemm_chunk(ctx, v); }

// What a launch does to its sums before it stores them (shaders/conv_epilogue.glsl):
// accumulate into its output (requested, or a split sum's later parts), add a bias,
// activate.
struct Epilogue {
  bool accumulates = false, bias = false;
  Activation activation = Activation::None;
};

void add_epilogue_constants(rt::KernelSpec& spec, const Epilogue& e) {
  spec.constants.insert(spec.constants.end(),
                        {{8, e.accumulates ? 1u : 0u}, {9, e.bias ? 1u : 0u}, activation_constant(10, e.activation)});
}

// Groups of lanes of the lanes variant (kGemmGroups in gemm.glsl): 2 where M rows fill
// no more than half of a subgroup's 8 x lanes (lanes of 8 or more each).
std::uint32_t lane_groups(GemmVariant v, std::uint32_t lanes, std::uint64_t m) {
  return v == GemmVariant::Lanes && lanes >= 16 && m <= 8 * (lanes / 2) ? 2 : 1;
}

// How the lanes variant shares B across its lanes (kGemmBroadcast in gemm.glsl): by
// subgroupBroadcast on lavapipe of Mesa 25 and later, whose shuffles loop over the lanes
// (the transposed convolutions' GEMMs 1.2-1.5x faster there, docs/benchmarks.md), by
// subgroupShuffle elsewhere (Mesa 22.3 loops over the lanes for a broadcast);
// PTN_GEMM_SHARE=shuffle|broadcast decides instead. Broadcast needs groups of 8 lanes, so
// subgroups of 8 or 16.
bool shares_by_broadcast(const rt::Context& ctx) {
  const rt::DeviceInfo& info = ctx.info();
  if (!info.subgroup_ballot || subgroup_workgroup(ctx) > 16) return false;
  const char* env = std::getenv("PTN_GEMM_SHARE");
  if (!env || !*env) return mesa25_lavapipe(ctx);
  const std::string name = env;
  if (name == "broadcast") return true;
  if (name == "shuffle") return false;
  throw rt::Error("PTN_GEMM_SHARE is \"" + name + "\"; expected shuffle or broadcast");
}

rt::KernelSpec gemm_spec(const rt::Context& ctx, GemmVariant v, ALayout layout, std::uint64_t m, std::uint64_t n,
                         std::uint64_t k, const Epilogue& e) {
  rt::KernelSpec spec;
  if (v == GemmVariant::Tiled) {
    spec.workgroup = {16, 16, 1};
    spec.constants = {{3, 1}, {4, 1024}};
    spec.shared_memory = 2 * 1024 * sizeof(float);
  } else {
    const bool lanes = v == GemmVariant::Lanes;
    const std::uint32_t size = subgroup_workgroup(ctx);
    spec.workgroup = {size, 1, 1};
    const std::uint32_t broadcast = lanes && shares_by_broadcast(ctx) ? 1 : 0;
    spec.constants = {{3, variant_constant(v)},       {4, 1},
                      {5, lanes ? layout : kAScalar}, {6, lanes && wide(n) ? 1u : 0u},
                      {7, lane_groups(v, size, m)},   {12, broadcast}};
    spec.shared_memory = 2 * sizeof(float);
  }
  Epilogue parts = e;
  parts.accumulates = e.accumulates || split_sum(ctx, v, k);
  add_epilogue_constants(spec, parts);
  return spec;
}

// The three builds of a GEMM kernel (shaders/inputs.glsl).
struct GemmBuilds {
  const rt::ShaderCode& storage;
  const rt::ShaderCode& texel;   // inputs as r32f texel buffers
  const rt::ShaderCode& texel4;  // and A as rgba32f texels
};

// The build to run: the CPU variants read their inputs as texel buffers where they fit,
// lanes A 4 floats a texel where it is read in runs of 4 (lavapipe loads texels without
// its loop over the lanes: 1.2-2x), the tiled variant as storage buffers.
// Whether the lanes variant can read A as rgba32f texels (where its layout has runs of 4).
bool lanes_reads_a4(const rt::Limits& l, GemmVariant v, rt::BufferView a, rt::BufferView b) {
  return v == GemmVariant::Lanes && rt::fits_texel_view(l, b) && rt::fits_texel_view(l, a, 4);
}

const rt::ShaderCode& gemm_code(const rt::Context& ctx, GemmVariant v, ALayout layout, const GemmBuilds& builds,
                                rt::BufferView a, rt::BufferView b) {
  const rt::Limits& l = ctx.limits();
  if (v == GemmVariant::Tiled || !rt::fits_texel_view(l, b)) return builds.storage;
  if (layout != kAScalar && lanes_reads_a4(l, v, a, b)) return builds.texel4;
  return rt::fits_texel_view(l, a) ? builds.texel : builds.storage;
}

// The lanes variant reads A along k from 8 x lanes rows at once: rows a multiple of 4 KiB
// apart fall in one cache set and evict each other (deconv1's backward-data, rows of 64
// KiB: 1.2x slower than with 255 channels). Where A is read by 8 column tiles or more, a
// copy of its `rows` rows of `k` floats, each CONV_A_PAD floats longer, costs less than it
// saves; for the 2 tiles of a linear layer at batch 32 it cost more (docs/kernels.md).
constexpr std::uint64_t kPadFromColumns = 8 * 16;
bool pads_rows(const rt::Context& ctx, GemmVariant v, std::uint64_t rows, std::uint64_t k, std::uint64_t n,
               rt::BufferView b) {
  const std::uint64_t padded_bytes = rows * (k + CONV_A_PAD) * sizeof(float);
  return k * sizeof(float) % 4096 == 0 && n >= kPadFromColumns &&
         lanes_reads_a4(ctx.limits(), v, {nullptr, 0, padded_bytes}, b);
}
rt::BufferView padded_rows(rt::Graph& g, rt::BufferView a, std::uint64_t rows, std::uint64_t k, std::string name) {
  const std::uint64_t row_bytes = k * sizeof(float), padded_bytes = (k + CONV_A_PAD) * sizeof(float);
  const rt::BufferView copy = g.scratch(rows * padded_bytes, name);
  g.copy_rows(a, row_bytes, copy, padded_bytes, rows, row_bytes, std::move(name));
  return copy;
}

// 8-column tiles per workgroup of the lanes variant: about 2048 k per workgroup, since
// lavapipe's cost per workgroup swamps short sums (deconv2 forward, k = 256: 1.7x).
std::uint32_t n_tiles(GemmVariant v, std::uint64_t k) {
  return v == GemmVariant::Tiled
             ? 1
             : static_cast<std::uint32_t>(std::clamp<std::uint64_t>(2048 / std::max<std::uint64_t>(k, 1), 1, 64));
}

std::array<std::uint32_t, 3> gemm_groups(const rt::Kernel& k, GemmVariant v, std::uint64_t m, std::uint64_t n,
                                         std::uint32_t tiles) {
  const std::uint32_t lanes = k.workgroup()[0], groups = lane_groups(v, lanes, m);
  const std::uint64_t tm = v == GemmVariant::Tiled ? 64 : v == GemmVariant::Columns ? 8 : 8 * (lanes / groups);
  const std::uint64_t tn = v == GemmVariant::Tiled     ? 64
                           : v == GemmVariant::Columns ? 8 * lanes * tiles
                                                       : (wide(n) ? 16ull : 8ull) * tiles * groups;
  const std::uint64_t gm = (m + tm - 1) / tm, gn = (n + tn - 1) / tn;
  if (gm > UINT32_MAX || gn > UINT32_MAX)
    throw rt::Error(k.name() + ": GEMM of " + std::to_string(m) + " x " + std::to_string(n) + " is too large");
  return {static_cast<std::uint32_t>(gm), static_cast<std::uint32_t>(gn), 1};
}

shader::ConvPush push_of(const ConvGeometry& g, const ConvOptions& o, std::uint32_t extra_flags) {
  shader::ConvPush p{};
  p.batch = g.batch;
  p.small_c = g.small_c;
  p.small_d = g.small[0], p.small_h = g.small[1], p.small_w = g.small[2];
  p.large_c = g.large_c;
  p.large_d = g.large[0], p.large_h = g.large[1], p.large_w = g.large[2];
  p.k_d = g.kernel[0], p.k_h = g.kernel[1], p.k_w = g.kernel[2];
  p.s_d = g.stride[0], p.s_h = g.stride[1], p.s_w = g.stride[2];
  p.p_d = g.pad[0], p.p_h = g.pad[1], p.p_w = g.pad[2];
  p.activation = static_cast<std::uint32_t>(o.activation);
  p.flags = extra_flags | (o.accumulate ? CONV_FLAG_ACCUMULATE : 0u);
  return p;
}

// The shaders index with 32-bit integers.
void check_geometry(const char* op, const ConvGeometry& g) {
  const double big =
      std::max({double(g.batch) * g.large_c * double(g.large_size()),
                double(g.batch) * g.small_c * double(g.small_size()), double(g.small_c) * g.large_c * double(g.taps()),
                double(g.large_c) * double(g.taps()) * g.batch * double(g.small_size())});
  if (big >= 4294967296.0) throw rt::Error(std::string(op) + ": tensor too large for 32-bit indexing");
  for (int d = 0; d < 3; ++d)
    if (g.stride[d] == 0 || g.kernel[d] == 0)
      throw rt::Error(std::string(op) + ": kernel size and stride must be positive");
}

std::string name_or(const ConvOptions& o, const char* fallback) { return o.name.empty() ? fallback : o.name; }

// Dispatches a GEMM kernel over k in [0, K), in parts that keep each invocation's
// loop below the device's iteration limit. Parts after the first add to the
// output; bias and activation apply once, in the last. The output is the last arg.
void dispatch_gemm(rt::Graph& g, const rt::Kernel& k, GemmVariant v, std::uint64_t m, std::uint64_t n, std::uint64_t K,
                   std::vector<rt::Arg> args, shader::ConvPush push, rt::Work work, const std::string& name) {
  const std::uint64_t chunk = gemm_chunk(g.context(), v);
  const std::uint64_t parts = std::max<std::uint64_t>(1, (K + chunk - 1) / chunk);
  const std::uint32_t tiles = n_tiles(v, std::min(K, chunk));
  const auto groups = gemm_groups(k, v, m, n, tiles);
  for (std::uint64_t i = 0; i < parts; ++i) {
    shader::ConvPush p = push;
    p.n_tiles = tiles;
    p.k_begin = static_cast<std::uint32_t>(i * chunk);
    p.k_count = static_cast<std::uint32_t>(std::min(chunk, K - i * chunk));
    if (i > 0) {
      p.flags |= CONV_FLAG_ACCUMULATE;
      args.back().access = rt::Access::ReadWrite;
    }
    if (i + 1 < parts) {
      p.flags &= ~CONV_FLAG_BIAS;
      p.activation = shader::kActivationNone;
    }
    const double share = double(p.k_count) / double(K);
    g.dispatch(k, groups, args, p, {work.flops * share, work.bytes * share},
               parts == 1 ? name : name + " part " + std::to_string(i + 1));
  }
}

// PTN_GEMM_VARIANT=lanes|tiled|columns in place of Auto, to compare the variants on a device.
GemmVariant variant_from_environment() {
  const char* env = std::getenv("PTN_GEMM_VARIANT");
  if (!env || !*env) return GemmVariant::Auto;
  const std::string name = env;
  if (name == "lanes") return GemmVariant::Lanes;
  if (name == "tiled") return GemmVariant::Tiled;
  if (name == "columns") return GemmVariant::Columns;
  throw rt::Error("PTN_GEMM_VARIANT is \"" + name + "\"; expected lanes, tiled or columns");
}

// col2im's variant: on CPU devices the rows variant where the w axis is small enough to
// unroll (its outputs in registers), from blocked columns (conv_col.comp's kColBlocks) that
// fit an rgba32f view; otherwise the columns as r32f texels where they fit; on GPUs (the
// tiled GEMM) storage buffers.
constexpr std::uint64_t kExactDivisions = 1u << 21;  // conv_div's range
bool col2im_rows_fit(const rt::Context& ctx, GemmVariant v, const ConvGeometry& geo) {
  constexpr std::uint32_t kRowsMaxW = 32, kRowsMaxUnroll = 256;
  return ctx.info().type == "CPU" && v != GemmVariant::Tiled && geo.large[2] <= kRowsMaxW &&
         geo.small[2] <= kRowsMaxW && geo.kernel[2] * geo.small[2] <= kRowsMaxUnroll &&
         std::uint64_t{geo.large_c} * geo.taps() < kExactDivisions;
}
// Bytes of one object's columns, blocked or not.
std::uint64_t column_bytes(const ConvGeometry& geo, bool blocked) {
  const std::uint64_t m = std::uint64_t{geo.large_c} * geo.taps();
  if (!blocked) return m * geo.small_size() * sizeof(float);
  return m / geo.kernel[2] * geo.small[0] * geo.small[1] * CONV_COL_BLOCK(std::uint64_t{geo.kernel[2]}, geo.small[2]) *
         sizeof(float);
}
const rt::Kernel& col2im_kernel(rt::Context& ctx, bool rows, GemmVariant v, const ConvGeometry& geo,
                                const rt::BufferView& col, const Epilogue& e) {
  rt::KernelSpec spec = elementwise_spec(ctx);
  add_epilogue_constants(spec, e);
  if (rows) {
    spec.constants.insert(
        spec.constants.end(),
        {{3, geo.large[2]}, {4, geo.small[2]}, {5, geo.kernel[2]}, {6, geo.stride[2]}, {7, geo.pad[2]}});
    return ctx.kernel(shaders::conv_col2im_rows, spec);
  }
  return ctx.kernel(v != GemmVariant::Tiled && rt::fits_texel_view(ctx.limits(), col) ? shaders::conv_col2im_texel
                                                                                      : shaders::conv_col2im,
                    spec);
}

}  // namespace

GemmVariant resolve_variant(const rt::Context& ctx, GemmVariant v, std::uint64_t rows) {
  if (v == GemmVariant::Auto) v = variant_from_environment();
  if (v == GemmVariant::Auto && ctx.info().type == "CPU")
    v = rows < kColumnsBelowRows ? GemmVariant::Columns : GemmVariant::Lanes;
  if (v == GemmVariant::Auto) v = GemmVariant::Tiled;
  // The tiled core needs 256 invocations and 8 KiB of shared memory.
  if (v == GemmVariant::Tiled &&
      (ctx.limits().max_workgroup_invocations < 256 || ctx.limits().max_workgroup_size[0] < 16 ||
       ctx.limits().max_workgroup_size[1] < 16 || ctx.limits().max_shared_memory < 8192))
    v = GemmVariant::Lanes;
  return v;
}

void conv_gather(rt::Graph& g, const ConvGeometry& geo, rt::BufferView weight, rt::BufferView large,
                 rt::BufferView bias, rt::BufferView out_small, const ConvOptions& o) {
  check_geometry("conv_gather", geo);
  const GemmVariant v = resolve_variant(g.context(), o.variant, geo.small_c);
  // A = weight [small_c][large_c * taps], contiguous along k (flipped: backwards).
  const std::uint64_t K = geo.large_c * geo.taps(), n = geo.batch * geo.small_size();
  const ALayout layout = K % 4 == 0 && !o.flip ? kAAlongK : kAScalar;
  const std::string name = name_or(o, "conv_gather");
  rt::BufferView a = weight;
  std::uint32_t flags = 0;
  if (layout == kAAlongK && pads_rows(g.context(), v, geo.small_c, K, n, large)) {
    a = padded_rows(g, weight, geo.small_c, K, name + " padded weight");
    flags = CONV_FLAG_PADDED_A;
  }
  const rt::Kernel& k = g.context().kernel(
      gemm_code(g.context(), v, layout, {shaders::conv_gather, shaders::conv_gather_texel, shaders::conv_gather_texel4},
                a, large),
      gemm_spec(g.context(), v, layout, geo.small_c, n, K, {o.accumulate, bias.buffer != nullptr, o.activation}));
  const bool has_bias = bias.buffer != nullptr;
  const auto push = push_of(geo, o, flags | (has_bias ? CONV_FLAG_BIAS : 0u) | (o.flip ? CONV_FLAG_FLIP : 0u));
  dispatch_gemm(
      g, k, v, geo.small_c, n, K,
      {rt::in(a), rt::in(large), rt::in(has_bias ? bias : a), o.accumulate ? rt::inout(out_small) : rt::out(out_small)},
      push, {2.0 * geo.macs(), double(weight.size + large.size + out_small.size)}, name);
}

void conv_scatter(rt::Graph& g, const ConvGeometry& geo, rt::BufferView weight, rt::BufferView small,
                  rt::BufferView bias, rt::BufferView out_large, const ConvOptions& o) {
  check_geometry("conv_scatter", geo);
  rt::Context& ctx = g.context();
  // A = weight [small_c][large_c * taps] read transposed, contiguous along m.
  const ALayout layout = (geo.large_c * geo.taps()) % 4 == 0 ? kAAlongM : kAScalar;
  const std::uint64_t m = geo.large_c * geo.taps(), n = geo.batch * geo.small_size();
  const GemmVariant v = resolve_variant(ctx, o.variant, m);
  const std::string name = name_or(o, "conv_scatter");
  // A 1x1x1 kernel with stride 1 and no pad maps positions one to one: no column buffer.
  const bool direct = geo.taps() == 1 && geo.stride == Dims3{1, 1, 1} && geo.pad == Dims3{0, 0, 0} &&
                      geo.small == geo.large && bias.buffer == nullptr && o.activation == Activation::None;
  const auto gemm_kernel = [&](const rt::KernelSpec& spec) -> const rt::Kernel& {
    return ctx.kernel(gemm_code(ctx, v, layout, {shaders::conv_col, shaders::conv_col_texel, shaders::conv_col_texel4},
                                weight, small),
                      spec);
  };
  if (direct) {
    const rt::Kernel& gemm = gemm_kernel(gemm_spec(ctx, v, layout, m, n, geo.small_c, {o.accumulate}));
    dispatch_gemm(g, gemm, v, m, n, geo.small_c,
                  {rt::in(weight), rt::in(small), o.accumulate ? rt::inout(out_large) : rt::out(out_large)},
                  push_of(geo, o, CONV_FLAG_DIRECT),
                  {2.0 * geo.macs(), double(weight.size + small.size + out_large.size)}, name);
    return;
  }
  // The column buffer holds whole objects, as many as one descriptor may cover: a device
  // with a small maxStorageBufferRange (or a large batch) takes them in pieces. col2im's
  // invocations per object: per row (b, lc, d) and residue of w modulo its stride, a
  // multiple of 8, or one per row (b, lc, d, h) in the rows variant; fewer than 2^21 a
  // piece in either, where their divisions are exact (conv_div).
  const std::uint64_t per_residue = (geo.large[2] + geo.stride[2] - 1) / geo.stride[2];
  const auto object_invocations = [&](bool rows) {
    return std::uint64_t{geo.large_c} * geo.large[0] *
           (rows ? geo.large[1] : geo.stride[2] * ((per_residue + 7) / 8 * 8));
  };
  const std::uint64_t most_invocations = std::max(object_invocations(false), object_invocations(true));
  if (most_invocations >= kExactDivisions)
    throw rt::Error(name + ": col2im would need " + std::to_string(most_invocations) +
                    " invocations per object; fewer than 2^21 are supported");
  const auto objects_per_piece = [&](bool blocked) {
    return static_cast<std::uint32_t>(
        std::clamp<std::uint64_t>(std::min(ctx.limits().max_storage_buffer_range / column_bytes(geo, blocked),
                                           (kExactDivisions - 1) / most_invocations),
                                  1, geo.batch));
  };
  // The rows variant's blocked columns: a piece's columns within an rgba32f view, and its
  // GEMM's columns within conv_div's range (conv_col.comp).
  bool rows = col2im_rows_fit(ctx, v, geo);
  std::uint32_t per_piece = objects_per_piece(rows);
  rows = rows && per_piece * column_bytes(geo, true) / 16 <= ctx.limits().max_texel_buffer_elements &&
         std::uint64_t{per_piece} * geo.small_size() < kExactDivisions;
  if (!rows) per_piece = objects_per_piece(false);
  // Whole rgba32f texels (blocked columns are).
  const rt::BufferView col = g.scratch((per_piece * column_bytes(geo, rows) + 15) / 16 * 16, name + " columns");
  rt::KernelSpec spec = gemm_spec(ctx, v, layout, m, n, geo.small_c, {});
  spec.constants.push_back({11, rows ? 1u : 0u});  // kColBlocks
  const rt::Kernel& gemm = gemm_kernel(spec);
  const bool has_bias = bias.buffer != nullptr;
  const rt::Kernel& col2im = col2im_kernel(ctx, rows, v, geo, col, {o.accumulate, has_bias, o.activation});
  for (std::uint32_t first = 0; first < geo.batch; first += per_piece) {
    ConvGeometry piece = geo;
    piece.batch = std::min(per_piece, geo.batch - first);
    const std::string part = per_piece == geo.batch ? name : name + " objects " + std::to_string(first) + "+";
    ConvOptions col_options = o;
    col_options.accumulate = false;
    shader::ConvPush push = push_of(piece, col_options, 0);
    push.batch_begin = first;
    dispatch_gemm(g, gemm, v, m, piece.batch * geo.small_size(), geo.small_c,
                  {rt::in(weight), rt::in(small), rt::out(col)}, push,
                  {2.0 * piece.macs(), double(weight.size + small.size + col.size)}, part + " gemm");
    push = push_of(piece, o, has_bias ? CONV_FLAG_BIAS : 0u);
    push.batch_begin = first;
    const std::uint64_t elements = std::uint64_t{piece.batch} * geo.large_c * geo.large_size();
    g.dispatch(col2im, col2im.groups_for({piece.batch * object_invocations(rows), 1, 1}),
               {rt::in(col), rt::in(has_bias ? bias : col), o.accumulate ? rt::inout(out_large) : rt::out(out_large)},
               push, {0, double(col.size + elements * sizeof(float))}, part + " col2im");
  }
}

void conv_weight_grad(rt::Graph& g, const ConvGeometry& geo, rt::BufferView small, rt::BufferView large,
                      rt::BufferView grad, const ConvOptions& o) {
  check_geometry("conv_weight_grad", geo);
  rt::Context& ctx = g.context();
  const GemmVariant v = resolve_variant(ctx, o.variant, geo.small_c);
  const std::string name = name_or(o, "conv_weight_grad");
  // A = small [batch][small_c][positions] with k = (batch, position): contiguous along
  // k within a batch when positions are a multiple of 4, along m with one position.
  const std::uint64_t S = geo.small_size();
  ALayout layout = S % 4 == 0 ? kAAlongK : (S == 1 && geo.small_c % 4 == 0) ? kAAlongM : kAScalar;
  // Otherwise the lanes variant reads a channels-last copy along m, 4 rows a texel
  // (deconv1's and deconv3's weight gradients 1.5x faster, docs/kernels.md).
  const std::uint64_t small_bytes = std::uint64_t{geo.batch} * geo.small_c * S * sizeof(float);
  std::uint32_t flags = 0;
  if (layout == kAScalar && geo.small_c % 4 == 0 && lanes_reads_a4(ctx.limits(), v, {nullptr, 0, small_bytes}, large)) {
    const rt::BufferView copy = g.scratch(small_bytes, name + " channels last");
    channels_last(g, geo.batch, geo.small_c, S, small, copy, name + " channels last");
    small = copy;
    layout = kAAlongM;
    flags = CONV_FLAG_CHANNELS_LAST;
  } else if (layout == kAAlongK && pads_rows(ctx, v, geo.batch * geo.small_c, S, geo.large_c * geo.taps(), large)) {
    small = padded_rows(g, small, geo.batch * geo.small_c, S, name + " padded");
    flags = CONV_FLAG_PADDED_A;
  }
  const rt::Kernel& k = ctx.kernel(
      gemm_code(ctx, v, layout,
                {shaders::conv_weight_grad, shaders::conv_weight_grad_texel, shaders::conv_weight_grad_texel4}, small,
                large),
      gemm_spec(ctx, v, layout, geo.small_c, geo.large_c * geo.taps(), geo.batch * S, {o.accumulate}));
  dispatch_gemm(g, k, v, geo.small_c, geo.large_c * geo.taps(), geo.batch * geo.small_size(),
                {rt::in(small), rt::in(large), o.accumulate ? rt::inout(grad) : rt::out(grad)}, push_of(geo, o, flags),
                {2.0 * geo.macs(), double(small.size + large.size + grad.size)}, name);
}

void bias_grad(rt::Graph& g, std::uint32_t batch, std::uint32_t channels, std::uint64_t positions, rt::BufferView dy,
               rt::BufferView db, bool accumulate, std::string name) {
  ConvGeometry geo;
  geo.batch = batch;
  geo.small_c = channels;
  geo.small = {1, 1, static_cast<std::uint32_t>(positions)};
  check_floats("bias_grad", "dy", dy, batch * channels * positions);
  check_floats("bias_grad", "db", db, channels);
  const double n = double(batch) * double(positions);
  // Short sums: one invocation per channel (kSlots 1); long ones: a power-of-two
  // workgroup per channel for the shared-memory tree, over texels of T floats a row.
  const bool serial = n <= kSerialBiasSum;
  const std::uint32_t max_wg = std::min<std::uint32_t>(256, g.context().limits().max_workgroup_invocations);
  std::uint32_t wg = 1;
  while (wg * 2 <= max_wg) wg *= 2;
  const std::uint64_t row_texels = (positions + 6) / 4;
  check_loop("bias_grad", g.context(), serial ? n : (double(batch) * double(row_texels) + wg - 1) / wg);
  // The CPU build gives an invocation `run` slots (shaders/bias_grad.comp).
  const bool cpu = stream_cpu_takes(g.context(), {dy}) && rt::fits_texel_view(g.context().limits(), dy, 4);
  std::uint32_t run = 1;
  while (cpu && !serial && run * 2 <= std::min(kBiasRun, wg)) run *= 2;
  rt::KernelSpec spec;
  spec.workgroup = {serial ? std::min<std::uint32_t>(64, max_wg) : wg / run, 1, 1};
  spec.constants = {{3, serial ? 1u : wg}, {4, run}};
  spec.shared_memory = (serial ? 1 : wg / run) * 4 * sizeof(float);  // a vec4 per invocation
  const rt::Kernel& k = g.context().kernel(cpu ? shaders::bias_grad_cpu : shaders::bias_grad, spec);
  const std::array<std::uint32_t, 3> groups =
      serial ? k.groups_for({channels, 1, 1}) : std::array<std::uint32_t, 3>{channels, 1, 1};
  ConvOptions o;
  o.accumulate = accumulate;
  g.dispatch(k, groups, {rt::in(dy), accumulate ? rt::inout(db) : rt::out(db)}, push_of(geo, o, 0),
             {double(batch) * channels * double(positions), double(dy.size + db.size)},
             name.empty() ? "bias_grad" : std::move(name));
}

}  // namespace ptn::nn
