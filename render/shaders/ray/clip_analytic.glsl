// Fills hook `clip_intervals` with analytic clipping (ClipTechnique::Analytic): the exact
// inside intervals of up to MAX_CLIP_SHAPES procedural shapes, posed by their clip
// object's similarity transform as resolveClipResources folds it, the same formulas as
// segmentation/clip_shapes.cpp (closed form; the torus by sphere tracing and bisection,
// INCISE_CLIP_TORUS), combined by union or intersection, then kept (probe) or removed (cut)
// from [a, b] as render/reference/reference_renderer.cpp does, with the surface normals.
#include "common/units.glsl"
#include "ray/clip_analytic_spans.glsl"

// Mirror of ClipShapeGpu / ClipParamsGpu in render/ray/analytic_clip.cpp (std140, asserted there).
struct ClipShapeGpu {
  mat4 worldToLocal;  // local = R^T (world - centre) / scale
  vec4 params;        // x: radius (torus: major), y: cylinder half height, z: scale, w: kind (ShapeKind order)
  vec4 halfExtents;   // xyz: box half extents (local), w: torus minor radius
};
layout(std140, binding = BLOCK_CLIP_SHAPES) uniform ClipParams {
  ClipShapeGpu shapes[MAX_CLIP_SHAPES];
  ivec4 info;  // x: shape count, y: 0 union / 1 intersection, z: 0 probe / 1 cut
} clip;

const int kShapeSphere = 0, kShapeBox = 1, kShapeCylinder = 2, kShapeHalfSpace = 3, kShapeTorus = 4;

// Signed distance of shape k in local units (clip_shapes.cpp's sdf*Local).
float shapeSdfLocal(int kind, ClipShapeGpu s, vec3 p) {
  if (kind == kShapeSphere) return length(p) - s.params.x;
  if (kind == kShapeBox) {
    const vec3 q = abs(p) - s.halfExtents.xyz;
    return length(max(q, 0.0)) + min(max(q.x, max(q.y, q.z)), 0.0);
  }
  if (kind == kShapeCylinder) {
    const vec2 q = vec2(length(p.xy) - s.params.x, abs(p.z) - s.params.y);
    return length(max(q, 0.0)) + min(max(q.x, q.y), 0.0);
  }
  if (kind == kShapeHalfSpace) return p.z;
  return length(vec2(length(p.xy) - s.params.x, p.z)) - s.halfExtents.w;
}

// Unit gradient (local) of the shape's distance field at p: the outward normal on the
// surface, the parallel-transported normal off it (the reference differentiates the
// exact SDF numerically; this is its closed form away from the medial axis).
vec3 shapeNormalLocal(int kind, ClipShapeGpu s, vec3 p) {
  const vec3 sg = vec3(p.x < 0.0 ? -1.0 : 1.0, p.y < 0.0 ? -1.0 : 1.0, p.z < 0.0 ? -1.0 : 1.0);
  if (kind == kShapeSphere) return normalize(p);
  if (kind == kShapeBox) {
    const vec3 q = abs(p) - s.halfExtents.xyz;
    if (max(q.x, max(q.y, q.z)) > 0.0) return normalize(max(q, 0.0) * sg);
    const int axis = q.x >= q.y && q.x >= q.z ? 0 : (q.y >= q.z ? 1 : 2);
    vec3 n = vec3(0.0);
    n[axis] = sg[axis];
    return n;
  }
  if (kind == kShapeCylinder) {
    const float r = length(p.xy);
    const vec2 radial = p.xy / max(r, 1.0e-30);
    const vec2 q = vec2(r - s.params.x, abs(p.z) - s.params.y);
    if (max(q.x, q.y) > 0.0) {
      const vec2 g = normalize(max(q, 0.0));
      return vec3(radial * g.x, sg.z * g.y);
    }
    return q.x > q.y ? vec3(radial, 0.0) : vec3(0.0, 0.0, sg.z);
  }
  if (kind == kShapeHalfSpace) return vec3(0.0, 0.0, 1.0);
  const float r = length(p.xy);
  const vec2 q = vec2(r - s.params.x, p.z);
  return normalize(vec3(p.xy / max(r, 1.0e-30) * q.x, q.y));
}

