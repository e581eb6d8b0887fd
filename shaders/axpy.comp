#version 450
#extension GL_GOOGLE_include_directive : require
// y += alpha * x (stream.glsl): y bound as input 1 and output 2, x must not overlap it.
#include "kernel.glsl"
#include "stream.glsl"
#include "axpy.h"

PTN_PUSH(AxpyPush)
PTN_STREAM_IN(0, x);
PTN_STREAM_IN(1, y_in);
PTN_STREAM_OUT(2, y);

vec4 value4(uint t) { return PTN_LOAD4(y_in, t) + pc.p.alpha * PTN_LOAD4(x, t); }
float value1(uint e) { return PTN_LOAD1(y_in, e) + pc.p.alpha * PTN_LOAD1(x, e); }
PTN_STREAM_MAIN(y)
