// Implicit GEMM core of the convolution kernels: C[m][n] = sum_k A(m, k) B(k, n).
// The including shader enables GL_KHR_shader_subgroup_ballot, binds A at binding 0 and defines GEMM_M, GEMM_N, GEMM_K, the
// range GEMM_K_BEGIN .. GEMM_K_END of k this dispatch sums, and
//   struct GemmCol, GemmK;                  what B's index math needs per column / per k
//   GemmCol gemm_col(uint n);  GemmK gemm_k(uint k);
//   uint gemm_a_index(uint m, uint k);      where A(m, k) is in binding 0
//   float gemm_a(uint m, uint k);           A, zero for m >= GEMM_M
//   float gemm_b(GemmK k, GemmCol c);       B, zero outside the tensor
//   void gemm_store(uint m, GemmCol c, float acc);  for m < GEMM_M and valid columns
//   bool gemm_col_valid(GemmCol c);
// then calls gemm_main().
//
// Two variants, chosen by specialization constant from the device's type:
// - kGemmVariant 0, "lanes" (CPU devices: lavapipe turns every non-uniform load
//   into a per-lane loop): each lane owns 8 rows, the workgroup 8 columns, so
//   B's loads and index math are uniform and every loaded A value feeds 8 FMAs.
//   A is read as vec4s where its layout allows (kGemmALayout), 4 k at a time.
// - kGemmVariant 1, "tiled" (GPUs): 16x16 threads, 64x64 tiles staged through
//   shared memory 16 k at a time, 4x4 outputs per thread.

layout(constant_id = 3) const uint kGemmVariant = 0;
layout(constant_id = 4) const uint kGemmShared = 1;  // floats per shared tile: 1024 for "tiled"
// How the lanes variant reads A: 0 one float at a time; 1 vec4s along k (row
// length GEMM_K and k range multiples of 4); 2 vec4s along m (GEMM_M a multiple of 4).
layout(constant_id = 5) const uint kGemmALayout = 0;

layout(binding = 0) readonly buffer GemmA4 { vec4 gemm_a4[]; };

shared float gemm_as[kGemmShared];  // [16 k][64 m]
shared float gemm_bs[kGemmShared];  // [16 k][64 n]

// A(m0 + i, k + kk) for i < 8, kk < 4, as a[i][kk]; zero for k + kk >= GEMM_K_END.
void gemm_a_tile(uint m0, uint k, out vec4 a[8]) {
  if (kGemmALayout == 1) {
    for (uint i = 0; i < 8; ++i) a[i] = gemm_a4[gemm_a_index(min(m0 + i, GEMM_M - 1), k) / 4];
  } else if (kGemmALayout == 2) {
    const uint lo = min(m0, GEMM_M - 4), hi = min(m0 + 4, GEMM_M - 4);
    for (uint kk = 0; kk < 4; ++kk) {
      vec4 r0 = vec4(0.0), r1 = vec4(0.0);
      if (k + kk < GEMM_K_END) {
        r0 = gemm_a4[gemm_a_index(lo, k + kk) / 4];
        r1 = gemm_a4[gemm_a_index(hi, k + kk) / 4];
      }
      for (uint i = 0; i < 4; ++i) {
        a[i][kk] = r0[i];
        a[i + 4][kk] = r1[i];
      }
    }
  } else {
    for (uint i = 0; i < 8; ++i)
      for (uint kk = 0; kk < 4; ++kk) a[i][kk] = k + kk < GEMM_K_END ? gemm_a(m0 + i, k + kk) : 0.0;
  }
}

// B(k, n0 + j) for j < 8, uniform: lane j computes and loads its column's value
// (so the index math runs once, vectorised across lanes), then every lane
// receives all 8 by broadcast. Needs 8 lanes or more per subgroup.
#define GEMM_BROADCAST8(v, b) \
  b[0] = subgroupBroadcast(v, 0); b[1] = subgroupBroadcast(v, 1); b[2] = subgroupBroadcast(v, 2); \
  b[3] = subgroupBroadcast(v, 3); b[4] = subgroupBroadcast(v, 4); b[5] = subgroupBroadcast(v, 5); \
  b[6] = subgroupBroadcast(v, 6); b[7] = subgroupBroadcast(v, 7);

void gemm_lanes() {
  const uint m0 = PTN_GROUP_ID.x * (8 * gl_WorkGroupSize.x) + gl_LocalInvocationID.x * 8;
  const uint n0 = PTN_GROUP_ID.y * 8;
  const GemmCol my_col = gemm_col(n0 + gl_SubgroupInvocationID % 8);
  float acc[8][8];
  for (uint i = 0; i < 8; ++i)
    for (uint j = 0; j < 8; ++j) acc[i][j] = 0.0;
  for (uint k = GEMM_K_BEGIN; k < GEMM_K_END; k += 4) {
    vec4 a[8];
    gemm_a_tile(m0, k, a);
    for (uint kk = 0; kk < 4; ++kk) {
      if (k + kk >= GEMM_K_END) break;
      const float mine = gemm_b(gemm_k(k + kk), my_col);
      float b[8];
      GEMM_BROADCAST8(mine, b)
      for (uint i = 0; i < 8; ++i)
        for (uint j = 0; j < 8; ++j) acc[i][j] = fma(a[i][kk], b[j], acc[i][j]);
    }
  }
  for (uint j = 0; j < 8; ++j) {
    const GemmCol c = gemm_col(n0 + j);
    if (!gemm_col_valid(c)) continue;
    for (uint i = 0; i < 8; ++i)
      if (m0 + i < GEMM_M) gemm_store(m0 + i, c, acc[i][j]);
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
      gemm_as[(lk + 4 * r) * 64 + lm] = in_k ? gemm_a(m0 + lm, k) : 0.0;
      gemm_bs[(lk + 4 * r) * 64 + lm] = in_k ? gemm_b(gemm_k(k), col) : 0.0;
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
  else
    gemm_tiled();
}
