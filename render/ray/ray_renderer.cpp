#include "render/ray/ray_renderer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <tuple>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "render/feature_matrix.h"
#include "render/gl/gl_util.h"
#include "render/gl/program.h"
#include "render/ray/techniques.h"

namespace incise {

namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

// std140 mirror of render/shaders/ray_params.glsl.
struct RayParamsGpu {
  float worldToTex[16];
  float eye[4], forward[4], right[4], up[4];
  float projection[4];  // tan(fovY/2), aspect, ortho height, near
  float viewport[4];    // width, height, dx, early-termination transmittance
  float background[4];
  float transfer[4];  // window low, 1 / window (texel units), table size
  float bricks[4];    // dims / brick size, skip empty bricks
};
static_assert(sizeof(RayParamsGpu) == 64 + 9 * 16, "RayParams: std140 size");
static_assert(offsetof(RayParamsGpu, eye) == 64 && offsetof(RayParamsGpu, transfer) == 64 + 7 * 16,
              "RayParams: std140 offsets");

void put3(float* dst, const glm::dvec3& v, double w = 0.0) {
  dst[0] = float(v.x);
  dst[1] = float(v.y);
  dst[2] = float(v.z);
  dst[3] = float(w);
}

// `fast`: the fast paths (RayRenderer::setFastPaths): INCISE_FAST_PATHS for the snippets
// that have one, and the packed value + gradient texture for precomputed gradients (not with
// `bricked`: INCISE_BRICKS, one draw per brick of a volume beyond the 3D texture limit,
// shaders/ray/bricks.glsl, whose gradients are the bricked gradient texture).
gl::ProgramDesc programDesc(VariantKey key, bool fast, bool bricked = false) {
  gl::ProgramDesc d;
  d.vertex = "common/fullscreen.vert";
  d.fragment = "ray/raycast.frag";
  d.defines = variantDefines(key);
  d.hooks = ray::hooksFor(key);
  d.label = key.name();
  if (bricked) {
    d.defines += "#define INCISE_BRICKS 1\n";
    d.label += " (bricks)";
  }
  if (fast) {
    d.defines += "#define INCISE_FAST_PATHS 1\n";
    if (key.has(Feature::GradientTexture) && !bricked) d.hooks["gradient"] = "ray/gradient_packed.glsl";
    if (key.has(Feature::Shading)) d.hooks["shade"] = "ray/shade_phong.glsl";
  } else {
    d.label += " (no fast paths)";
  }
  return d;
}

// Throws std::invalid_argument for what the GL ray caster cannot render faithfully.
// `textureLimit`: the 3D texture limit per axis (VolumeTextures::maxTextureSize).
void checkSupported(const Scene& scene, const VolumeData& data, const ClipResources& clip, int textureLimit) {
  const auto& r = scene.render;
  if (r.width <= 0 || r.height <= 0)
    throw std::invalid_argument("render.width/height: expected > 0, got " + std::to_string(r.width) + "x" +
                                std::to_string(r.height));
  if (!(r.stepMm > 0.0) || !std::isfinite(r.stepMm))
    throw std::invalid_argument("render.stepMm: expected a finite step > 0 mm, got " + std::to_string(r.stepMm));
  if (data.grid.voxelCount() == 0 || data.values.size() != data.grid.voxelCount())
    throw std::invalid_argument("volume: expected " + std::to_string(data.grid.voxelCount()) + " values, got " +
                                std::to_string(data.values.size()));
  const VariantKey key = variantKeyFor(scene);
  const std::vector<const ray::RayTechnique*> active = ray::activeTechniques(key);  // throws on conflicting bits
  for (const ray::RayTechnique* t : active)
    if (!t->clips && t->check) t->check(scene, clip);
  // The combinations the ray caster does not draw: one table (render/feature_matrix.h).
  refuseUnsupported(scene, FeatureRenderer::Ray);
  if (const auto refusal = textureLimitRefusal(scene, FeatureRenderer::Ray, data.grid.dims, textureLimit))
    throw std::invalid_argument(*refusal);
  // The clip volume stays one texture (on its own grid, usually coarser than the volume's).
  if (scene.clip.enabled() && clip.gl.volume) {
    const glm::ivec3 c = clip.gl.volume->grid.dims;
    if (c.x > textureLimit || c.y > textureLimit || c.z > textureLimit)
      throw std::invalid_argument("clip volume: " + std::to_string(c.x) + "x" + std::to_string(c.y) + "x" +
                                  std::to_string(c.z) + " voxels exceed the GL 3D texture limit of " +
                                  std::to_string(textureLimit) +
                                  " per axis (GL_MAX_3D_TEXTURE_SIZE); the clip volume is one texture: give the "
                                  "clip objects a coarser clip grid (clip.objects[].sdf_spacing_mm)");
  }
  if (!scene.clip.enabled()) return;
  for (const ray::RayTechnique* tech : active)
    if (tech->clips && tech->check) tech->check(scene, clip);
}

RayParamsGpu rayParams(const Scene& scene, const VolumeData& data, const VolumeTextures& textures, bool skipEmpty) {
  RayParamsGpu p{};
  const Grid& g = data.grid;
  const glm::dmat4 indexToTex =
      glm::scale(glm::dmat4(1.0), 1.0 / glm::dvec3(g.dims)) * glm::translate(glm::dmat4(1.0), glm::dvec3(0.5));
  const glm::mat4 w2t(indexToTex * g.worldToIndex());
  std::copy(glm::value_ptr(w2t), glm::value_ptr(w2t) + 16, p.worldToTex);
  const Camera& cam = scene.camera;
  const Camera::Frame f = cam.frame();
  put3(p.eye, f.eye);
  put3(p.forward, f.forward);
  put3(p.right, f.right);
  put3(p.up, f.up);
  const double aspect = double(scene.render.width) / double(scene.render.height);
  p.projection[0] = float(std::tan(cam.fovYDeg * 3.14159265358979323846 / 360.0));
  p.projection[1] = float(aspect);
  p.projection[2] = float(cam.orthoHeight);
  p.projection[3] = float(cam.nearMm);
  p.viewport[0] = float(scene.render.width);
  p.viewport[1] = float(scene.render.height);
  p.viewport[2] = float(scene.render.stepMm);
  p.viewport[3] = float(scene.render.earlyTermination);
  put3(p.background, scene.render.background, 1.0);
  // u = (physical - low) / window with physical = texel * scale + offset, in texel units.
  const double scale = textures.valueScale(), offset = textures.valueOffset();
  p.transfer[0] = float((scene.tf.level - 0.5 * scene.tf.window - offset) / scale);
  p.transfer[1] = float(scale / scene.tf.window);
  p.transfer[2] = float(kTransferTableSize);
  put3(p.bricks, glm::dvec3(g.dims) / double(kBrickSize), skipEmpty && textures.occupancy() ? 1.0 : 0.0);
  return p;
}

// The pixels (GL's bottom-up x, y, w, h within `tile`) whose rays can meet the convex hull of
// `points` (world): the bounding rectangle of the points projected as raycast.frag's primaryRay
// casts (pixel centres), one pixel wider each side; the whole tile when a point lies at or behind
// the eye plane (perspective: the eye inside or beside the hull). A convex body in front of the
// eye projects inside its points' hull. False when it misses the tile.
bool pointsFootprint(const Scene& scene, const std::vector<glm::dvec3>& points, const int tile[4], int box[4]) {
  const Camera& cam = scene.camera;
  const Camera::Frame f = cam.frame();
  const double w = scene.render.width, h = scene.render.height, aspect = w / h;
  const double tanHalf = std::tan(cam.fovYDeg * 3.14159265358979323846 / 360.0);
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  bool whole = false;
  for (const glm::dvec3& p : points) {
    const glm::dvec3 v = p - f.eye;
    double nx, ny;
    if (cam.projection == Projection::Orthographic) {
      const double half = 0.5 * cam.orthoHeight;
      nx = glm::dot(v, f.right) / (half * aspect);
      ny = glm::dot(v, f.up) / half;
    } else {
      const double z = glm::dot(v, f.forward);
      if (!(z > 1e-9)) {
        whole = true;
        break;
      }
      nx = glm::dot(v, f.right) / (z * tanHalf * aspect);
      ny = glm::dot(v, f.up) / (z * tanHalf);
    }
    x0 = std::min(x0, 0.5 * (nx + 1.0) * w);
    x1 = std::max(x1, 0.5 * (nx + 1.0) * w);
    y0 = std::min(y0, 0.5 * (ny + 1.0) * h);
    y1 = std::max(y1, 0.5 * (ny + 1.0) * h);
  }
  int bx0 = tile[0], by0 = tile[1], bx1 = tile[0] + tile[2], by1 = tile[1] + tile[3];
  if (!whole) {  // pixel i's centre is at i + 0.5
    bx0 = std::max(bx0, int(std::clamp(std::floor(x0) - 1.0, -1.0, w + 1.0)));
    by0 = std::max(by0, int(std::clamp(std::floor(y0) - 1.0, -1.0, h + 1.0)));
    bx1 = std::min(bx1, int(std::clamp(std::ceil(x1) + 1.0, -1.0, w + 1.0)));
    by1 = std::min(by1, int(std::clamp(std::ceil(y1) + 1.0, -1.0, h + 1.0)));
  }
  if (bx1 <= bx0 || by1 <= by0) return false;
  box[0] = bx0;
  box[1] = by0;
  box[2] = bx1 - bx0;
  box[3] = by1 - by0;
  return true;
}

// The footprint of the voxel cells [cellLo, cellHi) of `grid` (a brick's core, or the whole
// volume: the unit cube of raycast.frag's volumeInterval).
bool boxFootprint(const Scene& scene, const Grid& grid, glm::ivec3 cellLo, glm::ivec3 cellHi, const int tile[4],
                  int box[4]) {
  std::vector<glm::dvec3> corners;
  for (int c = 0; c < 8; ++c) {
    const glm::dvec3 cell((c & 1) ? cellHi.x : cellLo.x, (c & 2) ? cellHi.y : cellLo.y, (c & 4) ? cellHi.z : cellLo.z);
    corners.push_back(grid.toWorld(cell - 0.5));
  }
  return pointsFootprint(scene, corners, tile, box);
}

bool brickFootprint(const Scene& scene, const Grid& grid, const Brick& brick, const int tile[4], int box[4]) {
  return boxFootprint(scene, grid, brick.coreLo, brick.coreHi, tile, box);
}

}  // namespace

