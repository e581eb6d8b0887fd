// Implicit GEMM core of the convolution kernels: C[m][n] = sum_k A(m, k) B(k, n).
// The including shader enables GL_EXT_control_flow_attributes and
// GL_KHR_shader_subgroup_shuffle and _ballot, declares A with
// PTN_INPUT_A (inputs.glsl) and its name as GEMM_A, and defines GEMM_M, GEMM_N, GEMM_K, the
// range GEMM_K_BEGIN .. GEMM_K_END of k this dispatch sums, and
//   struct GemmCol, GemmK;                  what B's index math needs per column / per k
//   GemmCol gemm_col(uint n);  GemmK gemm_k(uint k);
//   void gemm_k_next(inout GemmK q);        q of k to q of k + 1, without divisions
//   uint gemm_a_at(GemmK q);  GEMM_A_ROW_STRIDE   A(m, k) is float gemm_a_at(q) + m * stride of GEMM_A
//   float gemm_b(GemmK k, GemmCol c);       B, zero outside the tensor
//   bool gemm_col_valid(GemmCol c);
//   uint gemm_c_index(uint m, GemmCol c);   where C(m, n) goes in binding GEMM_C_BINDING
//   float gemm_finish(uint m, float acc, float previous);  the value stored (bias, activation)
//   GEMM_ACCUMULATE                         true: previous = the value in C, else 0
// (conv_epilogue.glsl), then calls gemm_main().
//
// The lanes variant steps k with gemm_k_next rather than calling gemm_k: lavapipe runs
// even a uniform integer division once per lane, and splitting k into channel, tap or
// position took more time than the FMAs where the sums are long (1.4-2x).
//
// Three variants, chosen by specialization constant from the device's type and M:
// - kGemmVariant 0, "lanes" (CPU devices: lavapipe turns every non-uniform load
//   into a per-lane loop): each lane owns 8 rows, the workgroup 8 columns (16 with
//   kGemmWide; twice that in two groups of lanes with kGemmGroups), so B's loads and
//   index math are uniform and every loaded A value feeds 8 FMAs (16).
//   A is read 4 consecutive floats at a time where its layout allows (kGemmALayout).
// - kGemmVariant 1, "tiled" (GPUs): 16x16 threads, 64x64 tiles staged through
//   shared memory 16 k at a time, 4x4 outputs per thread.
// - kGemmVariant 2, "columns" (CPU devices, M below 32, e.g. a convolution with 3
//   output channels): the lanes share 8 rows and
//   each owns 8 columns, so A's loads are uniform and B's are the lane's own; the lanes
//   variant would leave all but M of its 8 x lanes rows idle.

layout(constant_id = 3) const uint kGemmVariant = 0;
layout(constant_id = 4) const uint kGemmShared = 1;  // floats per shared tile: 1024 for "tiled"
// How the lanes variant reads A: 0 one float at a time; 1 runs of 4 along k (row
// length GEMM_K and k range multiples of 4); 2 runs of 4 along m (GEMM_M a multiple of 4).
layout(constant_id = 5) const uint kGemmALayout = 0;
layout(constant_id = 6) const bool kGemmWide = false;
// Lanes variant: the subgroup's lanes in this many groups, each with its own column tile
// over the same rows: 2 where M fills no more than half of 8 x lanes rows (M = 64 at 16
// lanes), which would otherwise leave half the lanes computing rows past M.
layout(constant_id = 7) const uint kGemmGroups = 1;
// How the lanes variant shares B across its lanes: false subgroupShuffle, true
// subgroupBroadcast (gemm_share8).
layout(constant_id = 12) const bool kGemmBroadcast = false;

// A(i), and A(i .. i + 3) for i a multiple of 4 (kGemmALayout 1 and 2).
float gemm_a_load(uint i) { return PTN_READ_A(GEMM_A, i); }
vec4 gemm_a_load4(uint i) { return PTN_READ_A4(GEMM_A, i / 4); }
layout(binding = GEMM_C_BINDING) buffer GemmC { float gemm_c[]; };

void gemm_store(uint m, GemmCol c, float acc) {
  const uint i = gemm_c_index(m, c);
  gemm_c[i] = gemm_finish(m, acc, GEMM_ACCUMULATE ? gemm_c[i] : 0.0);
}

