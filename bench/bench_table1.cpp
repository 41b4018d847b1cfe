// The paper's Table 1 rebuilt on real data, in one run: every clipping technique, both GL
// renderers, shading off and on with each clip-surface model, on the engine, the bonsai and
// the TotalSegmentator CT (segment clip: the liver), step one voxel, at each image size.
// Columns: ms per frame (median of --frames frames after one warm-up frame; RenderReport::
// frameMs, glFinish + CPU clock), fps, the ratio to "no clipping" of the same renderer and
// shading, the GPU memory of the row's 3D textures (a fresh renderer per row, so only what
// the row uploads) and the first frame (uploads, program builds, clip geometry).
// Prints Markdown; --tsv FILE also writes one line per (data set, row, size) for scripts
// (scripts/bench-vs-vtk.sh joins it with the VTK peer).
//
//   build/bench/incise_bench_table1 [--quick] [--data engine,bonsai,ct] [--sizes 512,1024]
//       [--frames 5] [--moving] (every timed frame a camera 1e-4 degree off the last: clip geometry re-peeled as in a
//       drag) [--rows SUBSTRING] [--context osmesa|egl] [--data-root ../shared/data]
//       [--save DIR] [--tsv FILE] [--ab] (rows also without the levers, frames alternating; slice rows too) [--ab-fast]
//       (ray rows also without the fast paths, RayRenderer::setFastPaths, frames alternating) [--no-levers] (ray caster
//       without native-type textures, empty-space skipping and the fast paths, slice renderer without its levers: the
//       before of docs/performance.md, in the same
//       build) [--slow-frame-ms 15000] (rows whose warm-up frame is slower: one timed frame) [--count-steps] (ray rows:
//       one more frame with RayRenderer::setDiagnosticDefines("#define INCISE_COUNT_STEPS"), whose pixels are each
//       ray's counts; prints samples, steps, lit samples and clip texture reads per pixel and splits each row's ratio
//       to its unclipped row into "more samples" x "more time per sample") [--defines A,B] (#define A 1 in the ray
//       caster's programs: experiments with the shaders) [--ab-defines A,B] (ray rows also drawn by a second renderer
//       whose programs add these #defines, frames alternating: a shader experiment against the build's own code in one
//       process) [--vs-ray] (every slice row also drawn by the ray caster on the same scene, frames alternating:
//       the column "/ ray caster, same scene"; the depth techniques' counterpart is ray-depth with the same clip
//       object, mode and shading, voxel clipping's the same voxel technique) [--ab-slice NAMES] (slice rows also drawn
//       with the levers but NAMES off, frames alternating: scissors, empty-space, one-sweep, reuse-clip, tiles,
//       clip-tiles, clip-rect, pairs-at-once, pair-tile-ranges, surface-in-sweep (SliceLevers), or session4 /
//       session6: the levers before session 5 / 7) [--ab-peel] (every row also drawn by a
//       second renderer of the same settings whose depth layers are peeled, DepthLayers::setSinglePass(false), frames
//       alternating: the depth layers in one draw against the peel; with --moving both rebuild them every frame)
//       [--ab-lean] (the same, but the second renderer's one draw keeps session 6's per-row statistics,
//       DepthLayers::setLeanDraw(false))
//       [--ab-native] (ray rows also drawn by a second renderer of the same settings but R32F textures,
//       setNativeTextures(false): what the product uploaded below 2^26 voxels before session 7, against the
//       native-type textures the rows use and the product's default for integer data, frames alternating)
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench/bench_common.h"
#include "bench/texture_memory.h"
#include "bench/table1_scenes.h"
#include "io/image_write.h"
#include "render/clip/clip_resources.h"
#include "render/common/depth_layers.h"
#include "render/gl/context.h"
#include "render/ray/ray_renderer.h"
#include "render/slice/slice_renderer.h"