constexpr int kUploadUnit = 15;  // above every unit of shaders/common/units.glsl

struct RayRenderer::Impl {
  using ProgramKey = std::tuple<VariantKey, bool, bool>;  // the variant, the fast paths, bricks
  std::map<ProgramKey, gl::Program> programs;
  std::set<ProgramKey> warmed;  // programs drawn once (driver compile done)
  gl::VertexArray emptyVao = gl::VertexArray::create();
  gl::Buffer rayUbo = gl::Buffer::create();
  gl::Buffer overflowCounter = gl::Buffer::create();  // ATOMIC_RAY_INTERVAL_OVERFLOW
  VolumeTextures textures;
  gl::ColorTarget target;
  std::map<const ray::RayTechnique*, std::unique_ptr<ray::RayPart>> parts;  // made on first use
  bool skipEmpty = true;
  bool fastPaths = true;
  int compact = -1;         // -1: automatic (integer data), 0 off (R32F), 1 on
  std::string diagnostics;  // setDiagnosticDefines
  // The ray-depth probe's footprint: each clip mesh's bounding box (object space) for geometry id probeBoundsId.
  std::vector<std::pair<glm::dvec3, glm::dvec3>> probeBounds;
  uint64_t probeBoundsId = ~uint64_t(0);
  // The voxel probe's footprint: the clip bounds (ray::clipInsideBounds) of geometry id voxelBoundsId.
  glm::vec3 voxelBoundsLo{0.0f}, voxelBoundsHi{0.0f};
  uint64_t voxelBoundsId = ~uint64_t(0);
  bool voxelBoundsBinary = false;
  long castPixels = 0;     // RayRenderer::castPixels: the pixels the frame's draws cast (unbricked volumes)
  gl::Texture brickAccum;  // bricks: colour and transmittance between the draws (RGBA32F)
  int brickAccumW = 0, brickAccumH = 0;
  // Bricks with voxel clipping, the experiment INCISE_BRICK_KEEP_INTERVALS (shaders/ray/bricks.glsl):
  // each ray's clip intervals between the draws, two a layer (RGBA32F array), their count and flags (R32UI).
  gl::Texture brickIntervals, brickIntervalFlags;
  int brickIntervalsW = 0, brickIntervalsH = 0, brickIntervalLayers = 0;

