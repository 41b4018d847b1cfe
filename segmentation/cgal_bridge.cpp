// The only file that sees CGAL types (it compiles slowly: keep CGAL here).
#include "segmentation/cgal_bridge.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <list>
#include <variant>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_degeneracies.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Polygon_mesh_processing/border.h>
#include <CGAL/Polygon_mesh_processing/stitch_borders.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/helpers.h>

namespace incise::cgal {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
namespace PMP = CGAL::Polygon_mesh_processing;

Point toPoint(const glm::dvec3& v) { return Point(v.x, v.y, v.z); }

}  // namespace

namespace {

// The polygon soup of `in` (triangles with an index out of range dropped and counted).
void toSoup(const TriangleMesh& in, std::vector<Point>& points, std::vector<std::vector<size_t>>& polygons,
            RepairStats& stats) {
  points.reserve(in.vertices.size());
  for (const auto& v : in.vertices) points.push_back(toPoint(v));
  polygons.reserve(in.triangles.size());
  for (const auto& t : in.triangles) {
    if (t[0] >= points.size() || t[1] >= points.size() || t[2] >= points.size()) {
      ++stats.polygonsRemoved;
      continue;
    }
    polygons.push_back({t[0], t[1], t[2]});
  }
}

// Soup repair (duplicates, degenerate polygons), consistent orientation (splitting
// non-manifold vertices and edges), then a halfedge mesh without degenerate faces.
Mesh soupToMesh(std::vector<Point>& points, std::vector<std::vector<size_t>>& polygons, RepairStats& stats) {
  const size_t p0 = points.size(), f0 = polygons.size();
  PMP::repair_polygon_soup(points, polygons);
  stats.pointsMerged = p0 > points.size() ? p0 - points.size() : 0;
  stats.polygonsRemoved += f0 - polygons.size();
  const size_t p1 = points.size();
  PMP::orient_polygon_soup(points, polygons);
  stats.pointsDuplicated = points.size() - p1;
  Mesh sm;
  PMP::polygon_soup_to_polygon_mesh(points, polygons, sm);
  const size_t facesBefore = sm.number_of_faces();
  stats.degenerateRemovalComplete = PMP::remove_degenerate_faces(sm);
  sm.collect_garbage();
  stats.degenerateFacesRemoved = facesBefore - sm.number_of_faces();
  return sm;
}

size_t cycleLength(const Mesh& sm, Mesh::Halfedge_index h) {
  size_t n = 0;
  for (auto e : CGAL::halfedges_around_face(h, sm)) {
    (void)e;
    ++n;
  }
  return n;
}

// Stitches coincident borders, then closes each remaining hole up to the bound with a
// minimal-area triangulation (CGAL's triangulate_hole).
void fillHoles(Mesh& sm, const RepairSettings& settings, RepairStats& stats) {
  stats.edgesStitched = PMP::stitch_borders(sm);
  std::vector<Mesh::Halfedge_index> cycles;
  PMP::extract_boundary_cycles(sm, std::back_inserter(cycles));
  for (auto h : cycles) {
    const size_t edges = cycleLength(sm, h);
    std::vector<Mesh::Face_index> added;
    if (edges <= settings.maxHoleEdges) PMP::triangulate_hole(sm, h, std::back_inserter(added));
    if (added.empty()) {
      ++stats.holesLeft;
      stats.largestHoleLeft = std::max(stats.largestHoleLeft, edges);
    } else {
      ++stats.holesFilled;
      stats.trianglesAdded += added.size();
    }
  }
  sm.collect_garbage();
}

TriangleMesh fromMesh(const Mesh& sm) {
  TriangleMesh out;
  out.vertices.reserve(sm.number_of_vertices());
  for (auto v : sm.vertices()) {
    const Point& p = sm.point(v);
    out.vertices.emplace_back(p.x(), p.y(), p.z());
  }
  out.triangles.reserve(sm.number_of_faces());
  for (auto f : sm.faces()) {
    std::array<uint32_t, 3> t{};
    int n = 0;
    for (auto v : CGAL::vertices_around_face(sm.halfedge(f), sm)) {
      if (n < 3) t[size_t(n)] = uint32_t(v.idx());
      ++n;
    }
    if (n == 3) out.triangles.push_back(t);
  }
  return out;
}

}  // namespace

