#version 450
#extension GL_GOOGLE_include_directive : require
// dx = dy * f'(x), with f' taken from the forward output y (stream.glsl); dx may be dy.
#include "kernel.glsl"
#include "stream.glsl"
#include "activation.glsl"

layout(constant_id = 3) const uint kActivation = 0u;
PTN_PUSH(ActivationPush)
PTN_STREAM_IN(0, y);
PTN_STREAM_IN(1, dy);
PTN_STREAM_OUT(2, dx);

vec4 value4(uint t) { return PTN_LOAD4(dy, t) * activation_grad(kActivation, PTN_LOAD4(y, t)); }
float value1(uint e) { return PTN_LOAD1(dy, e) * activation_grad(kActivation, PTN_LOAD1(y, e)); }
PTN_STREAM_MAIN(dx)