  // Native-type textures (render/common/volume_textures.h) for every volume whose values are all
  // integers (session 7: before, only from 2^26 voxels); float data keep R32F and RGBA32F gradients.
  // setNativeTextures forces them on (float data: R32F volume, RGBA16F gradients) or off (R32F).
  bool nativeTextures(const VolumeData& data) const {
    return compact == 1 || (compact < 0 && textures.integerData(data));
  }
  // The bytes per voxel of the largest 3D texture a frame of `key` uploads: the precomputed
  // gradients when lit (packed or not: RGBA16 / RGBA16F for integer data in native textures,
  // else RGBA32F), else the volume (labels are no larger).
  int texelBytes(const VolumeData& data, VariantKey key) const {
    const bool native = nativeTextures(data) && textures.integerData(data);
    if (key.has(Feature::GradientTexture)) return native ? 8 : 16;
    return native ? 2 : 4;
  }
  // The per-axis limit of the layout: the driver's 3D texture limit, lowered where one of the
  // frame's textures would exceed kMaxTextureBytes.
  int textureLimit(const VolumeData& data, VariantKey key) const {
    return textureLimitForBytes(data.grid.dims, textures.maxTextureSize(), texelBytes(data, key));
  }
  // Whether `data` is drawn in bricks (a dimension beyond the texture limit).
  bool bricked(const VolumeData& data, VariantKey key) const {
    const int limit = textureLimit(data, key);
    const glm::ivec3 d = data.grid.dims;
    return d.x > limit || d.y > limit || d.z > limit;
  }
  // Refuses what bricks cannot draw when the bricks come from the byte limit alone (the
  // per-axis limit is checked by checkSupported).
  void checkTextureBytes(const Scene& scene, const VolumeData& data, VariantKey key) const {
    const int limit = textureLimit(data, key);
    if (limit >= textures.maxTextureSize()) return;
    const glm::ivec3 d = data.grid.dims;
    const double gib = double(d.x) * d.y * d.z * texelBytes(data, key) / double(uint64_t(1) << 30);
    char size[64];
    std::snprintf(size, sizeof size, "%.2f", gib);
    const std::string why = "volume: " + std::to_string(d.x) + "x" + std::to_string(d.y) + "x" + std::to_string(d.z) +
                            " voxels take " + size + " GiB in one texture at " + std::to_string(texelBytes(data, key)) +
                            " bytes a voxel (" +
                            (key.has(Feature::GradientTexture) ? "precomputed gradients" : "the volume") +
                            "), beyond the 1 GiB a 3D texture may hold (kMaxTextureBytes)";
    if (const auto refusal = textureLimitRefusal(scene, FeatureRenderer::Ray, d, limit, why))
      throw std::invalid_argument(*refusal);
  }

  // The frame being drawn (beginFrame .. endFrame).
  struct Pending {
    Scene scene;
    const VolumeData* data = nullptr;
    const ClipResources* clip = nullptr;
    VariantKey key;
    const gl::Program* program = nullptr;
    std::vector<ray::RayPart*> parts;
    double setupMs = 0.0, frameMs = 0.0;
    long nonFinite = 0;
  };
  std::optional<Pending> pending;

  ray::RayPart* part(const ray::RayTechnique* t) {
    if (!t->make) return nullptr;
    auto& slot = parts[t];
    if (!slot) slot = t->make();
    return slot.get();
  }

  const gl::Program& program(VariantKey key, bool bricks) {
    const ProgramKey pk{key, fastPaths, bricks};
    auto it = programs.find(pk);
    if (it == programs.end()) {
      gl::ProgramDesc desc = programDesc(key, fastPaths, bricks);
      // INCISE_NO_FOOTPRINT switches the footprint off on the CPU side (volumeFootprint); no shader
      // reads it, so it stays out of the source: the A/B draws the same program (one compile).
      std::string defines = diagnostics;
      const std::string noFootprint = "#define INCISE_NO_FOOTPRINT 1\n";
      for (size_t at; (at = defines.find(noFootprint)) != std::string::npos;) defines.erase(at, noFootprint.size());
      desc.defines += defines;
      it = programs.emplace(pk, gl::Program::build(desc)).first;
    }
    return it->second;
  }

  // Uploads what `scene` needs (volume, transfer function, labels, occupancy) and returns
  // the active parts of `key`.
  std::vector<ray::RayPart*> setUp(const Scene& scene, const VolumeData& data, VariantKey key) {
    textures.setLargestTexelBytes(texelBytes(data, key));
    textures.update(data, scene.tf, key.has(Feature::Tagging), nativeTextures(data), true);
    if (skipEmpty) {
      // Empty-space skipping for every transfer function the frame classifies with.
      std::vector<const TransferFunction*> tfs = {&scene.tf};
      if (key.has(Feature::Tagging))
        for (const auto& st : scene.segments)
          if (st.tf) tfs.push_back(&*st.tf);
      textures.updateOccupancy(data, tfs);
    }
    uploadBlock(rayUbo, block::RayParams, rayParams(scene, data, textures, skipEmpty));
    std::vector<ray::RayPart*> active;
    for (const ray::RayTechnique* t : ray::activeTechniques(key))
      if (ray::RayPart* p = part(t)) active.push_back(p);
    return active;
  }