// The local interval [t0, t1] clipped to [lo, hi] as a world span with its end normals;
// false when nothing is left. An end clipped to lo or hi is world's .x or .y exactly (the
// world [a, b] that lo and hi were divided from: lo x scale may round off a by an ulp, which
// left a sliver interval at the volume's face).
bool shapeSpan(int kind, ClipShapeGpu s, vec3 o, vec3 d, float t0, float t1, float lo, float hi, vec2 world,
               out ClipSpan sp) {
  const float c0 = max(t0, lo), c1 = min(t1, hi);
  if (!(c1 > c0)) return false;
  const mat3 toWorld = transpose(mat3(s.worldToLocal));  // R / scale: normalized below
  sp.t = vec2(t0 > lo ? c0 * s.params.z : world.x, t1 < hi ? c1 * s.params.z : world.y);
  sp.n0 = t0 > lo ? vec4(normalize(toWorld * shapeNormalLocal(kind, s, o + c0 * d)), 1.0) : vec4(0.0);
  sp.n1 = t1 < hi ? vec4(normalize(toWorld * shapeNormalLocal(kind, s, o + c1 * d)), 1.0) : vec4(0.0);
  return true;
}

// Appends the local interval [t0, t1] clipped to [lo, hi] with its end normals (world).
void pushShapeSpan(int kind, ClipShapeGpu s, vec3 o, vec3 d, float t0, float t1, float lo, float hi,
                   inout ClipSpan out_[MAX_INTERVALS], inout int n) {
  ClipSpan sp;
  if (!shapeSpan(kind, s, o, d, t0, t1, lo, hi, vec2(lo, hi) * s.params.z, sp)) return;
  if (n >= MAX_INTERVALS) {
    intervalsDropped();
    return;
  }
  out_[n++] = sp;
}

#ifdef INCISE_CLIP_TORUS
// Restricted to the bounding sphere, sphere tracing of the exact (1-Lipschitz) SDF, then
// bisection of each sign change, as ClipShape::intersect; a minimum step keeps grazing
// rays bounded.
void torusSpans(ClipShapeGpu s, vec3 o, vec3 d, float lo, float hi, inout ClipSpan out_[MAX_INTERVALS], inout int n) {
  const float bound = s.params.x + s.halfExtents.w;
  const float bq = dot(o, d), c = dot(o, o) - bound * bound * 1.0001;
  const float disc = bq * bq - c;
  if (disc <= 0.0) return;
  float t = max(lo, -bq - sqrt(disc));
  const float tEnd = min(hi, -bq + sqrt(disc));
  if (t >= tEnd) return;
  float ft = shapeSdfLocal(kShapeTorus, s, o + t * d);
  bool in_ = ft < 0.0;
  float start = t;
  for (int it = 0; it < 512 && t < tEnd; ++it) {
    const float tn = min(t + max(abs(ft), 2.0e-4 * bound), tEnd);
    const float fn = shapeSdfLocal(kShapeTorus, s, o + tn * d);
    if ((fn < 0.0) != in_) {
      float a0 = t, a1 = tn;
      for (int k = 0; k < 24; ++k) {
        const float m = 0.5 * (a0 + a1);
        if ((shapeSdfLocal(kShapeTorus, s, o + m * d) < 0.0) == in_) a0 = m; else a1 = m;
      }
      const float tc = 0.5 * (a0 + a1);
      if (in_) pushShapeSpan(kShapeTorus, s, o, d, start, tc, lo, hi, out_, n);
      else start = tc;
      in_ = !in_;
    }
    t = tn;
    ft = fn;
  }
  if (in_) pushShapeSpan(kShapeTorus, s, o, d, start, tEnd, lo, hi, out_, n);
}
#endif

