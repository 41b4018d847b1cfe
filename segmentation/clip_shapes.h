#pragma once
// Procedural clip objects with exact signed distances (negative inside, mm), exact
// ray intervals and a closed outward mesh, so tests have analytic answers.
//
// Every shape lives in its own local frame placed by a rigid transform and a uniform
// scale (world = centre + scale * rotation * local), which keeps the distance exact:
// sdf_world(p) = scale * sdf_local(local(p)).
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "io/triangle_mesh.h"

namespace incise {

// A parametric interval [t0, t1] along a ray that lies inside a clip object. n0 / n1
// are the unit outward normals of the clip surface at the ends, or zero where an end is
// not on a clip surface (clamped to the range asked for).
struct ClipInterval {
  double t0, t1;
  glm::dvec3 n0{0.0}, n1{0.0};
  bool startsOnSurface() const { return n0 != glm::dvec3(0.0); }
};

enum class ShapeKind { Sphere, Box, Cylinder, HalfSpace, Torus };
const char* shapeKindName(ShapeKind k);
ShapeKind shapeKindFromName(const std::string& name);  // throws std::invalid_argument

struct ClipShape {
  ShapeKind kind = ShapeKind::Sphere;
  glm::dvec3 centre{0.0};
  glm::dmat3 rotation{1.0};  // columns: local x, y, z axes in world
  double scale = 1.0;
  // Local parameters (mm, before scale):
  double radius = 10.0;          // sphere, cylinder radius; torus major radius
  double minorRadius = 3.0;      // torus tube radius
  double halfHeight = 10.0;      // cylinder half-length along local z
  glm::dvec3 halfExtents{10.0};  // box
  // HalfSpace: inside is local z < 0 (the plane through `centre` with normal local z).

  static ClipShape sphere(glm::dvec3 c, double r);
  static ClipShape box(glm::dvec3 c, glm::dvec3 halfExtents, glm::dmat3 rot = glm::dmat3(1.0));
  static ClipShape cylinder(glm::dvec3 c, double r, double halfHeight, glm::dmat3 rot = glm::dmat3(1.0));
  static ClipShape halfSpace(glm::dvec3 pointOnPlane, glm::dvec3 outwardNormal);
  static ClipShape torus(glm::dvec3 c, double majorR, double minorR, glm::dmat3 rot = glm::dmat3(1.0));

  double sdf(const glm::dvec3& world) const;
  bool inside(const glm::dvec3& world) const { return sdf(world) < 0.0; }
  // Unit outward normal of the distance field (its gradient), by central differences of
  // the exact SDF; defined everywhere except on the medial axis.
  glm::dvec3 gradient(const glm::dvec3& world) const;
  // Sorted, disjoint intervals where the ray o + t d (|d| = 1) is inside, for t in
  // [tMin, tMax]. Closed form for sphere, box, cylinder, half-space; robust sphere
  // tracing plus bisection for the torus.
  std::vector<ClipInterval> intersect(const glm::dvec3& o, const glm::dvec3& d, double tMin, double tMax) const;
  // Closed, outward-oriented mesh. `detail` sets the tessellation; a half-space becomes a
  // box of half-size `extent` behind its plane.
  TriangleMesh mesh(int detail = 64, double extent = 1000.0) const;

  glm::dvec3 toLocal(const glm::dvec3& world) const;
  glm::dvec3 toWorld(const glm::dvec3& local) const;
};

// Intersection of a ray with an axis-aligned box; false when it misses.
bool intersectAabb(const glm::dvec3& o, const glm::dvec3& d, const glm::dvec3& lo, const glm::dvec3& hi, double& t0,
                   double& t1);

// Interval-list algebra (both inputs sorted and disjoint).
std::vector<ClipInterval> intervalUnion(const std::vector<ClipInterval>& a, const std::vector<ClipInterval>& b);
std::vector<ClipInterval> intervalIntersection(const std::vector<ClipInterval>& a, const std::vector<ClipInterval>& b);
// Complement within [tMin, tMax].
std::vector<ClipInterval> intervalComplement(const std::vector<ClipInterval>& a, double tMin, double tMax);

}  // namespace incise
