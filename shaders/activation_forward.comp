#version 450
#extension GL_GOOGLE_include_directive : require
// y = f(x), f the specialization constant kActivation (stream.glsl).
#include "kernel.glsl"
#include "stream.glsl"
#include "activation.glsl"

layout(constant_id = 3) const uint kActivation = 0u;
PTN_PUSH(ActivationPush)
PTN_STREAM_IN(0, x);
PTN_STREAM_OUT(1, y);

vec4 value4(uint t) { return activation_apply(kActivation, PTN_LOAD4(x, t)); }
float value1(uint e) { return activation_apply(kActivation, PTN_LOAD1(x, e)); }
PTN_STREAM_MAIN(y)
