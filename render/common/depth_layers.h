#pragma once
// The per-pixel depth structure of clip meshes (paper section 3, Fig. 2), built by depth
// peeling (Everitt) into float textures, rebuilt every frame from the meshes.
//
// Layer i of `layers()` (an RG32F 2D array texture, one layer per peel) holds, per pixel,
// the window depth of the i-th nearest surface and a code: +(object + 1) for a front
// face (the ray enters object `object`), -(object + 1) for a back face; depth 1 and
// code 0 where there is none. Faces are classified by orientation (gl_FrontFacing with
// counter-clockwise outward meshes), so insideness is a winding count per object:
// w(near) = #back - #front over all layers of that object, +1 at each front face, -1 at
// each back face (docs/conventions.md). Nested and overlapping components, a camera
// inside the object and a mesh crossing the near plane are all handled by that count.
//
// Geometry beyond the far plane or before the near plane is kept by depth clamping (at
// depth 1 or 0), so the counts stay right for large clip objects such as half-spaces.
//
// Coincident fragments (coincident faces, faces clamped to depth 0 or 1) peel as separate
// layers, ordered by triangle number (shaders/common/depth_peel.frag): every crossing counts.
// Each layer takes two passes over the meshes (nearest depth, then smallest key there).
//
// The number of layers is found, not guessed: peel until an occlusion query reports no
// fragment, up to `maxLayers`; when the cap is hit one more peel counts the pixels that
// had more layers (capHitPixels). Waiting for each layer's query would stall the driver
// once per layer (llvmpipe: the binning thread waits for the rasterizer threads), so the
// layers up to one past the previous build's count are issued without waiting, each with
// its own query, and the queries are read after them; only when every one of those found
// fragments does peeling go on, layer by layer (a rising count never loses a layer).
//
// Depth layers in one draw (session 6, on by default; setSinglePass(false): the peel above).
// Peeling draws the meshes twice per layer and once more to stop: the liver of the CT
// (24540 triangles, 10 layers) took 22 draws. Instead one draw of the meshes appends every
// fragment (depth, key, code, normal - the peel's own expressions) to a per-pixel list in
// image arrays (an imageAtomicAdd counter per pixel picks the slot), and one fullscreen pass
// (shaders/common/depth_resolve.frag) selects each pixel's layers in the peel's order,
// (depth, key), writes them, clears what the previous build left past this build's layers,
// and counts per row the largest list, the cap-hit pixels and the fragments. The layers,
// normals, layerCount() and capHitPixels() are the peel's bit for bit (tests/render/
// gl_depth_layers_test.cpp). The lists have as many slots as the largest list seen so far
// (8 at first); a pixel with more keeps none, and the build draws again with enough slots,
// or peels when they would take more than fragmentListLimit().
//
// The lean draw (session 7, on by default; setLeanDraw(false): session 6's draw). The draw only
// counts and stores fragments: the rectangle the resolve runs on is the meshes' vertices
// projected on the CPU (two pixels wider; the whole image when one lies at or behind the eye
// plane), and the resolve itself records each row's longest list and the cap-hit pixels, read
// back once after it; a list that overflowed resolves nothing and the build draws and resolves
// again with enough slots. Without normals the draw's program has no world position and no
// face normal (INCISE_PEEL_NO_NORMALS). The same layers, bit for bit (tests/render/
// gl_clip_moving_test.cpp).
#include <vector>

#include <glm/glm.hpp>

#include "render/camera.h"
#include "render/gl/handles.h"
#include "render/gl/program.h"
#include "render/common/gpu_mesh.h"

