// The unit outward normal of a distance clip volume (shared by the slice and ray
// renderers' voxel snippets): central differences of one clip voxel `h` in texture space
// at tc, then the chain rule to world, grad_world = W^T grad_tex for tex = W world.
vec3 clipVolumeNormal(sampler3D field, vec3 tc, vec3 h, mat3 worldToTexLinear) {
  const vec3 gt = vec3(texture(field, tc + vec3(h.x, 0, 0)).r - texture(field, tc - vec3(h.x, 0, 0)).r,
                       texture(field, tc + vec3(0, h.y, 0)).r - texture(field, tc - vec3(0, h.y, 0)).r,
                       texture(field, tc + vec3(0, 0, h.z)).r - texture(field, tc - vec3(0, 0, h.z)).r) / (2.0 * h);
  const vec3 g = transpose(worldToTexLinear) * gt;
  const float len = length(g);
  return len > 0.0 ? g / len : vec3(0.0, 0.0, 1.0);
}
