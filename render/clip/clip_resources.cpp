#include "render/clip/clip_resources.h"

#include <cmath>
#include <functional>

#include "io/error.h"
#include "io/load.h"
#include "segmentation/distance_transform.h"
#include "segmentation/geometry_cache.h"
#include "segmentation/label_to_mesh.h"
#include "segmentation/mesh_distance.h"
#include "segmentation/mesh_repair.h"

#include <atomic>

namespace incise {

uint64_t nextClipGeometryId() {
  static std::atomic<uint64_t> next{1};
  return next.fetch_add(1);
}

bool isDepthTechnique(ClipTechnique t) {
  return t == ClipTechnique::SingleBoundary || t == ClipTechnique::TwoPass || t == ClipTechnique::DepthShift ||
         t == ClipTechnique::InverseZ || t == ClipTechnique::ShadowTest || t == ClipTechnique::Multipass ||
         t == ClipTechnique::RayDepth;
}
bool isVoxelTechnique(ClipTechnique t) { return t == ClipTechnique::VoxelBinary || t == ClipTechnique::VoxelDistance; }

namespace {

// A similarity transform (rotation, uniform scale, translation) folds into a shape's own
// placement, which keeps its distance exact; anything else is refused for shapes.
bool foldSimilarity(const glm::dmat4& m, ClipShape& s) {
  const glm::dmat3 a(m);
  const double scale = std::cbrt(std::abs(glm::determinant(a)));
  if (!(scale > 0.0) || glm::determinant(a) < 0.0) return false;
  const glm::dmat3 r = a / scale;
  const glm::dmat3 g = glm::transpose(r) * r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (std::abs(g[i][j] - (i == j ? 1.0 : 0.0)) > 1e-6) return false;
  s.centre = glm::dvec3(m * glm::dvec4(s.centre, 1.0));
  s.rotation = r * s.rotation;
  s.scale *= scale;
  return true;
}

TriangleMesh worldMesh(const TriangleMesh& m, const glm::dmat4& pose) {
  TriangleMesh w = m;
  w.transform(pose);
  return w;
}

}  // namespace

namespace {

// The mesh of a segment clip object (labels of the scene's label map), from the geometry
// cache when it holds one under the key `incise mesh` uses; what was done goes to `notes`.
TriangleMesh segmentMesh(const Scene& scene, const VolumeData& data, const ClipObject& o, const std::string& field,
                         const std::filesystem::path& cacheDir, std::vector<std::string>& notes) {
  const ClipTechnique tech = scene.clip.technique;
  TriangleMesh mesh;
  if (!data.labels) throw InputError("", field + ".labels", "the scene has no label map to take segments from");
  try {
    requireLabelsPresent(*data.labels, o.labels);
  } catch (const std::invalid_argument& e) {
    throw InputError(scene.volume.labelsPath, field + ".labels", e.what());
  }
  // The key `incise mesh` uses for its defaults (smoothing 0.5, no decimation).
  std::optional<GeometryCache> cache;
  std::optional<CacheKey> key;
  if (!cacheDir.empty() && !scene.volume.labelsPath.empty() && isDepthTechnique(tech)) {
    cache.emplace(cacheDir);
    key.emplace("segment-mesh-v1");
    key->addFile("labels", scene.volume.labelsPath).add("label", o.labels).add("smooth", 0.5).add("triangles", 0.0);
  }
  if (auto cached = cache ? cache->loadMesh(*key) : std::nullopt) {
    mesh = std::move(*cached);
    notes.push_back(field + ": segment mesh from the cache " + cache->entryPath(*key).string());
  } else {
    SegmentMeshReport rep;
    mesh = labelToMesh(*data.labels, o.labels, {}, &rep);
    notes.push_back(field + ": " + rep.describe());
    if (cache) {
      RepairedMesh rm = repairMesh(mesh, RepairOptions{false});
      if (rm.report.usableForDepthClipping) {
        try {
          cache->storeMesh(*key, rm.mesh);
        } catch (const std::exception& e) {
          notes.push_back(field + ": not cached: " + e.what());
        }
      }
    }
  }
  return mesh;
}

// The signed distance of a mesh or segment clip object on its own grid (the object's sdf
// spacing or the data's finest): from the label map for segments, else from the mesh.
SignedDistanceVolume objectDistance(const VolumeData& data, const ClipObject& o, const TriangleMesh& mesh) {
  const double spacing =
      o.sdfSpacingMm > 0.0 ? o.sdfSpacingMm : std::min({data.grid.spacing.x, data.grid.spacing.y, data.grid.spacing.z});
  if (!o.labels.empty() && data.labels) {
    LabelDistanceOptions opt;
    opt.spacing = spacing;
    return signedDistanceFromLabels(*data.labels, o.labels, opt);
  }
  return meshSignedDistance(mesh, gridAroundMesh(mesh, spacing, 4.0 * spacing));
}

// The voxel techniques' clip volume: one object in its own frame, posed through texture
// coordinates; several objects combined (union: min, intersection: max) on a grid over the data.
ClipVolume clipVolumeOf(const Scene& scene, const VolumeData& data, const ClipSettings& exactShapes,
                        std::vector<SignedDistanceVolume>& sdfs) {
  const ClipObject& first = scene.clip.objects.front();
  double spacing = first.sdfSpacingMm;
  if (!(spacing > 0.0)) spacing = std::min({data.grid.spacing.x, data.grid.spacing.y, data.grid.spacing.z});
  if (scene.clip.objects.size() == 1 && first.shape) {
    // One object: voxelized once in its own frame, posed through texture coordinates.
    ClipVolume v = voxelizeShapes(scene.clip, data.grid, spacing);
    v.pose = first.transform;
    return v;
  }
  if (scene.clip.objects.size() == 1) {
    ClipVolume v;
    v.grid = sdfs[0].grid;
    v.distance = std::move(sdfs[0].distance);
    v.pose = first.transform;
    return v;
  } else {
    // Several objects (e.g. one per segment plus a sphere): their distances combined
    // (union: min, intersection: max) on one grid over the data, in world space.
    std::vector<std::function<double(const glm::dvec3&)>> parts;
    size_t shapeIndex = 0, sdfIndex = 0;
    for (const auto& o : scene.clip.objects) {
      if (o.shape) {
        const ClipShape posed = *exactShapes.objects[shapeIndex++].shape;
        parts.push_back([posed](const glm::dvec3& p) { return posed.sdf(p); });
      } else {
        const SignedDistanceVolume* v = &sdfs[sdfIndex++];
        const glm::dmat4 toObject = glm::inverse(o.transform);
        parts.push_back(
            [v, toObject](const glm::dvec3& p) { return v->sample(glm::dvec3(toObject * glm::dvec4(p, 1.0))); });
      }
    }
    const bool uni = scene.clip.combine == ClipCombine::Union;
    return voxelizeFunction(data.grid, spacing, [&](const glm::dvec3& p) {
      double d = parts[0](p);
      for (size_t i = 1; i < parts.size(); ++i) d = uni ? std::min(d, parts[i](p)) : std::max(d, parts[i](p));
      return d;
    });
  }
}

}  // namespace

ClipResources resolveClipResources(const Scene& scene, const VolumeData& data, int detail,
                                   const std::filesystem::path& cacheDir) {
  ClipResources res;
  if (!scene.clip.enabled()) return res;
  const ClipTechnique tech = scene.clip.technique;
  const double extent = 4.0 * data.grid.diagonal();
  std::vector<TriangleMesh> exactMeshes;  // world space, for the reference
  ClipSettings exactShapes = scene.clip;
  exactShapes.objects.clear();
  std::vector<SignedDistanceVolume> sdfs;
  for (size_t i = 0; i < scene.clip.objects.size(); ++i) {
    const ClipObject& o = scene.clip.objects[i];
    const std::string field = "clip.objects[" + std::to_string(i) + "]";
    if (o.shape) {
      ClipShape posed = *o.shape;
      if (!foldSimilarity(o.transform, posed))
        throw InputError("", field + ".transform",
                         "a procedural shape takes only rotation, uniform scale and translation");
      ClipObject e;
      e.shape = posed;
      exactShapes.objects.push_back(e);
      res.gl.meshes.push_back(o.shape->mesh(detail, extent));
      res.gl.poses.push_back(o.transform);
      continue;
    }
    TriangleMesh mesh;
    if (!o.meshPath.empty()) {
      mesh = loadMesh(o.meshPath);
    } else {
      mesh = segmentMesh(scene, data, o, field, cacheDir, res.notes);
    }
    if (isDepthTechnique(tech)) {
      RepairedMesh rm = repairMesh(mesh, RepairOptions{false});
      if (!rm.report.usableForDepthClipping) throw InputError(o.meshPath, field, rm.report.message);
      mesh = std::move(rm.mesh);
    }
    exactMeshes.push_back(worldMesh(mesh, o.transform));
    if (isVoxelTechnique(tech)) {
      sdfs.push_back(objectDistance(data, o, mesh));
    }
    res.gl.meshes.push_back(std::move(mesh));
    res.gl.poses.push_back(o.transform);
  }
  res.exact = exactClipGeometry(exactShapes, exactMeshes);
  if (isVoxelTechnique(tech)) res.gl.volume = clipVolumeOf(scene, data, exactShapes, sdfs);
  return res;
}

}  // namespace incise
