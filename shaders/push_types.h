// Shared by GLSL and C++: push-constant structs are declared once, in headers that
// include this one, so the two sides cannot drift. Use only 32-bit scalars
// (uint, int, float): their layout is the same in std430 and in C++.
#ifndef PTN_PUSH_TYPES_H
#define PTN_PUSH_TYPES_H

#ifdef __cplusplus
#include <cstdint>
#define PTN_SHADER_NAMESPACE_BEGIN \
  namespace ptn::shader {          \
  using uint = std::uint32_t;
#define PTN_SHADER_NAMESPACE_END }
#else
#define PTN_SHADER_NAMESPACE_BEGIN
#define PTN_SHADER_NAMESPACE_END
#endif

PTN_SHADER_NAMESPACE_BEGIN

// The first 16 bytes of every kernel's push constants, written by the runtime:
// the workgroup offset of this part of a dispatch that was split to fit
// maxComputeWorkGroupCount.
struct DispatchBase {
  uint group_x;
  uint group_y;
  uint group_z;
  uint reserved;
};

PTN_SHADER_NAMESPACE_END

#endif
