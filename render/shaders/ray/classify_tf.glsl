// Fills hook `classify` with the 1D transfer function (common/classify_tf.glsl) of the RayParams block.
#define INCISE_TRANSFER_MAP ray.transfer
#include "common/classify_tf.glsl"
// Untagged: no segment style, so the style point does not matter (ray/raycast.frag's surface layer).
vec4 classifyStyled(vec3 tex, vec3 styleTex) { return classify(tex); }
