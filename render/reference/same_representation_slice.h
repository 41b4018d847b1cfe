#pragma once
// ReferenceMode::SameRepresentation for the GL slice renderer (issue 11): what the slice
// renderer evaluates (render/slice/, render/shaders/slice/), per pixel, in double.
//   samples:      the view-aligned slices of render/slice/slice_stack.h (the same camera, far
//                 plane moved behind the volume, the planes at the float eye depths GL is
//                 given), where the pixel-centre ray meets each plane, in slice order; each
//                 opacity-corrected for its length along the ray, dx / cos (slice.frag);
//   material:     the transfer table, label, segment-distance and gradient textures as the
//                 ray-caster reference samples them (the textures the two GL renderers share);
//   depth techniques: the depth images GL rasterizes from the tessellated, posed meshes: each
//                 triangle snapped to the sub-pixel grid and tested at the pixel centre as a
//                 rasterizer does, at its window depth with GL's depth clamping (faces
//                 before the near plane at 0); then each
//                 technique's own test on window depths, line by line: single boundary's
//                 depth test, two-pass's two sweeps against the near-plane-closed z_front and
//                 z_back, depth shift's shifted depths, the 1/z mapping, the shadow test's two
//                 comparisons, multipass's peeled layers (capped at clip.max_peel_layers),
//                 winding counts, pairs (as many as GL forms) and sweeps;
//   voxel techniques: the clip texture sampled at each slice point as clip_voxel.glsl does
//                 (nearest mask or trilinear distance, clamp to edge, nothing outside its grid),
//                 fading and the exploded view's displaced part included;
//   clip surfaces: skin on the first slice at or after the face the sweep's interval starts
//                 on (the faces' normals, the peeled layer's, the distance gradient), the
//                 impregnation layer from the clip texture or, for clip meshes, along the ray
//                 from the face the fragment's interval starts on (slice/clip_layer_distance.glsl),
//                 the surface model's lit layer drawn before its sweep (slice/clip_surface_layer.frag);
//   compositing:  front-to-back "under" in sweep order, no early termination (GL has none).
// GL against this is the slice renderer's implementation error.
#include "render/clip/clip_resources.h"
#include "render/reference/reference_renderer.h"

namespace incise {

// The slice renderer's same-representation image of `scene` (a slice-renderer scene; the
// caller has asked the feature matrix for refusals). Throws std::invalid_argument for what
// the slice renderer refuses outside the feature matrix (too many styled segments).
ImageRGBA renderSliceSameRepresentation(const Scene& scene, const VolumeData& data, const ClipResources& res,
                                        RenderReport* report = nullptr, int threads = 0);

}  // namespace incise
