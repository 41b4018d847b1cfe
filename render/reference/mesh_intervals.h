#pragma once
// Exact inside intervals of a closed triangle mesh along a ray, for the CPU reference
// (the judge of every depth-based technique).
//
// Inside means a non-zero winding number. Along a ray the winding changes by +1 where
// the ray enters through a front face (dot(n, d) < 0) and by -1 where it leaves through
// a back face; it is 0 at t = +infinity, so the winding at any t is
//   w(t) = #back-face hits beyond t - #front-face hits beyond t.
// This classifies nested and overlapping components correctly, and a ray that starts
// inside the mesh (camera inside, mesh crossing the near plane) starts inside.
#include <vector>

#include <glm/glm.hpp>

#include "io/triangle_mesh.h"
#include "segmentation/clip_shapes.h"

namespace incise {

class MeshIntervals {
 public:
  explicit MeshIntervals(const TriangleMesh& mesh);

  struct Hit {
    double t;
    int sign;           // +1 entering (front face), -1 leaving (back face)
    glm::dvec3 normal;  // unit outward normal of the triangle hit
  };
  // All crossings of the line o + t d, sorted by t, with coincident same-orientation hits
  // (a ray through a shared edge or vertex) merged into one.
  std::vector<Hit> hits(const glm::dvec3& o, const glm::dvec3& d) const;
  // Sorted, disjoint intervals of [t0, t1] where the winding number is non-zero.
  std::vector<ClipInterval> intervals(const glm::dvec3& o, const glm::dvec3& d, double t0, double t1) const;
  size_t triangleCount() const { return tris_.size(); }

 private:
  struct Node {
    glm::dvec3 lo, hi;
    int left = -1, right = -1;  // children, or -1 for a leaf
    int first = 0, count = 0;   // leaf triangle range in order_
  };
  int build(int first, int count, int depth);
  std::vector<glm::dvec3> v0_, e1_, e2_;  // per triangle
  std::vector<std::array<glm::dvec3, 3>> tris_;
  std::vector<int> order_;
  std::vector<glm::dvec3> centroid_;
  std::vector<Node> nodes_;
};

}  // namespace incise
