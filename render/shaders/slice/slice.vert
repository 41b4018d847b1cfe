// View-aligned slices (paper section 1, [7], [8]): slice `zEye` is a quad perpendicular to
// the view direction at eye depth zEye (mm), covering the viewport; drawn as a
// 4-vertex triangle strip. worldPos feeds the 3D texture lookup.
uniform mat4 projection;
uniform mat4 viewToWorld;
uniform float zEye;
uniform vec2 halfSizePerDepth;  // perspective: (tan(fovY/2) aspect, tan(fovY/2))
uniform vec2 orthoHalfSize;     // orthographic: half width, half height (mm)
uniform int orthographic;
out vec3 worldPos;
void main() {
  const vec2 corner = vec2(float(gl_VertexID & 1), float(gl_VertexID >> 1)) * 2.0 - 1.0;
  const vec2 halfSize = (orthographic != 0 ? orthoHalfSize : halfSizePerDepth * zEye) * 1.02;
  const vec4 viewPos = vec4(corner * halfSize, -zEye, 1.0);
  worldPos = (viewToWorld * viewPos).xyz;
  gl_Position = projection * viewPos;
}
