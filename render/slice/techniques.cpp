#include "render/slice/techniques.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>

#include "render/slice/passes.h"

namespace incise {

namespace {

// The slice techniques, registered once: the scene's technique, the paper's section, the
// clip_test snippet, the one mode it can do (or none) with the refusal otherwise, and
// its factory.
struct SliceTechniqueInfo {
  ClipTechnique technique;
  const char* section;
  const char* snippet;
  std::optional<ClipMode> onlyMode;
  const char* refusal;  // when the scene's mode is not onlyMode
  std::unique_ptr<SliceClipTechnique> (*make)(ClipMode mode);
};

const std::vector<SliceTechniqueInfo>& sliceTechniques() {
  static const std::vector<SliceTechniqueInfo> table = {
      {ClipTechnique::SingleBoundary, "3.1", "slice/clip_depth_test.glsl", std::nullopt, "",
       [](ClipMode m) -> std::unique_ptr<SliceClipTechnique> { return slice::makeSingleBoundary(m); }},
      {ClipTechnique::TwoPass, "3.2", "slice/clip_depth_test.glsl", ClipMode::Cut,
       "clip: two-pass rendering (3.2) is convex cutting; for probing use depth-shift, shadow-test or multipass",
       [](ClipMode) -> std::unique_ptr<SliceClipTechnique> { return slice::makeTwoPass(); }},
      {ClipTechnique::DepthShift, "3.3", "slice/clip_depth_shift.glsl", ClipMode::Probe,
       "clip: depth-shift (3.3) is convex probing; for cutting use inverse-z, two-pass, shadow-test or multipass",
       [](ClipMode) -> std::unique_ptr<SliceClipTechnique> { return slice::makeDepthShift(); }},
      {ClipTechnique::InverseZ, "3.4", "slice/clip_inverse_z.glsl", ClipMode::Cut,
       "clip: the 1/z mapping (3.4) is convex cutting; for probing use depth-shift, shadow-test or multipass",
       [](ClipMode) -> std::unique_ptr<SliceClipTechnique> { return slice::makeInverseZ(); }},
      {ClipTechnique::ShadowTest, "3.5", "slice/clip_shadow_test.glsl", std::nullopt, "",
       [](ClipMode m) -> std::unique_ptr<SliceClipTechnique> { return slice::makeShadowTest(m); }},
      {ClipTechnique::Multipass, "3.6", "slice/clip_multipass.glsl", std::nullopt, "",
       [](ClipMode) -> std::unique_ptr<SliceClipTechnique> { return slice::makeMultipass(); }},
      {ClipTechnique::VoxelBinary, "4", "slice/clip_voxel.glsl", std::nullopt, "",
       [](ClipMode m) -> std::unique_ptr<SliceClipTechnique> { return slice::makeVoxel(true, m); }},
      {ClipTechnique::VoxelDistance, "4", "slice/clip_voxel.glsl", std::nullopt, "",
       [](ClipMode m) -> std::unique_ptr<SliceClipTechnique> { return slice::makeVoxel(false, m); }},
  };
  return table;
}

const SliceTechniqueInfo* findSliceTechnique(ClipTechnique t) {
  for (const auto& i : sliceTechniques())
    if (i.technique == t) return &i;
  return nullptr;
}

}  // namespace

const char* sliceClipSnippet(ClipTechnique t) {
  const SliceTechniqueInfo* i = findSliceTechnique(t);
  return i ? i->snippet : nullptr;
}

std::vector<ClipTechnique> sliceClipTechniques() {
  std::vector<ClipTechnique> v;
  for (const auto& i : sliceTechniques()) v.push_back(i.technique);
  return v;
}

std::unique_ptr<SliceClipTechnique> makeSliceClipTechnique(ClipTechnique t, ClipMode mode) {
  const SliceTechniqueInfo* i = findSliceTechnique(t);
  if (!i)
    throw std::invalid_argument(std::string("clip: technique '") + clipTechniqueName(t) +
                                "' is not a slice-renderer technique");
  if (i->onlyMode && *i->onlyMode != mode) throw std::invalid_argument(i->refusal);
  return i->make(mode);
}

SliceRect clipMeshRect(const std::vector<ClipMeshInstance>& meshes,
                       const std::vector<std::array<glm::dvec3, 2>>& bounds, const Camera& camera, int width,
                       int height) {
  const SliceRect all{0, 0, width, height};
  if (bounds.size() != meshes.size()) return all;
  const glm::dmat4 viewProj = camera.projectionMatrix(double(width) / height) * camera.view();
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (size_t m = 0; m < meshes.size(); ++m) {
    const glm::dmat4 mvp = viewProj * meshes[m].model;
    const auto& [lo, hi] = bounds[m];
    for (int i = 0; i < 8; ++i) {
      const glm::dvec4 q = mvp * glm::dvec4((i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z, 1.0);
      // A box that reaches to the eye plane projects without bound (depth clamping keeps
      // what lies before the near plane): no rectangle then.
      if (!(q.w > 1e-6 * (std::abs(q.x) + std::abs(q.y) + 1.0))) return all;
      const double x = (q.x / q.w * 0.5 + 0.5) * width, y = (q.y / q.w * 0.5 + 0.5) * height;
      x0 = std::min(x0, x);
      x1 = std::max(x1, x);
      y0 = std::min(y0, y);
      y1 = std::max(y1, y);
    }
  }
  if (!(x1 >= x0) || !(y1 >= y0)) return SliceRect{};
  // The projected box's hull holds every projected point of the box; two pixels of margin
  // for the float vertices and the GPU's float transform.
  SliceRect r;
  r.x0 = int(std::max(0.0, std::floor(x0) - 2.0));
  r.y0 = int(std::max(0.0, std::floor(y0) - 2.0));
  r.x1 = int(std::min(double(width), std::ceil(x1) + 2.0));
  r.y1 = int(std::min(double(height), std::ceil(y1) + 2.0));
  if (r.empty()) return SliceRect{};
  return r;
}

gl::ProgramDesc slicePassProgram(const std::string& label) {
  for (const auto& d : slicePassPrograms())
    if (d.label == label) return d;
  throw std::logic_error("slice renderer: no pass program '" + label + "'");
}

std::vector<gl::ProgramDesc> slicePassPrograms() {
  auto desc = [](const char* vertex, const char* fragment, const char* label) {
    gl::ProgramDesc d;
    d.vertex = vertex;
    d.fragment = fragment;
    d.label = label;
    return d;
  };
  gl::ProgramDesc pairsAtOnce = desc("common/fullscreen.vert", "slice/multipass_pairs.frag", "multipass-pairs-at-once");
  pairsAtOnce.defines = "#define INCISE_PAIRS_AT_ONCE 1\n";
  return {desc("common/depth_peel.vert", "slice/clip_faces.frag", "clip-faces"),
          desc("common/depth_peel.vert", "slice/clip_face_normals.frag", "clip-face-normals"),
          desc("common/depth_peel.vert", "slice/clip_faces_shifted.frag", "clip-faces-shifted"),
          desc("common/fullscreen.vert", "slice/close_near_plane.frag", "close-near-plane"),
          desc("common/fullscreen.vert", "slice/inverse_z_mid_scale.frag", "slice/inverse_z_mid_scale.frag"),
          desc("common/fullscreen.vert", "slice/multipass_pairs.frag", "slice/multipass_pairs.frag"),
          pairsAtOnce,
          DepthLayers::programDesc(),
          DepthLayers::fragmentProgramDesc(),
          DepthLayers::resolveProgramDesc()};
}

}  // namespace incise
