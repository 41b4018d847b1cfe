#include "app/render_backend.h"

#include "app/arg_parser.h"
#include "render/reference/reference_renderer.h"

namespace incise::app {

ImageRGBA renderScene(const Scene& scene, const VolumeData& data, const std::string& backend,
                      const std::string& context, RenderReport& report) {
  (void)context;
  if (backend == "cpu") {
    ReferenceRenderer ref;
    return ref.render(scene, data, &report);
  }
  throw UsageError("--backend: expected gl or cpu, got '" + backend + "'");
}

}  // namespace incise::app