namespace incise::bench {
namespace {

struct Options {
  std::vector<std::string> data = datasetNames();
  std::vector<int> sizes = {512, 1024};
  int frames = 5;
  std::string rows;  // comma-separated substrings of row ids to run (empty: all)
  std::string context = "osmesa";
  std::string dataRoot = INCISE_SHARED_DATA;
  std::string tsv;
  std::string save;  // folder: the last frame of each row and size as PNG
  double slowFrameMs = 15000.0;
  bool levers = true;       // false: the ray caster without native textures, empty-space skipping and fast paths
  bool ab = false;          // ray rows also without the levers (or only without the fast paths), frames alternating
  bool abFast = false;      // --ab-fast: the second renderer differs only in the fast paths
  bool countSteps = false;  // --count-steps
  bool moving = false;      // --moving: every timed frame's camera differs (clip geometry re-peeled, as in a drag)
  std::string defines;      // --defines "A,B": #define A 1 ... in the ray caster's programs (experiments)
  std::string abDefines;    // --ab-defines "A,B": the second renderer is the first plus these #defines
  bool vsRay = false;       // --vs-ray: slice rows also drawn by the ray caster, same scene, frames alternating
  std::string abSlice;      // --ab-slice NAMES: the second slice renderer has these levers off
  bool abPeel = false;      // --ab-peel: the second renderer is the first with its depth layers peeled
  bool abLean = false;      // --ab-lean: ... with its depth layers' draw keeping per-row statistics (session 6)
  bool abNative = false;    // --ab-native: the second renderer is the first with R32F textures
};

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(a + ": expected a value");
      return argv[++i];
    };
    if (a == "--quick") {
      o.sizes = {256};
      o.frames = 2;
    } else if (a == "--data") {
      o.data = split(value());
    } else if (a == "--sizes") {
      o.sizes.clear();
      for (const auto& s : split(value())) o.sizes.push_back(std::stoi(s));
    } else if (a == "--frames") {
      o.frames = std::stoi(value());
    } else if (a == "--rows") {
      o.rows = value();
    } else if (a == "--context") {
      o.context = value();
    } else if (a == "--data-root") {
      o.dataRoot = value();
    } else if (a == "--slow-frame-ms") {
      o.slowFrameMs = std::stod(value());
    } else if (a == "--ab") {
      o.ab = true;
    } else if (a == "--defines" && i + 1 < argc) {
      for (const auto& name : split(argv[++i])) o.defines += "#define " + name + " 1\n";
    } else if (a == "--ab-defines" && i + 1 < argc) {
      for (const auto& name : split(argv[++i])) o.abDefines += "#define " + name + " 1\n";
      o.ab = true;
    } else if (a == "--ab-slice") {
      o.abSlice = value();
      o.ab = true;
    } else if (a == "--vs-ray") {
      o.vsRay = true;
    } else if (a == "--count-steps") {
      o.countSteps = true;
    } else if (a == "--moving") {
      o.moving = true;
    } else if (a == "--ab-peel") {
      o.ab = o.abPeel = true;
    } else if (a == "--ab-lean") {
      o.ab = o.abPeel = o.abLean = true;
    } else if (a == "--ab-native") {
      o.ab = o.abNative = true;
    } else if (a == "--ab-fast") {
      o.ab = o.abFast = true;
    } else if (a == "--no-levers") {
      o.levers = false;
    } else if (a == "--save") {
      o.save = value();
    } else if (a == "--tsv") {
      o.tsv = value();
    } else {
      throw std::invalid_argument("unknown option '" + a + "' (see the header of bench/bench_table1.cpp)");
    }
  }
  if (o.frames < 1) throw std::invalid_argument("--frames: expected >= 1");
  return o;
}

struct Cell {
  double ms = 0.0;
  long nonFinite = 0;
  int frames = 0;
  double msOff = 0.0;  // --ab: the same row without the levers
  double msRay = 0.0;  // --vs-ray: the ray caster on the same scene
  // --count-steps: per pixel, over the whole image (INCISE_COUNT_STEPS in shaders/ray/raycast.frag).
  double samples = 0.0, steps = 0.0, lit = 0.0, clipReads = 0.0;
};
struct Result {
  Row row;
  std::map<int, Cell> bySize;
  std::string refused;
  TextureMemory memory;
  double firstFrameMs = 0.0;  // clip resolve + setup of the first frame at the first size
  std::string variant;
  int layers = 0;
};

std::string clipKey(const Row& r) {
  if (r.object == RowObject::None) return "none";
  const bool voxel = isVoxelTechnique(r.technique), depth = isDepthTechnique(r.technique);
  return std::to_string(int(r.object)) + (voxel ? "v" : depth ? "d" : "a") + std::to_string(int(r.mode));
}

