// Depth peeling: clip meshes in object space, placed by their model matrix.
layout(location = 0) in vec3 position;
uniform mat4 modelViewProjection;
uniform mat4 model;  // object -> world, for the face normals (output 2)
// INCISE_PEEL_NO_NORMALS (the one-draw build without normals, render/common/depth_layers.cpp): no
// world position to interpolate; gl_Position is the same expression.
#ifndef INCISE_PEEL_NO_NORMALS
out vec3 worldPosition;
#endif
void main() {
#ifndef INCISE_PEEL_NO_NORMALS
  worldPosition = (model * vec4(position, 1.0)).xyz;
#endif
  gl_Position = modelViewProjection * vec4(position, 1.0);
}
