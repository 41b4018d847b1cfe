#pragma once
// The feature matrix (issue 11): every scene feature, and which combinations each GL
// renderer draws. A combination is either drawn consistently by GL and the CPU reference
// (ReferenceMode::SameRepresentation mirrors what GL evaluates) or refused here, in one
// place, with a message naming the scene fields. The renderers ask featureRefusal()
// before drawing (RayRenderer, SliceRenderer); the reference in same-representation mode
// asks the same question, so both refuse with the same message. A few combinations are
// drawn with a documented degradation and a warning (FeatureRule::Kind::Warning): both GL
// and the same-representation reference draw them the same way; only the exact reference
// differs (that is representation error). GL-free: `incise features` prints this table and
// docs/feature-matrix.md is generated from it (a test keeps the doc current).
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "render/scene.h"

namespace incise {

enum class FeatureRenderer { Ray, Slice };
template <>
struct EnumNames<FeatureRenderer> {
  static constexpr const char* what = "GL renderer";
  static constexpr EnumName<FeatureRenderer> table[] = {{FeatureRenderer::Ray, "ray"},
                                                        {FeatureRenderer::Slice, "slice"}};
};

// The clip techniques the GL ray caster draws (the rest are the slice renderer's).
bool rayCasterDrawsTechnique(ClipTechnique t);

// The GL renderer that draws `scene` (render.renderer, or auto: the ray caster for none,
// analytic, ray-depth and the voxel techniques; the slice renderer for the paper's slice
// techniques and for fading / exploded views).
FeatureRenderer featureRendererFor(const Scene& scene);

// One feature of the scene, with its scene-file field and its values.
struct SceneFeature {
  const char* name;
  const char* field;
  const char* values;
};
const std::vector<SceneFeature>& sceneFeatures();

struct FeatureRule {
  enum class Kind { Refusal, Warning };
  Kind kind;
  FeatureRenderer renderer;
  const char* fields;   // the scene fields the combination is made of
  const char* summary;  // the combination, in words (for the docs)
  const char* reason;   // why (for the docs)
  std::function<bool(const Scene&)> applies;
  std::function<std::string(const Scene&)> message;  // what the user reads (names the fields)
};
const std::vector<FeatureRule>& featureRules();

struct FeatureRefusal {
  std::string fields;
  std::string message;
};
// The first refusal rule of `renderer` that applies to `scene`, if any.
std::optional<FeatureRefusal> featureRefusal(const Scene& scene, FeatureRenderer renderer);
// Throws std::invalid_argument(message) where featureRefusal gives one.
void refuseUnsupported(const Scene& scene, FeatureRenderer renderer);

// The slice renderer's capacity beyond the matrix's rows (styled segments, smooth boundaries):
// throws std::invalid_argument naming the field. SliceRenderer::variantFor and its
// same-representation reference both call it.
void refuseBeyondSliceCapacity(const Scene& scene);
// The warnings of the Warning rules that apply.
std::vector<std::string> featureWarnings(const Scene& scene, FeatureRenderer renderer);

// Volumes with a dimension beyond the driver's 3D texture limit (GL_MAX_3D_TEXTURE_SIZE,
// issue 13): the ray caster draws them in bricks (render/common/bricks.h), except smooth
// segment boundaries (their distance textures are not bricked) and fading / exploded views
// (their own march); the slice renderer draws the volume as one 3D texture and refuses them.
// The message names the volume's size, the limit and the field; nullopt where it is drawn.
// `why`, when given, replaces the first part (what exceeds which limit: the ray caster also
// bricks a volume whose largest texture would exceed kMaxTextureBytes).
std::optional<std::string> textureLimitRefusal(const Scene& scene, FeatureRenderer renderer, glm::ivec3 dims, int limit,
                                               const std::string& why = "");

// docs/feature-matrix.md's generated section: the features and every rule with its reason.
std::string featureMatrixMarkdown();

}  // namespace incise
