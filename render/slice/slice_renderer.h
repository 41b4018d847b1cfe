#pragma once
// The texture-based slice renderer: the paper's own setting, reproduced faithfully.
// View-aligned slices through the 3D texture (planes perpendicular to the view direction,
// dx apart), composited front to back into an RGBA32F target with the "under" operator;
// each fragment is classified by the transfer function and opacity-corrected for the
// slice distance along its ray, and the clipping technique's per-fragment test (GLSL
// snippet + fixed-function state, render/slice/techniques.h) decides visibility.
//
// Lit scenes (paper section 5) use the ray caster's optical model (common/optical_model.glsl and
// its gradient / shade / clip_surface snippets, the same Shading block): Blinn-Phong with
// the central-difference data gradient on every slice fragment; the surface model (5.5)
// with multipass clipping, the clip surface drawn as a lit layer before each depth pair's
// slices (slice/clip_surface_layer.frag, volume and surface parts interleaved in depth order),
// and with the convex techniques that draw the interval a clip surface starts in its own
// sweep (single boundary and the shadow test probing, two-pass's second sweep, depth shift);
// the impregnation layer with the voxel-distance technique. Volume tagging (segments: their
// visibility, colour and transfer function, smooth boundaries) classifies every slice
// fragment as the ray caster does (common/classify_tagged.glsl, common/tagging_block.h).
// Other combinations throw with the paper's reason.
//
// The ray caster (render/ray/ray_renderer.h) is the production path; this renderer is the
// reproduction and the comparison. Both are judged by the CPU reference.
#include <array>
#include <map>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "io/image_write.h"
#include "io/triangle_mesh.h"
#include "render/clip/clip_resources.h"
#include "render/slice/slice_params.h"
#include "render/slice/techniques.h"
#include "render/common/feature_key.h"
#include "render/common/shading_block.h"
#include "render/common/tagging_block.h"
#include "render/gl/gl_util.h"
#include "render/render_report.h"
#include "render/scene.h"
#include "render/volume_data.h"
#include "render/common/volume_textures.h"

