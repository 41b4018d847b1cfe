// incise view: open a case in the workstation window; a CLI11 command like the others
// (app/commands.h), registered from app/main.cpp because incise_viewer is linked only
// into the executable.
#include <memory>
#include <string>

#include "app/cli.h"
#include "app/scene_file.h"
#include "app/viewer/viewer.h"
#include "app/viewer/viewer_app.h"
#include "io/error.h"
#include "segmentation/geometry_cache.h"

namespace incise::viewer {

namespace {

// What `incise view` was asked for, before the scene file is read.
struct ViewArgs {
  std::string volume, phantom, labels, series, scene, mesh, size, record, replay, screenshotDir, saveScene, stateDir,
      cache;
  int phantomSize = -1;
  double previewScale = -1.0;
  double stepMm = -1.0;
  bool noRestore = false, noAutosave = false, noCache = false, stay = false;
};

int runView(const ViewArgs& a) {
  if (!a.volume.empty() && !a.phantom.empty()) throw app::UsageError("give either VOLUME or --phantom, not both");
  ViewerOptions o;
  if (!a.scene.empty()) {
    o.scene = readSceneFile(a.scene);
    o.sceneFromFile = true;
  }
  if (!a.volume.empty() || !a.phantom.empty()) {
    o.scene.volume = VolumeSource{};
    if (!a.volume.empty())
      o.scene.volume.path = a.volume;
    else
      o.scene.volume.phantom = a.phantom;
  } else if (a.scene.empty()) {
    throw app::UsageError("expected a VOLUME, --phantom NAME or --scene FILE");
  }
  if (!a.labels.empty()) o.scene.volume.labelsPath = a.labels;
  if (!a.series.empty()) o.scene.volume.series = a.series;
  if (a.phantomSize >= 0) o.scene.volume.phantomSize = a.phantomSize;
  if (!a.size.empty()) {
    app::parseImageSize("--size", a.size, o.width, o.height);
    if (o.width < 320 || o.height < 240) throw app::UsageError("--size: expected WxH of at least 320x240");
  }
  o.meshPath = a.mesh;
  o.record = a.record;
  o.replay = a.replay;
  if (!a.screenshotDir.empty()) o.screenshotDir = a.screenshotDir;
  o.saveScene = a.saveScene;
  o.stateDir = a.stateDir;
  o.restore = !a.noRestore;
  o.autosave = !a.noAutosave;
  o.exitAfterReplay = !a.stay;
  if (a.previewScale > 0.0) o.previewScale = a.previewScale;
  if (a.stepMm > 0.0) o.stepMm = a.stepMm;
  if (!a.noCache) o.cacheDir = !a.cache.empty() ? a.cache : GeometryCache::defaultDirectory().string();
  return runViewer(o);
}

}  // namespace

void addViewCommand(CLI::App& root) {
  auto a = std::make_shared<ViewArgs>();
  CLI::App& cmd = app::addCommand(root, "view", "open a case in the workstation window (cuts, picking, slices)");
  cmd.footer(
      "Opens the case in a window: a 3D view (the GL ray caster), a slice pane, the segment list and an\n"
      "overlay; F1 in the window lists the bindings (docs/viewer.md).");
  cmd.add_option("VOLUME", a->volume, "NIfTI (.nii, .nii.gz), NRRD (.nrrd, .nhdr) or a DICOM folder");
  cmd.add_option("--phantom", a->phantom, "a built-in phantom instead of VOLUME")
      ->type_name("fig9|segmentation|segmentation-aniso|segmentation-oblique");
  cmd.add_option("--phantom-size", a->phantomSize, "phantom grid size in voxels (0: the phantom's default)")
      ->type_name("N")
      ->check(app::integerIn(0, 1024));
  cmd.add_option("--labels", a->labels, "label map for the volume")->type_name("FILE");
  cmd.add_option("--series", a->series, "DICOM folder with several series: which one")->type_name("N|UID");
  cmd.add_option("--scene", a->scene, "start from a scene file (its volume unless VOLUME / --phantom is given)")
      ->type_name("FILE.json");
  cmd.add_option("--mesh", a->mesh, "a mesh (OBJ, STL, PLY, OFF, VTK) that M makes the clip object")->type_name("FILE");
  cmd.add_option("--size", a->size, "window size (default 1200x760, at least 320x240)")
      ->type_name("WxH")
      ->check(app::imageSizeValue());
  cmd.add_option("--record", a->record, "write the input events (with times) when the window closes")
      ->type_name("FILE.json");
  cmd.add_option("--replay", a->replay,
                 "drive the window from recorded events; at the end write the final scene and a screenshot and "
                 "close (--stay keeps the window open)")
      ->type_name("FILE.json");
  cmd.add_flag("--stay", a->stay, "keep the window open after a replay");
  cmd.add_option("--screenshot-dir", a->screenshotDir, "where P / F12 (and a replay) write screenshots (default .)")
      ->type_name("DIR");
  cmd.add_option("--save-scene", a->saveScene,
                 "where ctrl+S (and the end of a replay) writes the scene (default DIR/<case>.scene.json, "
                 "DIR/final.scene.json after a replay)")
      ->type_name("FILE");
  cmd.add_option("--state-dir", a->stateDir, "autosave folder (default $XDG_STATE_HOME/incise/autosave)")
      ->type_name("DIR");
  cmd.add_flag("--no-restore", a->noRestore, "do not restore the last session's cut of this case");
  cmd.add_flag("--no-autosave", a->noAutosave, "do not autosave");
  cmd.add_option("--cache", a->cache, "geometry cache for segment meshes (default $XDG_CACHE_HOME/incise)")
      ->type_name("DIR");
  cmd.add_flag("--no-cache", a->noCache, "bypass the geometry cache");
  cmd.add_option("--step", a->stepMm,
                 "full-quality step along the ray in mm (default: the scene's, or for a case opened without one half "
                 "the smallest voxel spacing, at least 0.5)")
      ->type_name("MM")
      ->check(app::numberIn(1e-3, 100.0));
  cmd.add_option("--preview-scale", a->previewScale, "resolution of the preview while dragging (default 0.5)")
      ->type_name("F")
      ->check(app::numberIn(0.1, 1.0));
  app::onRun(cmd, [a] { return runView(*a); });
}

}  // namespace incise::viewer