  // Everything bound, then one draw over the target's `scissor` (x, y, w, h in GL's
  // bottom-up pixels); the depth layers are built by prepare() first.
  // `warm`: the draw that moves the driver's compile into the setup (every brick is drawn,
  // whatever its footprint: llvmpipe compiles a variant per combination of texture sizes).
  void draw(const gl::Program& prog, const std::vector<ray::RayPart*>& active, const ray::Frame& frame,
            const int scissor[4], bool warm = false) {
    const auto& g = gl::fn();
    prog.use();
    bindTexture(unit::Volume, GL_TEXTURE_3D, textures.volume());  // a part may bind its own (packed gradients)
    bindTexture(unit::Transfer, GL_TEXTURE_1D, textures.transfer());
    bindTexture(unit::Occupancy, GL_TEXTURE_3D, textures.occupancy());
    // A part that uploads a texture (VoxelClip on a new clip volume) binds it on the active
    // unit to fill it: make that a unit no program samples, so the bindings above stay.
    g.glActiveTexture(GL_TEXTURE0 + kUploadUnit);
    for (ray::RayPart* p : active) p->bind(frame);
    gl::ScopedFramebuffer bindTarget(target.fbo.id());
    gl::ScopedViewport viewport(0, 0, target.width, target.height);
    gl::ScopedEnable noDepth(GL_DEPTH_TEST, false);
    gl::ScopedEnable noBlend(GL_BLEND, false);
    gl::ScopedEnable noCull(GL_CULL_FACE, false);
    gl::ScopedEnable scissorTest(GL_SCISSOR_TEST, true);
    g.glScissor(scissor[0], scissor[1], scissor[2], scissor[3]);
    g.glBindVertexArray(emptyVao.id());
    if (textures.bricks().bricked()) {
      drawBricks(prog, frame, scissor, warm);
    } else {
      int box[4];
      if (warm || !volumeFootprint(frame, scissor, box) || std::equal(box, box + 4, scissor)) {
        g.glDrawArrays(GL_TRIANGLES, 0, 3);
        if (!warm) castPixels += long(scissor[2]) * long(scissor[3]);
      } else {
        // Only the volume's screen footprint is cast; the rest of the tile is what raycast.frag
        // writes for a ray that misses the volume, the background (0 when each pixel is its
        // ray's counts, INCISE_COUNT_STEPS), by a clear.
        const bool counts = diagnostics.find("INCISE_COUNT_STEPS") != std::string::npos;
        const glm::vec3 bg(frame.scene.render.background);
        GLfloat previous[4];
        g.glGetFloatv(GL_COLOR_CLEAR_VALUE, previous);
        if (counts)
          g.glClearColor(0.0f, 0.0f, 0.0f, 0.0f);
        else
          g.glClearColor(bg.r, bg.g, bg.b, 1.0f);
        g.glClear(GL_COLOR_BUFFER_BIT);
        g.glClearColor(previous[0], previous[1], previous[2], previous[3]);
        if (box[2] > 0 && box[3] > 0) {
          castPixels += long(box[2]) * long(box[3]);
          g.glScissor(box[0], box[1], box[2], box[3]);
          g.glDrawArrays(GL_TRIANGLES, 0, 3);
          g.glScissor(scissor[0], scissor[1], scissor[2], scissor[3]);
        }
      }
    }
    g.glBindVertexArray(0);
    g.glUseProgram(0);
  }

