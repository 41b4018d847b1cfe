#pragma once
// The GL ray caster (production renderer): one fragment per pixel marches the volume
// through the transfer function with the integration scheme of render/ray_integration.h,
// so it matches the CPU reference (render/reference/) up to float precision.
//
//   auto ctx = gl::createContext();              // OSMesa, current
//   RayRenderer renderer;                         // needs the current context
//   ImageRGBA img = renderer.render(scene, data, &report);
//
// Supported: perspective and orthographic cameras, no clipping or ClipTechnique::Analytic
// with up to kMaxClipShapes sphere / box / cylinder / half-space shapes (probe or cut,
// union or intersection). Other techniques and torus shapes throw std::invalid_argument;
// shading is not implemented yet (the image is unshaded and the report says so).
// GL objects (volume and transfer-function textures, programs per variant key, the
// render target) are kept between frames and re-made only when their input changes.
#include <memory>
#include <string>

#include "io/image_write.h"
#include "render/features.h"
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

  ImageRGBA render(const Scene& scene, const VolumeData& data, RenderReport* report = nullptr);

  // The features of `scene` this renderer builds a program for (Shading is dropped).
  static VariantKey variantFor(const Scene& scene);
  // The generated GLSL of a variant, without GL: what the driver compiles (for tests and
  // glslangValidator). Throws gl::ShaderError on a missing file or hook.
  struct Sources {
    std::string vertex, fragment;
  };
  static Sources sources(VariantKey key);
  // Every variant the renderer can build.
  static std::vector<VariantKey> supportedVariants();

  // Programs compiled so far (tests: one per variant key).
  int cachedPrograms() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace incise
