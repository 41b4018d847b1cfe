#pragma once
// The GL ray caster (production renderer): one fragment per pixel marches the volume
// through the transfer function with the integration scheme of render/step_scheme.h,
// so it matches the CPU reference (render/reference/) up to float precision.
//
//   auto ctx = gl::createContext();              // OSMesa, current
//   RayRenderer renderer;                         // needs the current context
//   ClipResources clip = resolveClipResources(scene, data);   // once per clip geometry
//   ImageRGBA img = renderer.render(scene, data, clip, &report);
//
// Everything the CPU reference renders, in one ray-casting pass per pixel:
// - clipping: ClipTechnique::None, Analytic (up to kMaxClipShapes posed shapes, torus
//   included), RayDepth (clip meshes peeled into depth layers each frame, winding counts
//   per object, up to kMaxDepthObjects), VoxelBinary / VoxelDistance (the clip volume,
//   boundary bisected along the ray); probe or cut, union or intersection. Fading
//   (clip.fade_width_mm) and exploded views (clip.explode_offset_mm) with analytic shapes
//   and the voxel techniques, as the reference's traceFadedOrExploded (render/ray/clip_parts.cpp;
//   not with ray-depth). The paper's slice techniques belong to SliceRenderer and throw
//   std::invalid_argument here.
// - shading (paper 5.1-5.5): Blinn-Phong with on-the-fly or precomputed gradients, the
//   skin, impregnation and surface clip-surface models, the clip-surface mark; with clip
//   meshes (ray-depth) the impregnation layer's distance is measured along the ray from the
//   peeled boundary (render/reference/layer_distance.h).
// - volume tagging (scene.segments, up to kMaxSegmentStyles styled labels).
// Speed (docs/performance.md): native-type volume textures (R16_SNORM / R16 for integer
// data, render/common/volume_textures.h), empty-space skipping over a brick occupancy grid
// rebuilt when the transfer functions change, lighting only samples with extinction, early
// ray termination. None changes the image beyond float rounding.
// Each feature is a bit of the variant key (render/common/feature_key.h) and one snippet; a
// program is compiled per key. GL objects (textures, programs, the render target) are
// kept between frames and re-made only when their input changes.
#include <memory>
#include <string>
#include <vector>

#include "io/image_write.h"
#include "render/clip/clip_resources.h"
#include "render/common/feature_key.h"
#include "render/render_report.h"
#include "render/scene.h"
#include "render/volume_data.h"

namespace incise {

class RayRenderer {
 public:
  // Requires a current GL 4.5 context (gl::GlContext::makeCurrent); the renderer's GL
  // objects belong to it, so destroy the renderer while that context is current.
  RayRenderer();
  ~RayRenderer();
  RayRenderer(const RayRenderer&) = delete;
  RayRenderer& operator=(const RayRenderer&) = delete;

  // `clip`: the scene's clip objects resolved (resolveClipResources); its meshes are
  // uploaded once per GlClipGeometry::id, poses are per frame.
  ImageRGBA render(const Scene& scene, const VolumeData& data, const ClipResources& clip,
                   RenderReport* report = nullptr);
  // Resolves the clip objects itself (every frame: meant for procedural shapes and tests).
  ImageRGBA render(const Scene& scene, const VolumeData& data, RenderReport* report = nullptr);

  // Progressive frames (the viewer refines a full-quality frame in tiles between input
  // polls): beginFrame does what render() does before the ray casting (checks, uploads,
  // depth peeling at the whole image's size); each castTile ray-casts one rectangle of the
  // image (x, y from its top-left, clamped to it) and returns that rectangle, row 0 at its
  // top; endFrame fills the report (frame time summed over the tiles). The tiles of a frame
  // together give render()'s image bit for bit. `scene` is copied; `data` and `clip` must
  // outlive the frame. A new beginFrame abandons an unfinished frame (cancellation).
  void beginFrame(const Scene& scene, const VolumeData& data, const ClipResources& clip);
  ImageRGBA castTile(int x, int y, int width, int height);
  void endFrame(RenderReport* report = nullptr);
  bool frameInProgress() const;