namespace incise {

struct ClipMeshInstance {
  const GpuMesh* mesh = nullptr;
  glm::dmat4 model{1.0};  // object -> world (the clip object's pose)
};

class DepthLayers {
 public:
  // Triangle numbers are the tie-break key, exact in float: all meshes together stay below.
  static constexpr double kMaxPeelTriangles = 16777215.0;
  DepthLayers();                         // needs a current context
  static gl::ProgramDesc programDesc();  // the peel program (tests validate it)
  // The one-draw build: its fragment lists and its resolve (leanDraw false: session 6's, with the
  // per-row statistics in the draw, INCISE_PEEL_ROW_STATS).
  static gl::ProgramDesc fragmentProgramDesc(bool leanDraw = true, bool normals = true);
  static gl::ProgramDesc resolveProgramDesc(bool leanDraw = true);
  // Peels `meshes` as seen by `camera` at width x height. `withNormals`: also fill
  // normals() with each fragment's unit face normal (world), for lighting clip surfaces.
  void build(const std::vector<ClipMeshInstance>& meshes, const Camera& camera, int width, int height, int maxLayers,
             bool withNormals = false);
  GLuint texture() const { return layers_.id(); }   // GL_TEXTURE_2D_ARRAY, RG32F
  GLuint normals() const { return normals_.id(); }  // GL_TEXTURE_2D_ARRAY, RGBA32F (withNormals)
  int layerCount() const { return count_; }         // layers holding at least one fragment
  // Peel passes issued by the last build before its first query read (the speculative
  // batch: the previous count plus one, at most maxLayers); for tests.
  int speculativeLayers() const { return speculated_; }
  // Builds (peels) by every DepthLayers of the process so far: tests check that a frame
  // reused the layers instead of peeling (render/ray/depth_clip.cpp caches them).
  static long totalBuilds();
  // Off: every layer waits for its query before the next is issued, as before the
  // speculative batch (bench/bench_viewer.cpp compares both in one run). On by default.
  static void setSpeculation(bool on);
  // Off: peel (two draws per layer) instead of one draw and a resolve. On by default; the
  // layers are the same either way (bench_table1 --ab-peel compares both in one run).
  static void setSinglePass(bool on);
  static bool singlePass();
  // The lean draw (session 7, on by default): the one-draw build's draw only appends fragments; the
  // rectangle the resolve runs on is the meshes' projected bounding boxes (conservative: pixels
  // without a fragment resolve to nothing), and the longest list and the cap-hit pixels come from
  // the resolve, read back once after it (a list that overflowed: drawn and resolved again with more
  // slots). Off: the draw also keeps per-row statistics (each fragment's extra atomics), read back
  // between the draw and the resolve (session 6). The layers are the same bit for bit either way.
  static void setLeanDraw(bool on);
  static bool leanDraw();
  // The fragment lists may take this much (bytes, normals included; default 512 MiB); a build
  // whose lists would need more peels instead (tests lower it to reach that path).
  static void setFragmentListLimit(double bytes);
  static double fragmentListLimit();
  // How the last build ran: true for one draw and a resolve, false for the peel.
  bool lastBuildSinglePass() const { return lastSingle_; }
  // Draws of the meshes into fragment lists by the last build (1, or 2 when the lists had to
  // grow; 1 before a fallback to peeling that found lists past the limit; 0 when it peeled at
  // once) and the largest fragment count of a pixel (-1 after a peel).
  int fragmentDraws() const { return fragmentDraws_; }
  long maxFragmentsPerPixel() const { return maxFragments_; }
  long capHitPixels() const { return capHit_; }
  int width() const { return width_; }
  int height() const { return height_; }
  // Reads layer i back (depth, code per pixel, row 0 at the bottom as in GL): for tests.
  std::vector<glm::vec2> readLayer(int i) const;
  // Reads normal layer i back (x, y, z, 0 per pixel; meaningful where layer i has a fragment).
  std::vector<glm::vec4> readNormals(int i) const;

 private:
  void allocate(int width, int height, int maxLayers);
  // One peel pass into `target` (an attached layer or the scratch texture); returns
  // whether any fragment was written.
  // `wait`: read the pass's query at once (the result is returned) and skip the second
  // pass when it found nothing; otherwise both passes are issued and peel returns true
  // (the caller reads queries_[pass] later).
  bool peel(const std::vector<ClipMeshInstance>& meshes, const glm::dmat4& viewProj, int pass, bool wait = true);
  void drawMeshes(const gl::Program& program, const std::vector<ClipMeshInstance>& meshes,
                  const glm::dmat4& viewProj) const;
  // One draw and a resolve; false (nothing changed that the peel does not write) when the
  // lists would need more than fragmentListLimit().
  bool buildSinglePass(const std::vector<ClipMeshInstance>& meshes, const glm::dmat4& viewProj);
  void buildByPeeling(const std::vector<ClipMeshInstance>& meshes, const glm::dmat4& viewProj, int maxLayers);
  void allocateSlots(int slots, bool normals);
  void clearColor(GLuint texture, int layer, const GLuint* uvalue, const float* fvalue);

  gl::Program program_;
  gl::Framebuffer fbo_;
  gl::Texture layers_, normals_, depth_, keyDepth_, prev_[2], nearest_, scratch_;
  std::vector<gl::Query> queries_;  // one per pass (cap-hit pass included)
  int width_ = 0, height_ = 0, capacity_ = 0, maxLayers_ = 0, count_ = 0, speculated_ = 0;
  long capHit_ = 0;
  bool withNormals_ = false;
  // One draw and a resolve: the programs, the per-pixel counts (this build's and the last
  // one's, ping-pong), the lists, the per-row statistics.
  struct Rect {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // pixels [x0, x1) x [y0, y1)
    bool empty() const { return x1 <= x0 || y1 <= y0; }
  };
  // Per row of stats_: the longest list, width - the first x and 1 + the last x with a
  // fragment (0: none; depth_fragments.frag), the cap-hit pixels (depth_resolve.frag).
  static constexpr int kStatsColumns = 4;
  // The pixels the meshes can cover (their vertices projected, two pixels wider; the whole
  // image when a corner lies at or behind the eye), for the lean draw.
  Rect meshRect(const std::vector<ClipMeshInstance>& meshes, const glm::dmat4& viewProj) const;
  // [0] session 6's, [1] the lean draw's, [2] the lean draw's without normals (resolve: [0], [1])
  gl::Program fragmentProgram_[3], resolveProgram_[2];
  gl::VertexArray emptyVao_;
  gl::Texture counts_[2], slots_, slotNormals_, stats_;
  Rect countRect_[2];  // counts_[i] is 0 outside countRect_[i]
  int slotCount_ = 0, slotNormalCount_ = 0, currentCounts_ = 0, fragmentDraws_ = 0;
  bool writtenValid_ = false;  // counts_[currentCounts_] holds the layers the last build wrote per pixel
  bool lastSingle_ = false;
  long maxFragments_ = -1;
};

}  // namespace incise