shared float gemm_as[kGemmShared];  // [16 k][64 m]
shared float gemm_bs[kGemmShared];  // [16 k][64 n]

// A(m0 + i, k + kk) for i < 8, kk < 4, as a[i][kk], where q[kk] is k + kk's state; zero
// for rows m >= GEMM_M and k + kk >= GEMM_K_END.
void gemm_a_tile(uint m0, uint k, GemmK q[4], out vec4 a[8]) {
  if (kGemmALayout == 1) {
    const uint at = gemm_a_at(q[0]);
    for (uint i = 0; i < 8; ++i) a[i] = gemm_a_load4(at + min(m0 + i, GEMM_M - 1) * GEMM_A_ROW_STRIDE);
  } else if (kGemmALayout == 2) {
    const uint lo = min(m0, GEMM_M - 4), hi = min(m0 + 4, GEMM_M - 4);
    for (uint kk = 0; kk < 4; ++kk) {
      vec4 r0 = vec4(0.0), r1 = vec4(0.0);
      if (k + kk < GEMM_K_END) {
        const uint at = gemm_a_at(q[kk]);
        r0 = gemm_a_load4(at + lo);
        r1 = gemm_a_load4(at + hi);
      }
      for (uint i = 0; i < 4; ++i) {
        a[i][kk] = r0[i];
        a[i + 4][kk] = r1[i];
      }
    }
  } else {
    for (uint kk = 0; kk < 4; ++kk) {
      const uint at = gemm_a_at(q[kk]);
      for (uint i = 0; i < 8; ++i)
        a[i][kk] = k + kk < GEMM_K_END && m0 + i < GEMM_M ? gemm_a_load(at + (m0 + i) * GEMM_A_ROW_STRIDE) : 0.0;
    }
  }
}

// Lanes per group of the lanes variant (a multiple of 8), and this lane's group.
uint gemm_group_lanes() { return gl_WorkGroupSize.x / kGemmGroups; }
uint gemm_group() { return gl_LocalInvocationID.x / gemm_group_lanes(); }

// B(k, n0 + j) for j < 8, uniform within a group: the group's lane j computes and loads
// its column's value (so the index math runs once, vectorised across lanes), then every
// lane of the group receives all 8 from the others. Needs 8 lanes or more per group. Which
// exchange is cheap depends on lavapipe's release (BM_ShareB): Mesa 22.3 runs a
// subgroupBroadcast as a loop over the lanes for the first active one (3x the time of a
// shuffle, and they were the largest cost left in the GEMMs) and a subgroupShuffle with a
// constant lane as one permute; Mesa 25.0 the other way round, so kGemmBroadcast picks.
// Each group has its own exchange with constant lanes, and each lane selects its group's:
// a lane index that differs between lanes would make lavapipe loop. subgroupBroadcast takes
// a compile-time constant lane, so GEMM_BROADCAST is written out for each j, and it needs
// groups of exactly 8 lanes where there are two (the second group's lane j is 8 + j).
#define GEMM_BROADCAST(j)                            \
  b[j] = subgroupBroadcast(v, j);                    \
  if (kGemmGroups == 2) {                            \
    const float other = subgroupBroadcast(v, 8 + j); \
    b[j] = group == 1 ? other : b[j];                \
  }
void gemm_share8(float v, out float b[8]) {
  const uint group = gemm_group();
  if (kGemmBroadcast) {
    GEMM_BROADCAST(0) GEMM_BROADCAST(1) GEMM_BROADCAST(2) GEMM_BROADCAST(3)
    GEMM_BROADCAST(4) GEMM_BROADCAST(5) GEMM_BROADCAST(6) GEMM_BROADCAST(7)
    return;
  }
  for (uint j = 0; j < 8; ++j) {
    b[j] = subgroupShuffle(v, j);
    for (uint g = 1; g < kGemmGroups; ++g) {
      const float other = subgroupShuffle(v, g * gemm_group_lanes() + j);
      b[j] = group == g ? other : b[j];
    }
  }
}

