#version 450
#extension GL_GOOGLE_include_directive : require
// y = alpha * x (stream.glsl). x and y may be the same view (in place).
#include "kernel.glsl"
#include "stream.glsl"
#include "scale.h"

PTN_PUSH(ScalePush)
PTN_STREAM_IN(0, x);
PTN_STREAM_OUT(1, y);

vec4 value4(uint t) { return pc.p.alpha * PTN_LOAD4(x, t); }
float value1(uint e) { return pc.p.alpha * PTN_LOAD1(x, e); }
PTN_STREAM_MAIN(y)