// The inside span of convex shape k (sphere, box, cylinder, half-space) along o + t d within
// [tMin, tMax] (world t); false where the ray misses it there. Each kind gives its local
// interval [t0, t1] and shapeSpan is called once: llvmpipe runs every branch of an `if`
// (masked; only loops exit early), so a call per kind cost four spans and eight normals per
// pixel. INCISE_CLIP_HALF_SPACE (the variant's one shape is a plane) compiles the plane only.
bool convexShapeSpan(int k, vec3 ow, vec3 dw, float tMin, float tMax, out ClipSpan sp) {
  const ClipShapeGpu s = clip.shapes[k];
  const float scale = s.params.z;
  const vec3 o = (s.worldToLocal * vec4(ow, 1.0)).xyz;
  const vec3 d = mat3(s.worldToLocal) * dw * scale;  // R^T dw: unit length
  const float lo = tMin / scale, hi = tMax / scale;
#if defined(INCISE_CLIP_HALF_SPACE) && !defined(INCISE_NO_HALF_SPACE_ONLY)
  const int kind = kShapeHalfSpace;
#else
  const int kind = int(s.params.w + 0.5);
#endif
  float t0 = 0.0, t1 = 0.0;
  bool hit = false;
  if (kind == kShapeSphere) {
    const float r = s.params.x;
    const float b = dot(o, d);
    const vec3 f = o - b * d;  // closest point: disc without cancellation far from the eye
    const float disc = r * r - dot(f, f);
    if (disc > 0.0) {
      const float c = dot(o, o) - r * r;
      const float q = -b - sign(b) * sqrt(disc);
      const vec2 iv = q == 0.0 ? vec2(-sqrt(disc), sqrt(disc)) : vec2(min(q, c / q), max(q, c / q));
      t0 = iv.x;
      t1 = iv.y;
      hit = true;
    }
  } else if (kind == kShapeBox) {
    const vec3 h = s.halfExtents.xyz;
    float b0 = -3.0e38, b1 = 3.0e38;
    bool miss = false;
    for (int a = 0; a < 3; ++a) {
      if (d[a] == 0.0) {
        miss = miss || o[a] < -h[a] || o[a] > h[a];
        continue;
      }
      const float ta = (-h[a] - o[a]) / d[a], tb = (h[a] - o[a]) / d[a];
      b0 = max(b0, min(ta, tb));
      b1 = min(b1, max(ta, tb));
    }
    t0 = b0;
    t1 = b1;
    hit = !miss && b1 > b0;
  } else if (kind == kShapeCylinder) {
    const float r = s.params.x, hh = s.params.y;
    vec2 c = vec2(-3.0e38, 3.0e38);
    const float qa = d.x * d.x + d.y * d.y;
    const float qb = o.x * d.x + o.y * d.y;
    const float qc = o.x * o.x + o.y * o.y - r * r;
    bool miss = false;
    if (qa < 1.0e-30) {
      miss = qc >= 0.0;
    } else {
      const float disc = qb * qb - qa * qc;
      miss = disc <= 0.0;
      if (!miss) c = vec2(-qb - sqrt(disc), -qb + sqrt(disc)) / qa;
    }
    vec2 z = vec2(-3.0e38, 3.0e38);
    if (d.z == 0.0) {
      miss = miss || abs(o.z) >= hh;
    } else {
      const float za = (-hh - o.z) / d.z, zb = (hh - o.z) / d.z;
      z = vec2(min(za, zb), max(za, zb));
    }
    t0 = max(c.x, z.x);
    t1 = min(c.y, z.y);
    hit = !miss;
  } else if (kind == kShapeHalfSpace) {  // inside: local z < 0
    if (d.z == 0.0) {
      t0 = lo - 1.0;
      t1 = hi + 1.0;
      hit = o.z < 0.0;
    } else {
      const float t = -o.z / d.z;
      t0 = d.z > 0.0 ? lo - 1.0 : t;
      t1 = d.z > 0.0 ? t : hi + 1.0;
      hit = true;
    }
  }
  return hit && shapeSpan(kind, s, o, d, t0, t1, lo, hi, vec2(tMin, tMax), sp);
}

// The inside spans of shape k along o + t d within [tMin, tMax] (world t).
int clipShapeSpans(int k, vec3 ow, vec3 dw, float tMin, float tMax, out ClipSpan sp[MAX_INTERVALS]) {
  int n = 0;
#ifdef INCISE_CLIP_TORUS
  const ClipShapeGpu s = clip.shapes[k];
  if (int(s.params.w + 0.5) == kShapeTorus) {
    const float scale = s.params.z;
    const vec3 o = (s.worldToLocal * vec4(ow, 1.0)).xyz;
    const vec3 d = mat3(s.worldToLocal) * dw * scale;
    torusSpans(s, o, d, tMin / scale, tMax / scale, sp, n);
    return n;
  }
#endif
  ClipSpan one;
  if (convexShapeSpan(k, ow, dw, tMin, tMax, one)) sp[n++] = one;
  return n;
}

