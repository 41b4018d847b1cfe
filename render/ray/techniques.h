#pragma once
// The ray caster's techniques (internal to render/ray/): each describes itself once, in
// rayTechniques() (techniques.cpp): its feature bit of the variant key, the bits it needs,
// the hooks of shaders/ray/raycast.frag it fills (snippet files), what it refuses (check)
// and the part that binds its uniforms and textures. One file per technique:
//   analytic_clip.cpp  ClipTechnique::Analytic  -> shaders/ray/clip_analytic.glsl
//   depth_clip.cpp     ClipTechnique::RayDepth  -> shaders/ray/clip_depth_layers.glsl
//   voxel_clip.cpp     ClipTechnique::Voxel*    -> shaders/ray/clip_voxel.glsl
//   tagging.cpp        volume tagging           -> shaders/ray/classify_tagged.glsl
//   clip_parts.cpp     fading, exploded views   -> shaders/ray/clip_parts.glsl
//   shading.cpp        the optical model (5.1-5.5) -> shaders/common/{shade,gradient,clip_surface}_*.glsl
// Texture units and block bindings are the named ones of render/common/units.h.
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "render/clip/clip_resources.h"
#include "render/common/feature_key.h"
#include "render/common/gl_binding.h"
#include "render/common/volume_textures.h"
#include "render/gl/program.h"
#include "render/render_report.h"
#include "render/scene.h"
#include "render/volume_data.h"

namespace incise::ray {

// What a part sees of the frame being drawn.
struct Frame {
  const Scene& scene;
  const VolumeData& data;
  const ClipResources& clip;
  VariantKey key;
  const gl::Program& program;
  int width, height;
  VolumeTextures& textures;
  bool fastPaths = true;  // RayRenderer::setFastPaths
};

// The GL side of one technique: state kept across frames (buffers, uploaded textures).
class RayPart {
 public:
  virtual ~RayPart() = default;
  virtual void prepare(const Frame&) {}   // before the draw, counted in the frame time (peeling)
  virtual void bind(const Frame& f) = 0;  // the program is bound
  virtual void report(const Frame&, RenderReport&) const {}
};

struct RayTechnique {
  const char* name;                                        // for messages
  Feature bit;                                             // selects the technique in the variant key
  uint32_t needs = 0;                                      // bits that must be set too (else the technique is inactive)
  uint32_t needsAny = 0;                                   // at least one of these bits (0: none needed)
  std::vector<std::pair<const char*, const char*>> hooks;  // hook -> snippet it fills
  bool clips = false;                                      // a clip technique: checked only when the scene clips
  ClipTechnique technique = ClipTechnique::None;           // the scene's technique it draws, if a clip technique
  // Throws std::invalid_argument with the refusal message when it cannot draw the scene.
  void (*check)(const Scene&, const ClipResources&) = nullptr;
  std::unique_ptr<RayPart> (*make)() = nullptr;  // nullptr: nothing to bind
  bool activeIn(VariantKey key) const;
};

// Every ray technique, in binding order: the one registry.
const std::vector<RayTechnique>& rayTechniques();

// The active techniques of `key`; throws std::invalid_argument when two of them fill the
// same hook (conflicting bits, e.g. clip-analytic + clip-depth).
std::vector<const RayTechnique*> activeTechniques(VariantKey key);

// raycast.frag's hooks for `key`: each active technique's snippets, the defaults elsewhere.
gl::HookMap hooksFor(VariantKey key);

// The parts, one per technique file.
void checkAnalyticClip(const Scene& scene, const ClipResources& res);
std::unique_ptr<RayPart> makeAnalyticClip();
// The screen footprint of a bounded analytic probe (RayRenderer): the 8 world corners of a box
// holding the clip object's posed shape (a sphere, box, cylinder or torus), with room for the
// snippet's float rounding; false for a half-space (unbounded) or a pose analytic clipping refuses.
bool analyticShapeBounds(const ClipObject& o, glm::dvec3 corners[8]);
void checkDepthClip(const Scene& scene, const ClipResources& res);
std::unique_ptr<RayPart> makeDepthClip();
void checkVoxelClip(const Scene& scene, const ClipResources& res);
std::unique_ptr<RayPart> makeVoxelClip();
// The clip bounds of shaders/ray/clip_voxel.glsl in clip texture coordinates (voxel_clip.cpp):
// outside [lo, hi] every read of the clip volume is outside (+-1e30: an unbounded side); also the
// screen footprint of a voxel probe (RayRenderer).
void clipInsideBounds(const ClipVolume& v, bool binary, glm::vec3& lo, glm::vec3& hi);
void checkTagging(const Scene& scene, const ClipResources& res);
std::unique_ptr<RayPart> makeTagging();
std::unique_ptr<RayPart> makeShading();
std::unique_ptr<RayPart> makeClipParts();

}  // namespace incise::ray