// --ab-slice: every slice lever but `names`.
SliceLevers sliceLeversWithout(const std::string& names) {
  SliceLevers l;
  for (const auto& n : split(names)) {
    bool SliceLevers::*f = n == "scissors"           ? &SliceLevers::scissors
                           : n == "empty-space"      ? &SliceLevers::emptySpace
                           : n == "one-sweep"        ? &SliceLevers::oneSweep
                           : n == "reuse-clip"       ? &SliceLevers::reuseClipData
                           : n == "tiles"            ? &SliceLevers::tiles
                           : n == "clip-tiles"       ? &SliceLevers::clipTiles
                           : n == "clip-rect"        ? &SliceLevers::clipRect
                           : n == "pairs-at-once"    ? &SliceLevers::pairsAtOnce
                           : n == "pair-tile-ranges" ? &SliceLevers::pairTileRanges
                           : n == "surface-in-sweep" ? &SliceLevers::surfaceInSweep
                                                     : nullptr;
    if (n == "session4")
      l = SliceLevers::session4();
    else if (n == "session6")
      l = SliceLevers::session6();
    else if (!f)
      throw std::invalid_argument("--ab-slice: unknown lever '" + n +
                                  "' (scissors, empty-space, one-sweep, reuse-clip, tiles, clip-tiles, clip-rect, "
                                  "pairs-at-once, pair-tile-ranges, surface-in-sweep, session4, session6)");
    else
      l.*f = false;
  }
  return l;
}

// --vs-ray: the ray-caster row of a slice row's scene (the paper's depth techniques: ray-depth
// with the same clip object, mode and shading; voxel clipping: the same technique).
Row rayPeerOf(const Row& row) {
  Row r = row;
  r.renderer = RowRenderer::Ray;
  if (row.object != RowObject::None && isDepthTechnique(row.technique)) r.technique = ClipTechnique::RayDepth;
  return r;
}

