#pragma once
// Shared by the GL tests: an OSMesa context per test process (gtest_discover_tests runs
// each test in its own process) and the phantom scenes the GL and CPU renderers compare on.
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

#include "render/gl/context.h"
#include "render/scene.h"
#include "render/volume_data.h"
#include "segmentation/phantoms.h"

namespace incise::test {

inline std::unique_ptr<gl::GlContext> makeTestContext(int w = 16, int h = 16) {
  return gl::createContext(gl::Backend::OSMesa, w, h);
}

inline VolumeData phantomData(const std::string& name, int size) {
  Phantom p = makePhantom(name, size);
  return VolumeData::fromVolume(p.volume, std::move(p.labels));
}

// A 3/4 view from above framing the whole volume (as defaultScene does), small image.
inline Scene phantomScene(const VolumeData& data, const std::string& tf, Projection projection, double stepMm,
                          int size = 96) {
  Scene s;
  s.tf = TransferFunction::preset(tf);
  s.render.width = size;
  s.render.height = size;
  s.render.stepMm = stepMm;
  s.render.background = glm::dvec3(0.08, 0.08, 0.1);
  s.camera = Camera::framing(data.grid.centre(), data.grid.diagonal(), 35.0, 25.0);
  s.camera.projection = projection;
  s.cameraSet = true;
  return s;
}

// The tests' second light: not a headlight, from above and to the side, tinted.
inline Light sideLight() {
  Light side;
  side.headlight = false;
  side.direction = glm::normalize(glm::dvec3(-0.3, 0.8, -0.5));
  side.colour = glm::dvec3(0.6, 0.5, 0.4);
  return side;
}

// A clip object: a sphere, or the segments of the label map with these labels.
inline ClipObject sphereObject(const glm::dvec3& c, double r) {
  ClipObject o;
  o.shape = ClipShape::sphere(c, r);
  return o;
}
inline ClipObject segmentObject(std::vector<int> labels) {
  ClipObject o;
  o.labels = std::move(labels);
  return o;
}

// A point on the camera's side of the volume's centre, `f` diagonals towards the eye.
inline glm::dvec3 towardsEye(const Scene& s, const VolumeData& d, double f) {
  return d.grid.centre() - f * d.grid.diagonal() * s.camera.frame().forward;
}

// One clip object of `shape`, clipped by technique `t` in `mode`.
inline void clipWith(Scene& s, ClipTechnique t, ClipMode mode, const ClipShape& shape) {
  s.clip.technique = t;
  s.clip.mode = mode;
  ClipObject o;
  o.shape = shape;
  s.clip.objects = {o};
}

// Lit by the headlight with on-the-fly gradients and clip-surface model `model` (layer 3 mm;
// the surface model with its mark), as the slice renderer's lever tests light their scenes.
inline void litWithClipSurface(Scene& s, ClipSurfaceModel model) {
  s.shading.enabled = true;
  s.shading.lights = {Light{}};
  s.shading.precomputedGradients = false;
  s.shading.clipSurface = model;
  s.shading.layerThicknessMm = 3.0;
  s.shading.markClipSurface = model == ClipSurfaceModel::Surface;
}

}  // namespace incise::test
