#pragma once
// Chooses the renderer for a scene: "gl" (the GL ray caster on an offscreen context)
// or "cpu" (the reference). Throws UsageError for unknown names.
#include <filesystem>
#include <string>

#include "io/image_write.h"
#include "render/render_report.h"
#include "render/scene.h"
#include "render/volume_data.h"

namespace incise::app {

// `cacheDir`: where derived clip geometry is cached (empty: none).
ImageRGBA renderScene(const Scene& scene, const VolumeData& data, const std::string& backend,
                      const std::string& context, RenderReport& report, const std::filesystem::path& cacheDir = {});

}  // namespace incise::app