std::vector<Result> runDataset(const Dataset& d, const Options& o, gl::GlContext& ctx) {
  std::vector<Result> results;
  std::map<std::string, ClipResources> clips;
  for (const Row& row : table1Rows()) {
    bool wanted = o.rows.empty();
    for (const auto& part : split(o.rows)) wanted = wanted || row.id.find(part) != std::string::npos;
    if (!wanted) continue;
    Result res{row, {}, {}, {}, 0.0, {}, 0};
    try {
      const auto t0 = std::chrono::steady_clock::now();
      const Scene first = sceneFor(d, row, o.sizes.front());
      auto it = clips.find(clipKey(row));
      if (it == clips.end()) it = clips.emplace(clipKey(row), resolveClipResources(first, d.data)).first;
      const ClipResources& clip = it->second;
      std::unique_ptr<RayRenderer> ray;
      std::unique_ptr<SliceRenderer> slice;
      if (row.renderer == RowRenderer::Ray) {
        ray = std::make_unique<RayRenderer>();
        ray->setEmptySpaceSkipping(o.levers);
        ray->setNativeTextures(o.levers);  // the default for integer data (all three data sets); off: R32F
        ray->setFastPaths(o.levers);
        ray->setDiagnosticDefines(o.defines);
      }
      std::unique_ptr<RayRenderer> rayOff;
      std::unique_ptr<SliceRenderer> sliceOff;
      if (o.abNative && ray) {
        rayOff = std::make_unique<RayRenderer>();  // the same renderer with the textures of small volumes
        rayOff->setEmptySpaceSkipping(o.levers);
        rayOff->setNativeTextures(false);
        rayOff->setFastPaths(o.levers);
        rayOff->setDiagnosticDefines(o.defines);
      } else if (o.abPeel && ray) {
        rayOff = std::make_unique<RayRenderer>();  // the same renderer; drawOff peels its layers
        rayOff->setEmptySpaceSkipping(o.levers);
        rayOff->setNativeTextures(o.levers);
        rayOff->setFastPaths(o.levers);
        rayOff->setDiagnosticDefines(o.defines);
      } else if (o.ab && ray && !o.abDefines.empty()) {
        rayOff = std::make_unique<RayRenderer>();  // the same renderer, its programs with the extra #defines
        rayOff->setEmptySpaceSkipping(o.levers);
        rayOff->setNativeTextures(o.levers);
        rayOff->setFastPaths(o.levers);
        rayOff->setDiagnosticDefines(o.defines + o.abDefines);
      } else if (o.ab && ray && o.abSlice.empty()) {  // --ab-slice: only the slice rows get a second renderer
        rayOff = std::make_unique<RayRenderer>();
        rayOff->setEmptySpaceSkipping(o.abFast);
        rayOff->setNativeTextures(o.abFast);
        rayOff->setFastPaths(false);
      } else if (!ray) {
        slice = std::make_unique<SliceRenderer>();
        slice->setLevers(o.levers);
        if (o.ab) {
          sliceOff = std::make_unique<SliceRenderer>();
          if (o.abPeel || o.abNative)
            sliceOff->setLevers(o.levers);
          else if (o.abSlice.empty())
            sliceOff->setLevers(false);
          else
            sliceOff->setLevers(sliceLeversWithout(o.abSlice));
        }
      }
      std::unique_ptr<RayRenderer> rayPeer;  // --vs-ray
      if (o.vsRay && slice) rayPeer = std::make_unique<RayRenderer>();
      bool firstFrame = true;
      for (int size : o.sizes) {
        Scene s = sceneFor(d, row, size);
        Scene peerScene = sceneFor(d, rayPeerOf(row), size);
        const double azimuth = s.camera.azimuthDeg;
        ImageRGBA last;
        auto draw = [&](RenderReport& rep) {
          if (ray)
            last = ray->render(s, d.data, clip, &rep);
          else
            last = slice->render(s, d.data, clip.gl, &rep);
        };
        RenderReport warm;
        draw(warm);
        if (firstFrame) {
          res.firstFrameMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
          res.variant = warm.variant;
          firstFrame = false;
        }
        std::vector<double> ms, msOff;
        Cell cell;
        auto drawOff = [&](RenderReport& rep) {
          if (o.abPeel && !o.abLean) DepthLayers::setSinglePass(false);
          if (o.abLean) DepthLayers::setLeanDraw(false);
          if (rayOff) rayOff->render(s, d.data, clip, &rep);
          if (sliceOff) sliceOff->render(s, d.data, clip.gl, &rep);
          DepthLayers::setSinglePass(true);
          DepthLayers::setLeanDraw(true);
        };
        if (rayOff || sliceOff) {
          RenderReport w2;
          drawOff(w2);
        }
        std::vector<double> msRay;
        RenderReport wr;
        if (rayPeer) rayPeer->render(peerScene, d.data, clip, &wr);
        const int frames = warm.frameMs > o.slowFrameMs ? 1 : o.frames;
        cell.frames = frames;
        for (int f = 0; f < frames; ++f) {
          if (o.moving) {
            // A camera 1e-4 degree off the last frame's: the same image to the eye, but every
            // cache keyed on the camera (ray-depth's peel, multipass's layers and pairs) is
            // rebuilt, as in every frame of a drag.
            s.camera.azimuthDeg = peerScene.camera.azimuthDeg = azimuth + (f % 2 == 0 ? 1e-4 : -1e-4);
          }
          RenderReport rep;
          draw(rep);
          ms.push_back(rep.frameMs);
          if (rayOff || sliceOff) {
            RenderReport r2;
            drawOff(r2);
            msOff.push_back(r2.frameMs);
          }
          if (rayPeer) {
            RenderReport r3;
            rayPeer->render(peerScene, d.data, clip, &r3);
            msRay.push_back(r3.frameMs);
          }
          cell.nonFinite = std::max(cell.nonFinite, rep.nonFinitePixels);
          res.layers = rep.peelLayers;
        }
        cell.ms = median(ms);
        cell.msOff = median(msOff);
        cell.msRay = median(msRay);
        if (o.countSteps && ray) {
          // The same renderer settings, the counting variant: one frame, its pixels the counts.
          RayRenderer counter;
          counter.setEmptySpaceSkipping(o.levers);
          counter.setNativeTextures(o.levers);
          counter.setFastPaths(o.levers);
          counter.setDiagnosticDefines(o.defines + "#define INCISE_COUNT_STEPS 1\n");
          const ImageRGBA counts = counter.render(s, d.data, clip, nullptr);
          double sum[4] = {0, 0, 0, 0};
          for (size_t p = 0; p * 4 < counts.rgba.size(); ++p)
            for (int k = 0; k < 4; ++k) sum[k] += counts.rgba[p * 4 + size_t(k)];
          const double px = double(counts.width) * counts.height;
          cell.samples = sum[0] / px;
          cell.steps = sum[1] / px;
          cell.lit = sum[2] / px;
          cell.clipReads = sum[3] / px;
        }
        if (!o.save.empty()) writePng(o.save + "/" + d.name + "." + row.id + "." + std::to_string(size) + ".png", last);
        res.bySize[size] = cell;
      }
      rayOff.reset();  // only the row's own renderer counts
      sliceOff.reset();
      rayPeer.reset();
      res.memory = textureMemory(ctx);
    } catch (const std::exception& e) {
      res.refused = e.what();
    }
    std::cerr << "  " << d.name << " " << row.id << ": "
              << (res.refused.empty() ? fmt(res.bySize.begin()->second.ms) + " ms" : "refused: " + res.refused) << "\n";
    results.push_back(std::move(res));
  }
  return results;
}

