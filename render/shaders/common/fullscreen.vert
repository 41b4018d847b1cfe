// One triangle that covers the viewport (vertices 0, 1, 2; no vertex buffer): every
// pixel runs the fragment stage once, at its centre.
void main() {
  const vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
  gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
}
