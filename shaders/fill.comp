#version 450
#extension GL_GOOGLE_include_directive : require
// y = value (stream.glsl).
#include "kernel.glsl"
#include "stream.glsl"
#include "fill.h"

PTN_PUSH(FillPush)
PTN_STREAM_OUT(0, y);

vec4 value4(uint t) { return vec4(pc.p.value); }
float value1(uint e) { return pc.p.value; }
PTN_STREAM_MAIN(y)
