// Fills hook `classify` with the 1D transfer function: the volume's physical value at
// `tex` (R32F, trilinear, clamp to edge) looked up in the 4096-entry (colour, tau) table.
// The table's entry i holds the value at u = i / (n - 1) of the window, so u maps to the
// texel centre (u (n - 1) + 0.5) / n; outside the window the ends clamp.
vec4 classify(vec3 tex) {
  const float value = texture(uVolume, tex).r;
  const float u = clamp((value - ray.transfer.x) * ray.transfer.y, 0.0, 1.0);
  const float n = ray.transfer.z;
  return texture(uTransfer, (u * (n - 1.0) + 0.5) / n);
}
