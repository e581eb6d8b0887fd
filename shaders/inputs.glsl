// Read-only float inputs of the GEMM kernels, bound as storage buffers or, built with
// PTN_TEXEL_INPUTS (the <name>_texel and <name>_texel4 SPIR-V), as readonly storage texel
// buffers (imageBuffer):
//   PTN_INPUT(binding, name);   declares input `name`, read with PTN_READ(name, i): float i
//   PTN_INPUT_A(binding, name); the GEMM's A, read with PTN_READ_A(name, i), float i, and
//                               PTN_READ_A4(name, t), floats 4t .. 4t + 3; with PTN_TEXEL_A4
//                               (<name>_texel4) its texels are rgba32f
// Why: lavapipe turns each storage-buffer load into a loop over the lanes, one masked
// load at a time, a texel load into a gather, and an rgba32f texel load into 8 loads of
// 16 bytes and a transpose: 4.6x a storage vec4 (BM_Load). Texel buffers hold at most
// maxTexelBufferElements (65536 on some devices), so the storage-buffer build stays.
#ifdef PTN_TEXEL_INPUTS
#define PTN_INPUT(b, name) layout(binding = b, r32f) uniform readonly imageBuffer name
#define PTN_READ(name, i) imageLoad(name, int(i)).r
#ifdef PTN_TEXEL_A4
#define PTN_INPUT_A(b, name) layout(binding = b, rgba32f) uniform readonly imageBuffer name
#define PTN_READ_A4(name, t) imageLoad(name, int(t))
#define PTN_READ_A(name, i) PTN_READ_A4(name, (i) / 4u)[(i) % 4u]
#else
#define PTN_INPUT_A(b, name) PTN_INPUT(b, name)
#define PTN_READ_A(name, i) PTN_READ(name, i)
#define PTN_READ_A4(name, t) \
  vec4(PTN_READ(name, 4u * (t)), PTN_READ(name, 4u * (t) + 1u), PTN_READ(name, 4u * (t) + 2u), PTN_READ(name, 4u * (t) + 3u))
#endif
#else
#define PTN_INPUT(b, name) layout(binding = b) readonly buffer Input##b { float name[]; }
#define PTN_READ(name, i) name[i]
// A float and a vec4 view of one binding (a shader has one A).
#define PTN_INPUT_A(b, name) \
  PTN_INPUT(b, name);        \
  layout(binding = b) readonly buffer InputA4 { vec4 ptn_input_a4[]; }
#define PTN_READ_A(name, i) name[i]
#define PTN_READ_A4(name, t) ptn_input_a4[t]
#endif