// The "no clipping" row of the same renderer and shading (clip-surface models compare with
// volume shading: they are volume shading plus the clip surface).
const Result* baselineOf(const std::vector<Result>& all, const Row& row) {
  const bool lit = row.shading != RowShading::Off;
  const RowShading want = !lit                                  ? RowShading::Off
                          : row.shading == RowShading::OnTheFly ? RowShading::OnTheFly
                                                                : RowShading::Volume;
  for (const auto& r : all)
    if (r.row.renderer == row.renderer && r.row.object == RowObject::None && r.row.shading == want && r.refused.empty())
      return &r;
  return nullptr;
}

void printTable(const Dataset& d, const std::vector<Result>& results, const Options& o, std::ostream& out) {
  const Grid& g = d.data.grid;
  out << "\n### " << d.name << ": " << g.dims.x << "x" << g.dims.y << "x" << g.dims.z << ", spacing "
      << fmt(g.spacing.x, 2) << " x " << fmt(g.spacing.y, 2) << " x " << fmt(g.spacing.z, 2) << " mm, step "
      << fmt(d.stepMm, 2) << " mm, TF " << d.tf.presetName << " (window " << fmt(d.tf.window) << ", level "
      << fmt(d.tf.level) << "), load " << fmt(d.loadMs, 0) << " ms\n\n";
  out << "| renderer | technique | clip | shading |";
  const char* offName = o.abNative             ? " R32F textures (--ab-native) ms | x none | speed-up |"
                        : o.abLean             ? " session-6 draw (--ab-lean) ms | x none | speed-up |"
                        : o.abPeel             ? " layers peeled (--ab-peel) ms | x none | speed-up |"
                        : !o.abSlice.empty()   ? " with --ab-slice off ms | x none | speed-up |"
                        : !o.abDefines.empty() ? " with --ab-defines ms | x none | speed-up |"
                        : o.abFast             ? " no fast paths ms | x none | speed-up |"
                                               : " no levers ms | x none | speed-up |";
  const char* rayName = " ray caster ms | / ray caster, same scene |";
  for (int s : o.sizes)
    out << " " << s << "^2 ms | fps | x none |" << (o.ab ? offName : "") << (o.vsRay ? rayName : "");
  out << " GPU 3D textures | B/voxel | first frame ms |\n|---|---|---|---|";
  for (size_t i = 0; i < o.sizes.size(); ++i)
    out << "---:|---:|---:|" << (o.ab ? "---:|---:|---:|" : "") << (o.vsRay ? "---:|---:|" : "");
  out << "---:|---:|---:|\n";
  const double voxels = double(g.voxelCount());
  for (const auto& r : results) {
    const Row& row = r.row;
    std::string clip = rowObjectName(row.object, d);
    if (row.object != RowObject::None) clip += row.mode == ClipMode::Probe ? " probe" : " cut";
    out << "| " << (row.renderer == RowRenderer::Ray ? "ray" : "slice") << " | "
        << (row.object == RowObject::None ? "none" : clipTechniqueName(row.technique)) << " | " << clip << " | "
        << rowShadingName(row.shading) << " |";
    if (!r.refused.empty()) {
      std::string msg = r.refused;
      for (char& c : msg)
        if (c == '|') c = '/';
      out << " refused: " << msg;
      for (size_t i = 0; i < o.sizes.size() * ((o.ab ? 6 : 3) + (o.vsRay ? 2 : 0)) + 2; ++i) out << " |";
      out << "\n";
      continue;
    }
    const Result* base = baselineOf(results, row);
    for (int s : o.sizes) {
      const Cell& c = r.bySize.at(s);
      out << " " << fmt(c.ms) << (c.frames < o.frames ? " (1 frame)" : "")
          << (c.nonFinite ? " (" + std::to_string(c.nonFinite) + " non-finite px)" : "") << " | " << fmt(1000.0 / c.ms)
          << " | ";
      if (base && base->bySize.count(s)) out << fmt(c.ms / base->bySize.at(s).ms, 2) << "x";
      out << " |";
      if (o.ab) {
        std::string offRatio;
        if (base && base->bySize.count(s) && base->bySize.at(s).msOff > 0 && c.msOff > 0)
          offRatio = fmt(c.msOff / base->bySize.at(s).msOff, 2) + "x";
        out << " "
            << (c.msOff > 0 ? fmt(c.msOff) + " | " + offRatio + " | " + fmt(c.msOff / c.ms, 2) + "x" : " - | | -")
            << " |";
      }
      if (o.vsRay) out << " " << (c.msRay > 0 ? fmt(c.msRay) + " | " + fmt(c.ms / c.msRay, 2) + "x" : " - | -") << " |";
    }
    out << " " << fmt(double(r.memory.bytes3d) / (1024.0 * 1024.0)) << " MiB (" << r.memory.count3d << ") | "
        << fmt(double(r.memory.bytes3d) / voxels, 1) << " | " << fmt(r.firstFrameMs, 0) << " |\n";
  }
}

