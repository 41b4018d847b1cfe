#include "app/framing.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>

#include "io/load.h"
#include "render/reference/mesh_intervals.h"

namespace incise {

namespace {

std::vector<glm::dvec3> boxCorners(const glm::dvec3& lo, const glm::dvec3& hi) {
  std::vector<glm::dvec3> c;
  for (int i = 0; i < 8; ++i) c.emplace_back(i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z);
  return c;
}

// A mesh-file clip object's inside on the lattice of shownPoints: one ray per lattice row
// (along the grid's i axis), its exact winding intervals (MeshIntervals, as the CPU reference
// judges meshes), each lattice point inside when a non-zero-winding interval holds it.
class MeshLattice {
 public:
  MeshLattice(const ClipObject& o, const Grid& g, const glm::ivec3& stride, const glm::ivec3& n) : n_(n) {
    TriangleMesh mesh = loadMesh(o.meshPath);
    mesh.transform(o.transform);
    const MeshIntervals mi(mesh);
    inside_.assign(size_t(n.x) * n.y * n.z, 0);
    for (int k = 0; k < n.z; ++k)
      for (int j = 0; j < n.y; ++j) {
        const glm::dvec3 a = g.toWorld(glm::dvec3(0, j * stride.y, k * stride.z));
        const glm::dvec3 step = g.toWorld(glm::dvec3(stride.x, j * stride.y, k * stride.z)) - a;
        const double len = glm::length(step);  // mm per lattice point along the row
        const glm::dvec3 d = step / len;
        for (const auto& iv : mi.intervals(a, d, -len, (n.x + 1) * len))
          for (int i = std::max(0, int(std::ceil(iv.t0 / len))); i < n.x && i * len <= iv.t1; ++i)
            inside_[(size_t(k) * n.y + j) * n.x + i] = 1;
      }
  }
  bool inside(const glm::ivec3& l) const { return inside_[(size_t(l.z) * n_.y + l.y) * n_.x + l.x] != 0; }