  // The footprint lever (docs/performance.md, "What a pixel costs" and "The product's textures
  // and probe footprints"): whether the draw over `scissor` is narrowed to `box`, the pixels whose
  // rays can meet the visible part of the volume (an empty box: no pixel of the tile can). Not with the exploded view
  // (the clipped-away part is drawn displaced, beyond the volume's box) and not with INCISE_NO_FOOTPRINT among the
  // diagnostic defines (the A/B switch: bench_table1 --ab-defines INCISE_NO_FOOTPRINT). False: draw the whole scissor.
  bool volumeFootprint(const ray::Frame& frame, const int scissor[4], int box[4]) {
    if (frame.key.has(Feature::ClipExplode) || diagnostics.find("INCISE_NO_FOOTPRINT") != std::string::npos)
      return false;
    const Grid& grid = frame.data.grid;
    if (!boxFootprint(frame.scene, grid, glm::ivec3(0), grid.dims, scissor, box)) {
      box[2] = box[3] = 0;
      return true;
    }
    // Narrows `box` to the footprint of `points` within it; false (and `box` empty) when no pixel
    // of it is left (no points, or none projecting into it).
    const auto narrowTo = [&](const std::vector<glm::dvec3>& points) {
      int inner[4];
      if (points.empty() || !pointsFootprint(frame.scene, points, box, inner)) {
        box[2] = box[3] = 0;
        return false;
      }
      std::copy(inner, inner + 4, box);
      return true;
    };
    // One half-space (analytic): only the volume on its visible side can be seen, a convex
    // polytope whose vertices are the box corners on that side and the plane's crossings of the
    // box edges (the plane as the analytic snippet poses it: the object's similarity transform
    // folded into the shape).
    const ClipSettings& clipSettings = frame.scene.clip;
    if (frame.key.has(Feature::ClipAnalytic) && clipSettings.objects.size() == 1 &&
        clipSettings.objects.front().shape && clipSettings.objects.front().shape->kind == ShapeKind::HalfSpace &&
        !frame.key.has(Feature::ClipFade)) {
      const ClipObject& o = clipSettings.objects.front();
      const glm::dvec3 point(o.transform * glm::dvec4(o.shape->centre, 1.0));
      const glm::dvec3 normal = glm::normalize(glm::dmat3(o.transform) * o.shape->rotation[2]);
      const double side = clipSettings.mode == ClipMode::Cut ? 1.0 : -1.0;  // cut keeps the outside
      glm::dvec3 corner[8];
      double dist[8];
      for (int c = 0; c < 8; ++c) {
        const glm::dvec3 cell((c & 1) ? grid.dims.x : 0, (c & 2) ? grid.dims.y : 0, (c & 4) ? grid.dims.z : 0);
        corner[c] = grid.toWorld(cell - 0.5);
        dist[c] = side * glm::dot(corner[c] - point, normal);
      }
      std::vector<glm::dvec3> vertices;
      for (int c = 0; c < 8; ++c) {
        if (dist[c] >= 0.0) vertices.push_back(corner[c]);
        for (int bit = 1; bit < 8; bit <<= 1) {  // each edge once, from its lower corner
          const int e = c | bit;
          if ((c & bit) || !((dist[c] < 0.0) != (dist[e] < 0.0))) continue;
          vertices.push_back(corner[c] + (corner[e] - corner[c]) * (dist[c] / (dist[c] - dist[e])));
        }
      }
      if (!narrowTo(vertices)) return true;
    }
    // A bounded analytic probe keeps only what lies inside its shapes (spheres, boxes, cylinders,
    // tori; a half-space is unbounded): a pixel whose ray misses a box holding each shape has no
    // visible interval. Union: the rectangle of every shape's box (all of them bounded);
    // intersection: the rectangles of the bounded ones intersected.
    if (frame.key.has(Feature::ClipAnalytic) && clipSettings.mode == ClipMode::Probe &&
        !frame.key.has(Feature::ClipFade)) {
      const bool intersection = clipSettings.combine == ClipCombine::Intersection;
      std::vector<glm::dvec3> all;
      bool bounded = true;
      for (const ClipObject& o : clipSettings.objects) {
        glm::dvec3 corners[8];
        if (!ray::analyticShapeBounds(o, corners)) {
          bounded = false;
          continue;
        }
        if (!intersection) {
          all.insert(all.end(), corners, corners + 8);
          continue;
        }
        if (!narrowTo(std::vector<glm::dvec3>(corners, corners + 8))) return true;
      }
      if (!intersection && bounded && !all.empty() && !narrowTo(all)) return true;
    }
    // A voxel probe keeps only what lies inside the clip volume's inside bounds (clipInsideBounds,
    // clip texture coordinates: its sides unbounded where the inside voxels reach the clip grid's
    // edge), within the volume's box: the corners of that box in clip texture space, clamped to the
    // volume's, back in world. Not when the counting diagnostics read the clip texture outside
    // the bounds (INCISE_NO_CLIP_BOUNDS with INCISE_COUNT_STEPS: those pixels count their reads).
    if ((frame.key.has(Feature::ClipVoxelBinary) || frame.key.has(Feature::ClipVoxelDistance)) &&
        clipSettings.mode == ClipMode::Probe && !frame.key.has(Feature::ClipFade) && frame.clip.gl.volume &&
        !(diagnostics.find("INCISE_NO_CLIP_BOUNDS") != std::string::npos &&
          diagnostics.find("INCISE_COUNT_STEPS") != std::string::npos)) {
      const ClipVolume& v = *frame.clip.gl.volume;
      const bool binary = frame.key.has(Feature::ClipVoxelBinary);
      if (voxelBoundsId != frame.clip.gl.id || voxelBoundsBinary != binary) {
        ray::clipInsideBounds(v, binary, voxelBoundsLo, voxelBoundsHi);
        voxelBoundsId = frame.clip.gl.id;
        voxelBoundsBinary = binary;
      }
      const glm::dmat4 w2t = v.worldToTexture(), t2w = glm::inverse(w2t);
      glm::dvec3 lo(1e300), hi(-1e300);  // the volume's box in clip texture coordinates
      for (int c = 0; c < 8; ++c) {
        const glm::dvec3 cell((c & 1) ? grid.dims.x : 0, (c & 2) ? grid.dims.y : 0, (c & 4) ? grid.dims.z : 0);
        const glm::dvec3 t(w2t * glm::dvec4(grid.toWorld(cell - 0.5), 1.0));
        lo = glm::min(lo, t);
        hi = glm::max(hi, t);
      }
      lo = glm::max(lo, glm::dvec3(voxelBoundsLo));
      hi = glm::min(hi, glm::dvec3(voxelBoundsHi));
      if (!(lo.x <= hi.x && lo.y <= hi.y && lo.z <= hi.z)) {  // no inside within the volume
        box[2] = box[3] = 0;
        return true;
      }
      std::vector<glm::dvec3> corners;
      for (int c = 0; c < 8; ++c)
        corners.push_back(
            glm::dvec3(t2w * glm::dvec4((c & 1) ? hi.x : lo.x, (c & 2) ? hi.y : lo.y, (c & 4) ? hi.z : lo.z, 1.0)));
      if (!narrowTo(corners)) return true;
    }
    // A ray-depth probe keeps only what lies inside its meshes: a pixel off their projection has
    // no depth layer, so no visible interval. The corners of each mesh's bounding box, posed.
    if (frame.key.has(Feature::ClipDepth) && frame.scene.clip.mode == ClipMode::Probe &&
        !frame.key.has(Feature::ClipFade)) {
      const GlClipGeometry& geo = frame.clip.gl;
      if (probeBoundsId != geo.id || probeBounds.size() != geo.meshes.size()) {
        probeBounds.clear();
        for (const TriangleMesh& m : geo.meshes) {
          glm::dvec3 lo(1e300), hi(-1e300);
          for (const glm::dvec3& v : m.vertices) {
            lo = glm::min(lo, v);
            hi = glm::max(hi, v);
          }
          probeBounds.push_back({lo, hi});
        }
        probeBoundsId = geo.id;
      }
      std::vector<glm::dvec3> corners;
      for (size_t i = 0; i < probeBounds.size() && i < geo.poses.size(); ++i) {
        const auto& [lo, hi] = probeBounds[i];
        if (!(lo.x <= hi.x)) continue;  // no vertices
        for (int c = 0; c < 8; ++c)
          corners.push_back(glm::dvec3(
              geo.poses[i] * glm::dvec4((c & 1) ? hi.x : lo.x, (c & 2) ? hi.y : lo.y, (c & 4) ? hi.z : lo.z, 1.0)));
      }
      if (!narrowTo(corners)) return true;
    }
    return true;
  }