namespace incise {

// Meshes of the scene's procedural clip shapes (tessellated with `detail`) with the
// objects' transforms as poses, and, for voxel techniques, their voxelization on a grid
// over the data with the object's sdf spacing (or the data's finest spacing).
GlClipGeometry proceduralClipGeometry(const Scene& scene, const VolumeData& data, int detail = 96);

// The slice program of a scene: the technique's clip_test snippet and the shading bits of
// its variant key (Shading, GradientTexture, ClipImpregnation, ClipSurface); programs are
// cached per name().
struct SliceVariant {
  std::string snippet = "slice/clip_none.glsl";
  VariantKey key;
  std::string name() const;  // "slice+slice/clip_multipass.glsl+shading+clip-surface"
};

struct SliceScissors;  // slice_renderer.cpp: per slice the scissor boxes around its cross-section

// The slice renderer's speed levers, none of which changes a pixel (SliceClipping.
// SpeedLeversChangeNoPixel, SliceSpeed.*): each is a switch for A/B runs (bench_table1 --ab,
// --ab-slice). Off together: the renderer as the paper draws it.
struct SliceLevers {
  // Per slice, scissor boxes around what the slice can draw (the quad and its varyings are
  // unchanged, so every fragment drawn is the fragment drawn before).
  bool scissors = true;
  // Empty-space skipping: a fragment whose brick no transfer function makes visible (brick
  // occupancy), or whose extinction is zero, is discarded before classification and shading.
  bool emptySpace = true;
  // Multipass in one sweep (not with the surface or skin model).
  bool oneSweep = true;
  // The clip technique's per-frame data (multipass: the peeled layers and the pairs) reused
  // while nothing it depends on changed (camera, clip geometry and poses, image size, mode).
  bool reuseClipData = true;
  // The scissor boxes (with `scissors`) from a mask of 16 x 16 pixel tiles per slice instead
  // of 8 row bands of the volume box's cross-section: the tiles the occupied bricks' cross-
  // sections cover (with `emptySpace`), merged into as few boxes as pay for their draw call.
  bool tiles = true;
  // With `tiles`: also leave out the tiles the clip test discards at that slice's depth
  // (multipass: outside every depth pair the sweep keeps, from the pairs read back per tile).
  bool clipTiles = true;
  // Session 7. Multipass: the passes that find nothing outside the window rectangle of the clip
  // meshes' boxes (the pairs, the surface model's layers) scissored to it.
  bool clipRect = true;
  // Multipass: the depth pairs 8 at a time in one pass into 8 attachments (one walk over a
  // pixel's layers instead of one per pair).
  bool pairsAtOnce = true;
  // With `clipTiles` and multipass: a tile's depth ranges from the pixels that hold the pair,
  // and (1, 1) for those that do not, instead of one range over all (which reached to depth 1
  // wherever one pixel of the tile lacked the pair).
  bool pairTileRanges = true;
  // Multipass with the surface model in one sweep: pair k's clip-surface layer drawn right
  // before the first slice at or behind its start (a stencil bit per pair: each pixel's layer
  // once), instead of one sweep per pair with the layer before it. At most 8 pairs.
  bool surfaceInSweep = true;
  // surfaceInSweep only from this many pairs on: with few pairs the per-pair sweeps redraw little
  // while the layers drawn per slice cost more (bonsai's torus, 3 pairs: 0.86x in two loaded A/B
  // runs; the CT's liver, 6 pairs: 1.4-1.9x). Tests set 2 to reach the path on small scenes.
  int surfaceInSweepMinPairs = 4;
  static SliceLevers none() { return {false, false, false, false, false, false, false, false, false, false}; }
  static SliceLevers session4() {  // before session 5
    return {true, true, true, false, false, false, false, false, false, false};
  }
  static SliceLevers session6() {  // before session 7
    return {true, true, true, true, true, true, false, false, false, false};
  }
};

// What the last SliceRenderer::render did, for tests that check a lever ran: its slice sweeps,
// whether the surface model's layers were drawn inside the one sweep (surfaceInSweep), and the
// window rectangle the technique bounded the clip meshes' fragments by (clipRect; nullopt: none).
struct SliceFrameStats {
  int sweeps = 0;
  bool surfaceInSweep = false;
  std::optional<SliceRect> clipRect;
};

class SliceRenderer {
 public:
  // The variant `scene` calls for; throws std::invalid_argument for what the slice
  // renderer cannot draw (a lit clip surface model its technique cannot separate, ...).
  static SliceVariant variantFor(const Scene& scene);
  // The program's generated sources, without GL (tests inspect them).
  static gl::ProgramSources sources(const SliceVariant& variant);
  // Every slice program variant, generated from the slice technique list (glslang
  // validation covers these, the surface program and slicePassPrograms()).
  static std::vector<SliceVariant> supportedVariants();
  // The surface model's clip-surface program (slice/clip_surface_layer.frag) for `key`:
  // multipass's depth pairs, or (`faces`) the convex techniques' nearest faces.
  static gl::ProgramDesc surfaceProgramDesc(VariantKey key, bool faces = false);
  // The same layer drawn inside multipass's one sweep (SliceLevers::surfaceInSweep): the slices'
  // vertex stage (slice/slice.vert), so that it sees each slice's own fragment depth.
  static gl::ProgramDesc sweepSurfaceProgramDesc(VariantKey key);

  SliceRenderer();  // needs a current GL 4.5 context
  ~SliceRenderer();
  SliceRenderer(const SliceRenderer&) = delete;
  SliceRenderer& operator=(const SliceRenderer&) = delete;

