#pragma once
// The clip objects of a scene turned into what the renderers draw: meshes (object space,
// with the object's pose) for depth-based clipping, a clip volume for voxel clipping, and
// the exact geometry the CPU reference judges with. Procedural shapes, mesh files and
// segments of the label map (as one object per entry) are all resolved here, once;
// moving a clip object afterwards changes only its pose.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "io/triangle_mesh.h"
#include "render/clip/clip_volume.h"
#include "render/reference/reference_renderer.h"
#include "render/scene.h"
#include "render/volume_data.h"

namespace incise {

uint64_t nextClipGeometryId();

struct GlClipGeometry {
  // Renderers upload meshes once per id (copies share it: same content).
  uint64_t id = nextClipGeometryId();
  std::vector<TriangleMesh> meshes;  // object space
  std::vector<glm::dmat4> poses;     // object -> world, one per mesh
  std::optional<ClipVolume> volume;  // voxel techniques
};

struct ClipResources {
  GlClipGeometry gl;
  ClipGeometry exact;              // for the CPU reference
  std::vector<std::string> notes;  // what resolving did (meshes extracted, repaired, ...)
};

bool isDepthTechnique(ClipTechnique t);
bool isVoxelTechnique(ClipTechnique t);

// Throws InputError naming the clip object (e.g. "clip.objects[1].mesh") when a mesh
// cannot be used: open or non-manifold after repair (with the counts, suggesting voxel
// clipping), or a segment with no voxel. `detail`: tessellation of procedural shapes.
// `cacheDir` (non-empty): segment meshes of a label-map file are read from / stored in the
// geometry cache there (segmentation/geometry_cache.h), under the same key `incise mesh`
// uses, so reopening a case does not re-extract them.
ClipResources resolveClipResources(const Scene& scene, const VolumeData& data, int detail = 96,
                                   const std::filesystem::path& cacheDir = {});

}  // namespace incise
