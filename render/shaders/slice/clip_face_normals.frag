// The surface model (5.5) with the convex techniques (3.1-3.3, 3.5 probing): the nearest
// front or back face's unit normal (world), from the derivatives of the world position
// (exact for a planar triangle; lighting is two-sided, so its sign is irrelevant), with
// its depth in the depth buffer: the clip surface an interval starts on.
in vec3 worldPosition;
layout(location = 0) out vec4 normalOut;
void main() {
  const vec3 n = cross(dFdx(worldPosition), dFdy(worldPosition));
  const float len = length(n);
  normalOut = vec4(len > 0.0 ? n / len : vec3(0.0, 0.0, 1.0), 0.0);
}
