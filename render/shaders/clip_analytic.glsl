// Fills hook `clip_intervals` with analytic clipping (ClipTechnique::Analytic): the exact
// inside intervals of up to MAX_CLIP_SHAPES procedural shapes in closed form, the same
// formulas as segmentation/clip_shapes.cpp, combined by union or intersection, then kept
// (probe) or removed (cut) from [a, b] as render/reference/reference_renderer.cpp does.

// Mirror of ClipShapeGpu / ClipParamsGpu in render/ray_renderer.cpp (std140, asserted there).
struct ClipShapeGpu {
  mat4 worldToLocal;  // local = R^T (world - centre) / scale
  vec4 params;        // x: radius, y: cylinder half height, z: scale, w: kind (ShapeKind order)
  vec4 halfExtents;   // xyz: box half extents (local)
};
layout(std140, binding = 1) uniform ClipParams {
  ClipShapeGpu shapes[MAX_CLIP_SHAPES];
  ivec4 info;  // x: shape count, y: 0 union / 1 intersection, z: 0 probe / 1 cut
} clip;

const int kShapeSphere = 0, kShapeBox = 1, kShapeCylinder = 2, kShapeHalfSpace = 3;

// Intersection of local [t0, t1] with [lo, hi]; false when empty (pushClipped).
bool clipToRange(inout vec2 iv, float lo, float hi) {
  iv = vec2(max(iv.x, lo), min(iv.y, hi));
  return iv.y > iv.x;
}

// The inside interval of shape k along o + t d within [tMin, tMax] (world t); every
// supported shape is convex, so there is at most one.
bool clipShapeInterval(int k, vec3 ow, vec3 dw, float tMin, float tMax, out vec2 iv) {
  const ClipShapeGpu s = clip.shapes[k];
  const float scale = s.params.z;
  const vec3 o = (s.worldToLocal * vec4(ow, 1.0)).xyz;
  const vec3 d = mat3(s.worldToLocal) * dw * scale;  // R^T dw: unit length
  const float lo = tMin / scale, hi = tMax / scale;
  const int kind = int(s.params.w + 0.5);
  iv = vec2(0.0);
  bool hit = false;
  if (kind == kShapeSphere) {
    const float r = s.params.x;
    const float b = dot(o, d);
    const vec3 f = o - b * d;  // closest point: disc without cancellation far from the eye
    const float disc = r * r - dot(f, f);
    if (disc > 0.0) {
      const float c = dot(o, o) - r * r;
      const float q = -b - sign(b) * sqrt(disc);
      iv = q == 0.0 ? vec2(-sqrt(disc), sqrt(disc)) : vec2(min(q, c / q), max(q, c / q));
      hit = clipToRange(iv, lo, hi);
    }
  } else if (kind == kShapeBox) {
    const vec3 h = s.halfExtents.xyz;
    float t0 = -3.0e38, t1 = 3.0e38;
    bool miss = false;
    for (int a = 0; a < 3; ++a) {
      if (d[a] == 0.0) {
        miss = miss || o[a] < -h[a] || o[a] > h[a];
        continue;
      }
      const float ta = (-h[a] - o[a]) / d[a], tb = (h[a] - o[a]) / d[a];
      t0 = max(t0, min(ta, tb));
      t1 = min(t1, max(ta, tb));
    }
    if (!miss && t1 > t0) {
      iv = vec2(t0, t1);
      hit = clipToRange(iv, lo, hi);
    }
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
    if (!miss) {
      iv = vec2(max(c.x, z.x), min(c.y, z.y));
      hit = clipToRange(iv, lo, hi);
    }
  } else if (kind == kShapeHalfSpace) {  // inside: local z < 0
    if (d.z == 0.0) {
      iv = vec2(lo, hi);
      hit = o.z < 0.0 && hi > lo;
    } else {
      const float t = -o.z / d.z;
      iv = d.z > 0.0 ? vec2(lo, min(t, hi)) : vec2(max(t, lo), hi);
      hit = iv.y > iv.x;
    }
  }
  iv *= scale;
  return hit;
}

// Interval-list algebra on sorted, disjoint lists (segmentation/clip_shapes.cpp).
int clipIntervalUnion(vec2 a[MAX_INTERVALS], int na, vec2 b, out vec2 o[MAX_INTERVALS]) {
  // b is one interval: insert it in order, then merge touching neighbours.
  vec2 all[MAX_INTERVALS + 1];
  int n = 0;
  bool placed = false;
  for (int i = 0; i < na; ++i) {
    if (!placed && b.x < a[i].x) {
      all[n++] = b;
      placed = true;
    }
    all[n++] = a[i];
  }
  if (!placed) all[n++] = b;
  int m = 0;
  for (int i = 0; i < n; ++i) {
    if (m > 0 && all[i].x <= o[m - 1].y) o[m - 1].y = max(o[m - 1].y, all[i].y);
    else if (m < MAX_INTERVALS) o[m++] = all[i];
  }
  return m;
}

int clipIntervalIntersection(vec2 a[MAX_INTERVALS], int na, vec2 b, out vec2 o[MAX_INTERVALS]) {
  int m = 0;
  for (int i = 0; i < na; ++i) {
    const vec2 x = vec2(max(a[i].x, b.x), min(a[i].y, b.y));
    if (x.y > x.x) o[m++] = x;
  }
  return m;
}

int visibleIntervals(vec3 o, vec3 d, float a, float b, out vec2 iv[MAX_INTERVALS]) {
  vec2 inside[MAX_INTERVALS];
  int n = 0;
  for (int k = 0; k < clip.info.x; ++k) {
    vec2 s;
    const bool hit = clipShapeInterval(k, o, d, a, b, s);
    vec2 next[MAX_INTERVALS];
    if (k == 0) {
      if (hit) inside[n++] = s;
      continue;
    }
    if (clip.info.y == 0) {
      if (hit) {
        n = clipIntervalUnion(inside, n, s, next);
        inside = next;
      }
    } else {
      n = hit ? clipIntervalIntersection(inside, n, s, next) : 0;
      inside = next;
    }
  }
  if (clip.info.z == 0) {  // probe: keep the inside (already within [a, b])
    iv = inside;
    return n;
  }
  int m = 0;  // cut: the complement of the inside within [a, b]
  float t = a;
  for (int i = 0; i < n; ++i) {
    if (inside[i].x > t) iv[m++] = vec2(t, min(inside[i].x, b));
    t = max(t, inside[i].y);
  }
  if (t < b) iv[m++] = vec2(t, b);
  return m;
}
