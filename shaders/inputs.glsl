// Read-only float inputs of the GEMM kernels, bound as storage buffers or, built with
// PTN_TEXEL_INPUTS (the <name>_texel SPIR-V), as uniform texel buffers (R32_SFLOAT):
//   PTN_INPUT(binding, name);   declares input `name`
//   PTN_READ(name, i)           its float i
// Why both: lavapipe turns each storage-buffer load into a loop over the lanes, one
// masked load at a time, and a texel fetch into a gather, which made the convolutions
// up to 2x faster (docs/benchmarks.md). Texel buffers hold at most maxTexelBufferElements
// (65536 on some devices), so the storage-buffer build stays for larger inputs.
#ifdef PTN_TEXEL_INPUTS
#define PTN_INPUT(b, name) layout(binding = b) uniform samplerBuffer name
#define PTN_READ(name, i) texelFetch(name, int(i)).r
#else
#define PTN_INPUT(b, name) layout(binding = b) readonly buffer Input##b { float name[]; }
#define PTN_READ(name, i) name[i]
#endif