int visibleIntervals(vec3 o, vec3 d, float a, float b, out vec2 iv[MAX_INTERVALS], out vec4 n0[MAX_INTERVALS]) {
#if defined(INCISE_FAST_PATHS) && defined(INCISE_CLIP_ONE_SHAPE) && !defined(INCISE_NO_ONE_SHAPE)
  // One convex shape: its one span straight to the visible intervals, without the span lists
  // (what clipSpansToVisible makes of a list of one), the common case of a plane, box or sphere.
  // The span algebra below is not compiled into this variant: its code alone, never run, made
  // llvmpipe's half-space frame 2.8x slower (docs/performance.md). INCISE_NO_ONE_SHAPE
  // (bench_table1 --ab-defines) compiles it in again, to measure the lever.
  {
    ClipSpan sp;
    const bool hit = convexShapeSpan(0, o, d, a, b, sp);
    if ((clip.info.z != 0) == gClipInvert) {  // probe (or the exploded part of a cut): the inside
      iv[0] = sp.t;
      n0[0] = sp.n0;
      return hit ? 1 : 0;
    }
    if (!hit) {
      iv[0] = vec2(a, b);
      n0[0] = vec4(0.0);
      return 1;
    }
#if MAX_INTERVALS == 1
    // clip-one-interval, a half-space cut: the inside span reaches a or b (exactly, shapeSpan),
    // so what is left is the one side of the plane, as below with no second interval.
    if (sp.t.x > a) {
      iv[0] = vec2(a, min(sp.t.x, b));
      n0[0] = vec4(0.0);
      return 1;
    }
    iv[0] = vec2(sp.t.y, b);
    n0[0] = sp.n1;
    return sp.t.y < b ? 1 : 0;
#else
    int m = 0;
    if (sp.t.x > a) {
      iv[0] = vec2(a, min(sp.t.x, b));
      n0[0] = vec4(0.0);
      m = 1;
    }
    float t = a;
    vec4 nt = vec4(0.0);
    if (sp.t.y > a) {
      t = sp.t.y;
      nt = sp.n1;
    }
    if (t < b) {
      iv[m] = vec2(t, b);
      n0[m] = nt;
      ++m;
    }
    return m;
#endif
  }
#else
  ClipSpan inside[MAX_INTERVALS];
  int n = 0;
  for (int k = 0; k < clip.info.x; ++k) {
    ClipSpan s[MAX_INTERVALS];
    const int ns = clipShapeSpans(k, o, d, a, b, s);
    if (k == 0) {
      inside = s;
      n = ns;
      continue;
    }
    ClipSpan next[MAX_INTERVALS];
    n = clip.info.y == 0 ? clipSpanUnion(inside, n, s, ns, next) : clipSpanIntersection(inside, n, s, ns, next);
    inside = next;
  }
  return clipSpansToVisible(inside, n, (clip.info.z != 0) != gClipInvert, a, b, iv, n0);
#endif
}

#if defined(INCISE_CLIP_IMPREGNATION) || defined(INCISE_CLIP_FADE)
// The combined signed distance (world mm): union min, intersection max of the shapes'
// exact distances, as exactClipGeometry's `distance`.
float clipDistance(vec3 p) {
  float dist = 0.0;
  for (int k = 0; k < clip.info.x; ++k) {
    const ClipShapeGpu s = clip.shapes[k];
    const float dk = s.params.z * shapeSdfLocal(int(s.params.w + 0.5), s, (s.worldToLocal * vec4(p, 1.0)).xyz);
    dist = k == 0 ? dk : (clip.info.y == 0 ? min(dist, dk) : max(dist, dk));
  }
  return dist;
}
// Its unit gradient: that of the shape selected by the min / max (closed form per shape).
vec3 clipDistanceNormal(vec3 p) {
  float dist = 0.0;
  int chosen = 0;
  vec3 local = vec3(0.0);
  for (int k = 0; k < clip.info.x; ++k) {
    const ClipShapeGpu s = clip.shapes[k];
    const vec3 lp = (s.worldToLocal * vec4(p, 1.0)).xyz;
    const float dk = s.params.z * shapeSdfLocal(int(s.params.w + 0.5), s, lp);
    if (k == 0 || (clip.info.y == 0 ? dk < dist : dk > dist)) {
      dist = dk;
      chosen = k;
      local = lp;
    }
  }
  const ClipShapeGpu s = clip.shapes[chosen];
  return normalize(transpose(mat3(s.worldToLocal)) * shapeNormalLocal(int(s.params.w + 0.5), s, local));
}
#endif
