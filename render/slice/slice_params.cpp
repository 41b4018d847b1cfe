#include "render/slice/slice_params.h"

#include <algorithm>
#include <cmath>

#include <glm/gtc/type_ptr.hpp>

#include "render/common/volume_textures.h"

namespace incise::slice {

namespace {
void putMatrix(float* dst, const glm::mat4& m) { std::copy(glm::value_ptr(m), glm::value_ptr(m) + 16, dst); }
void put4(float* dst, double x, double y, double z, double w) {
  dst[0] = float(x);
  dst[1] = float(y);
  dst[2] = float(z);
  dst[3] = float(w);
}
}  // namespace

SliceParamsGpu sliceParams(const Scene& scene, const VolumeData& data, double dx) {
  SliceParamsGpu p{};
  const Camera& cam = scene.camera;
  const Camera::Frame fr = cam.frame();
  const double aspect = double(scene.render.width) / scene.render.height;
  glm::dmat4 indexToTex(1.0);
  for (int a = 0; a < 3; ++a) {
    indexToTex[a][a] = 1.0 / data.grid.dims[a];
    indexToTex[3][a] = 0.5 / data.grid.dims[a];
  }
  putMatrix(p.projection, glm::mat4(cam.projectionMatrix(aspect)));
  putMatrix(p.viewToWorld, glm::mat4(glm::inverse(cam.view())));
  putMatrix(p.worldToTex, glm::mat4(indexToTex * data.grid.worldToIndex()));
  putMatrix(p.windowToWorld, glm::mat4(glm::inverse(cam.projectionMatrix(aspect) * cam.view())));
  const bool ortho = cam.projection == Projection::Orthographic;
  put4(p.eye, fr.eye.x, fr.eye.y, fr.eye.z, ortho ? 1.0 : 0.0);
  put4(p.forward, fr.forward.x, fr.forward.y, fr.forward.z, dx);
  const double tanHalf = std::tan(glm::radians(cam.fovYDeg) * 0.5);
  put4(p.halfSize, tanHalf * aspect, tanHalf, 0.5 * cam.orthoHeight * aspect, 0.5 * cam.orthoHeight);
  const glm::vec3 off(scene.clip.explodeOffsetMm);  // float first, as the uniform was
  put4(p.explode, off.x, off.y, off.z, scene.clip.exploded() ? 1.0 : 0.0);
  const TransferFunction& tf = scene.tf;
  put4(p.transfer, tf.level - 0.5 * tf.window, 1.0 / tf.window, double(kTransferTableSize), 0.0);
  put4(p.viewport, scene.render.width, scene.render.height, 0.0, 0.0);
  return p;
}

}  // namespace incise::slice
