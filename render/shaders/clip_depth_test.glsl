// Single boundary (3.1) and two-pass convex cutting (3.2): the clip geometry is in the
// depth buffer and the fixed-function depth test (GL_LESS / GL_GREATER, no depth
// writes) does the clipping; nothing to do per fragment.
bool clipKeep(vec3 world) { return true; }
