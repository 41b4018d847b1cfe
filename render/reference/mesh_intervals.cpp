#include "render/reference/mesh_intervals.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace incise {

MeshIntervals::MeshIntervals(const TriangleMesh& mesh) {
  for (const auto& t : mesh.triangles) {
    const std::array<glm::dvec3, 3> tri{mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]};
    const glm::dvec3 n = glm::cross(tri[1] - tri[0], tri[2] - tri[0]);
    if (glm::dot(n, n) <= 0.0) continue;  // degenerate: cannot be crossed
    tris_.push_back(tri);
  }
  order_.resize(tris_.size());
  centroid_.resize(tris_.size());
  for (size_t i = 0; i < tris_.size(); ++i) {
    order_[i] = int(i);
    centroid_[i] = (tris_[i][0] + tris_[i][1] + tris_[i][2]) / 3.0;
  }
  if (!tris_.empty()) build(0, int(tris_.size()), 0);
}

int MeshIntervals::build(int first, int count, int depth) {
  Node node;
  node.lo = glm::dvec3(std::numeric_limits<double>::infinity());
  node.hi = -node.lo;
  for (int i = first; i < first + count; ++i)
    for (const auto& p : tris_[order_[i]]) {
      node.lo = glm::min(node.lo, p);
      node.hi = glm::max(node.hi, p);
    }
  const int index = int(nodes_.size());
  nodes_.push_back(node);
  if (count <= 4 || depth > 40) {
    nodes_[index].first = first;
    nodes_[index].count = count;
    return index;
  }
  const glm::dvec3 ext = node.hi - node.lo;
  const int axis = ext.x > ext.y ? (ext.x > ext.z ? 0 : 2) : (ext.y > ext.z ? 1 : 2);
  const int mid = first + count / 2;
  std::nth_element(order_.begin() + first, order_.begin() + mid, order_.begin() + first + count,
                   [&](int a, int b) { return centroid_[a][axis] < centroid_[b][axis]; });
  const int l = build(first, mid - first, depth + 1);
  const int r = build(mid, first + count - mid, depth + 1);
  nodes_[index].left = l;
  nodes_[index].right = r;
  return index;
}

namespace {
// Watertight ray/triangle intersection (Woop, Benthin, Wald 2013) in double precision.
// Returns false on a miss; `sign` is +1 for a front face (ray against the normal).
bool intersectTriangle(const glm::dvec3& o, const glm::dvec3& d, int kx, int ky, int kz, const glm::dvec3& S,
                       const std::array<glm::dvec3, 3>& tri, double& t, int& sign, glm::dvec3& normal) {
  const glm::dvec3 A = tri[0] - o, B = tri[1] - o, C = tri[2] - o;
  const double Ax = A[kx] - S.x * A[kz], Ay = A[ky] - S.y * A[kz];
  const double Bx = B[kx] - S.x * B[kz], By = B[ky] - S.y * B[kz];
  const double Cx = C[kx] - S.x * C[kz], Cy = C[ky] - S.y * C[kz];
  const double U = Cx * By - Cy * Bx, V = Ax * Cy - Ay * Cx, W = Bx * Ay - By * Ax;
  if ((U < 0 || V < 0 || W < 0) && (U > 0 || V > 0 || W > 0)) return false;
  const double det = U + V + W;
  if (det == 0.0) return false;
  const double T = U * S.z * A[kz] + V * S.z * B[kz] + W * S.z * C[kz];
  t = T / det;
  // Orientation relative to the ray from the triangle's own normal (robust to the
  // permuted axes above).
  const glm::dvec3 n = glm::cross(tri[1] - tri[0], tri[2] - tri[0]);
  sign = glm::dot(n, d) < 0.0 ? +1 : -1;
  normal = glm::normalize(n);
  return std::isfinite(t);
}
}  // namespace

