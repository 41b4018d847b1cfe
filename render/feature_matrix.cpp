#include "render/feature_matrix.h"

#include <sstream>
#include <stdexcept>

#include "render/clip/clip_resources.h"
#include "render/common/feature_key.h"

namespace incise {

bool rayCasterDrawsTechnique(ClipTechnique t) {
  return t == ClipTechnique::None || t == ClipTechnique::Analytic || t == ClipTechnique::RayDepth ||
         isVoxelTechnique(t);
}

FeatureRenderer featureRendererFor(const Scene& scene) {
  if (scene.render.renderer == RendererChoice::Ray) return FeatureRenderer::Ray;
  if (scene.render.renderer == RendererChoice::Slice) return FeatureRenderer::Slice;
  // The ray caster draws fading and exploded views too, wherever the slice renderer does.
  const ClipTechnique t = scene.clip.enabled() ? scene.clip.technique : ClipTechnique::None;
  return rayCasterDrawsTechnique(t) ? FeatureRenderer::Ray : FeatureRenderer::Slice;
}

const std::vector<SceneFeature>& sceneFeatures() {
  static const std::vector<SceneFeature> f = {
      {"renderer", "render.renderer", "auto, ray, slice"},
      {"clip technique", "clip.technique",
       "none, analytic, ray-depth, voxel-binary, voxel-distance (ray caster); "
       "single-boundary, two-pass, depth-shift, inverse-z, shadow-test, multipass, "
       "voxel-binary, voxel-distance (slice renderer)"},
      {"clip object kind", "clip.objects[].shape / .mesh / .labels",
       "sphere, box, cylinder, half-space, torus, a mesh "
       "file, segments of the label map"},
      {"probe / cut", "clip.mode", "probe, cut"},
      {"union / intersection", "clip.combine", "union, intersection (of several clip objects)"},
      {"volume tagging", "segments[].visibility", "none, shown, clipped, ghosted (per segment)"},
      {"segment material", "segments[].colour / .transfer_function", "colour override, own transfer function"},
      {"smooth boundaries", "smooth_segment_boundaries", "off, on"},
      {"shading", "shading.enabled", "off, on"},
      {"gradients", "shading.precomputed_gradients", "precomputed texture, central differences"},
      {"gradient opacity", "shading.gradient_opacity_modulation", "off, on"},
      {"lights", "shading.lights", "one (the headlight: a light without the light loop), several"},
      {"clip-surface model", "shading.clip_surface", "none, skin, impregnation, surface"},
      {"layer weight", "shading.weight", "step, linear, smooth"},
      {"fade", "clip.fade_width_mm", "0 (hard clip), > 0"},
      {"explode", "clip.explode_offset_mm", "zero, an offset"},
      {"projection", "camera.projection", "perspective, orthographic"},
  };
  return f;
}

namespace {

ClipTechnique activeTechnique(const Scene& s) { return s.clip.enabled() ? s.clip.technique : ClipTechnique::None; }
bool fadesOrExplodes(const Scene& s) { return s.clip.fadeWidthMm > 0.0 || s.clip.exploded(); }
bool litClipSurface(const Scene& s) {
  return s.shading.enabled && activeTechnique(s) != ClipTechnique::None &&
         s.shading.clipSurface != ClipSurfaceModel::None;
}
std::string tech(const Scene& s) { return clipTechniqueName(activeTechnique(s)); }

std::vector<FeatureRule> makeRules() {
  using K = FeatureRule::Kind;
  using R = FeatureRenderer;
  std::vector<FeatureRule> r;
  // --- the GL ray caster (render/ray/ray_renderer.cpp asks before drawing)
  r.push_back({K::Refusal, R::Ray, "clip.fade_width_mm, clip.explode_offset_mm, clip.technique",
               "fading or an exploded view with ray-depth",
               "ray-depth peels the clip meshes for each pixel's own ray: no distance to fade over and no displaced "
               "rays for the exploded part (analytic shapes and the voxel techniques draw both)",
               [](const Scene& s) { return fadesOrExplodes(s) && activeTechnique(s) == ClipTechnique::RayDepth; },
               [](const Scene&) {
                 return std::string(
                     "clip.fade_width_mm / clip.explode_offset_mm: ray-depth clipping peels the clip meshes for this "
                     "pixel's ray only, which gives neither a distance to fade over nor the displaced rays of the "
                     "exploded part; use analytic (procedural shapes) or voxel-distance / voxel-binary (any clip "
                     "object)");
               }});
  r.push_back({K::Refusal, R::Ray, "shading.clip_surface, clip.fade_width_mm, clip.explode_offset_mm",
               "a clip-surface model with fading or an exploded view",
               "not implemented: those views light the volume only (as in the slice renderer)",
               [](const Scene& s) { return litClipSurface(s) && fadesOrExplodes(s); },
               [](const Scene&) {
                 return std::string(
                     "shading.clip_surface: fading and exploded views light the volume only; set the clip surface "
                     "model to none");
               }});
  r.push_back({K::Refusal, R::Ray, "clip.technique, render.renderer", "a slice technique forced into the ray caster",
               "the paper's slice techniques (3.1-3.6) are slice-renderer passes",
               [](const Scene& s) { return !rayCasterDrawsTechnique(activeTechnique(s)); },
               [](const Scene& s) {
                 return "clip.technique: '" + tech(s) +
                        "' is a slice technique (SliceRenderer); the GL ray caster renders none, analytic, ray-depth, "
                        "voxel-binary and voxel-distance";
               }});
  r.push_back({K::Refusal, R::Ray, "clip.technique, clip.objects[]", "analytic clipping of a mesh or segment object",
               "analytic intervals exist for procedural shapes only (use ray-depth or a voxel technique)",
               [](const Scene& s) {
                 if (activeTechnique(s) != ClipTechnique::Analytic) return false;
                 for (const auto& o : s.clip.objects)
                   if (!o.shape) return true;
                 return false;
               },
               [](const Scene& s) {
                 size_t i = 0;
                 while (i < s.clip.objects.size() && s.clip.objects[i].shape) ++i;
                 return "clip.objects[" + std::to_string(i) + "]: analytic clipping needs a procedural shape";
               }});
  r.push_back({K::Warning, R::Ray, "clip.technique, shading.clip_surface", "voxel-binary with a clip-surface model",
               "a binary mask sampled nearest has no usable normal: the model is off (GL and the same-representation "
               "reference draw the volume lit without it; the exact reference draws the model, so the difference is "
               "representation error)",
               [](const Scene& s) { return litClipSurface(s) && activeTechnique(s) == ClipTechnique::VoxelBinary; },
               [](const Scene&) {
                 return std::string("shading: a binary clip mask has no surface normal; clip surface models are off");
               }});
  r.push_back({K::Warning, R::Ray, "clip.fade_width_mm, clip.technique", "fading with voxel-binary",
               "a binary mask has no distance to fade over: the clip is hard, in GL and the reference alike",
               [](const Scene& s) {
                 return s.clip.enabled() && s.clip.fadeWidthMm > 0.0 &&
                        activeTechnique(s) == ClipTechnique::VoxelBinary;
               },
               [](const Scene&) {
                 return std::string(
                     "clip.fade_width_mm: a binary clip mask has no distance to fade over; the clip is hard (use "
                     "voxel-distance to fade)");
               }});
  // --- the slice renderer (render/slice/slice_renderer.cpp asks before drawing)
  r.push_back({K::Refusal, R::Slice, "clip.technique, render.renderer", "analytic or ray-depth in the slice renderer",
               "both are ray-caster techniques (intervals per ray, not per slice)",
               [](const Scene& s) {
                 const ClipTechnique t = activeTechnique(s);
                 return t == ClipTechnique::RayDepth || t == ClipTechnique::Analytic;
               },
               [](const Scene& s) {
                 return "clip: technique '" + tech(s) + "' belongs to the ray caster, not the slice renderer";
               }});
  r.push_back({K::Refusal, R::Slice, "clip.technique, clip.mode", "two-pass or inverse-z probing, depth-shift cutting",
               "two-pass (3.2) and the 1/z mapping (3.4) are convex cutting, depth shift (3.3) convex probing: each "
               "does the one mode its depth test can express",
               [](const Scene& s) {
                 const ClipTechnique t = activeTechnique(s);
                 const bool cut = s.clip.mode == ClipMode::Cut;
                 return ((t == ClipTechnique::TwoPass || t == ClipTechnique::InverseZ) && !cut) ||
                        (t == ClipTechnique::DepthShift && cut);
               },
               [](const Scene& s) {
                 // The same words as the slice technique registry (render/slice/techniques.cpp).
                 const ClipTechnique t = activeTechnique(s);
                 if (t == ClipTechnique::TwoPass)
                   return std::string(
                       "clip: two-pass rendering (3.2) is convex cutting; for probing use depth-shift, shadow-test or "
                       "multipass");
                 if (t == ClipTechnique::DepthShift)
                   return std::string(
                       "clip: depth-shift (3.3) is convex probing; for cutting use inverse-z, two-pass, shadow-test or "
                       "multipass");
                 return std::string(
                     "clip: the 1/z mapping (3.4) is convex cutting; for probing use depth-shift, shadow-test or "
                     "multipass");
               }});
  r.push_back({K::Refusal, R::Slice, "clip.technique, clip.objects[]",
               "several clip objects with a convex depth technique, or more than 4 with multipass",
               "the convex techniques (3.1-3.5) hold one front and one back face per pixel; multipass counts the "
               "winding of at most 4 objects per pixel",
               [](const Scene& s) {
                 const ClipTechnique t = activeTechnique(s);
                 if (!isDepthTechnique(t) || t == ClipTechnique::RayDepth) return false;
                 return s.clip.objects.size() > (t == ClipTechnique::Multipass ? 4u : 1u);
               },
               [](const Scene& s) {
                 if (activeTechnique(s) == ClipTechnique::Multipass)
                   return std::string("clip: multipass clipping combines at most 4 meshes");
                 return "clip: " + tech(s) + " takes one convex clip object; use multipass to combine several";
               }});
  r.push_back({K::Refusal, R::Slice, "clip.fade_width_mm, clip.explode_offset_mm, clip.technique",
               "fading or an exploded view with a depth technique",
               "a depth test sees one fragment's own depth: no distance to fade over, no second part to displace",
               [](const Scene& s) { return fadesOrExplodes(s) && !isVoxelTechnique(activeTechnique(s)); },
               [](const Scene&) {
                 return std::string(
                     "clip: fading and exploded views need a voxel clip technique (voxel-distance or voxel-binary) in "
                     "the slice renderer");
               }});
  r.push_back({K::Refusal, R::Slice, "shading.clip_surface, clip.fade_width_mm, clip.explode_offset_mm",
               "a clip-surface model with fading or an exploded view",
               "not implemented: those views light the volume only",
               [](const Scene& s) { return litClipSurface(s) && fadesOrExplodes(s); },
               [](const Scene&) {
                 return std::string(
                     "shading.clip_surface: fading and exploded views light the volume only; set the clip surface "
                     "model to none");
               }});
  r.push_back({K::Refusal, R::Slice, "shading.clip_surface, clip.technique, clip.mode",
               "the surface model with inverse-z, or with shadow-test cutting",
               "the surface layer (5.5) is composited between the slices in front of the clip surface and behind "
               "it; these techniques cut in one sweep, so the surface a cut shows (the back faces) lies inside it",
               [](const Scene& s) {
                 const ClipTechnique t = activeTechnique(s);
                 return litClipSurface(s) && s.shading.clipSurface == ClipSurfaceModel::Surface &&
                        (t == ClipTechnique::InverseZ ||
                         (t == ClipTechnique::ShadowTest && s.clip.mode == ClipMode::Cut));
               },
               [](const Scene& s) {
                 return "shading.clip_surface: the surface model (paper 5.5) draws the clip surface as a layer between "
                        "the slices in front of it and behind it; '" +
                        tech(s) +
                        "' cuts in one sweep of slices, so the surface a cut shows (the back faces) lies inside that "
                        "sweep (use two-pass, multipass or the ray caster)";
               }});
  r.push_back({K::Refusal, R::Slice, "shading.clip_surface, clip.technique", "the surface model with voxel clipping",
               "voxel clipping decides per fragment in one sweep and has no surface geometry to draw the layer from",
               [](const Scene& s) {
                 return litClipSurface(s) && s.shading.clipSurface == ClipSurfaceModel::Surface &&
                        isVoxelTechnique(activeTechnique(s));
               },
               [](const Scene& s) {
                 return "shading.clip_surface: the surface model (paper 5.5) draws the clip surface as a layer between "
                        "the slices in front of it and behind it; voxel clipping ('" +
                        tech(s) +
                        "') decides per fragment in one sweep and has no surface geometry to draw it from (use "
                        "impregnation, a depth technique or the ray caster)";
               }});
  // The impregnation layer with the depth techniques measures its distance along the ray from
  // the clip surface each interval starts on (slice/clip_layer_distance.glsl), as the ray
  // caster does for clip meshes; a binary mask has neither a distance nor a surface.
  r.push_back({K::Refusal, R::Slice, "shading.clip_surface, clip.technique", "the impregnation layer with voxel-binary",
               "the layer needs a distance to the clip surface; a binary mask sampled nearest has none (voxel-distance "
               "and the depth techniques draw it)",
               [](const Scene& s) {
                 return litClipSurface(s) && s.shading.clipSurface == ClipSurfaceModel::Impregnation &&
                        activeTechnique(s) == ClipTechnique::VoxelBinary;
               },
               [](const Scene&) {
                 return std::string(
                     "shading.clip_surface: the impregnation layer needs a distance to the clip surface; a binary clip "
                     "mask has none (use voxel-distance, a depth technique or the ray caster)");
               }});
  return r;
}

}  // namespace

const std::vector<FeatureRule>& featureRules() {
  static const std::vector<FeatureRule> rules = makeRules();
  return rules;
}

std::optional<FeatureRefusal> featureRefusal(const Scene& scene, FeatureRenderer renderer) {
  for (const auto& rule : featureRules())
    if (rule.kind == FeatureRule::Kind::Refusal && rule.renderer == renderer && rule.applies(scene))
      return FeatureRefusal{rule.fields, rule.message(scene)};
  return std::nullopt;
}

void refuseUnsupported(const Scene& scene, FeatureRenderer renderer) {
  if (const auto r = featureRefusal(scene, renderer)) throw std::invalid_argument(r->message);
}

std::optional<std::string> textureLimitRefusal(const Scene& scene, FeatureRenderer renderer, glm::ivec3 dims, int limit,
                                               const std::string& why) {
  if (dims.x <= limit && dims.y <= limit && dims.z <= limit) return std::nullopt;
  const std::string size = !why.empty() ? why
                                        : "volume: " + std::to_string(dims.x) + "x" + std::to_string(dims.y) + "x" +
                                              std::to_string(dims.z) + " voxels exceed the GL 3D texture limit of " +
                                              std::to_string(limit) + " per axis (GL_MAX_3D_TEXTURE_SIZE)";
  if (renderer == FeatureRenderer::Slice)
    return size + "; the slice renderer draws the volume as one 3D texture (render.renderer: ray draws it in bricks)";
  if (!scene.segments.empty() && scene.smoothSegmentBoundaries)
    return size +
           "; the ray caster draws it in bricks, but not with smooth_segment_boundaries (their distance "
           "textures are one texture each): turn smooth_segment_boundaries off";
  if (scene.clip.enabled() && (scene.clip.fadeWidthMm > 0.0 || scene.clip.exploded()))
    return size + "; the ray caster draws it in bricks, but not with clip.fade_width_mm or clip.explode_offset_mm";
  return std::nullopt;
}

std::vector<std::string> featureWarnings(const Scene& scene, FeatureRenderer renderer) {
  std::vector<std::string> w;
  for (const auto& rule : featureRules())
    if (rule.kind == FeatureRule::Kind::Warning && rule.renderer == renderer && rule.applies(scene))
      w.push_back(rule.message(scene));
  return w;
}

std::string featureMatrixMarkdown() {
  std::ostringstream o;
  o << "### Scene features\n\n| feature | scene field | values |\n|---|---|---|\n";
  for (const auto& f : sceneFeatures()) o << "| " << f.name << " | `" << f.field << "` | " << f.values << " |\n";
  o << "\nEvery combination of these is drawn by the renderer `render.renderer` picks, consistently with the CPU "
       "reference in same-representation mode, except the rows below (render/feature_matrix.cpp, in the order "
       "they are checked; the first that applies gives the message).\n";
  for (const FeatureRule::Kind kind : {FeatureRule::Kind::Refusal, FeatureRule::Kind::Warning}) {
    o << (kind == FeatureRule::Kind::Refusal
              ? "\n### Refused (no image, non-zero exit, the message names the fields)\n\n"
              : "\n### Drawn with a warning (GL and the same-representation reference agree; only the exact "
                "reference differs)\n\n");
    o << "| renderer | combination | fields | reason |\n|---|---|---|---|\n";
    for (const auto& r : featureRules())
      if (r.kind == kind)
        o << "| " << enumName(r.renderer) << " | " << r.summary << " | `" << r.fields << "` | " << r.reason << " |\n";
  }
  return o.str();
}

void refuseBeyondSliceCapacity(const Scene& scene) {
  if (scene.smoothSegmentBoundaries && int(scene.segments.size()) > kMaxSmoothSegments)
    throw std::invalid_argument("smooth_segment_boundaries: the slice renderer places the boundaries of at most " +
                                std::to_string(kMaxSmoothSegments) + " styled segments, got " +
                                std::to_string(scene.segments.size()));
  if (int(scene.segments.size()) > kMaxSegmentStyles)
    throw std::invalid_argument("segments: the slice renderer takes at most " + std::to_string(kMaxSegmentStyles) +
                                " styled labels, got " + std::to_string(scene.segments.size()));
}

}  // namespace incise
