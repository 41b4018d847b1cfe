#pragma once
// The clipping techniques of paper sections 3 and 4 as the slice renderer runs them:
// each is one class here plus one GLSL snippet filling the slice shader's clip_test hook.
// A technique builds its per-frame depth textures in prepare() (from the clip meshes,
// every frame: moving a clip object costs no preprocessing), then the renderer sweeps all
// slices front to back once per sweep, after beginSweep() has set the technique's
// fixed-function state and uniforms.
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "render/camera.h"
#include "render/clip/clip_volume.h"
#include "render/common/depth_layers.h"
#include "render/gl/program.h"
#include "render/scene.h"

namespace incise {

struct SliceClipFrame {
  const ClipSettings* clip = nullptr;
  const std::vector<ClipMeshInstance>* meshes = nullptr;  // depth-based techniques
  const ClipVolume* volume = nullptr;                     // voxel techniques
  const Camera* camera = nullptr;
  int width = 0, height = 0;
  GLuint compositeFbo = 0;  // the slices' target; its depth attachment is the depth buffer
  // A clip surface model (skin, impregnation of clip meshes, surface) reads the clip surface
  // each interval starts on: draw or peel the faces' normals too (bindClipSurface).
  bool clipSurfaceNormals = false;
  // A technique may draw in one sweep what the paper draws in several (not with the skin or
  // surface model, which act per sweep).
  bool mergeSweeps = true;
  // Speed levers (SliceLevers): reuse the last frame's clip data (peeled layers, pairs) when
  // nothing it depends on changed (`clipId`: the clip geometry's id); `tile` > 0: report
  // per tile of tile x tile pixels the window depths each sweep can keep (keptDepths).
  bool reuseClipData = false;
  uint64_t clipId = 0;
  int tile = 0;
  // Speed levers of session 7 (SliceLevers): `meshBounds` (per mesh of `meshes`, its object-
  // space box: lo, hi) bound the window rectangle the meshes' fragments can cover (clipRect:
  // the passes that find nothing outside it are scissored to it); `pairsAtOnce`: multipass's
  // pairs in one pass per 8; `pairTileRanges`: a tile's depth ranges from the pixels that
  // hold the pair; `surfaceInSweep`: the surface model's layers drawn inside one sweep
  // (SliceClipTechnique::surfaceStarts).
  const std::vector<std::array<glm::dvec3, 2>>* meshBounds = nullptr;
  bool clipRect = false;
  bool pairsAtOnce = false;
  bool pairTileRanges = false;
  bool surfaceInSweep = false;
  int surfaceInSweepMinPairs = 2;  // surfaceInSweep only with at least this many pairs
};

// A window rectangle of pixels [x0, x1) x [y0, y1).
struct SliceRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool empty() const { return x1 <= x0 || y1 <= y0; }
};

// The rectangle of the window (width x height) that the fragments of `meshes` (their boxes,
// `bounds`, posed by the instances' models) can cover as `camera` sees them, with two pixels of
// margin for the GPU's float rounding; the whole window when a box reaches to or behind the
// eye plane (its projection is unbounded there).
SliceRect clipMeshRect(const std::vector<ClipMeshInstance>& meshes,
                       const std::vector<std::array<glm::dvec3, 2>>& bounds, const Camera& camera, int width,
                       int height);

// surfaceInSweep: per tile and pair, the smallest and largest window depth at which the pair
// starts on a clip surface inside (0, 1) (start layer >= 0) over the tile's pixels; (2, -1)
// where no pixel of the tile has such a start. [tile * count + pair].
struct SliceSurfaceStarts {
  int tilesX = 0, tilesY = 0, count = 0;
  std::vector<glm::vec2> ranges;
};

// Per tile of SliceClipFrame::tile pixels (tilesX x tilesY, row-major from the window's
// bottom left), `count` window-depth ranges [min start, max end] over the tile's pixels: a
// sweep keeps no fragment of the tile whose window depth lies outside all of the ranges it
// names (keptDepths). A speed lever: the renderer leaves out the slices' tiles that lie
// outside, which the clip test would discard anyway.
struct SliceTileDepths {
  int tilesX = 0, tilesY = 0, count = 0;
  std::vector<glm::vec2> ranges;  // [tile * count + i]
};

