#include "render/slice/techniques.h"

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
  return {desc("common/depth_peel.vert", "slice/clip_faces.frag", "clip-faces"),
          desc("common/depth_peel.vert", "slice/clip_face_normals.frag", "clip-face-normals"),
          desc("common/depth_peel.vert", "slice/clip_faces_shifted.frag", "clip-faces-shifted"),
          desc("common/fullscreen.vert", "slice/close_near_plane.frag", "close-near-plane"),
          desc("common/fullscreen.vert", "slice/inverse_z_mid_scale.frag", "slice/inverse_z_mid_scale.frag"),
          desc("common/fullscreen.vert", "slice/multipass_pairs.frag", "slice/multipass_pairs.frag"),
          DepthLayers::programDesc(),
          DepthLayers::fragmentProgramDesc(),
          DepthLayers::resolveProgramDesc()};
}

}  // namespace incise
