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

LoadedScene loadSceneData(Scene& scene);

}  // namespace incise