  // The bricks front to back (BrickLayout::visibilityOrder), one draw each over its footprint
  // in `scissor`, with the brick's textures where the one texture would be
  // (shaders/ray/bricks.glsl); colour and transmittance carry between the draws in brickAccum,
  // set by a start draw and composited by a finish draw over `scissor`.
  void drawBricks(const gl::Program& prog, const ray::Frame& frame, const int scissor[4], bool warm) {
    const auto& g = gl::fn();
    const BrickLayout& layout = textures.bricks();
    if (!brickAccum || brickAccumW != target.width || brickAccumH != target.height) {
      brickAccum = gl::Texture::create();
      g.glBindTexture(GL_TEXTURE_2D, brickAccum.id());
      g.glTexStorage2D(GL_TEXTURE_2D, 1, GL_RGBA32F, target.width, target.height);
      g.glBindTexture(GL_TEXTURE_2D, 0);
      brickAccumW = target.width;
      brickAccumH = target.height;
    }
    g.glBindImageTexture(IMAGE_BRICK_ACCUM, brickAccum.id(), 0, GL_FALSE, 0, GL_READ_WRITE, GL_RGBA32F);
    // The program declares the interval images where it keeps the rays' intervals between the
    // draws (voxel clipping built with INCISE_BRICK_KEEP_INTERVALS, an experiment).
    const bool keepIntervals = prog.uniform("uBrickIntervalFlags") >= 0;
    if (keepIntervals) {
      const int layers = (maxIntervals(frame.key) + 1) / 2;
      if (!brickIntervals || brickIntervalsW != target.width || brickIntervalsH != target.height ||
          brickIntervalLayers != layers) {
        brickIntervals = gl::Texture::create();
        g.glBindTexture(GL_TEXTURE_2D_ARRAY, brickIntervals.id());
        g.glTexStorage3D(GL_TEXTURE_2D_ARRAY, 1, GL_RGBA32F, target.width, target.height, layers);
        g.glBindTexture(GL_TEXTURE_2D_ARRAY, 0);
        brickIntervalFlags = gl::Texture::create();
        g.glBindTexture(GL_TEXTURE_2D, brickIntervalFlags.id());
        g.glTexStorage2D(GL_TEXTURE_2D, 1, GL_R32UI, target.width, target.height);
        g.glBindTexture(GL_TEXTURE_2D, 0);
        brickIntervalsW = target.width;
        brickIntervalsH = target.height;
        brickIntervalLayers = layers;
        gl::checkGlError("allocating the bricks' interval images (" + std::to_string(layers) + " layers)");
      }
      g.glBindImageTexture(IMAGE_BRICK_INTERVALS, brickIntervals.id(), 0, GL_TRUE, 0, GL_READ_WRITE, GL_RGBA32F);
      g.glBindImageTexture(IMAGE_BRICK_INTERVAL_FLAGS, brickIntervalFlags.id(), 0, GL_FALSE, 0, GL_READ_WRITE,
                           GL_R32UI);
    }
    const Grid& grid = frame.data.grid;
    const glm::dvec3 dims(grid.dims);
    const Camera::Frame cam = frame.scene.camera.frame();
    const glm::dmat4 w2i = grid.worldToIndex();
    const glm::dvec3 eyeCell = glm::dvec3(w2i * glm::dvec4(cam.eye, 1.0)) + 0.5;
    const glm::dvec3 dirCell = glm::dmat3(w2i) * cam.forward;
    const std::vector<int> order =
        layout.visibilityOrder(eyeCell, dirCell, frame.scene.camera.projection == Projection::Orthographic);
    g.glUniform3i(prog.uniform("uBrickCount"), layout.count.x, layout.count.y, layout.count.z);
    g.glUniform3f(prog.uniform("uBrickCells"), float(dims.x / layout.core.x), float(dims.y / layout.core.y),
                  float(dims.z / layout.core.z));
    const bool labels = frame.key.has(Feature::Tagging), gradients = frame.key.has(Feature::GradientTexture);
    const GLint pass = prog.uniform("uBrickPass");
    g.glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);  // the brick draws write the image only
    g.glUniform1i(pass, 0);
    g.glDrawArrays(GL_TRIANGLES, 0, 3);
    g.glMemoryBarrier(GL_SHADER_IMAGE_ACCESS_BARRIER_BIT);
    g.glUniform1i(pass, 1);
    for (size_t n = 0; n < order.size(); ++n) {
      const size_t b = size_t(order[n]);
      const Brick& br = layout.bricks[b];
      int box[4];
      if (!brickFootprint(frame.scene, grid, br, scissor, box)) {  // no pixel of it in the tile
        if (!warm) continue;
        std::copy(scissor, scissor + 4, box);
      }
      g.glScissor(box[0], box[1], box[2], box[3]);
      bindTexture(unit::Volume, GL_TEXTURE_3D, textures.brickVolume(b));
      if (labels) bindTexture(unit::Labels, GL_TEXTURE_3D, textures.brickLabels(b));
      if (gradients) bindTexture(unit::Gradient, GL_TEXTURE_3D, textures.brickGradients(b));
      const glm::dvec3 size(br.size), origin(br.origin);
      glm::dvec3 lo = glm::dvec3(br.coreLo) / dims, hi = glm::dvec3(br.coreHi) / dims;
      for (int k = 0; k < 3; ++k) {  // the outer faces are open: a sample rounded past them is still owned
        if (br.index[k] == 0) lo[k] = -1.0e30;
        if (br.index[k] == layout.count[k] - 1) hi[k] = 1.0e30;
      }
      g.glUniform3i(prog.uniform("uBrickIndex"), br.index.x, br.index.y, br.index.z);
      g.glUniform3f(prog.uniform("uBrickScale"), float(dims.x / size.x), float(dims.y / size.y),
                    float(dims.z / size.z));
      g.glUniform3f(prog.uniform("uBrickOffset"), float(-origin.x / size.x), float(-origin.y / size.y),
                    float(-origin.z / size.z));
      g.glUniform3f(prog.uniform("uBrickTexel"), float(1.0 / size.x), float(1.0 / size.y), float(1.0 / size.z));
      g.glUniform3f(prog.uniform("uBrickLo"), float(lo.x), float(lo.y), float(lo.z));
      g.glUniform3f(prog.uniform("uBrickHi"), float(hi.x), float(hi.y), float(hi.z));
      g.glDrawArrays(GL_TRIANGLES, 0, 3);
      g.glMemoryBarrier(GL_SHADER_IMAGE_ACCESS_BARRIER_BIT);
    }
    g.glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    g.glScissor(scissor[0], scissor[1], scissor[2], scissor[3]);
    g.glUniform1i(pass, 2);
    g.glDrawArrays(GL_TRIANGLES, 0, 3);
    g.glBindImageTexture(IMAGE_BRICK_ACCUM, 0, 0, GL_FALSE, 0, GL_READ_WRITE, GL_RGBA32F);
    if (keepIntervals) {
      g.glBindImageTexture(IMAGE_BRICK_INTERVALS, 0, 0, GL_TRUE, 0, GL_READ_WRITE, GL_RGBA32F);
      g.glBindImageTexture(IMAGE_BRICK_INTERVAL_FLAGS, 0, 0, GL_FALSE, 0, GL_READ_WRITE, GL_R32UI);
    }
  }
};

RayRenderer::RayRenderer() : impl_(std::make_unique<Impl>()) {}
RayRenderer::~RayRenderer() = default;

bool RayRenderer::rendersTechnique(ClipTechnique t) {
  if (t == ClipTechnique::None) return true;
  for (const auto& r : ray::rayTechniques())
    if (r.clips && r.technique == t) return true;
  return false;
}

VariantKey RayRenderer::variantFor(const Scene& scene, const VolumeData* data) {
  VariantKey k = variantKeyFor(scene);
  if (data && !data->labels) k = k.without(Feature::Tagging).without(Feature::SmoothSegments);
  if (data && data->distanceLabels.empty()) k = k.without(Feature::SmoothSegments);
  // A binary mask has no distance to fade over: a hard clip, as in the slice renderer.
  if (k.has(Feature::ClipVoxelBinary)) k = k.without(Feature::ClipFade);
  return k;
}

RayRenderer::Sources RayRenderer::sources(VariantKey key, bool fastPaths, bool bricks) {
  const gl::ProgramSources p = gl::composeProgram(programDesc(key, fastPaths, bricks));
  return {p.vertex.text, p.fragment.text};
}

