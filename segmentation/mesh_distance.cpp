#include "segmentation/mesh_distance.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <random>
#include <sstream>

#include "segmentation/cgal_bridge.h"
#include "segmentation/parallel.h"

namespace incise {

std::string MeshDistanceReport::describe() const {
  std::ostringstream s;
  s << triangles << " triangles; " << bandVoxels << " voxels within the " << bandMm << " mm band computed exactly; "
    << lines << " grid lines signed by parity (" << retriedLines << " re-shot";
  if (oddLines) s << ", " << oddLines << " with an odd crossing count";
  s << ")";
  return s.str();
}

Grid gridAroundMesh(const TriangleMesh& mesh, double spacingMm, double marginMm) {
  if (!(spacingMm > 0.0)) throw std::invalid_argument("grid spacing must be > 0 mm");
  glm::dvec3 lo, hi;
  mesh.bounds(lo, hi);
  lo -= marginMm;
  hi += marginMm;
  Grid g;
  g.spacing = glm::dvec3(spacingMm);
  g.dims = glm::max(glm::ivec3(glm::ceil((hi - lo) / spacingMm)) + 1, glm::ivec3(1));
  g.origin = 0.5 * (lo + hi) - g.spacing * (glm::dvec3(g.dims) - 1.0) * 0.5;
  return g;
}

namespace {

// An open mesh (a bowl) can give every grid line an even crossing count and still have
// no inside: refused before parity is trusted.
void refuseOpen(const MeshReport& topology) {
  if (topology.boundaryEdges == 0) return;
  std::ostringstream s;
  s << "mesh is open (" << topology.boundaryEdges << " boundary edges, " << topology.nonManifoldEdges
    << " non-manifold edges, " << topology.components << " components): it does not bound a volume, so "
    << "inside and outside are undefined. Repair or close the mesh, or clip with the segment's label map instead.";
  throw MeshSignError(s.str());
}

void refuseOddLines(const MeshDistanceReport& r, const MeshReport& m) {
  if (r.oddLines == 0) return;
  std::ostringstream s;
  s << r.oddLines << " of " << r.lines << " grid lines cross the mesh an odd number of times: its surfaces overlap or "
    << "pass through each other (" << m.boundaryEdges << " boundary edges, " << m.nonManifoldEdges
    << " non-manifold edges, " << m.components
    << " components), so ray parity cannot tell inside from outside there. Repair the mesh, "
    << "or clip with the segment's label map instead.";
  throw MeshSignError(s.str());
}

// Crossings of grid line (j, k) along x, in index units of i; perturbed and shot again when
// degenerate. False when every attempt was degenerate or odd.
bool lineCrossings(const cgal::MeshQuery& query, const Grid& grid, int j, int k, const MeshDistanceOptions& options,
                   std::mt19937& rng, std::vector<double>& t, bool& retried) {
  std::uniform_real_distribution<double> jitter(-1e-3, 1e-3);
  const glm::dvec3 dir = grid.direction[0] * grid.spacing.x;
  retried = false;
  for (int attempt = 0; attempt <= options.maxRetries; ++attempt) {
    glm::dvec3 idx(0.0, j, k);
    if (attempt > 0) idx += glm::dvec3(0.0, jitter(rng), jitter(rng)) * double(attempt);
    if (query.lineCrossings(grid.toWorld(idx), dir, 1e-9, t) && t.size() % 2 == 0) return true;
    if (attempt == 0) retried = true;
  }
  return false;
}

// Inside (1) / outside (0) per voxel by ray parity along x lines; counts go to `r`.
std::vector<uint8_t> insideByParity(const cgal::MeshQuery& query, const Grid& grid, const MeshDistanceOptions& options,
                                    MeshDistanceReport& r) {
  const glm::ivec3 dims = grid.dims;
  std::vector<uint8_t> inside(grid.voxelCount(), 0);
  r.lines = size_t(dims.y) * size_t(dims.z);
  std::atomic<size_t> retried{0}, odd{0};
  parallelFor(r.lines, options.threads, [&](size_t begin, size_t end) {
    std::mt19937 rng(uint32_t(begin * 2654435761u + 17u));
    std::vector<double> t;
    for (size_t L = begin; L < end; ++L) {
      const int j = int(L % size_t(dims.y)), k = int(L / size_t(dims.y));
      bool again = false;
      const bool ok = lineCrossings(query, grid, j, k, options, rng, t, again);
      retried += again;
      if (!ok) {
        ++odd;
        continue;
      }
      size_t c = 0;
      for (int i = 0; i < dims.x; ++i) {
        while (c < t.size() && t[c] < double(i)) ++c;
        inside[grid.linearIndex(i, j, k)] = c % 2;
      }
    }
  });
  r.retriedLines = retried;
  r.oddLines = odd;
  return inside;
}

// Marks the voxels whose centre may lie within `bandMm` of the triangle (its box grown).
void markTriangleBand(const TriangleMesh& mesh, const std::array<uint32_t, 3>& tri, const Grid& grid, double bandMm,
                      std::vector<uint8_t>& inBand) {
  glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
  for (int c = 0; c < 3; ++c) {
    if (tri[c] >= mesh.vertices.size()) continue;
    lo = glm::min(lo, mesh.vertices[tri[c]]);
    hi = glm::max(hi, mesh.vertices[tri[c]]);
  }
  lo -= bandMm;
  hi += bandMm;
  glm::dvec3 ilo(std::numeric_limits<double>::infinity()), ihi(-std::numeric_limits<double>::infinity());
  for (int c = 0; c < 8; ++c) {
    const glm::dvec3 corner((c & 1) ? hi.x : lo.x, (c & 2) ? hi.y : lo.y, (c & 4) ? hi.z : lo.z);
    const glm::dvec3 idx = grid.toIndex(corner);
    ilo = glm::min(ilo, idx);
    ihi = glm::max(ihi, idx);
  }
  const glm::ivec3 a = glm::max(glm::ivec3(glm::ceil(ilo)), glm::ivec3(0));
  const glm::ivec3 b = glm::min(glm::ivec3(glm::floor(ihi)), grid.dims - 1);
  for (int k = a.z; k <= b.z; ++k)
    for (int j = a.y; j <= b.y; ++j)
      for (int i = a.x; i <= b.x; ++i) inBand[grid.linearIndex(i, j, k)] = 1;
}

// Exact distances in the band (clamped to it), negated inside; returns the band's voxel count.
size_t fillDistances(const cgal::MeshQuery& query, const Grid& grid, const std::vector<uint8_t>& inBand,
                     const std::vector<uint8_t>& inside, double bandMm, int threads, std::vector<float>& distance) {
  const glm::ivec3 dims = grid.dims;
  std::atomic<size_t> bandCount{0};
  parallelFor(size_t(dims.z), threads, [&](size_t k0, size_t k1) {
    size_t count = 0;
    for (size_t k = k0; k < k1; ++k)
      for (int j = 0; j < dims.y; ++j)
        for (int i = 0; i < dims.x; ++i) {
          const size_t li = grid.linearIndex(i, j, int(k));
          if (inBand[li]) {
            ++count;
            const double d = std::sqrt(query.squaredDistance(grid.toWorld(glm::dvec3(i, j, double(k)))));
            distance[li] = float(std::min(d, bandMm));
          }
          if (inside[li]) distance[li] = -distance[li];
        }
    bandCount += count;
  });
  return bandCount;
}

}  // namespace

SignedDistanceVolume meshSignedDistance(const TriangleMesh& mesh, const Grid& grid, const MeshDistanceOptions& options,
                                        MeshDistanceReport* report) {
  MeshDistanceReport local;
  MeshDistanceReport& r = report ? *report : local;
  r = MeshDistanceReport{};
  const cgal::MeshQuery query(mesh);
  r.triangles = query.triangles();
  if (r.triangles == 0) throw MeshSignError("mesh has no (non-degenerate) triangles: no inside to sign");
  const MeshReport topology = analyzeMesh(mesh);
  refuseOpen(topology);

  const double maxSpacing = std::max({grid.spacing.x, grid.spacing.y, grid.spacing.z});
  const bool banded = options.bandVoxels > 0.0 && std::isfinite(options.bandVoxels);
  r.bandMm = banded ? options.bandVoxels * maxSpacing : std::numeric_limits<double>::infinity();

  const std::vector<uint8_t> inside = insideByParity(query, grid, options, r);
  refuseOddLines(r, topology);

  SignedDistanceVolume out;
  out.grid = grid;
  out.band = r.bandMm;
  out.distance.assign(grid.voxelCount(), banded ? float(r.bandMm) : 0.0f);
  std::vector<uint8_t> inBand(grid.voxelCount(), banded ? 0 : 1);
  if (banded)
    for (const auto& tri : mesh.triangles) markTriangleBand(mesh, tri, grid, r.bandMm, inBand);
  r.bandVoxels = fillDistances(query, grid, inBand, inside, r.bandMm, options.threads, out.distance);
  return out;
}

}  // namespace incise
