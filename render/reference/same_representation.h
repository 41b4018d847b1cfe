#pragma once
// ReferenceMode::SameRepresentation's clip geometry (issue 11): what a GL clip technique
// evaluates, from the resources it draws (render/clip/clip_resources.h), in double.
//   analytic:           the shapes in closed form (as clip_analytic.glsl);
//   depth techniques:   the tessellated, posed meshes GL peels, intersected exactly;
//   voxel-distance:     the clip texture on its grid, trilinear, clamped to the edge,
//                       probed and bisected as shaders/ray/clip_voxel.glsl does, the
//                       normal by central differences of one clip voxel (clip_volume_normal.glsl);
//   voxel-binary:       the inside mask, nearest; no normal (no clip-surface model).
// GL against a reference drawn with this and ReferenceOptions::mode = SameRepresentation is
// the implementation error; against the exact geometry (ClipResources::exact), the
// representation error.
#include "render/clip/clip_resources.h"
#include "render/reference/reference_renderer.h"

namespace incise {

// The meshes GL peels (procedural shapes tessellated), posed, intersected exactly; no
// distance (GL has none for meshes either). What the depth techniques evaluate.
ClipGeometry peeledMeshClipGeometry(const Scene& scene, const ClipResources& res);

// `stepMm`: the GL ray caster's dx (the voxel probe spacing depends on it).
ClipGeometry sameRepresentationClipGeometry(const Scene& scene, const ClipResources& res);

// The reference in either mode for `scene` (a no-clip scene needs no resources):
// Exact judges with res.exact, SameRepresentation with sameRepresentationClipGeometry.
// Throws std::invalid_argument (the feature matrix's message) where the renderer GL would
// choose refuses the scene. Slice-renderer scenes: renderSliceSameRepresentation
// (same_representation_slice.h).
ImageRGBA renderReference(const Scene& scene, const VolumeData& data, const ClipResources& res, ReferenceMode mode,
                          RenderReport* report = nullptr, ReferenceOptions options = {});

}  // namespace incise
