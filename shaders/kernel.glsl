// Prelude of every compute shader: workgroup size from specialization constants
// 0, 1, 2 and a push block that starts with the runtime's DispatchBase.
#include "push_types.h"

layout(local_size_x_id = 0, local_size_y_id = 1, local_size_z_id = 2) in;

// Workgroup id within the whole (possibly split) dispatch.
#define PTN_GROUP_ID (gl_WorkGroupID + uvec3(pc.dispatch.group_x, pc.dispatch.group_y, pc.dispatch.group_z))
// Invocation id within the whole dispatch.
#define PTN_GLOBAL_ID (PTN_GROUP_ID * gl_WorkGroupSize + gl_LocalInvocationID)

// Declares the push block `pc`: pc.dispatch, then the kernel's own struct as pc.p.
#define PTN_PUSH(KernelPush)                  \
  layout(push_constant) uniform PushBlock {   \
    DispatchBase dispatch;                    \
    KernelPush p;                             \
  } pc;

// For kernels without parameters of their own.
#define PTN_PUSH_NONE                         \
  layout(push_constant) uniform PushBlock {   \
    DispatchBase dispatch;                    \
  } pc;
