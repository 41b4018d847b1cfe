// Depth peeling: clip meshes in object space, placed by their model matrix.
layout(location = 0) in vec3 position;
uniform mat4 modelViewProjection;
uniform mat4 model;  // object -> world, for the face normals (output 2)
out vec3 worldPosition;
void main() {
  worldPosition = (model * vec4(position, 1.0)).xyz;
  gl_Position = modelViewProjection * vec4(position, 1.0);
}
