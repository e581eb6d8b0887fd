// Float arrays of the element-wise kernels, in two builds (STREAM_SOURCES in
// nn/CMakeLists.txt, nn/stream.h picks one):
// - <name> (GPUs): storage buffers; invocation t takes vec4 t, the one holding the end
//   of a count that is no multiple of 4 its last floats one by one.
// - <name>_cpu (CPU devices, PTN_STREAM_CPU): inputs as rgba32f texel buffers, outputs
//   as storage buffers of u64vec4; invocation t takes floats 8t .. 8t + 7 and the count
//   is a multiple of 8 (the launcher sends the rest to the other build).
// Why: lavapipe turns every storage-buffer access into a loop over the lanes and, in it,
// a bounds check and a scalar access per component, while an rgba32f texel load is 8
// plain 16-byte loads and a transpose; a store stays a loop, so fewer, wider components
// make it cheaper. 16 MiB of y = 2x on lavapipe, cpu family 25: storage vec4s 3.8 GB/s,
// these 6.5 GB/s (docs/benchmarks-history.md, sixth round, BM_Stream).
//   PTN_STREAM_IN(b, name)   readonly floats, read as PTN_LOAD4(name, t) (vec4 t) or
//                            PTN_LOAD1(name, e) (float e)
//   PTN_STREAM_OUT(b, name)  writeonly floats, written by PTN_STORE8(name, t, lo, hi)
//                            (floats 8t .. 8t + 7, CPU build) or PTN_STORE4 / PTN_STORE1
// A kernel that updates an array in place binds it twice, as an input and an output;
// each invocation reads its floats before it writes them.
#ifdef PTN_STREAM_CPU
#extension GL_ARB_gpu_shader_int64 : require
#define PTN_STREAM_IN(b, name) layout(binding = b, rgba32f) uniform readonly imageBuffer name
#define PTN_LOAD4(name, t) imageLoad(name, int(t))
#define PTN_LOAD1(name, e) imageLoad(name, int((e) / 4u))[(e) % 4u]
#define PTN_STREAM_OUT(b, name) layout(binding = b) writeonly buffer StreamOut##b { u64vec4 name[]; }
uint64_t ptn_pack2(float a, float b) { return packUint2x32(uvec2(floatBitsToUint(a), floatBitsToUint(b))); }
#define PTN_STORE8(name, t, lo, hi) \
  name[t] = u64vec4(ptn_pack2((lo).x, (lo).y), ptn_pack2((lo).z, (lo).w), ptn_pack2((hi).x, (hi).y), ptn_pack2((hi).z, (hi).w))
#else
#define PTN_STREAM_IN(b, name)                                           \
  layout(binding = b) readonly buffer StreamIn##b { float name[]; };     \
  layout(binding = b) readonly buffer StreamIn4##b { vec4 name##_4[]; }
#define PTN_LOAD4(name, t) name##_4[t]
#define PTN_LOAD1(name, e) name[e]
#define PTN_STREAM_OUT(b, name)                                          \
  layout(binding = b) writeonly buffer StreamOut##b { float name[]; };   \
  layout(binding = b) writeonly buffer StreamOut4##b { vec4 name##_4[]; }
#define PTN_STORE4(name, t, v) name##_4[t] = (v)
#define PTN_STORE1(name, e, v) name[e] = (v)
#endif

// main() of a kernel with one output `out`: it defines vec4 value4(uint t), vec4 t of the
// result, and float value1(uint e), float e of it (for the GPU build's last floats).
#ifdef PTN_STREAM_CPU
#define PTN_STREAM_MAIN(out)                                  \
  void main() {                                               \
    const uint t = PTN_GLOBAL_ID.x;                           \
    if (8u * t >= pc.p.count) return;                         \
    PTN_STORE8(out, t, value4(2u * t), value4(2u * t + 1u));  \
  }
#else
#define PTN_STREAM_MAIN(out)                                                   \
  void main() {                                                                \
    const uint t = PTN_GLOBAL_ID.x;                                            \
    if (4u * t + 4u <= pc.p.count) {                                           \
      PTN_STORE4(out, t, value4(t));                                           \
    } else {                                                                   \
      for (uint e = 4u * t; e < pc.p.count; ++e) PTN_STORE1(out, e, value1(e)); \
    }                                                                          \
  }
#endif