class SliceClipTechnique {
 public:
  virtual ~SliceClipTechnique() = default;
  // The GLSL file that fills hook clip_test.
  virtual const char* snippet() const = 0;
  // Builds this frame's clip data; returns the number of slice sweeps.
  virtual int prepare(const SliceClipFrame& frame) = 0;
  // Sets state and uniforms for sweep `sweep` (the slice program is bound; texture units
  // from 4 up are the technique's).
  virtual void beginSweep(int sweep, const gl::Program& program, const SliceClipFrame& frame) = 0;
  // The surface model (paper 5.5), drawn before sweep `sweep`'s slices: binds the clip
  // surface that sweep's intervals start on for slice/clip_surface_layer.frag (`program`):
  // multipass the sweep's pair starts as `uIntervals` (RGBA32F array: z_start, z_end, start
  // layer or -1) and the peeled layers' normals as `uLayerNormals` (units SliceClip0/1), and
  // `uInterval`; the convex techniques the nearest front (probe) or back (cut, two-pass's
  // second sweep) faces' depth and normals as `uFaceDepth` and `uFaceNormals` (units
  // SliceFaceDepth / SliceFaceNormals, INCISE_SLICE_FACE_SURFACE). Returns false where no interval of the sweep
  // starts on a clip surface (a cut's front part, single-boundary cutting), or without
  // clipSurfaceNormals. Techniques that clip a cut in one sweep (1/z, the shadow test's cut,
  // voxels) are refused before (SliceRenderer::variantFor). The skin model and the
  // impregnation layer of clip meshes bind the same into the slice program (its
  // uEntrySurface: slice/clip_entry_faces.glsl, slice/clip_multipass.glsl); with multipass in
  // one sweep `uInterval` is -1 and each fragment finds its pair.
  virtual bool bindClipSurface(int /*sweep*/, const gl::Program& /*program*/) { return false; }
  // The speed lever of SliceClipFrame::tile: the depth ranges of sweep `sweep`, ranges
  // [first, first + n) of each tile (nullptr: not known, every tile may keep fragments).
  virtual const SliceTileDepths* keptDepths(int /*sweep*/, int& /*first*/, int& /*n*/) const { return nullptr; }
  // SliceClipFrame::surfaceInSweep: when prepare() returned one sweep for the surface model,
  // where each pair's clip surface starts (the renderer draws pair k's layer before the first
  // slice at or behind that depth, slice/clip_surface_layer.frag with INCISE_SLICE_LAYER_IN_SWEEP);
  // nullptr: the surface layers are drawn one per sweep (bindClipSurface). With it,
  // bindClipSurface(k, p) binds pair k's layer for any k < count.
  virtual const SliceSurfaceStarts* surfaceStarts() const { return nullptr; }
  // SliceClipFrame::clipRect: the window rectangle outside which no pixel has a clip surface
  // (nullptr: not known).
  virtual const SliceRect* clipRect() const { return nullptr; }
  virtual int peelLayers() const { return 0; }
  virtual long capHitPixels() const { return 0; }
};

// The clip_test snippet of a slice technique (no GL); nullptr for other techniques.
const char* sliceClipSnippet(ClipTechnique technique);

// Every slice technique, in the order of the paper (3.1-3.6, then section 4).
std::vector<ClipTechnique> sliceClipTechniques();

// The programs of the techniques' own passes (clip faces, shifted faces, near-plane
// closing, the 1/z mid/scale pass, multipass pairs, depth peeling): built from these, and
// validated from these by the tests. slicePassProgram throws std::logic_error for an unknown label.
std::vector<gl::ProgramDesc> slicePassPrograms();
gl::ProgramDesc slicePassProgram(const std::string& label);

// Throws std::invalid_argument when the technique cannot do the scene's mode (e.g.
// two-pass rendering is convex cutting only) or is not a slice technique.
std::unique_ptr<SliceClipTechnique> makeSliceClipTechnique(ClipTechnique technique, ClipMode mode);

}  // namespace incise
