#pragma once
// What accuracy costs in time on the user's own scene (`incise study`, issue 16): the scene
// rendered with every renderer, clip technique and setting that applies to it, each
// combination timed and judged by the CPU reference twice:
// - the implementation error, against the reference evaluating the same representation at
//   the same step (ImplementationReferenceFn: one function, switchable, so a reference that
//   samples the same clip texture can replace it); where the reference has no such mode the
//   row says so instead of giving a number;
// - the total error, against the exact geometry at a fine step (what the approximation
//   costs the user's picture).
// Which techniques apply is asked of the renderers (RayRenderer::rendersTechnique and the
// std::invalid_argument / InputError they throw for what they cannot draw), never listed here.
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "app/study/metrics.h"
#include "render/clip/clip_resources.h"
#include "render/scene.h"
#include "render/volume_data.h"

namespace incise::study {

// One point of the sweep. Fields that do not apply to the technique are 0 / ignored.
struct Setting {
  RendererChoice renderer = RendererChoice::Ray;  // Ray or Slice
  ClipTechnique technique = ClipTechnique::None;
  double stepMm = 0.5;
  double sdfSpacingMm = 0.0;  // voxel techniques: clip-texture spacing
  int maxPeelLayers = 0;      // ray-depth and multipass: peel-layer cap
  bool shading = false;
  bool precomputedGradients = true;  // with shading
  ClipSurfaceModel clipSurface = ClipSurfaceModel::None;
  int width = 0, height = 0;
  // "ray analytic dx=0.5", "+ tex=2mm", "+ peel=4", "+ grad=texture|fly", "+ surface", "+ 64x64"
  // (only the fields that apply; no commas, so it can sit in a CSV cell unquoted).
  std::string label() const;
};

// `base` with `s` applied (render.renderer set to Ray or Slice explicitly).
Scene applySetting(const Scene& base, const Setting& s);

// The scene's own setting (render.renderer auto resolved as `incise render` does).
Setting sceneSetting(const Scene& scene, const VolumeData& data);

struct ImplementationReference {
  std::optional<ImageRGBA> image;
  std::string unavailable;  // why there is no image: "n/a (...)"
};
// The reference evaluating what the GL renderer evaluates for `scene` (a scene from
// applySetting), with `clip` the resources the GL renderer drew with.
using ImplementationReferenceFn =
    std::function<ImplementationReference(const Scene& scene, const VolumeData& data, const ClipResources& clip)>;
// ReferenceMode::SameRepresentation (render/reference/same_representation.h) at the same
// step and early termination: the same clip representation (analytic shapes, the peeled
// meshes, the clip texture sampled as GL samples it), transfer table and gradient texture.
// For the slice renderer: its slices, depth images and per-fragment tests
// (render/reference/same_representation_slice.h).
ImplementationReference sameRepresentationReference(const Scene& scene, const VolumeData& data,
                                                    const ClipResources& clip);

struct StudyOptions {
  bool quick = false;                 // coarse sweep: two steps, the scene's other settings
  int frames = 0;                     // timed frames per combination after one warm-up (0: 5, quick 3)
  std::optional<double> targetError;  // RMSE for the recommendation (default 0.01)
  std::optional<double> budgetMs;     // frame budget for the recommendation (default: the scene's own setting's time)
  std::string context = "osmesa";     // offscreen GL context: osmesa | egl
  std::filesystem::path cacheDir;     // segment-mesh cache (empty: none)
  bool progress = false;              // draw a progress bar on stderr
  ImplementationReferenceFn implementationReference = sameRepresentationReference;
};

struct Row {
  Setting setting;
  std::string label;
  bool drawn = false;
  std::string refusal;    // the renderer's message when not drawn
  bool sceneLook = true;  // same shading and clip-surface model as the scene (on the Pareto front)
  bool sceneSetting = false;
  // Timing: medians of `frames` frames after a warm-up (glFinish + CPU clock, the render report).
  int frames = 0;
  double medianMs = 0, minMs = 0, maxMs = 0;
  double setupMs = 0;     // clip resources (meshes, clip volumes) + the first frame's uploads and program builds
  double textureMiB = 0;  // estimated from the textures the variant needs (the report has no figure)
  std::string variant;
  int peelLayers = 0;
  long capHitPixels = 0;
  ErrorMetrics total;  // against the exact geometry at the fine step (scene size)
  std::optional<ErrorMetrics> implementation;
  std::string implementationNote;  // "n/a (...)" when there is none
  ImageRGBA image;                 // the rendering (its own size)
};

struct FeatureCost {
  std::string feature;  // the variant-key bit
  std::string edit;     // the scene edit that switches it off
  double withMs = 0, withoutMs = 0;
  std::string note;  // bits the edit dropped too, or why it could not be measured
  bool measured = false;
};

struct StudyResult {
  std::string sceneName;
  std::string device;
  std::string timing;     // how frames were timed
  std::string setupNote;  // what the setup column holds (cold or warm renderers)
  double fineStepMm = 0;
  Setting scene;            // the scene's own setting
  std::string baseVariant;  // its variant key
  std::vector<Row> rows;
  std::vector<FeatureCost> featureCosts;
  std::vector<size_t> front;  // Pareto front (indices into rows), time increasing, error decreasing
  double targetError = 0.01, budgetMs = 0;
  std::string recommendation;
  ImageRGBA exactReference;  // the scene's look, exact geometry, fine step, scene size
  double wallSeconds = 0;
  // Where the wall time went besides the GL renders.
  double referenceSeconds = 0, resolveSeconds = 0, featureSeconds = 0;
};

// Runs the sweep. Needs no current GL context (makes its own offscreen one).
StudyResult runStudy(const Scene& scene, const VolumeData& data, const std::string& sceneName,
                     const StudyOptions& options);

// Drawn rows of the scene's look, sorted by time, each more accurate (total RMSE) than all
// faster ones.
std::vector<size_t> paretoFront(const std::vector<Row>& rows);
std::string recommendationLine(const std::vector<Row>& rows, double targetError, double budgetMs);

// DIR/study.csv, study.md, error-vs-time.png/.svg, front-strip.png, recommendation.txt.
void writeOutputs(const StudyResult& result, const std::filesystem::path& dir);

// The convergence of the clip-surface models as dx -> 0: for each model, the GL ray caster
// and the CPU reference at each dx against the reference at the finest dx / 4.
struct ConvergencePoint {
  std::string model;
  double dx = 0;
  double glRmse = 0, referenceRmse = 0;
};
std::vector<ConvergencePoint> runConvergence(const Scene& scene, const VolumeData& data,
                                             const std::vector<double>& steps, const std::string& context,
                                             bool progress);
// DIR/convergence.csv, convergence.png/.svg
void writeConvergence(const std::vector<ConvergencePoint>& points, const std::string& sceneName,
                      const std::filesystem::path& dir);

// Plots (PLplot, cairo drivers): device "pngcairo" or "svgcairo".
void plotErrorVsTime(const StudyResult& result, const std::filesystem::path& file, const std::string& device);
void plotConvergence(const std::vector<ConvergencePoint>& points, const std::string& sceneName,
                     const std::filesystem::path& file, const std::string& device);

// Entry point (app/commands.h): incise study ...
}  // namespace incise::study

namespace CLI {
class App;
}
namespace incise::app {
void addStudyCommand(CLI::App& root);  // app/study/cmd_study.cpp
}