  // Compiles ahead the programs of the variants `scenes` ask for (one per variant key, each
  // drawn once at the scene's image size with its textures and clip bound, so that the
  // driver's machine-code compile is done too): switching a scene to one of them later costs
  // no compile. A scene `clip` cannot draw (another clip technique's geometry) gets its
  // program compiled and linked only. Abandons an unfinished progressive frame. Returns the
  // number of variants compiled now (those already prepared are skipped).
  int prepare(const std::vector<Scene>& scenes, const VolumeData& data, const ClipResources& clip);
  // Whether the variant of `scene` has been compiled and drawn once.
  bool prepared(const Scene& scene, const VolumeData& data) const;

  // The features of `scene` this renderer builds a program for: variantKeyFor(scene),
  // less Tagging when `data` has no label map (the report says so).
  static VariantKey variantFor(const Scene& scene, const VolumeData* data = nullptr);
  // Whether the ray caster renders this clip technique (the slice techniques it does not).
  static bool rendersTechnique(ClipTechnique t);
  // The generated GLSL of a variant, without GL: what the driver compiles (for tests and
  // glslangValidator). Throws gl::ShaderError on a missing file or hook.
  struct Sources {
    std::string vertex, fragment;
  };
  // `fastPaths`: as setFastPaths (what the renderer draws by default: on); `bricks`: the
  // program that draws a bricked volume brick by brick (setMax3DTextureSize).
  static Sources sources(VariantKey key, bool fastPaths = true, bool bricks = false);
  // Variants that together use every snippet and #ifdef branch (tests validate them all).
  static std::vector<VariantKey> supportedVariants();

  // Programs compiled so far (tests: one per variant key).
  int cachedPrograms() const;
  // The pixels the tiles of the last frame begun ray-cast (tests): the screen footprint's rectangles
  // (docs/performance.md), each tile's whole rectangle without it; 0 for a bricked volume (each
  // brick has its own footprint, not counted).
  long castPixels() const;

  // Empty-space skipping (on by default; the image is the same either way, only the time
  // differs): off for tests and benchmarks that compare.
  void setEmptySpaceSkipping(bool on);
  // The fast paths (on by default; docs/performance.md): precomputed gradients packed with the
  // value into one RGBA texture (one 3D fetch per lit sample), voxel distance clipping
  // stepping by the distance field (sphere tracing) between its probes, analytic clip
  // intervals found without the general span algebra where one shape clips. Each leaves the
  // image within float rounding of the path without it; off draws exactly as before them, for
  // before / after benchmarks in one run (bench_table1 --ab-fast).
  void setFastPaths(bool on);
  // Native-type textures (render/common/volume_textures.h): by default for every volume whose
  // values are all integers (R16_SNORM / R16 volume, R8I / R16I labels, RGBA16F or packed 16-bit
  // gradients), within the reference bounds of the R32F path; float data keep R32F / R32I /
  // RGBA32F. Setting it forces it on or off: off is the R32F path for every volume (the A/B:
  // bench_table1 --ab-native), on also gives float data RGBA16F gradients.
  void setNativeTextures(bool on);
  // Benchmark diagnostics only (bench/, docs/performance.md): extra #define lines for every
  // program, e.g. "#define INCISE_COUNT_STEPS 1\n", with which each pixel's colour is its ray's
  // counts (r: samples classified, g: loop steps, b: samples lit) instead of the image.
  // Empty (the default) draws the image.
  void setDiagnosticDefines(const std::string& defines);
  // Bricks (issue 13, render/common/bricks.h): a volume with a dimension beyond the 3D texture
  // limit is uploaded in bricks that each fit (with the overlap filtering and gradients read)
  // and drawn brick by brick, front to back, marching the unbricked ray's steps: the same
  // image up to float rounding. The limit is GL_MAX_3D_TEXTURE_SIZE; `n` > 0 forces a smaller
  // one (tests, benchmarks), 0 gives the driver's back. Not drawn in bricks (refused, naming
  // the volume's size and the limit): smooth segment boundaries, fading and exploded views, a
  // clip volume (voxel clipping) itself beyond the limit.
  void setMax3DTextureSize(int n);
  int max3DTextureSize() const;
  // Bricks of the volume last uploaded (1: one texture each).
  int brickCount() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace incise
