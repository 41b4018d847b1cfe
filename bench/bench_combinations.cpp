// Issue 11's 65-combination table, re-measured with both numbers: for each combination of
// {analytic, ray-depth, voxel-distance, voxel-binary} x {sphere (cut), segment (probe)} x
// {tagging off, on, on with smooth boundaries} x {no clip-surface model, impregnation,
// surface}, the RMSE (RGB, float images) of the GL ray caster against
//   - the CPU reference in same-representation mode (implementation error; bound 1e-3), and
//   - the CPU reference in exact mode at reference_step_mm = step_mm (representation error),
// on the scene: segmentation phantom 64^3, 80x80, step 1 mm, camera azimuth 30,
// elevation 20, distance 480, target 0, ct-soft-tissue, shading on; sphere {0,-40,20} r 45
// and segment {2,3}, both sdf_spacing_mm 2.5; tagging colours labels 2 and 3, ghosts 4.
// Prints a Markdown table (docs/feature-matrix.md). Usage: incise_bench_combinations [SIZE]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "render/clip/clip_resources.h"
#include "render/gl/context.h"
#include "render/ray/ray_renderer.h"
#include "render/reference/same_representation.h"
#include "segmentation/phantoms.h"

namespace {

double rmse(const incise::ImageRGBA& a, const incise::ImageRGBA& b) {
  double s = 0.0;
  const size_t n = size_t(a.width) * a.height;
  for (size_t p = 0; p < n; ++p)
    for (int c = 0; c < 3; ++c) {
      const double d = double(a.rgba[p * 4 + c]) - double(b.rgba[p * 4 + c]);
      s += d * d;
    }
  return std::sqrt(s / double(3 * n));
}

}  // namespace

int main(int argc, char** argv) {
  using namespace incise;
  const int size = argc > 1 ? std::atoi(argv[1]) : 64;
  auto ctx = gl::createContext(gl::Backend::OSMesa, 16, 16);
  Phantom ph = makePhantom("segmentation", size);
  VolumeData data = VolumeData::fromVolume(ph.volume, std::move(ph.labels));
  data.computeSegmentDistances({2, 3, 4});
  Scene base;
  base.tf = TransferFunction::preset("ct-soft-tissue");
  base.render.width = base.render.height = 80;
  base.render.stepMm = 1.0;
  base.render.referenceStepMm = 1.0;
  base.render.renderer = RendererChoice::Ray;
  base.camera.azimuthDeg = 30;
  base.camera.elevationDeg = 20;
  base.camera.distance = 480;
  base.camera.target = glm::dvec3(0.0);
  base.cameraSet = true;
  base.shading.enabled = true;
  RayRenderer gl;
  std::printf("| technique | clip object | tagging | clip surface | implementation RMSE | representation RMSE |\n");
  std::printf("|---|---|---|---|---|---|\n");
  int rows = 0, implOver = 0, reprOver = 0;
  const auto start = std::chrono::steady_clock::now();
  for (const char* tech : {"analytic", "ray-depth", "voxel-distance", "voxel-binary"})
    for (int object = 0; object < 2; ++object)
      for (int tagging = 0; tagging < 3; ++tagging)
        for (ClipSurfaceModel model :
             {ClipSurfaceModel::None, ClipSurfaceModel::Impregnation, ClipSurfaceModel::Surface}) {
          Scene s = base;
          s.clip.technique = enumFromName<ClipTechnique>(tech);
          ClipObject o;
          o.sdfSpacingMm = 2.5;
          if (object == 0) {
            o.shape = ClipShape::sphere({0, -40, 20}, 45);
            s.clip.mode = ClipMode::Cut;
          } else {
            o.labels = {2, 3};
            s.clip.mode = ClipMode::Probe;
          }
          s.clip.objects.push_back(o);
          if (tagging > 0) {
            SegmentStyle a, b, c;
            a.label = 2;
            a.colour = glm::dvec3(0.9, 0.3, 0.3);
            b.label = 3;
            b.colour = glm::dvec3(0.3, 0.5, 0.9);
            c.label = 4;
            c.visibility = SegmentVisibility::Ghosted;
            s.segments = {a, b, c};
            s.smoothSegmentBoundaries = tagging == 2;
          }
          s.shading.clipSurface = model;
          const std::string label = std::string("| ") + tech + " | " + (object ? "segment (probe)" : "sphere (cut)") +
                                    " | " +
                                    (tagging == 0   ? "off"
                                     : tagging == 1 ? "on"
                                                    : "on, smooth") +
                                    " | " + enumName(model) + " | ";
          try {
            const ClipResources res = resolveClipResources(s, data);
            const ImageRGBA g = gl.render(s, data, res, nullptr);
            const double impl = rmse(g, renderReference(s, data, res, ReferenceMode::SameRepresentation));
            const double repr = rmse(g, renderReference(s, data, res, ReferenceMode::Exact));
            std::printf("%s%.1e | %.1e |\n", label.c_str(), impl, repr);
            implOver += impl > 1e-3;
            reprOver += repr > 0.005;
            ++rows;
          } catch (const std::exception& e) {
            std::printf("%srefused: %s | - |\n", label.c_str(), e.what());
          }
          std::fflush(stdout);
        }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf(
      "\n%d combinations drawn: %d above the implementation bound 1e-3, %d with a representation error above "
      "0.005 (%.0f s)\n",
      rows, implOver, reprOver, s);
  return implOver == 0 ? 0 : 1;
}
