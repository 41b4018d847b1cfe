#include "segmentation/clip_shapes.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace incise {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

double sdfBoxLocal(const glm::dvec3& p, const glm::dvec3& h) {
  const glm::dvec3 q = glm::abs(p) - h;
  return glm::length(glm::max(q, 0.0)) + std::min(std::max(q.x, std::max(q.y, q.z)), 0.0);
}
double sdfCylinderLocal(const glm::dvec3& p, double r, double hh) {
  const glm::dvec2 q(std::sqrt(p.x * p.x + p.y * p.y) - r, std::abs(p.z) - hh);
  return glm::length(glm::max(q, 0.0)) + std::min(std::max(q.x, q.y), 0.0);
}
double sdfTorusLocal(const glm::dvec3& p, double R, double r) {
  const glm::dvec2 q(std::sqrt(p.x * p.x + p.y * p.y) - R, p.z);
  return glm::length(q) - r;
}

// Appends [t0,t1] clipped to [lo,hi] if non-empty.
void pushClipped(std::vector<ClipInterval>& out, double t0, double t1, double lo, double hi) {
  t0 = std::max(t0, lo);
  t1 = std::min(t1, hi);
  if (t1 > t0) out.push_back({t0, t1});
}

uint32_t addVertex(TriangleMesh& m, const glm::dvec3& p) {
  m.vertices.push_back(p);
  return uint32_t(m.vertices.size() - 1);
}
// Quad a-b-c-d counter-clockwise seen from outside.
void addQuad(TriangleMesh& m, uint32_t a, uint32_t b, uint32_t c, uint32_t d) {
  m.triangles.push_back({a, b, c});
  m.triangles.push_back({a, c, d});
}

// Grid of (nu x nv) vertices from a parametric surface, wrapped in u (and v if wrapV),
// with poles collapsed for the sphere. Orientation is fixed afterwards by the sign of
// the enclosed volume.
template <class F>
TriangleMesh parametric(int nu, int nv, bool wrapV, F f) {
  TriangleMesh m;
  const int rows = wrapV ? nv : nv + 1;
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < nu; ++i) addVertex(m, f(double(i) / nu, double(j) / nv));
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const int j1 = wrapV ? (j + 1) % nv : j + 1;
      const uint32_t a = uint32_t(j * nu + i), b = uint32_t(j * nu + (i + 1) % nu);
      const uint32_t c = uint32_t(j1 * nu + (i + 1) % nu), d = uint32_t(j1 * nu + i);
      addQuad(m, a, b, c, d);
    }
  return m;
}

// Merges vertices that coincide (the sphere's poles), drops triangles that collapse.
void weld(TriangleMesh& m, double eps) {
  std::vector<uint32_t> remap(m.vertices.size());
  std::vector<glm::dvec3> kept;
  for (size_t i = 0; i < m.vertices.size(); ++i) {
    uint32_t found = uint32_t(-1);
    // Poles only: check against the last few kept vertices and the first ones.
    for (size_t k = 0; k < kept.size(); ++k)
      if (glm::length(kept[k] - m.vertices[i]) < eps) {
        found = uint32_t(k);
        break;
      }
    if (found == uint32_t(-1)) {
      kept.push_back(m.vertices[i]);
      found = uint32_t(kept.size() - 1);
    }
    remap[i] = found;
  }
  std::vector<std::array<uint32_t, 3>> tris;
  for (auto t : m.triangles) {
    for (auto& v : t) v = remap[v];
    if (t[0] != t[1] && t[1] != t[2] && t[0] != t[2]) tris.push_back(t);
  }
  m.vertices = std::move(kept);
  m.triangles = std::move(tris);
}

void orientOutward(TriangleMesh& m) {
  if (m.signedVolume() < 0.0)
    for (auto& t : m.triangles) std::swap(t[1], t[2]);
}