  ImageRGBA render(const Scene& scene, const VolumeData& data, const GlClipGeometry& clip,
                   RenderReport* report = nullptr);
  // The speed levers (default on, SliceLevers), none of which changes a pixel. Off: the
  // renderer as the paper draws it, the "before" of bench_table1 --ab.
  void setLevers(bool on) { levers_ = on ? SliceLevers{} : SliceLevers::none(); }
  void setLevers(const SliceLevers& levers) { levers_ = levers; }
  const SliceLevers& levers() const { return levers_; }
  const SliceFrameStats& lastFrame() const { return stats_; }

 private:
  const gl::Program& program(const SliceVariant& variant);
  // The RGBA32F + depth compositing target; `stencil`: a depth-stencil attachment (kept once made).
  void ensureTarget(int w, int h, bool stencil);
  void clearTarget(int w, int h);
  SliceClipTechnique* technique(const Scene& scene);  // made on first use; nullptr without a clip
  // The depth techniques' clip meshes (uploaded once per geometry) with this frame's poses.
  std::vector<ClipMeshInstance> clipInstances(const Scene& scene, const GlClipGeometry& clip);
  void bindUnder();  // the compositing target with front-to-back "under" blending
  void drawClipSurface(SliceClipTechnique& technique, int sweep, VariantKey key, const Scene& scene,
                       const VolumeData& data);
  // `scissors`: per slice the boxes to draw it in (nullptr: the whole viewport).
  void drawSlices(const gl::Program& prog, const slice::SliceStack& stack, const SliceScissors* scissors);
  // levers_.surfaceInSweep: the one sweep with pair k's surface layer (`layers[k]`: per slice the
  // boxes where it may start at that slice; `final[k]`: where it may be left after the last)
  // drawn before each slice, one stencil bit a pair.
  void drawSlicesWithSurfaceLayers(const gl::Program& prog, const slice::SliceStack& stack,
                                   const SliceScissors* scissors, SliceClipTechnique& technique, VariantKey key,
                                   const Scene& scene, const VolumeData& data, const std::vector<SliceScissors>& layers,
                                   const std::vector<std::vector<glm::ivec4>>& final);
  // levers_.tiles: the per-slice tiles the occupied bricks' cross-sections cover (every
  // tile of the volume box's without occupancy); empty when the lever is off.
  std::vector<uint8_t> occupiedTiles(const Scene& scene, const VolumeData& data, const slice::SliceStack& stack,
                                     bool occupancy);
  void resetState();
  void fillReport(RenderReport& report, const Scene& scene, const SliceVariant& variant, const SliceClipTechnique* tech,
                  double setupMs, double frameMs, long nonFinite);
  VolumeTextures textures_;
  std::map<std::string, gl::Program> programs_;
  std::map<uint64_t, gl::Program> surfaces_;       // slice/clip_surface_layer.frag per variant key, built on first use
  std::map<uint64_t, gl::Program> sweepSurfaces_;  // the same drawn with the slices (INCISE_SLICE_LAYER_IN_SWEEP)
  ShadingBlock shading_;
  TaggingBlock tagging_;
  // Per technique and mode: a technique is made for one mode (single boundary's depth test,
  // the shadow test's and voxel clipping's inversion).
  std::map<std::pair<ClipTechnique, ClipMode>, std::unique_ptr<SliceClipTechnique>> techniques_;
  std::vector<std::unique_ptr<GpuMesh>> meshes_;
  std::vector<std::array<glm::dvec3, 2>> meshBounds_;  // per mesh of meshes_: its object-space box
  uint64_t uploadedId_ = 0;
  gl::Framebuffer fbo_;
  gl::Texture colour_, depth_;
  int width_ = 0, height_ = 0;
  bool stencil_ = false;  // depth_ is DEPTH32F_STENCIL8
  SliceLevers levers_;
  SliceFrameStats stats_;
  std::vector<uint8_t> occupied_;  // the occupancy texture read back (levers_.tiles)
  gl::VertexArray vao_;
  gl::Buffer params_ = gl::Buffer::create();  // block::SliceParams
};

}  // namespace incise