TriangleMesh repairMesh(const TriangleMesh& in, const RepairSettings& settings, RepairStats& stats) {
  stats = RepairStats{};
  std::vector<Point> points;
  std::vector<std::vector<size_t>> polygons;
  toSoup(in, points, polygons, stats);
  Mesh sm = soupToMesh(points, polygons, stats);
  if (settings.fillHoles && !CGAL::is_closed(sm) && sm.number_of_faces() > 0) fillHoles(sm, settings, stats);
  stats.closed = CGAL::is_closed(sm) && sm.number_of_faces() > 0;
  if (settings.searchSelfIntersections && sm.number_of_faces() > 0) {
    std::vector<std::pair<Mesh::Face_index, Mesh::Face_index>> pairs;
    PMP::self_intersections(faces(sm), sm, std::back_inserter(pairs));
    stats.selfIntersections = pairs.size();
    stats.selfIntersectionsSearched = true;
  }
  if (stats.closed && stats.selfIntersectionsSearched && stats.selfIntersections == 0) {
    // Nested components (the inner wall of a shell) get the orientation that bounds
    // the solid between them.
    PMP::orient_to_bound_a_volume(sm);
    stats.orientedToBoundVolume = true;
  }
  TriangleMesh out = fromMesh(sm);
  if (out.signedVolume() < 0.0) {
    for (auto& t : out.triangles) std::swap(t[1], t[2]);
    stats.reversed = true;
  }
  return out;
}

// ---------------------------------------------------------------------------------------

struct MeshQuery::Impl {
  using Iterator = std::vector<K::Triangle_3>::const_iterator;
  using Primitive = CGAL::AABB_triangle_primitive<K, Iterator>;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;
  std::vector<K::Triangle_3> triangles;
  Tree tree;
};

MeshQuery::MeshQuery(const TriangleMesh& mesh) : impl_(std::make_unique<Impl>()) {
  impl_->triangles.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) {
    if (t[0] >= mesh.vertices.size() || t[1] >= mesh.vertices.size() || t[2] >= mesh.vertices.size()) continue;
    K::Triangle_3 tri(toPoint(mesh.vertices[t[0]]), toPoint(mesh.vertices[t[1]]), toPoint(mesh.vertices[t[2]]));
    if (!tri.is_degenerate()) impl_->triangles.push_back(tri);
  }
  if (impl_->triangles.empty()) return;
  impl_->tree.insert(impl_->triangles.begin(), impl_->triangles.end());
  impl_->tree.build();
  impl_->tree.accelerate_distance_queries();  // built now, before queries from threads
}

MeshQuery::~MeshQuery() = default;

size_t MeshQuery::triangles() const { return impl_->triangles.size(); }

double MeshQuery::squaredDistance(const glm::dvec3& p) const {
  if (impl_->triangles.empty()) return std::numeric_limits<double>::infinity();
  return impl_->tree.squared_distance(toPoint(p));
}

bool MeshQuery::lineCrossings(const glm::dvec3& o, const glm::dvec3& d, double eps, std::vector<double>& t) const {
  t.clear();
  if (impl_->triangles.empty()) return true;
  const K::Line_3 line(toPoint(o), K::Vector_3(d.x, d.y, d.z));
  using Hit = Impl::Tree::Intersection_and_primitive_id<K::Line_3>::Type;
  std::vector<boost::optional<Hit>> bhits;
  impl_->tree.all_intersections(line, std::back_inserter(bhits));
  const double dd = glm::dot(d, d);
  for (const auto& h : bhits) {
    if (!h) continue;
    const Point* p = boost::get<Point>(&h->first);
    if (!p) return false;  // the line lies in a triangle's plane
    t.push_back(glm::dot(glm::dvec3(p->x(), p->y(), p->z()) - o, d) / dd);
  }
  std::sort(t.begin(), t.end());
  for (size_t i = 1; i < t.size(); ++i)
    if (t[i] - t[i - 1] < eps) return false;  // through an edge or a vertex
  return true;
}

}  // namespace incise::cgal