TriangleMesh boxMesh(const glm::dvec3& h) {
  TriangleMesh m;
  for (int k = 0; k < 8; ++k)
    addVertex(m, glm::dvec3((k & 1) ? h.x : -h.x, (k & 2) ? h.y : -h.y, (k & 4) ? h.z : -h.z));
  // Faces CCW from outside.
  addQuad(m, 0, 2, 3, 1);  // -z
  addQuad(m, 4, 5, 7, 6);  // +z
  addQuad(m, 0, 1, 5, 4);  // -y
  addQuad(m, 2, 6, 7, 3);  // +y
  addQuad(m, 0, 4, 6, 2);  // -x
  addQuad(m, 1, 3, 7, 5);  // +x
  return m;
}
}  // namespace

const char* shapeKindName(ShapeKind k) {
  switch (k) {
    case ShapeKind::Sphere:
      return "sphere";
    case ShapeKind::Box:
      return "box";
    case ShapeKind::Cylinder:
      return "cylinder";
    case ShapeKind::HalfSpace:
      return "half-space";
    case ShapeKind::Torus:
      return "torus";
  }
  return "?";
}

ShapeKind shapeKindFromName(const std::string& n) {
  if (n == "sphere") return ShapeKind::Sphere;
  if (n == "box") return ShapeKind::Box;
  if (n == "cylinder") return ShapeKind::Cylinder;
  if (n == "half-space" || n == "halfspace" || n == "plane") return ShapeKind::HalfSpace;
  if (n == "torus") return ShapeKind::Torus;
  throw std::invalid_argument("unknown shape '" + n + "'; expected sphere, box, cylinder, half-space or torus");
}

