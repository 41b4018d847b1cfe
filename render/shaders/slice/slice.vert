// View-aligned slices (paper section 1, [7], [8]): slice `zEye` is a quad perpendicular to
// the view direction at eye depth zEye (mm), covering the viewport; drawn as a
// 4-vertex triangle strip. worldPos feeds the 3D texture lookup. The camera comes from the
// SliceParams block; zEye is the one per-slice uniform.
#define INCISE_SLICE_NO_VOLUME
#include "slice/slice_params.glsl"
uniform float zEye;
out vec3 worldPos;
void main() {
  const vec2 corner = vec2(float(gl_VertexID & 1), float(gl_VertexID >> 1)) * 2.0 - 1.0;
  const vec2 halfSize = (sliceOrthographic() ? slice.halfSize.zw : slice.halfSize.xy * zEye) * 1.02;
  const vec4 viewPos = vec4(corner * halfSize, -zEye, 1.0);
  worldPos = (slice.viewToWorld * viewPos).xyz;
  gl_Position = slice.projection * viewPos;
}
