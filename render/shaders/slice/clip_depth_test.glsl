// Single boundary (3.1) and two-pass convex cutting (3.2): the clip geometry is in the
// depth buffer and the fixed-function depth test (GL_LESS / GL_GREATER, no depth
// writes) does the clipping; nothing to do per fragment.
float clipWeight(vec3 world) { return 1.0; }
// Depth-based tests see only this fragment's own pixel and depth: no exploded view.
float removedWeight(vec3 world) { return 0.0; }
#if defined(INCISE_CLIP_SKIN) || defined(INCISE_CLIP_IMPREGNATION)
#include "slice/clip_entry_faces.glsl"
#endif
