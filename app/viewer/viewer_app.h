#pragma once
// The workstation window (`incise view`): a 3D pane drawn by the GL ray caster (or the
// slice renderer for the paper's slice techniques, fading and exploded views), a 2D slice
// pane, the segment list and a FreeType text overlay, all in our own GL on a GLFW
// window. docs/viewer.md lists the bindings.
//
// Threads: the window thread renders and handles input; loading the case and preparing
// clip geometry (segment meshes, distance volumes) run on worker threads whose results
// the window thread picks up between frames, so input is never blocked by them.
#include <filesystem>
#include <optional>
#include <string>

#include "render/scene.h"

namespace incise::viewer {

struct ViewerOptions {
  Scene scene;                     // its volume source names the case
  bool sceneFromFile = false;      // --scene given: do not restore the autosave over it
  int width = 1200, height = 760;  // window size
  std::filesystem::path record;    // write input events here on exit
  std::filesystem::path replay;    // drive the window from these events
  std::filesystem::path screenshotDir = ".";
  std::filesystem::path saveScene;  // Ctrl+S target (default: <screenshot dir>/<case>.scene.json)
  std::filesystem::path stateDir;   // autosave folder (default: autosaveDirectory())
  bool restore = true, autosave = true;
  std::filesystem::path cacheDir;  // geometry cache (empty: none)
  std::string meshPath;            // the mesh M makes the clip object
  bool exitAfterReplay = true;
  double previewScale = 0.5;       // preview resolution while dragging
  double stepMm = 0.0;             // --step: the full-quality step (0: the scene's or the data's)
  double previewStepFactor = 2.0;  // ... and its longer step
};

// Opens the window and runs until it is closed (or the replay ends). Returns the exit
// code; a window that cannot be opened is reported on stderr with exit code 1.
int runViewer(const ViewerOptions& options);

}  // namespace incise::viewer