// --count-steps: what each ray row's ratio to its unclipped row is made of. x none = (samples
// over the unclipped row's) x (ms per sample over the unclipped row's): a cut that exposes the
// interior takes more samples than the plain frame that terminates early at the skin; a larger
// shader costs more per sample (and per pixel: a row that samples nothing still costs its
// per-pixel overhead, which shows as a high time per sample).
void printCounts(const Dataset& d, const std::vector<Result>& results, const Options& o, std::ostream& out) {
  out << "\n#### " << d.name << ": samples per pixel (--count-steps)\n\n";
  out << "| renderer | technique | clip | shading | size | ms | x none | samples / px | x none | ms per sample x none |"
         " steps / px | contributing / px | clip reads / px "
         "|\n|---|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const auto& r : results) {
    const Row& row = r.row;
    if (!r.refused.empty() || row.renderer != RowRenderer::Ray) continue;
    const Result* base = baselineOf(results, row);
    std::string clip = rowObjectName(row.object, d);
    if (row.object != RowObject::None) clip += row.mode == ClipMode::Probe ? " probe" : " cut";
    for (int s : o.sizes) {
      const Cell& c = r.bySize.at(s);
      out << "| ray | " << (row.object == RowObject::None ? "none" : clipTechniqueName(row.technique)) << " | " << clip
          << " | " << rowShadingName(row.shading) << " | " << s << "^2 | " << fmt(c.ms) << " | ";
      const Cell* b = base && base->bySize.count(s) ? &base->bySize.at(s) : nullptr;
      if (b) out << fmt(c.ms / b->ms, 2) << "x";
      out << " | " << fmt(c.samples, 1) << " | ";
      if (b && b->samples > 0) out << fmt(c.samples / b->samples, 2) << "x";
      out << " | ";
      if (b && b->samples > 0 && c.samples > 0) out << fmt((c.ms / c.samples) / (b->ms / b->samples), 2) << "x";
      out << " | " << fmt(c.steps, 1) << " | " << fmt(c.lit, 1) << " | " << fmt(c.clipReads, 1) << " |\n";
    }
  }
}

int run(int argc, char** argv) {
  const Options o = parse(argc, argv);
  auto ctx = gl::createContext(gl::backendFromName(o.context), 16, 16);
  std::ofstream tsv;
  if (!o.tsv.empty()) {
    tsv.open(o.tsv);
    if (!tsv) throw std::runtime_error(o.tsv + ": cannot open for writing");
    tsv << "dataset\trow\tsize\tms\n";
  }
  std::ostringstream md;
  md << "## Table 1 (incise_bench_table1)\n\nDevice: " << ctx->renderer() << " (" << ctx->version()
     << "). Frames: median of " << o.frames
     << " after one warm-up; ms from glFinish + CPU clock. x none: over the same renderer's unclipped row with "
     << "the same shading (clip-surface models: over volume shading). GPU 3D textures: level 0 of every 3D texture the "
     << "row's renderer holds (count), per data voxel.\n";
  for (const auto& name : o.data) {
    std::cerr << "loading " << name << "\n";
    const Dataset d = loadDataset(name, o.dataRoot);
    const auto results = runDataset(d, o, *ctx);
    printTable(d, results, o, md);
    if (o.countSteps) printCounts(d, results, o, md);
    if (tsv)
      for (const auto& r : results)
        if (r.refused.empty())
          for (const auto& [size, cell] : r.bySize)
            tsv << d.name << "\t" << r.row.id << "\t" << size << "\t" << cell.ms << "\n";
  }
  std::cout << md.str();
  return 0;
}

}  // namespace
}  // namespace incise::bench

int main(int argc, char** argv) {
  try {
    return incise::bench::run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "incise_bench_table1: " << e.what() << "\n";
    return 1;
  }
}
