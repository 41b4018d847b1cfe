#pragma once
// The scene file: JSON image of render/scene.h. `render --scene` and the viewer read
// and write it; writing then reading gives the same Scene. Every problem is an
// InputError naming the file and the field path (e.g. "camera.azimuth").
#include <filesystem>
#include <string>

#include "render/scene.h"

namespace incise {

Scene readSceneFile(const std::filesystem::path& path);
Scene parseScene(const std::string& json, const std::string& fileName);
std::string sceneToJson(const Scene& scene);
// A transfer-function file: the scene file's "transfer_function" object on its own
// ({"preset": ..., "window": ..., "level": ..., "points": [[u, r, g, b, opacity], ...]}).
TransferFunction readTransferFunctionFile(const std::filesystem::path& path);
void writeSceneFile(const std::filesystem::path& path, const Scene& scene);

}  // namespace incise
