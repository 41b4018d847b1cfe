#pragma once
// The scene model: everything a render needs, so any image can be reproduced exactly.
// The scene file (JSON, app/scene_file.*) is a one-to-one image of this struct; the
// renderers read only this (plus the loaded data), never global options.
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "render/camera.h"
#include "render/transfer_function.h"
#include "segmentation/clip_shapes.h"

namespace incise {

// Where the volume comes from: a file, or a phantom from the catalogue.
struct VolumeSource {
  std::string path;          // NIfTI / NRRD / DICOM folder
  std::string phantom;       // phantom name when path is empty
  int phantomSize = 0;       // 0: the phantom's default
  std::string labelsPath;    // optional label map
  std::string series;        // DICOM: series index or UID when the folder holds several
};

enum class ClipMode { Probe, Cut };  // probe keeps the inside, cut keeps the outside
enum class ClipCombine { Union, Intersection };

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
const char* clipTechniqueName(ClipTechnique t);
ClipTechnique clipTechniqueFromName(const std::string& name);  // throws std::invalid_argument

struct ClipObject {
  std::optional<ClipShape> shape;   // procedural
  std::string meshPath;             // a mesh file
  std::vector<int> labels;          // segments of the scene's label map, as one object
  glm::dmat4 transform{1.0};        // applied to mesh / segment / distance volume (world)
  double sdfSpacingMm = 0.0;        // voxel clip texture spacing; 0: the data's spacing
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
  bool headlight = true;                // follows the camera (direction = view forward)
};

enum class ClipSurfaceModel { None, Skin, Impregnation, Surface };
enum class WeightFunction { Step, Linear, Smooth };

struct Shading {
  bool enabled = false;
  std::vector<Light> lights;
  double ambient = 0.25, diffuse = 0.7, specular = 0.3, shininess = 32.0;
  bool precomputedGradients = true;
  bool gradientOpacityModulation = false;  // extinction scaled by the gradient magnitude
  double gradientOpacityScaleMm = 10.0;    // full extinction where the value changes by a window over this
  ClipSurfaceModel clipSurface = ClipSurfaceModel::None;
  WeightFunction weight = WeightFunction::Step;
  double layerThicknessMm = 2.0;   // impregnation thickness; also dx_srf for the surface model
  bool markClipSurface = false;    // extra ambient term on the clip surface (Fig. 13b)
};

// Volume tagging (paper section 2 / 4): per segment of the label map a visibility and
// a material, in one pass, without baking a new volume.
enum class SegmentVisibility { Shown, Clipped, Ghosted };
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

struct RenderSettings {
  RendererChoice renderer = RendererChoice::Auto;
  int width = 512, height = 512;
  double stepMm = 0.5;                  // dx along the ray / between slices
  glm::dvec3 background{0.0};
  double earlyTermination = 1.0 / 512;  // stop a ray when transmittance falls below this
  double referenceStepMm = 0.0;         // CPU reference step; 0: a quarter of stepMm
  bool floatOutput = false;
};

struct Scene {
  VolumeSource volume;
  Camera camera;
  bool cameraSet = false;               // false: frame the volume on load
  TransferFunction tf = TransferFunction::preset("fig9");
  bool tfSet = false;                   // false: chosen from the data on load (CT or not)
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
