#include "render/slice/slice_stack.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace incise::slice {

namespace {

// The eye-depth range [zMin, zMax] of the volume's extent (and of the exploded part's).
void eyeDepthRange(const Scene& scene, const VolumeData& data, double& zMin, double& zMax) {
  const Camera::Frame fr = scene.camera.frame();
  zMin = 1e300;
  zMax = -1e300;
  auto extend = [&](const glm::dvec3& offset) {
    for (int c = 0; c < 8; ++c) {
      const glm::dvec3 idx((c & 1) ? data.grid.dims.x - 0.5 : -0.5, (c & 2) ? data.grid.dims.y - 0.5 : -0.5,
                           (c & 4) ? data.grid.dims.z - 0.5 : -0.5);
      const double z = glm::dot(data.grid.toWorld(idx) + offset - fr.eye, fr.forward);
      zMin = std::min(zMin, z);
      zMax = std::max(zMax, z);
    }
  };
  extend(glm::dvec3(0.0));
  if (scene.clip.exploded()) extend(scene.clip.explodeOffsetMm);
}

}  // namespace

Camera sliceCamera(const Scene& scene, const VolumeData& data) {
  Camera c = scene.camera;
  double zMin, zMax;
  eyeDepthRange(scene, data, zMin, zMax);
  if (zMax >= c.farMm) c.farMm = 1.01 * zMax + 1.0;  // as the ray caster's peel camera (render/ray/depth_clip.cpp)
  return c;
}

SliceStack sliceStack(const Scene& scene, const VolumeData& data) {
  double zMin, zMax;
  eyeDepthRange(scene, data, zMin, zMax);
  zMin = std::max(zMin, scene.camera.nearMm);
  SliceStack r;
  r.zMin = zMin;
  r.dx = scene.render.stepMm;
  const double n = zMax > zMin ? std::ceil((zMax - zMin) / r.dx) : 0.0;
  if (!(n <= 100000.0))
    throw std::invalid_argument("render.step_mm: " + std::to_string(long(std::min(n, 1e18))) +
                                " slices; expected a coarser step");
  r.slices = int(n);
  return r;
}

}  // namespace incise::slice
