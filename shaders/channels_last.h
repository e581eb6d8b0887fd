// Push constants of channels_last.comp: y[b][s][c] = x[b][c][s], x a [batch][channels]
// [positions] tensor. Invocation (s, u, b) of the grid writes position s of object b,
// channels kGroup u .. kGroup u + kGroup - 1 (kGroup 8 or 4 where the channels are a
// multiple of it, else 1): no index needs a division, which lavapipe runs once per lane.
#ifndef PTN_CHANNELS_LAST_H
#define PTN_CHANNELS_LAST_H
#include "push_types.h"
PTN_SHADER_NAMESPACE_BEGIN
struct ChannelsLastPush {
  uint channels;
  uint positions;
};
PTN_SHADER_NAMESPACE_END
#endif