ClipShape ClipShape::sphere(glm::dvec3 c, double r) {
  ClipShape s;
  s.kind = ShapeKind::Sphere;
  s.centre = c;
  s.radius = r;
  return s;
}
ClipShape ClipShape::box(glm::dvec3 c, glm::dvec3 h, glm::dmat3 rot) {
  ClipShape s;
  s.kind = ShapeKind::Box;
  s.centre = c;
  s.halfExtents = h;
  s.rotation = rot;
  return s;
}
ClipShape ClipShape::cylinder(glm::dvec3 c, double r, double hh, glm::dmat3 rot) {
  ClipShape s;
  s.kind = ShapeKind::Cylinder;
  s.centre = c;
  s.radius = r;
  s.halfHeight = hh;
  s.rotation = rot;
  return s;
}
ClipShape ClipShape::halfSpace(glm::dvec3 p, glm::dvec3 n) {
  ClipShape s;
  s.kind = ShapeKind::HalfSpace;
  s.centre = p;
  const glm::dvec3 z = glm::normalize(n);
  const glm::dvec3 helper = std::abs(z.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
  const glm::dvec3 x = glm::normalize(glm::cross(helper, z));
  s.rotation = glm::dmat3(x, glm::cross(z, x), z);
  return s;
}
ClipShape ClipShape::torus(glm::dvec3 c, double R, double r, glm::dmat3 rot) {
  ClipShape s;
  s.kind = ShapeKind::Torus;
  s.centre = c;
  s.radius = R;
  s.minorRadius = r;
  s.rotation = rot;
  return s;
}

glm::dvec3 ClipShape::toLocal(const glm::dvec3& w) const { return glm::transpose(rotation) * (w - centre) / scale; }
glm::dvec3 ClipShape::toWorld(const glm::dvec3& l) const { return centre + rotation * (l * scale); }

double ClipShape::sdf(const glm::dvec3& world) const {
  const glm::dvec3 p = toLocal(world);
  double d = 0.0;
  switch (kind) {
    case ShapeKind::Sphere:
      d = glm::length(p) - radius;
      break;
    case ShapeKind::Box:
      d = sdfBoxLocal(p, halfExtents);
      break;
    case ShapeKind::Cylinder:
      d = sdfCylinderLocal(p, radius, halfHeight);
      break;
    case ShapeKind::HalfSpace:
      d = p.z;
      break;
    case ShapeKind::Torus:
      d = sdfTorusLocal(p, radius, minorRadius);
      break;
  }
  return d * scale;
}

glm::dvec3 ClipShape::gradient(const glm::dvec3& w) const {
  const double h = 1e-4 * std::max(1.0, scale * radius);
  glm::dvec3 g(sdf(w + glm::dvec3(h, 0, 0)) - sdf(w - glm::dvec3(h, 0, 0)),
               sdf(w + glm::dvec3(0, h, 0)) - sdf(w - glm::dvec3(0, h, 0)),
               sdf(w + glm::dvec3(0, 0, h)) - sdf(w - glm::dvec3(0, 0, h)));
  const double len = glm::length(g);
  return len > 0.0 ? g / len : glm::dvec3(0, 0, 1);
}

bool intersectAabb(const glm::dvec3& o, const glm::dvec3& d, const glm::dvec3& lo, const glm::dvec3& hi, double& t0,
                   double& t1) {
  t0 = -kInf;
  t1 = kInf;
  for (int a = 0; a < 3; ++a) {
    if (d[a] == 0.0) {
      if (o[a] < lo[a] || o[a] > hi[a]) return false;
      continue;
    }
    double ta = (lo[a] - o[a]) / d[a], tb = (hi[a] - o[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return t1 > t0;
}

namespace {

// One interval function per shape kind, in local units (ClipShape::intersect scales back).
// The sphere |p| <= radius: the two roots of the quadratic, in a stable form.
void sphereIntervals(const ClipShape& sh, const glm::dvec3& o, const glm::dvec3& d, double lo, double hi,
                     std::vector<ClipInterval>& out) {
  const double b = glm::dot(o, d), c = glm::dot(o, o) - sh.radius * sh.radius;
  const double disc = b * b - c;
  if (disc > 0.0) {
    const double s = std::sqrt(disc);
    // Numerically stable roots.
    const double q = -b - std::copysign(s, b);
    double t0 = q, t1 = c / q;
    if (q == 0.0) {
      t0 = -s;
      t1 = s;
    }
    if (t0 > t1) std::swap(t0, t1);
    pushClipped(out, t0, t1, lo, hi);
  }
}

// The box |p_i| <= halfExtents_i: the slab test.
void boxIntervals(const ClipShape& sh, const glm::dvec3& o, const glm::dvec3& d, double lo, double hi,
                  std::vector<ClipInterval>& out) {
  double t0, t1;
  if (intersectAabb(o, d, -sh.halfExtents, sh.halfExtents, t0, t1)) pushClipped(out, t0, t1, lo, hi);
}

// The capped cylinder: the infinite cylinder's interval intersected with the slab |z| <= halfHeight.
void cylinderIntervals(const ClipShape& sh, const glm::dvec3& o, const glm::dvec3& d, double lo, double hi,
                       std::vector<ClipInterval>& out) {
  double c0 = -kInf, c1 = kInf;
  const double a = d.x * d.x + d.y * d.y;
  const double b = o.x * d.x + o.y * d.y;
  const double c = o.x * o.x + o.y * o.y - sh.radius * sh.radius;
  if (a < 1e-300) {
    if (c >= 0.0) return;
  } else {
    const double disc = b * b - a * c;
    if (disc <= 0.0) return;
    const double s = std::sqrt(disc);
    c0 = (-b - s) / a;
    c1 = (-b + s) / a;
  }
  double z0 = -kInf, z1 = kInf;
  if (d.z == 0.0) {
    if (std::abs(o.z) >= sh.halfHeight) return;
  } else {
    z0 = (-sh.halfHeight - o.z) / d.z;
    z1 = (sh.halfHeight - o.z) / d.z;
    if (z0 > z1) std::swap(z0, z1);
  }
  pushClipped(out, std::max(c0, z0), std::min(c1, z1), lo, hi);
}

// The half-space z <= 0 (local).
void halfSpaceIntervals(const ClipShape& /*sh*/, const glm::dvec3& o, const glm::dvec3& d, double lo, double hi,
                        std::vector<ClipInterval>& out) {
  if (d.z == 0.0) {
    if (o.z < 0.0) pushClipped(out, -kInf, kInf, lo, hi);
  } else {
    const double t = -o.z / d.z;
    if (d.z > 0.0)
      pushClipped(out, -kInf, t, lo, hi);
    else
      pushClipped(out, t, kInf, lo, hi);
  }
}

// The torus: exact SDF sphere-traced inside the bounding sphere, each sign change bisected.
void torusIntervals(const ClipShape& sh, const glm::dvec3& o, const glm::dvec3& d, double lo, double hi,
                    std::vector<ClipInterval>& out) {
  // Restrict to the bounding sphere, then sphere-trace the exact SDF and bisect each
  // sign change. The SDF is 1-Lipschitz, so a step of |f| never crosses the surface.
  const double bound = sh.radius + sh.minorRadius;
  const double b = glm::dot(o, d), c = glm::dot(o, o) - bound * bound * 1.0001;
  const double disc = b * b - c;
  if (disc <= 0.0) return;
  const double s = std::sqrt(disc);
  double t = std::max(lo, -b - s);
  const double tEnd = std::min(hi, -b + s);
  if (t >= tEnd) return;
  auto f = [&](double tt) { return sdfTorusLocal(o + tt * d, sh.radius, sh.minorRadius); };
  const double eps = 1e-9 * bound;
  double ft = f(t);
  bool in = ft < 0.0;
  double start = t;
  while (t < tEnd) {
    const double step = std::max(std::abs(ft), 1e-6 * bound);
    double tn = std::min(t + step, tEnd);
    double fn = f(tn);
    if ((fn < 0.0) != in) {
      double a0 = t, a1 = tn;  // bisection to machine-level precision
      for (int it = 0; it < 200 && a1 - a0 > eps; ++it) {
        const double m = 0.5 * (a0 + a1);
        if ((f(m) < 0.0) == in)
          a0 = m;
        else
          a1 = m;
      }
      const double tc = 0.5 * (a0 + a1);
      if (in)
        pushClipped(out, start, tc, lo, hi);
      else
        start = tc;
      in = !in;
    }
    t = tn;
    ft = fn;
  }
  if (in) pushClipped(out, start, tEnd, lo, hi);
}

}  // namespace

std::vector<ClipInterval> ClipShape::intersect(const glm::dvec3& ow, const glm::dvec3& dw, double tMin,
                                               double tMax) const {
  // In local units t_local = t_world / scale.
  const glm::dvec3 o = toLocal(ow);
  const glm::dvec3 d = glm::transpose(rotation) * dw;  // unit length
  const double lo = tMin / scale, hi = tMax / scale;
  std::vector<ClipInterval> out;
  switch (kind) {
    case ShapeKind::Sphere:
      sphereIntervals(*this, o, d, lo, hi, out);
      break;
    case ShapeKind::Box:
      boxIntervals(*this, o, d, lo, hi, out);
      break;
    case ShapeKind::Cylinder:
      cylinderIntervals(*this, o, d, lo, hi, out);
      break;
    case ShapeKind::HalfSpace:
      halfSpaceIntervals(*this, o, d, lo, hi, out);
      break;
    case ShapeKind::Torus:
      torusIntervals(*this, o, d, lo, hi, out);
      break;
  }
  for (auto& iv : out) {
    iv.t0 *= scale;
    iv.t1 *= scale;
    // Ends clamped to the range asked for are not on the surface.
    const double tol = 1e-9 * (1.0 + std::abs(tMin) + std::abs(tMax));
    if (iv.t0 > tMin + tol) iv.n0 = gradient(ow + iv.t0 * dw);
    if (iv.t1 < tMax - tol) iv.n1 = gradient(ow + iv.t1 * dw);
  }
  return out;
}

TriangleMesh ClipShape::mesh(int detail, double extent) const {
  using std::numbers::pi;
  const int n = std::max(8, detail);
  TriangleMesh m;
  switch (kind) {
    case ShapeKind::Sphere:
      m = parametric(n, n / 2, false, [&](double u, double v) {
        const double th = v * pi, ph = u * 2 * pi;
        return radius * glm::dvec3(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
      });
      weld(m, 1e-9 * radius);
      break;
    case ShapeKind::Box:
      m = boxMesh(halfExtents);
      break;
    case ShapeKind::HalfSpace:
      m = boxMesh(glm::dvec3(extent, extent, extent * 0.5 / scale));
      for (auto& p : m.vertices) p.z -= extent * 0.5 / scale;
      break;
    case ShapeKind::Cylinder: {
      // Side wall plus two fan caps around centre vertices.
      m = parametric(n, 1, false, [&](double u, double v) {
        const double ph = u * 2 * pi;
        return glm::dvec3(radius * std::cos(ph), radius * std::sin(ph), -halfHeight + 2 * halfHeight * v);
      });
      const uint32_t bottom = addVertex(m, glm::dvec3(0, 0, -halfHeight));
      const uint32_t top = addVertex(m, glm::dvec3(0, 0, halfHeight));
      for (int i = 0; i < n; ++i) {
        const uint32_t a = uint32_t(i), b = uint32_t((i + 1) % n);
        m.triangles.push_back({bottom, b, a});
        m.triangles.push_back({top, uint32_t(n) + a, uint32_t(n) + b});
      }
      break;
    }
    case ShapeKind::Torus:
      m = parametric(n, std::max(8, n / 2), true, [&](double u, double v) {
        const double ph = u * 2 * pi, th = v * 2 * pi;
        const double rr = radius + minorRadius * std::cos(th);
        return glm::dvec3(rr * std::cos(ph), rr * std::sin(ph), minorRadius * std::sin(th));
      });
      break;
  }
  orientOutward(m);
  for (auto& p : m.vertices) p = toWorld(p);
  return m;
}

std::vector<ClipInterval> intervalUnion(const std::vector<ClipInterval>& a, const std::vector<ClipInterval>& b) {
  std::vector<ClipInterval> all(a);
  all.insert(all.end(), b.begin(), b.end());
  std::sort(all.begin(), all.end(), [](auto& x, auto& y) { return x.t0 < y.t0; });
  std::vector<ClipInterval> out;
  for (const auto& iv : all) {
    if (!out.empty() && iv.t0 <= out.back().t1) {
      if (iv.t1 > out.back().t1) {
        out.back().t1 = iv.t1;
        out.back().n1 = iv.n1;
      }
    } else {
      out.push_back(iv);
    }
  }
  return out;
}

std::vector<ClipInterval> intervalIntersection(const std::vector<ClipInterval>& a, const std::vector<ClipInterval>& b) {
  std::vector<ClipInterval> out;
  size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    const ClipInterval& first = a[i].t0 >= b[j].t0 ? a[i] : b[j];
    const ClipInterval& last = a[i].t1 <= b[j].t1 ? a[i] : b[j];
    if (last.t1 > first.t0) out.push_back({first.t0, last.t1, first.n0, last.n1});
    (a[i].t1 < b[j].t1) ? ++i : ++j;
  }
  return out;
}

std::vector<ClipInterval> intervalComplement(const std::vector<ClipInterval>& a, double tMin, double tMax) {
  // The complement's ends are the same surfaces seen from the other side.
  std::vector<ClipInterval> out;
  double t = tMin;
  glm::dvec3 n(0.0);
  for (const auto& iv : a) {
    if (iv.t0 > t) {
      const bool clamped = iv.t0 >= tMax;
      out.push_back({t, std::min(iv.t0, tMax), n, clamped ? glm::dvec3(0.0) : iv.n0});
    }
    if (iv.t1 > t) {
      t = iv.t1;
      n = iv.n1;
    }
    if (t >= tMax) break;
  }
  if (t < tMax) out.push_back({t, tMax, n, glm::dvec3(0.0)});
  std::erase_if(out, [](const ClipInterval& iv) { return !(iv.t1 > iv.t0); });
  return out;
}

}  // namespace incise