std::vector<VariantKey> RayRenderer::supportedVariants() {
  // Generated from the registry: the base, every technique with what it needs, and every
  // clip technique paired with every other technique that can meet it in one scene
  // (conflicting pairs, e.g. two clip techniques, are skipped).
  const auto& all = ray::rayTechniques();
  auto complete = [&all](uint32_t bits) {
    for (int round = 0; round < 4; ++round)
      for (const auto& t : all)
        if (bits & uint32_t(t.bit)) {
          bits |= t.needs;
          if (t.needsAny && !(bits & t.needsAny)) bits |= t.needsAny & (~t.needsAny + 1);  // its lowest bit
        }
    return VariantKey{bits};
  };
  std::set<VariantKey> keys{VariantKey{}};
  for (size_t a = 0; a < all.size(); ++a)
    for (size_t b = a; b < all.size(); ++b) {
      if (a != b && !all[a].clips && !all[b].clips) continue;
      const VariantKey k = complete(uint32_t(all[a].bit) | uint32_t(all[b].bit));
      try {
        ray::activeTechniques(k);
      } catch (const std::invalid_argument&) {
        continue;  // two clip techniques, two clip surface models: no scene asks for both
      }
      bool allActive = true;
      for (const auto& t : all)
        if (k.has(t.bit) && !t.activeIn(k)) allActive = false;
      if (allActive) keys.insert(k);
    }
  return {keys.begin(), keys.end()};
}

int RayRenderer::cachedPrograms() const { return int(impl_->programs.size()); }
long RayRenderer::castPixels() const { return impl_->castPixels; }

void RayRenderer::setEmptySpaceSkipping(bool on) { impl_->skipEmpty = on; }
void RayRenderer::setFastPaths(bool on) { impl_->fastPaths = on; }
void RayRenderer::setDiagnosticDefines(const std::string& defines) {
  impl_->diagnostics = defines;
  impl_->programs.clear();
  impl_->warmed.clear();
}
void RayRenderer::setNativeTextures(bool on) { impl_->compact = on ? 1 : 0; }
void RayRenderer::setMax3DTextureSize(int n) { impl_->textures.setMaxTextureSize(n); }
int RayRenderer::max3DTextureSize() const { return impl_->textures.maxTextureSize(); }
int RayRenderer::brickCount() const { return int(impl_->textures.bricks().bricks.size()); }

ImageRGBA RayRenderer::render(const Scene& scene, const VolumeData& data, RenderReport* report) {
  const ClipResources clip = scene.clip.enabled() ? resolveClipResources(scene, data) : ClipResources{};
  return render(scene, data, clip, report);
}

ImageRGBA RayRenderer::render(const Scene& scene, const VolumeData& data, const ClipResources& clip,
                              RenderReport* report) {
  beginFrame(scene, data, clip);
  ImageRGBA img = castTile(0, 0, scene.render.width, scene.render.height);
  endFrame(report);
  return img;
}

bool RayRenderer::frameInProgress() const { return impl_->pending.has_value(); }

void RayRenderer::beginFrame(const Scene& scene, const VolumeData& data, const ClipResources& clip) {
  Impl& im = *impl_;
  im.pending.reset();
  const auto setupStart = Clock::now();
  checkSupported(scene, data, clip, im.textures.maxTextureSize());
  const VariantKey key = variantFor(scene, &data);
  im.checkTextureBytes(scene, data, key);
  const auto& g = gl::fn();
  const bool bricks = im.bricked(data, key);
  const gl::Program& prog = im.program(key, bricks);
  const std::vector<ray::RayPart*> parts = im.setUp(scene, data, key);
  const int w = scene.render.width, h = scene.render.height;
  if (!im.target.fbo || im.target.width != w || im.target.height != h) im.target = gl::makeColorTarget(w, h);
  const ray::Frame frame{scene, data, clip, key, prog, w, h, im.textures, im.fastPaths};
  gl::checkGlError("ray caster setup (variant " + key.name() + ")");
  if (im.warmed.insert({key, im.fastPaths, bricks}).second) {
    // Drivers (llvmpipe) compile a program's machine code at its first draw, which can
    // take seconds: a one-pixel draw moves that into the setup time.
    for (ray::RayPart* p : parts) p->prepare(frame);
    const int onePixel[4] = {0, 0, 1, 1};
    im.draw(prog, parts, frame, onePixel, true);
    g.glFinish();
  }
  Impl::Pending pend;
  pend.setupMs = msSince(setupStart);
  im.castPixels = 0;

  g.glFinish();  // GL_TIME_ELAPSED reads far too low on llvmpipe: time with the CPU clock
  const auto frameStart = Clock::now();
  for (ray::RayPart* p : parts) p->prepare(frame);  // depth layers are peeled every frame: part of it
  const GLuint zero = 0;
  g.glBindBuffer(GL_ATOMIC_COUNTER_BUFFER, im.overflowCounter.id());
  g.glBufferData(GL_ATOMIC_COUNTER_BUFFER, sizeof(GLuint), &zero, GL_DYNAMIC_READ);
  g.glBindBuffer(GL_ATOMIC_COUNTER_BUFFER, 0);
  // No glFinish here (each one waits for the driver's threads): the first tile's glFinish
  // waits for the peel too, and its time counts there.
  pend.frameMs = msSince(frameStart);
  pend.scene = scene;
  pend.data = &data;
  pend.clip = &clip;
  pend.key = key;
  pend.program = &prog;
  pend.parts = parts;
  im.pending = std::move(pend);
}

