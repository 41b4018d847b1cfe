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

SignedDistanceVolume meshSignedDistance(const TriangleMesh& mesh, const Grid& grid,
                                        const MeshDistanceOptions& options, MeshDistanceReport* report) {
  MeshDistanceReport local;
  MeshDistanceReport& r = report ? *report : local;
  r = MeshDistanceReport{};
  const cgal::MeshQuery query(mesh);
  r.triangles = query.triangles();
  if (r.triangles == 0) throw MeshSignError("mesh has no (non-degenerate) triangles: no inside to sign");
  // An open mesh (a bowl) can give every grid line an even crossing count and still have
  // no inside: refuse it before parity is trusted.
  const MeshReport topology = analyzeMesh(mesh);
  if (topology.boundaryEdges > 0) {
    std::ostringstream s;
    s << "mesh is open (" << topology.boundaryEdges << " boundary edges, " << topology.nonManifoldEdges
      << " non-manifold edges, " << topology.components << " components): it does not bound a volume, so "
      << "inside and outside are undefined. Repair or close the mesh, or clip with the segment's label map instead.";
    throw MeshSignError(s.str());
  }

  const glm::ivec3 dims = grid.dims;
  const size_t n = grid.voxelCount();
  const double maxSpacing = std::max({grid.spacing.x, grid.spacing.y, grid.spacing.z});
  const bool banded = options.bandVoxels > 0.0 && std::isfinite(options.bandVoxels);
  const double bandMm = banded ? options.bandVoxels * maxSpacing : std::numeric_limits<double>::infinity();
  r.bandMm = bandMm;

  SignedDistanceVolume out;
  out.grid = grid;
  out.band = bandMm;
  out.distance.assign(n, banded ? float(bandMm) : 0.0f);
  std::vector<uint8_t> insideMask(n, 0);

  // Sign by parity along x lines (t in index units of i).
  const size_t lines = size_t(dims.y) * size_t(dims.z);
  r.lines = lines;
  std::atomic<size_t> retried{0}, odd{0};
  const glm::dvec3 dir = grid.direction[0] * grid.spacing.x;
  parallelFor(lines, options.threads, [&](size_t begin, size_t end) {
    std::mt19937 rng(uint32_t(begin * 2654435761u + 17u));
    std::uniform_real_distribution<double> jitter(-1e-3, 1e-3);
    std::vector<double> t;
    for (size_t L = begin; L < end; ++L) {
      const int j = int(L % size_t(dims.y)), k = int(L / size_t(dims.y));
      bool ok = false;
      for (int attempt = 0; attempt <= options.maxRetries && !ok; ++attempt) {
        glm::dvec3 idx(0.0, j, k);
        if (attempt > 0) idx += glm::dvec3(0.0, jitter(rng), jitter(rng)) * double(attempt);
        ok = query.lineCrossings(grid.toWorld(idx), dir, 1e-9, t) && t.size() % 2 == 0;
        if (!ok && attempt == 0) ++retried;
      }
      if (!ok) {
        ++odd;
        continue;
      }
      size_t c = 0;
      for (int i = 0; i < dims.x; ++i) {
        while (c < t.size() && t[c] < double(i)) ++c;
        insideMask[grid.linearIndex(i, j, k)] = c % 2;
      }
    }
  });
  r.retriedLines = retried;
  r.oddLines = odd;
  if (r.oddLines > 0) {
    const MeshReport& m = topology;
    std::ostringstream s;
    s << r.oddLines << " of " << lines << " grid lines cross the mesh an odd number of times: its surfaces overlap or "
      << "pass through each other (" << m.boundaryEdges << " boundary edges, " << m.nonManifoldEdges << " non-manifold edges, "
      << m.components << " components), so ray parity cannot tell inside from outside there. Repair the mesh, "
      << "or clip with the segment's label map instead.";
    throw MeshSignError(s.str());
  }

  // Which voxels lie within the band: every triangle's box grown by the band.
  std::vector<uint8_t> inBand(n, banded ? 0 : 1);
  if (banded) {
    for (const auto& tri : mesh.triangles) {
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
      const glm::ivec3 b = glm::min(glm::ivec3(glm::floor(ihi)), dims - 1);
      for (int k = a.z; k <= b.z; ++k)
        for (int j = a.y; j <= b.y; ++j)
          for (int i = a.x; i <= b.x; ++i) inBand[grid.linearIndex(i, j, k)] = 1;
    }
  }
  std::atomic<size_t> bandCount{0};
  parallelFor(size_t(dims.z), options.threads, [&](size_t k0, size_t k1) {
    size_t count = 0;
    for (size_t k = k0; k < k1; ++k)
      for (int j = 0; j < dims.y; ++j)
        for (int i = 0; i < dims.x; ++i) {
          const size_t li = grid.linearIndex(i, j, int(k));
          if (inBand[li]) {
            ++count;
            const double d = std::sqrt(query.squaredDistance(grid.toWorld(glm::dvec3(i, j, double(k)))));
            out.distance[li] = float(std::min(d, bandMm));
          }
          if (insideMask[li]) out.distance[li] = -out.distance[li];
        }
    bandCount += count;
  });
  r.bandVoxels = bandCount;
  return out;
}

}  // namespace incise