 private:
  glm::ivec3 n_;
  std::vector<char> inside_;
};

// Is `world` (lattice point `l`) inside clip object `o`? Mesh files by their lattice (`mesh`).
bool insideObject(const ClipObject& o, const glm::dvec3& world, const glm::ivec3& l, const MeshLattice* mesh,
                  const VolumeData& data) {
  if (o.shape) return o.shape->inside(world);
  if (mesh) return mesh->inside(l);
  const glm::dvec3 local = glm::dvec3(glm::inverse(o.transform) * glm::dvec4(world, 1.0));
  if (!o.labels.empty()) {
    if (!data.labels) return false;
    const int label = data.labelAt(data.grid.toIndex(local));
    return std::find(o.labels.begin(), o.labels.end(), label) != o.labels.end();
  }
  return false;
}

bool keptByClip(const ClipSettings& clip, const glm::dvec3& world, const glm::ivec3& l,
                const std::vector<std::optional<MeshLattice>>& meshes, const VolumeData& data) {
  if (!clip.enabled()) return true;
  const bool cut = clip.mode == ClipMode::Cut;
  bool any = false, all = true;
  for (size_t i = 0; i < clip.objects.size(); ++i) {
    const bool in = insideObject(clip.objects[i], world, l, meshes[i] ? &*meshes[i] : nullptr, data);
    any = any || in;
    all = all && in;
  }
  const bool inside = clip.combine == ClipCombine::Union ? any : all;
  return cut ? !inside : inside;
}

bool visibleValue(const Scene& scene, const VolumeData& data, size_t voxel) {
  const TransferFunction* tf = &scene.tf;
  if (data.labels && !scene.segments.empty()) {
    if (const SegmentStyle* st = scene.styleOf(data.labels->labels[voxel])) {
      if (st->visibility == SegmentVisibility::Clipped) return false;
      if (st->tf) tf = &*st->tf;
    }
  }
  return tf->at(data.values[voxel]).tau > 0.0;
}

}  // namespace

std::vector<glm::dvec3> gridCorners(const Grid& grid) {
  std::vector<glm::dvec3> c;
  const glm::dvec3 hi = glm::dvec3(grid.dims) - 0.5;
  for (const auto& i : boxCorners(glm::dvec3(-0.5), hi)) c.push_back(grid.toWorld(i));
  return c;
}

std::vector<glm::dvec3> shownPoints(const Scene& scene, const VolumeData& data, bool clipped) {
  const Grid& g = data.grid;
  const glm::ivec3 stride = glm::max(glm::ivec3(1), (g.dims + 95) / 96);
  const glm::ivec3 n = (g.dims + stride - 1) / stride;  // lattice size
  std::vector<char> shown(size_t(n.x) * n.y * n.z, 0);
  auto at = [&](int i, int j, int k) -> char& { return shown[(size_t(k) * n.y + j) * n.x + i]; };
  std::vector<std::optional<MeshLattice>> meshes(scene.clip.objects.size());
  if (clipped && scene.clip.enabled())
    for (size_t m = 0; m < meshes.size(); ++m) {
      const ClipObject& o = scene.clip.objects[m];
      if (!o.shape && o.labels.empty() && !o.meshPath.empty()) meshes[m].emplace(o, g, stride, n);
    }
  for (int k = 0; k < n.z; ++k)
    for (int j = 0; j < n.y; ++j)
      for (int i = 0; i < n.x; ++i) {
        const glm::ivec3 v = glm::ivec3(i, j, k) * stride;
        if (!visibleValue(scene, data, g.linearIndex(v.x, v.y, v.z))) continue;
        if (clipped && !keptByClip(scene.clip, g.toWorld(glm::dvec3(v)), glm::ivec3(i, j, k), meshes, data)) continue;
        at(i, j, k) = 1;
      }
  // The first and last shown sample of every lattice row along each axis hold every
  // support point of the set (the point furthest along any direction), so framing them
  // frames it all; each stands for its cell (half a stride around it).
  std::vector<glm::dvec3> points;
  auto emit = [&](int i, int j, int k) {
    const glm::dvec3 c = glm::dvec3(glm::ivec3(i, j, k) * stride);
    const glm::dvec3 h = glm::dvec3(stride) * 0.5;
    for (int q = 0; q < 8; ++q)
      points.push_back(g.toWorld(c + glm::dvec3(q & 1 ? h.x : -h.x, q & 2 ? h.y : -h.y, q & 4 ? h.z : -h.z)));
  };
  for (int axis = 0; axis < 3; ++axis) {
    const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
    for (int u = 0; u < n[a1]; ++u)
      for (int v = 0; v < n[a2]; ++v) {
        int first = -1, last = -1;
        for (int t = 0; t < n[axis]; ++t) {
          glm::ivec3 idx;
          idx[axis] = t;
          idx[a1] = u;
          idx[a2] = v;
          if (at(idx.x, idx.y, idx.z)) {
            if (first < 0) first = t;
            last = t;
          }
        }
        if (first < 0) continue;
        for (int t : {first, last}) {
          glm::ivec3 idx;
          idx[axis] = t;
          idx[a1] = u;
          idx[a2] = v;
          emit(idx.x, idx.y, idx.z);
        }
      }
  }
  return points;
}

std::vector<glm::dvec3> framedPoints(const Scene& scene, const VolumeData& data, FrameMode mode,
                                     std::vector<std::string>* notes) {
  if (mode != FrameMode::Volume) {
    std::vector<glm::dvec3> p = shownPoints(scene, data, mode == FrameMode::Visible);
    if (!p.empty()) return p;
    if (notes)
      notes->push_back(std::string("framing: nothing is ") +
                       (mode == FrameMode::Visible ? "visible after clipping" : "shown by the transfer function") +
                       "; framing the whole volume");
  }
  return gridCorners(data.grid);
}

void frameCamera(Scene& scene, const std::vector<glm::dvec3>& corners, Camera::Keep keep) {
  scene.camera.fit(corners, double(scene.render.width) / double(scene.render.height), kFrameFill, keep);
}

bool cameraSeesVolume(const Camera& camera, const Grid& grid, int width, int height) {
  const glm::dmat4 toIndex = grid.worldToIndex();
  const glm::dvec3 lo(-0.5), hi = glm::dvec3(grid.dims) - 0.5;
  const Camera::Frame f = camera.frame();
  {
    const glm::dvec3 e = glm::dvec3(toIndex * glm::dvec4(f.eye, 1.0));
    if (glm::all(glm::greaterThanEqual(e, lo)) && glm::all(glm::lessThanEqual(e, hi))) return true;
  }
  // A corner in front of the eye inside the image.
  const glm::dmat4 clip = camera.projectionMatrix(double(width) / height) * camera.view();
  for (const auto& c : gridCorners(grid)) {
    const glm::dvec4 p = clip * glm::dvec4(c, 1.0);
    if (p.w > 0 && std::abs(p.x) <= p.w && std::abs(p.y) <= p.w && p.z >= -p.w)
      return true;  // no far: it bounds no ray
  }
  // Rays on a 33 x 33 lattice over the image (edges included) against the grid's box.
  const int n = 33;
  for (int b = 0; b < n; ++b)
    for (int a = 0; a < n; ++a) {
      glm::dvec3 o, d;
      camera.ray(-0.5 + double(a) / (n - 1) * width, -0.5 + double(b) / (n - 1) * height, width, height, o, d);
      const double t0 = camera.nearT(d), t1 = 1e300;  // the far plane bounds no ray (docs/conventions.md)
      const glm::dvec3 oi = glm::dvec3(toIndex * glm::dvec4(o, 1.0)), di = glm::dvec3(toIndex * glm::dvec4(d, 0.0));
      double tmin = t0, tmax = t1;
      for (int k = 0; k < 3 && tmin <= tmax; ++k) {
        if (std::abs(di[k]) < 1e-15) {
          if (oi[k] < lo[k] || oi[k] > hi[k]) tmax = -1e300;
          continue;
        }
        double ta = (lo[k] - oi[k]) / di[k], tb = (hi[k] - oi[k]) / di[k];
        if (ta > tb) std::swap(ta, tb);
        tmin = std::max(tmin, ta);
        tmax = std::min(tmax, tb);
      }
      if (tmin <= tmax) return true;
    }
  return false;
}

std::string cameraSeesNothingWarning(const Camera& camera, const Grid& grid) {
  std::ostringstream s;
  const glm::dvec3 c = grid.centre(), t = camera.target;
  s << "the camera sees no voxel of the volume: it looks at (" << t.x << ", " << t.y << ", " << t.z << ") mm from "
    << camera.distance << " mm (azimuth " << camera.azimuthDeg << ", elevation " << camera.elevationDeg
    << "), the volume's centre is (" << c.x << ", " << c.y << ", " << c.z << ") mm; leave camera.target and "
    << "camera.distance out of the scene file (or use --camera AZ,EL) to frame the volume";
  return s.str();
}

}  // namespace incise