// Stores an 8 x 8 block of C at rows m0.., columns n0.., float by float. Not as vec4s where
// a block's columns are contiguous: on lavapipe those were no faster (deconv2's
// backward-data 11-16 % slower), and choosing between the two at run time costs both
// (conv_epilogue.glsl; docs/benchmarks-history.md, twelfth round).
void gemm_store8(uint m0, uint n0, float acc[8][8]) {
  GemmCol c[8];
  for (uint j = 0; j < 8; ++j) c[j] = gemm_col(n0 + j);
  for (uint i = 0; i < 8; ++i) {
    const uint m = m0 + i;
    if (m >= GEMM_M) break;
    for (uint j = 0; j < 8; ++j)
      if (gemm_col_valid(c[j])) gemm_store(m, c[j], acc[i][j]);
  }
}

// 8 rows per lane, 8 columns per tile, or 16 (kGemmWide: two groups of 8, one value
// each per lane and k; each A value then feeds 16 FMAs, 1.2-1.3x faster where N is large).
void gemm_lanes_tile(uint m0, uint n0) {
  const uint lane = gl_SubgroupInvocationID % 8;
  const GemmCol col_lo = gemm_col(n0 + lane), col_hi = gemm_col(n0 + 8 + lane);
  float lo[8][8], hi[8][8];
  for (uint i = 0; i < 8; ++i)
    for (uint j = 0; j < 8; ++j) {
      lo[i][j] = 0.0;
      hi[i][j] = 0.0;
    }
  GemmK next = gemm_k(GEMM_K_BEGIN);
  for (uint k = GEMM_K_BEGIN; k < GEMM_K_END; k += 4) {
    // Past the end of the range q stays at the last k (its loads stay in bounds), A is zero
    // and B is selected to zero: the 4 steps are straight-line code, with no branch whose
    // merges would cost lavapipe a masked store of every accumulator at every step.
    GemmK q[4];
    for (uint kk = 0; kk < 4; ++kk) {
      q[kk] = next;
      if (k + kk + 1 < GEMM_K_END) gemm_k_next(next);
    }
    vec4 a[8];
    gemm_a_tile(m0, k, q, a);
    // The 4 steps' B first, then each accumulator's 4 FMAs in a row (the same order of
    // additions as step by step): lavapipe then loads, blends and stores each accumulator
    // once per trip rather than once per step, and keeps the 4 steps one block, where
    // step by step Mesa 25 kept them a loop (1.24-1.43x there, 1.04-1.25x on Mesa 22.3;
    // docs/benchmarks-history.md, eighteenth round).
    float blo[4][8], bhi[4][8];
    [[unroll]] for (uint kk = 0; kk < 4; ++kk) {
      const bool in_k = k + kk < GEMM_K_END;
      const float mine_lo = gemm_b(q[kk], col_lo);
      gemm_share8(in_k ? mine_lo : 0.0, blo[kk]);
      if (kGemmWide) {
        const float mine_hi = gemm_b(q[kk], col_hi);
        gemm_share8(in_k ? mine_hi : 0.0, bhi[kk]);
      }
    }
    [[unroll]] for (uint i = 0; i < 8; ++i)
      [[unroll]] for (uint j = 0; j < 8; ++j) {
        float v = lo[i][j];
        [[unroll]] for (uint kk = 0; kk < 4; ++kk) v = fma(a[i][kk], blo[kk][j], v);
        lo[i][j] = v;
        if (kGemmWide) {
          float w = hi[i][j];
          [[unroll]] for (uint kk = 0; kk < 4; ++kk) w = fma(a[i][kk], bhi[kk][j], w);
          hi[i][j] = w;
        }
      }
  }
  gemm_store8(m0, n0, lo);
  if (kGemmWide) gemm_store8(m0, n0 + 8, hi);
}

void gemm_lanes() {
  const uint lanes = gemm_group_lanes();
  const uint m0 = PTN_GROUP_ID.x * (8 * lanes) + (gl_LocalInvocationID.x % lanes) * 8;
  for (uint t = 0; t < GEMM_N_TILES; ++t) {
    const uint tile = (PTN_GROUP_ID.y * GEMM_N_TILES + t) * kGemmGroups + gemm_group();
    const uint n0 = tile * (kGemmWide ? 16 : 8);
    if (n0 >= GEMM_N) break;
    gemm_lanes_tile(m0, n0);
  }
}