std::vector<MeshIntervals::Hit> MeshIntervals::hits(const glm::dvec3& o, const glm::dvec3& d) const {
  std::vector<Hit> out;
  if (nodes_.empty()) return out;
  // Woop's axis permutation and shear constants.
  const glm::dvec3 ad = glm::abs(d);
  int kz = ad.x > ad.y ? (ad.x > ad.z ? 0 : 2) : (ad.y > ad.z ? 1 : 2);
  int kx = (kz + 1) % 3, ky = (kx + 1) % 3;
  if (d[kz] < 0.0) std::swap(kx, ky);
  const glm::dvec3 S(d[kx] / d[kz], d[ky] / d[kz], 1.0 / d[kz]);
  int stack[128];
  int sp = 0;
  stack[sp++] = 0;
  while (sp > 0) {
    const Node& n = nodes_[stack[--sp]];
    double t0, t1;
    // Slightly inflated box so hits exactly on a face of the box are not lost.
    const glm::dvec3 pad = 1e-9 * (n.hi - n.lo) + 1e-12;
    if (!intersectAabb(o, d, n.lo - pad, n.hi + pad, t0, t1)) continue;
    if (n.left < 0) {
      for (int i = n.first; i < n.first + n.count; ++i) {
        double t;
        int sign;
        glm::dvec3 normal;
        if (intersectTriangle(o, d, kx, ky, kz, S, tris_[order_[i]], t, sign, normal)) out.push_back({t, sign, normal});
      }
    } else {
      stack[sp++] = n.left;
      stack[sp++] = n.right;
    }
  }
  std::sort(out.begin(), out.end(),
            [](const Hit& a, const Hit& b) { return a.t < b.t || (a.t == b.t && a.sign < b.sign); });
  // A ray through a shared edge or vertex hits every adjacent triangle at the same t with
  // the same orientation: one crossing. Opposite orientations at one t (a silhouette
  // graze) are both kept and cancel.
  std::vector<Hit> merged;
  for (const Hit& h : out) {
    bool dup = false;
    for (size_t k = merged.size(); k-- > 0 && std::abs(merged[k].t - h.t) <= 1e-9 * (1.0 + std::abs(h.t));)
      if (merged[k].sign == h.sign) {
        dup = true;
        break;
      }
    if (!dup) merged.push_back(h);
  }
  return merged;
}

std::vector<ClipInterval> MeshIntervals::intervals(const glm::dvec3& o, const glm::dvec3& d, double t0,
                                                   double t1) const {
  const std::vector<Hit> h = hits(o, d);
  // Winding just after each hit, from w(+inf) = 0 backwards.
  std::vector<int> after(h.size());
  int w = 0;
  for (size_t i = h.size(); i-- > 0;) {
    after[i] = w;
    w += h[i].sign == -1 ? 1 : -1;  // before a back-face hit the winding is one higher
  }
  const int before = w;  // winding at t = -inf (0 for a closed mesh)
  std::vector<ClipInterval> out;
  double start = 0.0;
  glm::dvec3 startNormal(0.0);
  bool in = before != 0;
  if (in) start = -std::numeric_limits<double>::infinity();
  // An end clamped to [t0, t1] is not on the surface: its normal stays zero.
  auto push = [&](double a, const glm::dvec3& na, double b, const glm::dvec3& nb) {
    const glm::dvec3 n0 = a >= t0 ? na : glm::dvec3(0.0), n1 = b <= t1 ? nb : glm::dvec3(0.0);
    a = std::max(a, t0);
    b = std::min(b, t1);
    if (b > a) out.push_back({a, b, n0, n1});
  };
  for (size_t i = 0; i < h.size(); ++i) {
    const bool nowIn = after[i] != 0;
    if (nowIn && !in) {
      start = h[i].t;
      startNormal = h[i].normal;
    }
    if (!nowIn && in) push(start, startNormal, h[i].t, h[i].normal);
    in = nowIn;
  }
  if (in) push(start, startNormal, std::numeric_limits<double>::infinity(), glm::dvec3(0.0));
  return out;
}

}  // namespace incise
