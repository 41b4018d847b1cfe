// Fills hook `clip_parts` with fading (INCISE_CLIP_FADE, clip.fade_width_mm) and the exploded
// view (INCISE_CLIP_EXPLODE, clip.explode_offset_mm) in the ray caster, the scheme of the CPU
// reference's traceFadedOrExploded step for step: two parts along the ray, A the volume as
// clipped and B the clipped-away part displaced by the offset (sampled at p - offset, its
// intervals from the clip snippet with probe and cut swapped, gClipInvert). Fading keeps
// each part's whole extent and weights the extinction by v, the smoothstep of the visible-side
// clip distance over the fade width (B by 1 - v). Where both parts overlap their media add:
// tau = tau_A + tau_B, the colour weighted by extinction. Elementary intervals between all
// interval ends keep the partial steps exact. Volume lighting only (no clip-surface models,
// refused in render/ray/clip_parts.cpp); no empty-space skipping.
#ifdef INCISE_CLIP_FADE
uniform vec2 uFade;  // x: fade width (mm), y: visible side (+1 cut: outside the clip object, -1 probe)
#endif
#ifdef INCISE_CLIP_EXPLODE
uniform vec3 uExplodeOffset;  // mm, world
#endif

// Part intervals along o + t d (removed: the clipped-away part), within the volume and past tStart.
int partIntervals(vec3 o, vec3 d, float tStart, bool removed, out vec2 iv[MAX_INTERVALS]) {
  const vec3 oTex = (ray.worldToTex * vec4(o, 1.0)).xyz;
  const vec3 dTex = mat3(ray.worldToTex) * d;
  float a, b;
  if (!volumeInterval(oTex, dTex, a, b)) return 0;
  a = max(a, tStart);
  if (!(b > a)) return 0;
#ifdef INCISE_CLIP_FADE
  iv[0] = vec2(a, b);
  return 1;
#else
  vec4 n0[MAX_INTERVALS];
  gClipInvert = removed;
  const int n = visibleIntervals(o, d, a, b, iv, n0);
  gClipInvert = false;
  return n;
#endif
}

bool partCovers(vec2 iv[MAX_INTERVALS], int n, float t) {
  for (int i = 0; i < n; ++i)
    if (t > iv[i].x && t < iv[i].y) return true;
  return false;
}

// Adds the extinction and the extinction-weighted colour of one part's sample at world p.
void partSample(vec3 p, vec3 d, bool removed, inout float tau, inout vec3 weighted) {
  const vec3 tex = (ray.worldToTex * vec4(p, 1.0)).xyz;
  vec4 cs = classify(tex);
#ifdef INCISE_CLIP_FADE
  const float v = smoothstep(-0.5 * uFade.x, 0.5 * uFade.x, uFade.y * clipDistance(p));
  cs.a *= removed ? 1.0 - v : v;
#endif
#ifdef INCISE_GRADIENT_OPACITY
  cs.a *= clamp(length(volumeGradient(tex)) * uOpacityPerGradient, 0.0, 1.0);
#endif
  if (!(cs.a > 0.0)) return;
  tau += cs.a;
  weighted += cs.a * shadeSample(p, tex, cs.rgb, d, false, vec3(0.0, 0.0, 1.0));
}

void marchParts(vec3 o, vec3 d, float tStart, inout vec3 colour, inout float T) {
  vec2 ivA[MAX_INTERVALS], ivB[MAX_INTERVALS];
  const int nA = partIntervals(o, d, tStart, false, ivA);
#ifdef INCISE_CLIP_EXPLODE
  const vec3 shift = uExplodeOffset;
  const int nB = partIntervals(o - shift, d, tStart, true, ivB);
#else
  const vec3 shift = vec3(0.0);
  const int nB = 0;
#endif
  float ends[4 * MAX_INTERVALS];
  int ne = 0;
  for (int i = 0; i < nA; ++i) {
    ends[ne++] = ivA[i].x;
    ends[ne++] = ivA[i].y;
  }
  for (int i = 0; i < nB; ++i) {
    ends[ne++] = ivB[i].x;
    ends[ne++] = ivB[i].y;
  }
  for (int i = 1; i < ne; ++i) {  // insertion sort: a few dozen ends at most
    const float v = ends[i];
    int j = i - 1;
    while (j >= 0 && ends[j] > v) {
      ends[j + 1] = ends[j];
      --j;
    }
    ends[j + 1] = v;
  }
  const float dx = ray.viewport.z;
  for (int e = 0; e + 1 < ne; ++e) {
    const float t0 = ends[e], t1 = ends[e + 1];
    if (!(t1 > t0)) continue;
    const float mid = 0.5 * (t0 + t1);
    const bool inA = partCovers(ivA, nA, mid), inB = partCovers(ivB, nB, mid);
    if (!inA && !inB) continue;
    const int n = max(1, int(ceil((t1 - t0) / dx - 1.0e-5)));  // as raycast.frag's main loop
    for (int s = 0; s < n; ++s) {
      const float ts = t0 + float(s) * dx;
      const float ds = (s == n - 1) ? (t1 - ts) : dx;
      const float t = ts + 0.5 * ds;
      float tau = 0.0;
      vec3 weighted = vec3(0.0);
      if (inA) partSample(o + t * d, d, false, tau, weighted);
      if (inB) partSample(o + t * d - shift, d, true, tau, weighted);
      if (tau > 0.0) {
        const float alpha = 1.0 - exp(-tau * ds);
        colour += T * alpha * (weighted / tau);
        T *= 1.0 - alpha;
      }
      if (!(T > ray.viewport.w)) return;  // early ray termination
    }
  }
}
