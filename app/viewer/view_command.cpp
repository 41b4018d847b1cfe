// incise view: open a case in the workstation window.
#include <iostream>

#include "app/arg_parser.h"
#include "app/scene_file.h"
#include "app/viewer/viewer.h"
#include "app/viewer/viewer_app.h"
#include "io/error.h"
#include "segmentation/geometry_cache.h"

namespace incise::viewer {

namespace {
constexpr const char* kUsage = R"(usage: incise view [VOLUME | --phantom NAME] [options]

Opens the case in a window: a 3D view (the GL ray caster), a slice pane, the segment list
and an overlay; F1 in the window lists the bindings (docs/viewer.md).

  VOLUME               NIfTI (.nii, .nii.gz), NRRD (.nrrd, .nhdr) or a DICOM folder
  --phantom NAME       fig9 | segmentation | segmentation-aniso | segmentation-oblique
  --labels FILE        label map for the volume
  --series N|UID       DICOM folder with several series
  --scene FILE.json    start from a scene file (its volume unless VOLUME / --phantom is given)
  --mesh FILE          a mesh (OBJ, STL, PLY, OFF, VTK) that M makes the clip object
  --size WxH           window size (default 1200x760)
  --record FILE.json   write the input events (with times) when the window closes
  --replay FILE.json   drive the window from recorded events; at the end write the final
                       scene and a screenshot and close (--stay keeps the window open)
  --screenshot-dir DIR where P / F12 (and a replay) write screenshots (default .)
  --save-scene FILE    where ctrl+S (and the end of a replay) writes the scene
                       (default DIR/<case>.scene.json, DIR/final.scene.json after a replay)
  --state-dir DIR      autosave folder (default $XDG_STATE_HOME/incise/autosave)
  --no-restore         do not restore the last session's cut of this case
  --no-autosave        do not autosave
  --cache DIR          geometry cache for segment meshes (default $XDG_CACHE_HOME/incise); --no-cache
  --preview-scale F    resolution of the preview while dragging (default 0.5)
)";
}  // namespace

int runView(const std::vector<std::string>& args) {
  using app::ArgParser;
  using app::UsageError;
  try {
    ArgParser p(args,
                {"phantom", "labels", "series", "scene", "mesh", "size", "record", "replay", "screenshot-dir",
                 "save-scene", "state-dir", "cache", "preview-scale", "phantom-size"},
                {"no-restore", "no-autosave", "no-cache", "stay"});
    if (p.help()) {
      std::cout << kUsage;
      return 0;
    }
    if (p.positional().size() > 1) throw UsageError("expected at most one VOLUME argument");
    if (!p.positional().empty() && p.has("phantom")) throw UsageError("give either VOLUME or --phantom, not both");
    ViewerOptions o;
    if (auto sf = p.get("scene")) {
      o.scene = readSceneFile(*sf);
      o.sceneFromFile = true;
    }
    if (!p.positional().empty() || p.has("phantom")) {
      o.scene.volume = VolumeSource{};
      if (!p.positional().empty()) o.scene.volume.path = p.positional()[0];
      else o.scene.volume.phantom = *p.get("phantom");
    } else if (!p.has("scene")) {
      throw UsageError("expected a VOLUME, --phantom NAME or --scene FILE");
    }
    if (auto v = p.get("labels")) o.scene.volume.labelsPath = *v;
    if (auto v = p.get("series")) o.scene.volume.series = *v;
    o.scene.volume.phantomSize = p.integer("phantom-size", o.scene.volume.phantomSize, 0, 1024);
    p.size("size", o.width, o.height);
    if (o.width < 320 || o.height < 240) throw UsageError("--size: expected at least 320x240");
    if (auto v = p.get("mesh")) o.meshPath = *v;
    if (auto v = p.get("record")) o.record = *v;
    if (auto v = p.get("replay")) o.replay = *v;
    if (auto v = p.get("screenshot-dir")) o.screenshotDir = *v;
    if (auto v = p.get("save-scene")) o.saveScene = *v;
    if (auto v = p.get("state-dir")) o.stateDir = *v;
    o.restore = !p.has("no-restore");
    o.autosave = !p.has("no-autosave");
    o.exitAfterReplay = !p.has("stay");
    o.previewScale = p.number("preview-scale", o.previewScale, 0.1, 1.0);
    if (!p.has("no-cache")) o.cacheDir = p.get("cache").value_or(GeometryCache::defaultDirectory().string());
    return runViewer(o);
  } catch (const UsageError& e) {
    std::cerr << "incise view: " << e.what() << "\n(see incise view --help)\n";
    return 2;
  } catch (const InputError& e) {
    std::cerr << "incise view: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace incise::viewer
