// Interval lists with clip-surface normals for the clip_intervals snippets, the algebra of
// segmentation/clip_shapes.cpp (intervalUnion / intervalIntersection / intervalComplement):
// a span is [t.x, t.y] inside the clip object; n0 / n1 the unit outward normal at its ends
// and w 1 where that end lies on a clip surface, 0 where it was clamped to the range.
struct ClipSpan {
  vec2 t;
  vec4 n0, n1;
};

// Union of two sorted, disjoint lists (merge by start, then coalesce touching spans).
int clipSpanUnion(ClipSpan a[MAX_INTERVALS], int na, ClipSpan b[MAX_INTERVALS], int nb, out ClipSpan o[MAX_INTERVALS]) {
  int i = 0, j = 0, m = 0;
  while (i < na || j < nb) {
    const bool takeA = j >= nb || (i < na && a[i].t.x <= b[j].t.x);
    const ClipSpan s = takeA ? a[i] : b[j];
    if (takeA) ++i; else ++j;
    if (m > 0 && s.t.x <= o[m - 1].t.y) {
      if (s.t.y > o[m - 1].t.y) {
        o[m - 1].t.y = s.t.y;
        o[m - 1].n1 = s.n1;
      }
    } else if (m < MAX_INTERVALS) {
      o[m++] = s;
    } else {
      intervalsDropped();
    }
  }
  return m;
}

int clipSpanIntersection(ClipSpan a[MAX_INTERVALS], int na, ClipSpan b[MAX_INTERVALS], int nb, out ClipSpan o[MAX_INTERVALS]) {
  int i = 0, j = 0, m = 0;
  while (i < na && j < nb && m < MAX_INTERVALS) {
    const bool aFirst = a[i].t.x >= b[j].t.x, aLast = a[i].t.y <= b[j].t.y;
    const float t0 = aFirst ? a[i].t.x : b[j].t.x, t1 = aLast ? a[i].t.y : b[j].t.y;
    if (t1 > t0) {
      o[m].t = vec2(t0, t1);
      o[m].n0 = aFirst ? a[i].n0 : b[j].n0;
      o[m].n1 = aLast ? a[i].n1 : b[j].n1;
      ++m;
    }
    if (a[i].t.y < b[j].t.y) ++i; else ++j;
  }
  if (m == MAX_INTERVALS && i < na && j < nb) intervalsDropped();  // conservative: the rest may overlap
  return m;
}

// Probe keeps the inside spans (already within [a, b]); cut keeps the complement within
// [a, b], whose starts are the inside's ends seen from the other side.
int clipSpansToVisible(ClipSpan inside[MAX_INTERVALS], int n, bool cut, float a, float b, out vec2 iv[MAX_INTERVALS],
                       out vec4 n0[MAX_INTERVALS]) {
  if (!cut) {
    for (int i = 0; i < n; ++i) {
      iv[i] = inside[i].t;
      n0[i] = inside[i].n0;
    }
    return n;
  }
  int m = 0;
  float t = a;
  vec4 nt = vec4(0.0);
  for (int i = 0; i < n && m < MAX_INTERVALS; ++i) {
    if (inside[i].t.x > t) {
      iv[m] = vec2(t, min(inside[i].t.x, b));
      n0[m++] = nt;
    }
    if (inside[i].t.y > t) {
      t = inside[i].t.y;
      nt = inside[i].n1;
    }
  }
  if (t < b) {
    if (m < MAX_INTERVALS) {
      iv[m] = vec2(t, b);
      n0[m++] = nt;
    } else {
      intervalsDropped();
    }
  }
  return m;
}
