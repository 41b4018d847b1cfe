// Fills hook `clip_intervals` for scenes without clipping: all of [a, b] is visible.
int visibleIntervals(vec3 o, vec3 d, float a, float b, out vec2 iv[MAX_INTERVALS], out vec4 n0[MAX_INTERVALS]) {
  iv[0] = vec2(a, b);
  n0[0] = vec4(0.0);
  return 1;
}
