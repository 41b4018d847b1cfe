#pragma once
// Loading what a Scene names: the volume (file or phantom), its label map (resampled
// onto the volume grid when needed) and, when the scene has none, a camera framing it.
#include <string>
#include <vector>

#include "render/scene.h"
#include "render/volume_data.h"

namespace incise {

struct LoadedScene {
  VolumeData data;
  std::vector<std::string> notes;  // what loading did that the user should know (resampling, ...)
};

// Loads the scene's data; a scene without a camera gets one framing the volume, and one
// without a transfer function gets defaultTransferFunction (both reported in notes).
LoadedScene loadSceneData(Scene& scene);
TransferFunction defaultTransferFunction(const Volume& volume, const VolumeData& data);

}  // namespace incise