ImageRGBA RayRenderer::castTile(int x, int y, int width, int height) {
  Impl& im = *impl_;
  if (!im.pending) throw std::logic_error("RayRenderer::castTile: no frame begun (beginFrame)");
  Impl::Pending& pend = *im.pending;
  const int w = pend.scene.render.width, h = pend.scene.render.height;
  const int x0 = std::clamp(x, 0, w), y0 = std::clamp(y, 0, h);
  const int x1 = std::clamp(x + std::max(0, width), x0, w), y1 = std::clamp(y + std::max(0, height), y0, h);
  ImageRGBA img;
  img.width = x1 - x0;
  img.height = y1 - y0;
  if (img.width == 0 || img.height == 0) return img;
  const auto& g = gl::fn();
  // Whatever the caller drew on this context between tiles (the viewer's window) may have
  // rebound the uniform block: upload it again (the parts bind theirs in draw).
  uploadBlock(im.rayUbo, block::RayParams, rayParams(pend.scene, *pend.data, im.textures, im.skipEmpty));
  const ray::Frame frame{pend.scene, *pend.data, *pend.clip, pend.key, *pend.program, w, h, im.textures, im.fastPaths};
  const auto start = Clock::now();
  g.glBindBufferBase(GL_ATOMIC_COUNTER_BUFFER, block::RayIntervalOverflow, im.overflowCounter.id());
  const int scissor[4] = {x0, h - y1, img.width, img.height};  // GL rows are bottom-up
  im.draw(*pend.program, pend.parts, frame, scissor);
  g.glFinish();
  pend.frameMs += msSince(start);
  gl::checkGlError("ray casting " + std::to_string(img.width) + "x" + std::to_string(img.height) + " of " +
                   std::to_string(w) + "x" + std::to_string(h) + " (variant " + pend.key.name() + ")");
  std::vector<float> rows(size_t(img.width) * img.height * 4);
  GLint prevRead = 0;
  g.glGetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &prevRead);
  g.glBindFramebuffer(GL_READ_FRAMEBUFFER, im.target.fbo.id());
  g.glReadBuffer(GL_COLOR_ATTACHMENT0);
  g.glPixelStorei(GL_PACK_ALIGNMENT, 4);
  g.glReadPixels(x0, h - y1, img.width, img.height, GL_RGBA, GL_FLOAT, rows.data());
  g.glBindFramebuffer(GL_READ_FRAMEBUFFER, GLuint(prevRead));
  gl::checkGlError("reading back a " + std::to_string(img.width) + "x" + std::to_string(img.height) + " tile");
  img.rgba.resize(rows.size());
  const size_t rowFloats = size_t(img.width) * 4;
  for (int r = 0; r < img.height; ++r)  // GL row 0 is the bottom
    std::memcpy(&img.rgba[size_t(r) * rowFloats], &rows[size_t(img.height - 1 - r) * rowFloats],
                rowFloats * sizeof(float));
  for (size_t i = 0; i < img.rgba.size(); ++i)
    if (i % 4 != 3 && !std::isfinite(img.rgba[i])) ++pend.nonFinite;
  return img;
}

void RayRenderer::endFrame(RenderReport* report) {
  Impl& im = *impl_;
  if (!im.pending) throw std::logic_error("RayRenderer::endFrame: no frame begun (beginFrame)");
  const Impl::Pending pend = std::move(*im.pending);
  im.pending.reset();
  const auto& g = gl::fn();
  GLuint overflow = 0;
  g.glBindBuffer(GL_ATOMIC_COUNTER_BUFFER, im.overflowCounter.id());
  g.glGetBufferSubData(GL_ATOMIC_COUNTER_BUFFER, 0, sizeof(GLuint), &overflow);
  g.glBindBuffer(GL_ATOMIC_COUNTER_BUFFER, 0);
  if (!report) return;
  const Scene& scene = pend.scene;
  const VolumeData& data = *pend.data;
  const VariantKey key = pend.key;
  const int w = scene.render.width, h = scene.render.height;
  const ray::Frame frame{scene, data, *pend.clip, key, *pend.program, w, h, im.textures, im.fastPaths};
  report->backend = "gl-ray";
  report->device = reinterpret_cast<const char*>(g.glGetString(GL_RENDERER));
  report->technique = scene.clip.enabled() ? clipTechniqueName(scene.clip.technique) : "none";
  report->variant = key.name();
  report->setupMs = pend.setupMs;
  report->frameMs = pend.frameMs;
  report->nonFinitePixels = pend.nonFinite;
  report->textureBytes = im.textures.bytes();
  report->volumeFormat = im.textures.volumeFormat();
  report->intervalOverflowPixels = long(overflow);
  if (overflow > 0)
    report->warnings.push_back("clip: " + std::to_string(overflow) + " pixels have more visible clip intervals than " +
                               "the ray caster keeps (" + std::to_string(maxIntervals(key)) +
                               "); the intervals past it are not drawn there");
  for (ray::RayPart* p : pend.parts) p->report(frame, *report);
  if (!scene.segments.empty() && !data.labels)
    report->warnings.push_back("scene.segments: the volume has no label map, so volume tagging changes nothing");
  for (const std::string& warning : featureWarnings(scene, FeatureRenderer::Ray)) report->warnings.push_back(warning);
}

bool RayRenderer::prepared(const Scene& scene, const VolumeData& data) const {
  return impl_->warmed.count(
             {variantFor(scene, &data), impl_->fastPaths, impl_->bricked(data, variantFor(scene, &data))}) > 0;
}

int RayRenderer::prepare(const std::vector<Scene>& scenes, const VolumeData& data, const ClipResources& clip) {
  Impl& im = *impl_;
  im.pending.reset();
  const auto& g = gl::fn();
  int compiled = 0;
  for (const Scene& scene : scenes) {
    const VariantKey key = variantFor(scene, &data);
    const bool bricks = im.bricked(data, key);
    if (im.warmed.count({key, im.fastPaths, bricks})) continue;
    try {
      checkSupported(scene, data, clip, im.textures.maxTextureSize());
    } catch (const std::invalid_argument&) {
      // Not drawable with this clip geometry (another technique's, not resolved yet): its
      // program is still compiled and linked now; the driver's draw-time compile waits.
      try {
        ray::activeTechniques(key);
        if (!im.programs.count({key, im.fastPaths, bricks})) {
          im.program(key, bricks);
          ++compiled;
        }
      } catch (const std::invalid_argument&) {}
      continue;
    }
    const gl::Program& prog = im.program(key, bricks);
    const std::vector<ray::RayPart*> parts = im.setUp(scene, data, key);
    const int w = scene.render.width, h = scene.render.height;
    if (!im.target.fbo || im.target.width != w || im.target.height != h) im.target = gl::makeColorTarget(w, h);
    const ray::Frame frame{scene, data, clip, key, prog, w, h, im.textures, im.fastPaths};
    for (ray::RayPart* p : parts) p->prepare(frame);
    const int onePixel[4] = {0, 0, 1, 1};
    im.draw(prog, parts, frame, onePixel, true);
    g.glFinish();
    gl::checkGlError("preparing variant " + key.name());
    im.warmed.insert({key, im.fastPaths, bricks});
    ++compiled;
  }
  return compiled;
}

}  // namespace incise
