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

// Loads the scene's data; a scene without a camera (or with a partial one) gets one framing
// the volume, and one
// without a transfer function gets defaultTransferFunction (render/transfer_function.h; both reported in notes).
LoadedScene loadSceneData(Scene& scene);
// Segments styled without a colour (or a transfer function of their own) take their
// label-table colour, when the table has one (reported in `notes`).
void colourSegmentsFromTable(Scene& scene, const VolumeData& data, std::vector<std::string>& notes);
// No camera: a three-quarter view framing the volume (app/framing.h). A partial camera
// (Scene::cameraGiven): the fields not given frame the volume, reported in `notes`.
void frameUnsetCamera(Scene& scene, const VolumeData& data, std::vector<std::string>& notes);

}  // namespace incise
