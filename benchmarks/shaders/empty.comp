#version 450
#extension GL_GOOGLE_include_directive : require
#include "kernel.glsl"
PTN_PUSH_NONE

// Does nothing: what a dispatch costs when the kernel itself costs nothing.
void main() {}