// One k a trip (the launcher sizes the parts of a split sum by kGemmVariant).
void gemm_columns_tile(uint m0, uint n0) {
  GemmCol c[8];
  for (uint j = 0; j < 8; ++j) c[j] = gemm_col(n0 + j);
  float acc[8][8];
  for (uint i = 0; i < 8; ++i)
    for (uint j = 0; j < 8; ++j) acc[i][j] = 0.0;
  GemmK q = gemm_k(GEMM_K_BEGIN);
  for (uint k = GEMM_K_BEGIN; k < GEMM_K_END; ++k) {
    // Rows past M repeat row M - 1: in bounds, computed, never stored.
    const uint at = gemm_a_at(q);
    float a[8], b[8];
    for (uint i = 0; i < 8; ++i) a[i] = gemm_a_load(at + min(m0 + i, GEMM_M - 1) * GEMM_A_ROW_STRIDE);
    for (uint j = 0; j < 8; ++j) b[j] = gemm_b(q, c[j]);
    for (uint i = 0; i < 8; ++i)
      for (uint j = 0; j < 8; ++j) acc[i][j] = fma(a[i], b[j], acc[i][j]);
    gemm_k_next(q);
  }
  gemm_store8(m0, n0, acc);
}

void gemm_columns() {
  const uint m0 = PTN_GROUP_ID.x * 8, lane = gl_LocalInvocationID.x;
  for (uint t = 0; t < GEMM_N_TILES; ++t) {
    const uint n0 = ((PTN_GROUP_ID.y * GEMM_N_TILES + t) * gl_WorkGroupSize.x + lane) * 8;
    if (n0 >= GEMM_N) break;
    gemm_columns_tile(m0, n0);
  }
}

void gemm_tiled() {
  const uint tx = gl_LocalInvocationID.x, ty = gl_LocalInvocationID.y, t = ty * 16 + tx;
  const uint m0 = PTN_GROUP_ID.x * 64, n0 = PTN_GROUP_ID.y * 64;
  float acc[4][4];
  for (uint i = 0; i < 4; ++i)
    for (uint j = 0; j < 4; ++j) acc[i][j] = 0.0;
  // Each thread stages 4 elements of each tile: column t % 64, k rows t / 64 + 4 r.
  const uint lm = t % 64, lk = t / 64;
  const GemmCol col = gemm_col(n0 + lm);
  for (uint k0 = GEMM_K_BEGIN; k0 < GEMM_K_END; k0 += 16) {
    for (uint r = 0; r < 4; ++r) {
      const uint k = k0 + lk + 4 * r;
      const bool in_k = k < GEMM_K_END;
      const GemmK q = gemm_k(k);
      const uint m = m0 + lm;
      gemm_as[(lk + 4 * r) * 64 + lm] = in_k && m < GEMM_M ? gemm_a_load(gemm_a_at(q) + m * GEMM_A_ROW_STRIDE) : 0.0;
      gemm_bs[(lk + 4 * r) * 64 + lm] = in_k ? gemm_b(q, col) : 0.0;
    }
    barrier();
    for (uint kk = 0; kk < 16; ++kk) {
      float a[4], b[4];
      for (uint i = 0; i < 4; ++i) a[i] = gemm_as[kk * 64 + ty * 4 + i];
      for (uint j = 0; j < 4; ++j) b[j] = gemm_bs[kk * 64 + tx * 4 + j];
      for (uint i = 0; i < 4; ++i)
        for (uint j = 0; j < 4; ++j) acc[i][j] = fma(a[i], b[j], acc[i][j]);
    }
    barrier();
  }
  for (uint j = 0; j < 4; ++j) {
    const GemmCol c = gemm_col(n0 + tx * 4 + j);
    if (!gemm_col_valid(c)) continue;
    for (uint i = 0; i < 4; ++i)
      if (m0 + ty * 4 + i < GEMM_M) gemm_store(m0 + ty * 4 + i, c, acc[i][j]);
  }
}

void gemm_main() {
  if (kGemmVariant == 0)
    gemm_lanes();
  else if (kGemmVariant == 1)
    gemm_tiled();
  else
    gemm_columns();
}
