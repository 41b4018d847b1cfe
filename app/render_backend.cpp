#include "app/render_backend.h"

#include <memory>

#include "app/cli.h"
#include "render/clip/clip_resources.h"
#include "render/feature_matrix.h"
#include "render/gl/context.h"
#include "render/ray/ray_renderer.h"
#include "render/reference/same_representation.h"
#include "render/slice/slice_renderer.h"

namespace incise::app {

ImageRGBA renderScene(const Scene& scene, const VolumeData& data, const std::string& backend,
                      const std::string& context, RenderReport& report, const std::filesystem::path& cacheDir) {
  if (backend != "cpu" && backend != "gl") throw UsageError("--backend: expected gl or cpu, got '" + backend + "'");
  const ClipResources clip = resolveClipResources(scene, data, 96, cacheDir);
  for (const auto& n : clip.notes) report.notes.push_back(n);
  // Same-representation refuses what the GL renderer refuses, with the same message.
  if (backend == "cpu") return renderReference(scene, data, clip, scene.render.reference, &report);

  gl::Backend b;
  try {
    b = gl::backendFromName(context);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--context: ") + e.what());
  }
  if (b == gl::Backend::Glfw) throw UsageError("--context: offscreen rendering takes osmesa or egl");
  auto ctx = gl::createContext(b, 16, 16);
  // The ray caster (production) renders none, analytic, ray-depth and the voxel techniques;
  // the paper's slice techniques run in the slice renderer (render/feature_matrix.h decides).
  if (featureRendererFor(scene) == FeatureRenderer::Ray) {
    RayRenderer renderer;
    return renderer.render(scene, data, clip, &report);
  }
  SliceRenderer renderer;
  return renderer.render(scene, data, clip.gl, &report);
}

}  // namespace incise::app
