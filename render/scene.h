#pragma once
// The scene model: everything a render needs, so any image can be reproduced exactly.
// The scene file (JSON, app/scene_file.*) is a one-to-one image of this struct; the
// renderers read only this (plus the loaded data), never global options.
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "render/camera.h"
#include "render/transfer_function.h"
#include "segmentation/clip_shapes.h"

namespace incise {

// One name table per enum (the kFeatures pattern): the names the scene file, the command
// line, reports and error messages use, declared next to each enum as
// `template <> struct EnumNames<E> { what; table[] }`. enumName(v) prints,
// enumFromName<E>(s) parses (std::invalid_argument "unknown clip mode 'x'; expected one
// of: probe, cut"), enumChoices<E>() lists the names.
template <class E>
struct EnumName {
  E value;
  const char* name;
};
template <class E>
struct EnumNames;  // specialised for each enum below

template <class E>
const char* enumName(E v) {
  for (const auto& n : EnumNames<E>::table)
    if (n.value == v) return n.name;
  return "?";
}
template <class E>
std::string enumChoices(const char* separator = ", ") {
  std::string s;
  for (const auto& n : EnumNames<E>::table) s += (s.empty() ? "" : separator) + std::string(n.name);
  return s;
}
template <class E>
bool enumTryFromName(const std::string& name, E& out) {
  for (const auto& n : EnumNames<E>::table)
    if (name == n.name) {
      out = n.value;
      return true;
    }
  return false;
}
template <class E>
E enumFromName(const std::string& name) {
  E e{};
  if (!enumTryFromName(name, e))
    throw std::invalid_argument("unknown " + std::string(EnumNames<E>::what) + " '" + name +
                                "'; expected one of: " + enumChoices<E>());
  return e;
}

template <>
struct EnumNames<Projection> {
  static constexpr const char* what = "projection";
  static constexpr EnumName<Projection> table[] = {{Projection::Perspective, "perspective"},
                                                   {Projection::Orthographic, "orthographic"}};
};

// Where the volume comes from: a file, or a phantom from the catalogue.
struct VolumeSource {
  std::string path;        // NIfTI / NRRD / DICOM folder
  std::string phantom;     // phantom name when path is empty
  int phantomSize = 0;     // 0: the phantom's default
  std::string labelsPath;  // optional label map
  std::string series;      // DICOM: series index or UID when the folder holds several
};

enum class ClipMode { Probe, Cut };  // probe keeps the inside, cut keeps the outside
enum class ClipCombine { Union, Intersection };
template <>
struct EnumNames<ClipMode> {
  static constexpr const char* what = "clip mode";
  static constexpr EnumName<ClipMode> table[] = {{ClipMode::Probe, "probe"}, {ClipMode::Cut, "cut"}};
};
template <>
struct EnumNames<ClipCombine> {
  static constexpr const char* what = "clip combination";
  static constexpr EnumName<ClipCombine> table[] = {{ClipCombine::Union, "union"},
                                                    {ClipCombine::Intersection, "intersection"}};
};

// How clipping is evaluated. Depth-based techniques (paper section 3) use the clip
// object's mesh; voxel techniques (section 4) its distance volume.
enum class ClipTechnique {
  None,
  Analytic,        // exact intervals from procedural shapes (CPU reference, GL ray caster)
  RayDepth,        // ray caster over peeled depth layers (production path)
  SingleBoundary,  // 3.1
  TwoPass,         // 3.2 convex cutting
  DepthShift,      // 3.3 convex probing
  InverseZ,        // 3.4 convex cutting by the 1/z mapping
  ShadowTest,      // 3.5
  Multipass,       // 3.6 concave, depth peeling
  VoxelBinary,     // 4, nearest
  VoxelDistance,   // 4, signed distance, trilinear
};
template <>
struct EnumNames<ClipTechnique> {
  static constexpr const char* what = "clip technique";
  static constexpr EnumName<ClipTechnique> table[] = {
      {ClipTechnique::None, "none"},
      {ClipTechnique::Analytic, "analytic"},
      {ClipTechnique::RayDepth, "ray-depth"},
      {ClipTechnique::SingleBoundary, "single-boundary"},
      {ClipTechnique::TwoPass, "two-pass"},
      {ClipTechnique::DepthShift, "depth-shift"},
      {ClipTechnique::InverseZ, "inverse-z"},
      {ClipTechnique::ShadowTest, "shadow-test"},
      {ClipTechnique::Multipass, "multipass"},
      {ClipTechnique::VoxelBinary, "voxel-binary"},
      {ClipTechnique::VoxelDistance, "voxel-distance"},
  };
};
// The renderers' spelling of enumName / enumFromName for the technique.
inline const char* clipTechniqueName(ClipTechnique t) { return enumName(t); }
inline ClipTechnique clipTechniqueFromName(const std::string& name) { return enumFromName<ClipTechnique>(name); }

struct ClipObject {
  std::optional<ClipShape> shape;  // procedural
  std::string meshPath;            // a mesh file
  std::vector<int> labels;         // segments of the scene's label map, as one object
  glm::dmat4 transform{1.0};       // applied to mesh / segment / distance volume (world)
  double sdfSpacingMm = 0.0;       // voxel clip texture spacing; 0: the data's spacing
};

struct ClipSettings {
  ClipTechnique technique = ClipTechnique::None;
  ClipMode mode = ClipMode::Cut;
  ClipCombine combine = ClipCombine::Union;
  std::vector<ClipObject> objects;
  int maxPeelLayers = 16;
  // The paper's outlook (section 7): a continuous "clip" volume for smooth fading. The
  // extinction is scaled by smoothstep(-w/2, w/2, d) of the visible-side distance d to the
  // clip surface; 0 keeps the hard clip. Needs a clip distance (shapes, clip volumes).
  double fadeWidthMm = 0.0;
  // Exploded view (Fig. 11a/b): the clipped-away part is drawn too, displaced by this
  // offset (mm); zero draws the clipped volume alone.
  glm::dvec3 explodeOffsetMm{0.0};
  bool exploded() const { return explodeOffsetMm != glm::dvec3(0.0); }
  bool enabled() const { return technique != ClipTechnique::None && !objects.empty(); }
};

struct Light {
  glm::dvec3 direction{0.0, 1.0, 0.0};  // direction the light travels (world), normalized
  glm::dvec3 colour{1.0};
  bool headlight = true;  // follows the camera (direction = view forward)
};

enum class ClipSurfaceModel { None, Skin, Impregnation, Surface };
enum class WeightFunction { Step, Linear, Smooth };
template <>
struct EnumNames<ClipSurfaceModel> {
  static constexpr const char* what = "clip-surface model";
  static constexpr EnumName<ClipSurfaceModel> table[] = {{ClipSurfaceModel::None, "none"},
                                                         {ClipSurfaceModel::Skin, "skin"},
                                                         {ClipSurfaceModel::Impregnation, "impregnation"},
                                                         {ClipSurfaceModel::Surface, "surface"}};
};
template <>
struct EnumNames<WeightFunction> {
  static constexpr const char* what = "weight function";
  static constexpr EnumName<WeightFunction> table[] = {
      {WeightFunction::Step, "step"}, {WeightFunction::Linear, "linear"}, {WeightFunction::Smooth, "smooth"}};
};

struct Shading {
  bool enabled = false;
  std::vector<Light> lights;
  double ambient = 0.25, diffuse = 0.7, specular = 0.3, shininess = 32.0;
  bool precomputedGradients = true;
  bool gradientOpacityModulation = false;  // extinction scaled by the gradient magnitude
  double gradientOpacityScaleMm = 10.0;    // full extinction where the value changes by a window over this
  ClipSurfaceModel clipSurface = ClipSurfaceModel::None;
  WeightFunction weight = WeightFunction::Step;
  double layerThicknessMm = 2.0;  // impregnation thickness; also dx_srf for the surface model
  bool markClipSurface = false;   // extra ambient term on the clip surface (Fig. 13b)
};

// Volume tagging (paper section 2 / 4): per segment of the label map a visibility and
// a material, in one pass, without baking a new volume.
enum class SegmentVisibility { Shown, Clipped, Ghosted };
template <>
struct EnumNames<SegmentVisibility> {
  static constexpr const char* what = "segment visibility";
  static constexpr EnumName<SegmentVisibility> table[] = {{SegmentVisibility::Shown, "shown"},
                                                          {SegmentVisibility::Clipped, "clipped"},
                                                          {SegmentVisibility::Ghosted, "ghosted"}};
};
struct SegmentStyle {
  int label = 0;
  SegmentVisibility visibility = SegmentVisibility::Shown;
  double ghostOpacity = 0.15;          // extinction multiplier when ghosted
  std::optional<glm::dvec3> colour;    // replaces the transfer function's colour
  std::optional<TransferFunction> tf;  // replaces the transfer function for this segment
};

// Which GL renderer draws the scene. Auto: the ray caster (production) for none,
// analytic, ray-depth and voxel clipping; the slice renderer for the paper's slice
// techniques and for fading / exploded voxel views (which only it draws).
enum class RendererChoice { Auto, Ray, Slice };
template <>
struct EnumNames<RendererChoice> {
  static constexpr const char* what = "renderer";
  static constexpr EnumName<RendererChoice> table[] = {
      {RendererChoice::Auto, "auto"}, {RendererChoice::Ray, "ray"}, {RendererChoice::Slice, "slice"}};
};

// What the CPU reference (--backend cpu) judges with (render/reference/reference_renderer.h):
// the exact geometry, or what the GL technique evaluates (its clip texture, tessellated
// mesh, transfer table and gradient texture) - GL against that is the implementation error.
enum class ReferenceMode { Exact, SameRepresentation };
template <>
struct EnumNames<ReferenceMode> {
  static constexpr const char* what = "reference mode";
  static constexpr EnumName<ReferenceMode> table[] = {{ReferenceMode::Exact, "exact"},
                                                      {ReferenceMode::SameRepresentation, "same-representation"}};
};

struct RenderSettings {
  RendererChoice renderer = RendererChoice::Auto;
  int width = 512, height = 512;
  double stepMm = 0.5;  // dx along the ray / between slices
  glm::dvec3 background{0.0};
  double earlyTermination = 1.0 / 512;             // stop a ray when transmittance falls below this
  double referenceStepMm = 0.0;                    // CPU reference step; 0: a quarter of stepMm
  ReferenceMode reference = ReferenceMode::Exact;  // the CPU reference's mode (same-representation: GL's step)
  bool floatOutput = false;
  // Output for illustrations (app/image_output: the renderers draw one opaque image each):
  bool transparentBackground = false;  // RGBA PNG, alpha = 1 - transmittance
  int bitDepth = 8;                    // PNG bits per channel: 8 or 16
  int samples = 1;                     // supersampling: samples x samples per pixel, box filtered
};

// Which camera fields a scene file gave; the others frame the volume on load
// (app/scene_data.cpp), so a camera with angles only still sees the volume.
struct CameraFieldsGiven {
  bool target = true, distance = true, orthoHeight = true, nearFar = true;
  bool all() const { return target && distance && orthoHeight && nearFar; }
};

struct Scene {
  VolumeSource volume;
  Camera camera;
  bool cameraSet = false;         // false: frame the volume on load
  CameraFieldsGiven cameraGiven;  // with cameraSet: the fields not given are framed on load
  TransferFunction tf = TransferFunction::preset("fig9");
  bool tfSet = false;  // false: chosen from the data on load (CT or not)
  RenderSettings render;
  ClipSettings clip;
  Shading shading;
  std::vector<SegmentStyle> segments;  // empty: the label map does not change the render
  // Place the boundaries of styled segments by their signed distance fields (trilinear)
  // instead of the nearest label, so segments do not render as voxel staircases.
  bool smoothSegmentBoundaries = false;
  const SegmentStyle* styleOf(int label) const {
    for (const auto& st : segments)
      if (st.label == label) return &st;
    return nullptr;
  }
};

// The built-in default scene: the Fig. 9 phantom cut by a sphere, as in the paper.
Scene defaultScene();

}  // namespace incise
